/* rotor_type.c — the registry of rotor topologies (src/include/rbs/rotor_type.h) and its lookups.
 * Method: the type records of GSL's step types (gsl_odeiv2_step_type), as the seal and bearing models and
 * the coefficient sources (seal_model.c, bearing_model.c, coeff_source.c); doc/method.md §3.11, issue 19. A
 * new topology is one file with its record plus one line below (and its extern in rbs/rotor_type.h). */
#include "rbs/rotor_type.h"

#include <string.h>

/* The registered topologies; the first is the default. */
static const rbs_rotor_type *const TYPES[] = {
    &rbs_rotor_type_threemass, /* rotor.c */
    &rbs_rotor_type_jeffcott,  /* rotor_jeffcott.c */
};

size_t rbs_rotor_type_count(void) { return sizeof TYPES / sizeof TYPES[0]; }

const rbs_rotor_type *rbs_rotor_type_at(size_t i) { return i < rbs_rotor_type_count() ? TYPES[i] : NULL; }

const rbs_rotor_type *rbs_rotor_type_find(const char *name)
{
    for (size_t i = 0; name && i < rbs_rotor_type_count(); i++)
        if (!strcmp(TYPES[i]->name, name))
            return TYPES[i];
    return NULL;
}

const rbs_rotor_type *rbs_rotor_params_type(const rbs_rotor_params *p)
{
    return p && p->type ? p->type : TYPES[0];
}

const rbs_model_param *rbs_rotor_type_param(const rbs_rotor_type *t, const char *key)
{
    for (size_t i = 0; t && key && i < t->n_params; i++)
        if (!strcmp(t->params[i].key, key))
            return &t->params[i];
    return NULL;
}
