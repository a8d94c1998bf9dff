/* csvtext.c — the text layer of the numeric CSV readers (rbs/csvtext.h): one place for the checks every
 * table file gets before its columns are read (doc/method.md §8: bad input names file, line and what is
 * allowed). A CSV library would add nothing: the tables are a header and plain numeric columns. */
#include "rbs/csvtext.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

int rbs_csvtext_open(rbs_csvtext *t, const char *buf, size_t len, const char *name, const char *what,
                     const char *header, rbs_error *err)
{
    memset(t, 0, sizeof *t);
    if (len == 0)
        return rbs_error_set(err, RBS_EPARSE, "%s: empty %s (expected header %s)", name, what, header);
    for (size_t i = 0; i < len; i++) {
        const unsigned char c = (unsigned char)buf[i];
        if (c == 0 || (c < 32 && c != '\n' && c != '\r' && c != '\t'))
            return rbs_error_set(err, RBS_EPARSE,
                                 "%s: binary content (byte 0x%02x at offset %zu); expected a CSV text table", name, c, i);
    }
    char *copy = malloc(len + 1);
    if (!copy)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    memcpy(copy, buf, len);
    copy[len] = '\0';
    /* a UTF-8 byte-order mark (spreadsheet exports) is not content */
    if (len >= 3 && (unsigned char)copy[0] == 0xEF && (unsigned char)copy[1] == 0xBB && (unsigned char)copy[2] == 0xBF)
        memmove(copy, copy + 3, len - 2);
    t->copy = copy;
    t->next = copy;
    return RBS_OK;
}

char *rbs_csvtext_next(rbs_csvtext *t)
{
    char *p = t->next;
    if (!p || !*p)
        return NULL;
    char *nl = strchr(p, '\n');
    if (nl)
        *nl = '\0';
    t->next = nl ? nl + 1 : NULL;
    t->line++;
    return rbs_csvtext_trim(p);
}

void rbs_csvtext_close(rbs_csvtext *t)
{
    if (!t)
        return;
    free(t->copy);
    t->copy = t->next = NULL;
}

char *rbs_csvtext_trim(char *s)
{
    while (*s && isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

void rbs_csvtext_header(const char *l, char *hdr, size_t n)
{
    size_t k = 0;
    int depth = 0;
    for (const char *c = l; *c && k < n - 1; c++) {
        if (*c == '[' || *c == '(')
            depth++;
        else if ((*c == ']' || *c == ')') && depth > 0)
            depth--;
        else if (!depth && !isspace((unsigned char)*c))
            hdr[k++] = *c;
    }
    hdr[k] = '\0';
}

int rbs_csvtext_grow(double **rows, long **lines, size_t *cap, size_t ncol, rbs_error *err)
{
    const size_t c = *cap * 2;
    double *r2 = realloc(*rows, c * ncol * sizeof **rows);
    if (!r2)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    *rows = r2;
    long *l2 = realloc(*lines, c * sizeof **lines);
    if (!l2)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    *lines = l2;
    *cap = c;
    return RBS_OK;
}
