/* coeff_source.c — the registry of seal-coefficient sources (rbs/coeff_source.h) and its lookups.
 * Method: the type records of GSL's step types (gsl_odeiv2_step_type), as the seal and bearing models
 * (seal_model.c, bearing_model.c); doc/method.md §3.10. The order is that of RBS_METHOD_TRAD, RBS_METHOD_VP
 * (rbs/vocab.h): a method index is its source's index here. A new source is one file with its record plus
 * one line below (and its extern in rbs/coeff_source.h). */
#include "rbs/coeff_source.h"

#include <string.h>

/* The registered sources, in the order of the RBS_METHOD_* indices. */
static const rbs_coeff_source_type *const SOURCES[] = {
    &rbs_coeff_source_traditional, /* RBS_METHOD_TRAD */
    &rbs_coeff_source_vp,          /* RBS_METHOD_VP */
};

size_t rbs_coeff_source_count(void) { return sizeof SOURCES / sizeof SOURCES[0]; }

const rbs_coeff_source_type *rbs_coeff_source_at(size_t i)
{
    return i < rbs_coeff_source_count() ? SOURCES[i] : NULL;
}

const rbs_coeff_source_type *rbs_coeff_source_find(const char *name)
{
    for (size_t i = 0; name && i < rbs_coeff_source_count(); i++)
        if (!strcmp(SOURCES[i]->name, name))
            return SOURCES[i];
    return NULL;
}

int rbs_coeff_source_index(const rbs_coeff_source_type *t)
{
    for (size_t i = 0; t && i < rbs_coeff_source_count(); i++)
        if (SOURCES[i] == t)
            return (int)i;
    return -1;
}

int rbs_coeff_source_direct_end(const rbs_model *m, double omega, double eps, const double v[3], int cl,
                                const char *name, rbs_seal_coeffs *c, rbs_seal_base *b, double in[3], int *clamped,
                                rbs_error *err)
{
    rbs_seal_base bb;
    const int st = rbs_model_seal_base(m, omega, v[0], v[1], &bb, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "%s seal at speed %g rad/s, eps %g", name, omega, eps);
    rbs_seal_coeffs_eval(&m->seal, &bb, eps, v[2], c);
    if (b)
        *b = bb;
    if (in)
        memcpy(in, v, 3 * sizeof v[0]);
    if (clamped)
        *clamped = cl;
    return RBS_OK;
}
