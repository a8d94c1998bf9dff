/* samples.c — the VP samples table reader (doc/method.md §3.3, §8). A small hand-written CSV reader: the format is
 * five numeric columns with one header line and '#' comments, so a CSV library would add nothing. Every
 * error names file:line and what is allowed. */
#include "rbs/samples.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/csvtext.h"
#include "rbs/file.h"
#include "rbs/number.h"

static const char *COLS[5] = {"eps", "rpm", "v_z", "z", "tau"};

static const char *RULES[5] = {"0 <= eps < 1", "0 < rpm <= 1e6", "0 < v_z <= 1000 m/s", "-1 < z <= 100 (1 + z > 0)",
                                "0 <= tau <= 2"};

static int check_range(int col, double v, const char *name, long line, rbs_error *err)
{
    const char *rule = NULL;
    switch (col) {
    case 0: if (!(v >= 0.0 && v < 1.0)) rule = RULES[0]; break;
    case 1: if (!(v > 0.0 && v <= 1e6)) rule = RULES[1]; break;
    case 2: if (!(v > 0.0 && v <= 1e3)) rule = RULES[2]; break;
    case 3: if (!(v > -1.0 && v <= 100.0)) rule = RULES[3]; break;
    case 4: if (!(v >= 0.0 && v <= 2.0)) rule = RULES[4]; break;
    }
    if (rule)
        return rbs_error_set(err, RBS_EINVAL, "%s:%ld: column %s = %g out of range (allowed %s)", name, line,
                             COLS[col], v, rule);
    return RBS_OK;
}

int rbs_samples_parse(rbs_samples *s, const char *buf, size_t len, const char *name, rbs_error *err)
{
    memset(s, 0, sizeof *s);
    rbs_csvtext txt;
    int st = rbs_csvtext_open(&txt, buf, len, name, "samples file", "eps,rpm,v_z,z,tau", err);
    if (st != RBS_OK)
        return st;
    size_t cap = 64, n = 0;
    double *rows = malloc(cap * 5 * sizeof *rows);
    long *lines = malloc(cap * sizeof *lines);
    if (!rows || !lines) {
        free(rows), free(lines), rbs_csvtext_close(&txt);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    int have_header = 0, stand_in = 0;
    char note[512] = "";
    char *l;
    while (st == RBS_OK && (l = rbs_csvtext_next(&txt)) != NULL) {
        const long line = txt.line;
        if (*l == '\0')
            continue;
        if (*l == '#') {
            const char *c = rbs_csvtext_trim(l + 1);
            if (!note[0])
                snprintf(note, sizeof note, "%s", c);
            char up[512];
            size_t k = 0;
            for (; c[k] && k < sizeof up - 1; k++)
                up[k] = (char)toupper((unsigned char)c[k]);
            up[k] = '\0';
            if (strstr(up, "STAND-IN") || strstr(up, "NOT CFD"))
                stand_in = 1;
            continue;
        }
        if (!have_header) {
            char hdr[256];
            /* units may follow each name in brackets or parentheses: "v_z [m/s]" */
            rbs_csvtext_header(l, hdr, sizeof hdr);
            if (strcmp(hdr, "eps,rpm,v_z,z,tau") != 0) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: header is \"%.60s\"; expected eps,rpm,v_z,z,tau", name,
                                   line, l);
                break;
            }
            have_header = 1;
            continue;
        }
        if (n == cap && (st = rbs_csvtext_grow(&rows, &lines, &cap, 5, err)) != RBS_OK)
            break;
        char *q = l;
        for (int col = 0; col < 5 && st == RBS_OK; col++) {
            char *comma = strchr(q, ',');
            if (col < 4 && !comma) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: %d column(s), expected 5 (eps,rpm,v_z,z,tau)", name,
                                   line, col + 1);
                break;
            }
            if (col == 4 && comma) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: more than 5 columns (eps,rpm,v_z,z,tau)", name, line);
                break;
            }
            if (comma)
                *comma = '\0';
            char *f = rbs_csvtext_trim(q);
            double v = 0.0;
            /* the number rule of every input file (rbs/number.h): decimal only; subnormals are finite */
            const int nc = rbs_number_parse(f, &v);
            if (nc == RBS_NUMBER_OVERFLOW || nc == RBS_NUMBER_UNDERFLOW) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: column %s: \"%.40s\" %s; allowed %s", name, line, COLS[col],
                                   f, rbs_number_problem(nc), RULES[col]);
                break;
            }
            if (nc != RBS_NUMBER_OK) {
                st = rbs_error_set(err, RBS_EPARSE, "%s:%ld: column %s: \"%.40s\" %s", name, line, COLS[col], f,
                                   rbs_number_problem(nc));
                break;
            }
            st = check_range(col, v, name, line, err);
            rows[5 * n + (size_t)col] = v;
            q = comma ? comma + 1 : q;
        }
        if (st != RBS_OK)
            break;
        for (size_t i = 0; i < n; i++)
            if (rows[5 * i] == rows[5 * n] && rows[5 * i + 1] == rows[5 * n + 1]) {
                st = rbs_error_set(err, RBS_EINVAL, "%s:%ld: duplicate sample point (eps %g, rpm %g) first given on line %ld",
                                   name, line, rows[5 * n], rows[5 * n + 1], lines[i]);
                break;
            }
        lines[n] = line;
        n++;
    }
    if (st == RBS_OK && !have_header)
        st = rbs_error_set(err, RBS_EPARSE, "%s: no header line eps,rpm,v_z,z,tau", name);
    if (st == RBS_OK && n < RBS_RBF_MIN_POINTS)
        st = rbs_error_set(err, RBS_EINVAL, "%s: %zu sample rows, at least %d are needed", name, n, RBS_RBF_MIN_POINTS);
    if (st == RBS_OK)
        st = rbs_samples_alloc(s, n, err);
    if (st == RBS_OK) {
        for (size_t i = 0; i < n; i++) {
            s->eps[i] = rows[5 * i];
            s->rpm[i] = rows[5 * i + 1];
            s->v_z[i] = rows[5 * i + 2];
            s->z[i] = rows[5 * i + 3];
            s->tau[i] = rows[5 * i + 4];
            s->line[i] = lines[i];
        }
        s->stand_in = stand_in;
        snprintf(s->note, sizeof s->note, "%s", note);
    }
    free(rows);
    free(lines);
    rbs_csvtext_close(&txt);
    return st;
}

int rbs_samples_read(rbs_samples *s, const char *path, rbs_error *err)
{
    memset(s, 0, sizeof *s);
    char *buf = NULL;
    size_t len = 0;
    int st = rbs_file_read_named(path, (size_t)64 << 20, "samples file", &buf, &len, err);
    if (st == RBS_OK)
        st = rbs_samples_parse(s, buf, len, path, err);
    free(buf);
    return st;
}
