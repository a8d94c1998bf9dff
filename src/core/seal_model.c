/* seal_model.c — the registry of seal models (rbs/seal_model.h) and its lookups by name and key.
 * Method: the type records of GSL's step types (gsl_odeiv2_step_type), as the bearing models
 * (bearing_model.c); doc/method.md §3.9. A new seal model is one file with its record plus one line below
 * (and its extern in rbs/seal_model.h). */
#include "rbs/seal_model.h"

#include <string.h>

/* The registered seal models; the first is the default. */
static const rbs_seal_type *const TYPES[] = {
    &rbs_seal_type_muszynska,
    &rbs_seal_type_none,
};

size_t rbs_seal_type_count(void) { return sizeof TYPES / sizeof TYPES[0]; }

const rbs_seal_type *rbs_seal_type_at(size_t i) { return i < rbs_seal_type_count() ? TYPES[i] : NULL; }

const rbs_seal_type *rbs_seal_type_find(const char *name)
{
    for (size_t i = 0; name && i < rbs_seal_type_count(); i++)
        if (!strcmp(TYPES[i]->name, name))
            return TYPES[i];
    return NULL;
}

const rbs_seal_type *rbs_seal_params_type(const rbs_seal_params *p)
{
    return p && p->type ? p->type : TYPES[0];
}

const rbs_model_param *rbs_seal_type_param(const rbs_seal_type *t, const char *key)
{
    for (size_t i = 0; t && key && i < t->n_params; i++)
        if (!strcmp(t->params[i].key, key))
            return &t->params[i];
    return NULL;
}
