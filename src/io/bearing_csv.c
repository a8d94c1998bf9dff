/* bearing_csv.c — the reader of [bearing] model = table's coefficient table (doc/method.md §3.8): a small
 * hand-written CSV reader as samples.c (nine numeric columns, one header line, '#' comments: a CSV library
 * would add nothing). Every error names file:line and what is allowed. The core interpolates the table
 * (bearing_table.c); this file only reads and checks it. */
#include "rbs/bearing_csv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/csvtext.h"
#include "rbs/file.h"
#include "rbs/number.h"

#define NCOL 9
static const char *const COLS[NCOL] = {"speed", "kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"};
#define HEADER "speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy"

static int check_value(int col, double v, const char *name, long line, rbs_error *err)
{
    if (col == 0 && !(v > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "%s:%ld: column speed = %g out of range (allowed speed > 0)", name, line, v);
    if ((col == 1 || col == 4 || col == 5 || col == 8) && !(v >= 0.0))
        return rbs_error_set(err, RBS_EINVAL,
                             "%s:%ld: column %s = %g out of range (allowed %s >= 0: a direct coefficient)", name, line,
                             COLS[col], v, COLS[col]);
    return RBS_OK;
}

int rbs_bearing_csv_parse(rbs_bearing_table **out, const char *buf, size_t len, const char *name, int speed_unit,
                          rbs_error *err)
{
    *out = NULL;
    rbs_csvtext txt;
    int st = rbs_csvtext_open(&txt, buf, len, name, "bearing table", HEADER, err);
    if (st != RBS_OK)
        return st;
    size_t cap = 16, n = 0;
    double *rows = malloc(cap * NCOL * sizeof *rows);
    long *lines = malloc(cap * sizeof *lines);
    if (!rows || !lines) {
        free(rows), free(lines), rbs_csvtext_close(&txt);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    const double to_rad = speed_unit == RBS_BEARING_CSV_RPM ? M_PI / 30.0 : 1.0;
    int have_header = 0;
    char *l;
    while (st == RBS_OK && (l = rbs_csvtext_next(&txt)) != NULL) {
        const long line = txt.line;
        if (*l == '\0' || *l == '#')
            continue;
        if (!have_header) {
            char hdr[256];
            rbs_csvtext_header(l, hdr, sizeof hdr);
            if (strcmp(hdr, HEADER) != 0) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: header is \"%.60s\"; expected " HEADER, name, line, l);
                break;
            }
            have_header = 1;
            continue;
        }
        if (n == cap && (st = rbs_csvtext_grow(&rows, &lines, &cap, NCOL, err)) != RBS_OK)
            break;
        char *q = l;
        for (int col = 0; col < NCOL && st == RBS_OK; col++) {
            char *comma = strchr(q, ',');
            if (col < NCOL - 1 && !comma) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: %d column(s), expected %d (" HEADER ")", name, line,
                                   col + 1, NCOL);
                break;
            }
            if (col == NCOL - 1 && comma) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: more than %d columns (" HEADER ")", name, line, NCOL);
                break;
            }
            if (comma)
                *comma = '\0';
            char *f = rbs_csvtext_trim(q);
            double v = 0.0;
            const int nc = rbs_number_parse(f, &v); /* the number rule of every input file (rbs/number.h) */
            if (nc != RBS_NUMBER_OK) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: column %s: \"%.40s\" %s", name, line, COLS[col], f,
                                   rbs_number_problem(nc));
                break;
            }
            st = check_value(col, v, name, line, err);
            rows[NCOL * n + (size_t)col] = col == 0 ? v * to_rad : v;
            q = comma ? comma + 1 : q;
        }
        if (st != RBS_OK)
            break;
        if (n > 0 && !(rows[NCOL * n] > rows[NCOL * (n - 1)])) {
            st = rbs_error_set(err, RBS_EINVAL,
                               "%s:%ld: speed %g is not above the previous row's %g (line %ld): the speeds must "
                               "increase strictly", name, line, rows[NCOL * n] / to_rad,
                               rows[NCOL * (n - 1)] / to_rad, lines[n - 1]);
            break;
        }
        lines[n] = line;
        n++;
    }
    if (st == RBS_OK && !have_header)
        st = rbs_error_set(err, RBS_EPARSE, "%s: no header line " HEADER, name);
    if (st == RBS_OK && n < 2)
        st = rbs_error_set(err, RBS_EINVAL, "%s: %zu coefficient row(s), at least 2 are needed (the range of speeds)",
                           name, n);
    rbs_bearing_table *t = NULL;
    if (st == RBS_OK)
        st = rbs_bearing_table_new(&t, n, err);
    if (st == RBS_OK) {
        for (size_t i = 0; i < n; i++) {
            t->speed[i] = rows[NCOL * i];
            memcpy(t->kc + 8 * i, rows + NCOL * i + 1, 8 * sizeof *t->kc);
            t->line[i] = lines[i];
        }
        snprintf(t->file, sizeof t->file, "%s", name);
        *out = t;
    }
    free(rows);
    free(lines);
    rbs_csvtext_close(&txt);
    return st;
}

int rbs_bearing_csv_read(rbs_bearing_table **out, const char *path, int speed_unit, rbs_error *err)
{
    *out = NULL;
    char *buf = NULL;
    size_t len = 0;
    int st = rbs_file_read_named(path, (size_t)16 << 20, "bearing table", &buf, &len, err);
    if (st == RBS_OK)
        st = rbs_bearing_csv_parse(out, buf ? buf : "", len, path, speed_unit, err);
    free(buf);
    return st;
}
