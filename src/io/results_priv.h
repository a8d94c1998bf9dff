/* results_priv.h — private to src/io/results*.c: what the pieces of the results.json writer and reader
 * share (the obj_field row tables, the builder and the reader state, the rbs_rj_* helpers). Not installed;
 * see rbs/results.h for the interface. */
#ifndef RBS_RESULTS_PRIV_H
#define RBS_RESULTS_PRIV_H

#include <jansson.h>
#include <stddef.h>

#include "rbs/file.h"
#include "rbs/result_fields.h"
#include "rbs/results.h"

/* The nested objects with a fixed set of keys (a speed's "floquet", "synchronous_stability_loss" and its
 * crossings, the criteria checks, the operating range, the sidecar record) are tables of rows: the JSON
 * key, the kind of value and where it lives in the C record (offsetof). rbs_rj_put_obj writes the rows in table
 * order, rbs_rj_read_obj reads them back (each missing or mistyped key an error naming its path, as for the
 * field tables of rbs/result_fields.h). Keys whose value is derived (a "required" copied from the
 * settings, a verdict word) stay written and read by hand around them. */
enum {
    OF_NUM,     /* double; non-finite written as null, null read as NaN */
    OF_NUM_REQ, /* double that must be a number on reading */
    OF_UINT,    /* unsigned, 0 .. max */
    OF_ULONG,   /* unsigned long, 0 .. max */
    OF_SIZE,    /* size_t, 0 .. max */
    OF_ULL,     /* unsigned long long, 0 .. max */
    OF_STR,     /* char[n] */
    OF_BOOL,    /* int 0/1 as false/true */
    OF_NAME,    /* int: a name of the rbs_names table n (RBS_NAMES_*) */
    OF_FLAG,    /* int: 0 as null, 1 as the string word */
    OF_SIGN,    /* int: +1 as word, -1 as word2 */
    OF_TRI,     /* int: 0 as null, +1 as word, -1 as word2 */
    OF_NUMS,    /* double[n]; elements as OF_NUM */
    OF_OBJ,     /* a nested object of the rows sub[0 .. n-1] (offsets in the same record) */
    OF_EVENT    /* double as OF_NUM; when not finite, also the string word2 (key) from the char[n] at aux,
                   or word when it is empty; in_sweep: on reading, null or inside the sweep */
};

typedef struct obj_field {
    const char *key;
    int kind;
    size_t off;                  /* offsetof the value in the record */
    size_t n;                    /* OF_STR, OF_EVENT: capacity; OF_NUMS: count; OF_NAME: table; OF_OBJ: rows */
    unsigned long long max;      /* integer kinds: the largest value read */
    const char *word, *word2;    /* OF_FLAG, OF_SIGN, OF_TRI: the strings; OF_EVENT: default reason, its key */
    size_t aux;                  /* OF_EVENT: offsetof the reason */
    const struct obj_field *sub; /* OF_OBJ */
    int in_sweep;                /* OF_EVENT */
} obj_field;

#define OF_ROWS(t) (sizeof(t) / sizeof(t)[0])
#define R_NUM(T, k, m) {.key = k, .kind = OF_NUM, .off = offsetof(T, m)}
#define R_NUMREQ(T, k, m) {.key = k, .kind = OF_NUM_REQ, .off = offsetof(T, m)}
#define R_INT(kd, T, k, m, mx) {.key = k, .kind = kd, .off = offsetof(T, m), .max = mx}
#define R_STR(T, k, m) {.key = k, .kind = OF_STR, .off = offsetof(T, m), .n = sizeof(((T *)0)->m)}
#define R_BOOL(T, k, m) {.key = k, .kind = OF_BOOL, .off = offsetof(T, m)}
#define R_NAME(T, k, m, tab) {.key = k, .kind = OF_NAME, .off = offsetof(T, m), .n = tab}
#define R_WORD(kd, T, k, m, w1, w2) {.key = k, .kind = kd, .off = offsetof(T, m), .word = w1, .word2 = w2}
#define R_NUMS(T, k, m) {.key = k, .kind = OF_NUMS, .off = offsetof(T, m), .n = sizeof(((T *)0)->m) / sizeof(double)}
#define R_OBJ(k, rows) {.key = k, .kind = OF_OBJ, .n = OF_ROWS(rows), .sub = rows}
#define R_EVENT(T, k, m, rk, rm, dflt, chk)                                                                   \
    {.key = k, .kind = OF_EVENT, .off = offsetof(T, m), .n = sizeof(((T *)0)->rm), .word = dflt, .word2 = rk,  \
     .aux = offsetof(T, rm), .in_sweep = chk}

/* The top-level "sidecar" object: file, format, version and byte_order are written with the tree, bytes
 * and sha256 once the sidecar is complete; the reader checks all but byte_order. */
typedef struct sidecar_rec {
    char file[256], format[64], byte_order[64], sha256[72];
    unsigned version;
    unsigned long long bytes;
} sidecar_rec;

/* Building the tree: any allocation failure marks the builder failed; checked once at the end. With bin
 * set, the bulky arrays go to the sidecar bytes and the tree holds {"offset", "count"} references. */
typedef struct builder {
    int failed;
    rbs_buf *bin;     /* sidecar being built (NULL: inline form) */
} builder;

typedef struct rd {
    const char *name;
    rbs_error *err;
    int st;
    char path[512];
    size_t plen;
    const unsigned char *bin; /* the sidecar's bytes (checked against the record), or NULL */
    size_t blen;
    int has_sidecar;          /* the file names a sidecar */
    int skip_bulk;            /* RBS_RESULTS_SKIP_BULK: references read as empty arrays */
    const rbs_results *r;     /* for the sweep range of the value checks */
} rd;

/* results.c */
extern const char *const rbs_rj_sens_case[2];
extern const int rbs_rj_sens_events[3];
json_t *rbs_rj_bool(builder *b, int v);
json_t *rbs_rj_chk(builder *b, json_t *v);
json_t *rbs_rj_num(builder *b, double v);
json_t *rbs_rj_num_array(builder *b, const double *v, size_t n);
json_t *rbs_rj_obj_array(builder *b, const void *recs, size_t n, size_t sz, const obj_field *fs, size_t nf);
int rbs_rj_plain_name(const char *s);
void rbs_rj_push(builder *b, json_t *arr, json_t *v);
void rbs_rj_put(builder *b, json_t *obj, const char *key, json_t *v);
void rbs_rj_put_obj(builder *b, json_t *obj, const void *rec, const obj_field *fs, size_t n);
json_t *rbs_rj_str(builder *b, const char *s);
json_t *rbs_rj_uint(builder *b, unsigned long long v);

/* results_criteria.c */
void rbs_rj_build_verdict(builder *b, json_t *root, json_t *ms, const rbs_results *r);
int rbs_rj_read_verdict(rd *c, const json_t *root, rbs_results *r);

/* results_read.c */
int rbs_rj_as_num(rd *c, const json_t *v, double *out, int nullable);
int rbs_rj_as_str(rd *c, const json_t *v, char *buf, size_t cap);
int rbs_rj_as_uint(rd *c, const json_t *v, unsigned long long max, unsigned long long *out);
int rbs_rj_check_in_sweep(rd *c, double v);
int rbs_rj_check_method_values(rd *c, const rbs_method_result *m);
int rbs_rj_check_order(rd *c, const rbs_speed_result *s, size_t n, int descending);
int rbs_rj_check_speed_values(rd *c, const rbs_speed_result *s);
size_t rbs_rj_enter_index(rd *c, size_t i);
size_t rbs_rj_enter_key(rd *c, const char *key);
int rbs_rj_failm(rd *c, const char *msg);
int rbs_rj_failv(rd *c, const char *what, const json_t *v);
json_t *rbs_rj_field(rd *c, const json_t *obj, const char *key, size_t *old);
json_t *rbs_rj_get_arr(rd *c, const json_t *obj, const char *key, size_t *old);
int rbs_rj_get_bool(rd *c, const json_t *obj, const char *key, int *out);
int rbs_rj_get_bulk(rd *c, const json_t *obj, const char *key, size_t cols, double **out, size_t *n, int nullable);
int rbs_rj_get_name_in(rd *c, const json_t *obj, const char *key, const char *const *names, int n, int *out);
int rbs_rj_get_num(rd *c, const json_t *obj, const char *key, double *out, int nullable);
json_t *rbs_rj_get_obj(rd *c, const json_t *obj, const char *key, size_t *old);
int rbs_rj_get_rows(rd *c, const json_t *obj, const char *key, size_t cols, double **out, size_t *rows,
                    int nullable);
int rbs_rj_get_str(rd *c, const json_t *obj, const char *key, char *buf, size_t cap);
int rbs_rj_get_uint(rd *c, const json_t *obj, const char *key, unsigned long long max, unsigned long long *out);
int rbs_rj_get_unsigned(rd *c, const json_t *obj, const char *key, unsigned *out);
int rbs_rj_get_vec(rd *c, const json_t *obj, const char *key, double **out, size_t *n, int nullable);
void rbs_rj_leave(rd *c, size_t old);
int rbs_rj_name_index(rd *c, const json_t *v, const char *const *names, int n, int *out);
int rbs_rj_read_fixed(rd *c, const json_t *a, double *out, size_t n, int nullable);
int rbs_rj_read_obj(rd *c, const json_t *obj, void *rec, const obj_field *fs, size_t n);
int rbs_rj_read_obj_array(rd *c, const json_t *obj, const char *key, void *recs, size_t cap, size_t sz,
                          const obj_field *fs, size_t nf, size_t *n, const char *too_many);

/* results_tables.c */
extern const obj_field rbs_rj_floq_crossing[];
extern const size_t rbs_rj_floq_crossing_n;
extern const obj_field rbs_rj_floq_event[];
extern const size_t rbs_rj_floq_event_n;
extern const obj_field rbs_rj_floq_fit[];
extern const size_t rbs_rj_floq_fit_n;
extern const obj_field rbs_rj_floq_hyst[];
extern const size_t rbs_rj_floq_hyst_n;
extern const obj_field rbs_rj_floq_pn[];
extern const size_t rbs_rj_floq_pn_n;
extern const obj_field rbs_rj_floq_return[];
extern const size_t rbs_rj_floq_return_n;
extern const obj_field rbs_rj_floq_speed[];
extern const size_t rbs_rj_floq_speed_n;
extern const char *const rbs_rj_floq_status[];
extern const obj_field rbs_rj_floq_tolcheck[];
extern const size_t rbs_rj_floq_tolcheck_n;
/* the present methods of r in report order (rank ascending, the order of the file), mutable; returns the count */
size_t rbs_rj_ranked(rbs_results *r, rbs_method_result *out[RBS_MAX_METHODS]);
extern const obj_field rbs_rj_parameter[];
extern const size_t rbs_rj_parameter_n;
extern const obj_field rbs_rj_samples[];
extern const size_t rbs_rj_samples_n;
extern const char rbs_rj_sidecar_format[];
extern const obj_field rbs_rj_sidecar_head[];
extern const size_t rbs_rj_sidecar_head_n;
extern const unsigned char rbs_rj_sidecar_magic[8];
extern const char rbs_rj_sidecar_order[];
extern const obj_field rbs_rj_sidecar_order_row[];
extern const size_t rbs_rj_sidecar_order_row_n;
extern const obj_field rbs_rj_sidecar_tail[];
extern const size_t rbs_rj_sidecar_tail_n;
extern const obj_field rbs_rj_sweep[];
extern const size_t rbs_rj_sweep_n;
extern const obj_field rbs_rj_variant[];
extern const size_t rbs_rj_variant_n;
extern const char *const rbs_rj_vp_keys[];
void *rbs_rj_field_at(void *rec, const rbs_field *f, size_t k, size_t size);
int rbs_rj_field_int(const void *rec, const rbs_field *f, size_t k);
double rbs_rj_field_real(const void *rec, const rbs_field *f, size_t k);
unsigned rbs_rj_field_uint(const void *rec, const rbs_field *f, size_t k);
int rbs_rj_names_of(int type);

#endif
