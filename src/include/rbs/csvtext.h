/* rbs/csvtext.h — the text layer shared by the numeric CSV readers (samples.c, bearing_csv.c): the buffer
 * checked for text, copied with a UTF-8 byte-order mark dropped, walked line by line with exact line numbers
 * (empty lines counted, which strtok would merge), a header compared without its units, and the row store
 * grown. The readers keep their own columns, ranges and messages. */
#ifndef RBS_CSVTEXT_H
#define RBS_CSVTEXT_H

#include <stddef.h>

#include "rbs/error.h"

/* One table's text being walked. Owns copy; free with rbs_csvtext_close. */
typedef struct rbs_csvtext {
    char *copy;       /* the text, NUL-terminated, without a BOM; lines are cut in place */
    char *next;       /* where the next line starts, NULL at the end */
    long line;        /* 1-based number of the line rbs_csvtext_next returned last */
} rbs_csvtext;

/* Check buf[0..len) and copy it into *t. name is the file named in messages, what the table's kind and
 * header the expected header line (for "<name>: empty <what> (expected header <header>)"). Errors:
 * RBS_EPARSE for an empty buffer or a control byte other than tab, CR and LF ("binary content (byte 0x..
 * at offset N)"), RBS_ENOMEM. On error *t holds nothing to free. */
int rbs_csvtext_open(rbs_csvtext *t, const char *buf, size_t len, const char *name, const char *what,
                     const char *header, rbs_error *err);

/* The next line with blanks trimmed (it may be ""), its number in t->line; NULL after the last line. The
 * text is owned by t. */
char *rbs_csvtext_next(rbs_csvtext *t);

/* Free the copy (t may be NULL or closed already). */
void rbs_csvtext_close(rbs_csvtext *t);

/* s with leading and trailing blanks removed (trailing ones overwritten in place). */
char *rbs_csvtext_trim(char *s);

/* The header line l without white space and without units in brackets or parentheses ("v_z [m/s]" ->
 * "v_z"), into hdr[0..n) (n >= 1; a longer header is cut). */
void rbs_csvtext_header(const char *l, char *hdr, size_t n);

/* Double the row store (*rows: *cap rows of ncol doubles; *lines: their line numbers). On RBS_ENOMEM the
 * old arrays stay valid (and owned by the caller) and *cap is unchanged. */
int rbs_csvtext_grow(double **rows, long **lines, size_t *cap, size_t ncol, rbs_error *err);

#endif
