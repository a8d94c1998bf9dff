/* vocab.c — the vocabulary of the results (rbs/vocab.h): the name tables of motions, outcomes, events, sweep
 * modes, methods, bifurcation types, criticality, hysteresis status and the stiff stretches' methods (each
 * name spelled here only), by
 * kind and by value; the methods' identities (title, rank, colour) and the pairs the report compares.
 *
 * Method: one table of C strings per kind, indexed by its enum; linear search to parse. No references
 * (bookkeeping only). */
#include "rbs/vocab.h"

#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------------------------------------ */
/* names                                                                                            */

static const char *const MOTION_NAMES[] = {"period-1", "period-n", "quasi-periodic", "chaotic", "contact", "diverged",
                                           "transient"};
static const char *const OUTCOME_NAMES[] = {"ok", "contact", "diverged", "stiff"};
static const char *const EVENT_KEYS[] = {"critical_speed", "bifurcation_speed", "oil_whirl_speed", "stability_threshold"};
static const char *const MODE_NAMES[] = {"continuation", "independent", "coastdown"};
#define NAME_TRAD "traditional"
#define NAME_VP "vp"
static const char *const METHOD_NAMES[] = {NAME_TRAD, NAME_VP}; /* index RBS_METHOD_TRAD, RBS_METHOD_VP */
/* the methods' identities (rbs_method_info): title, short title, rank, colour (VP dark blue, traditional orange) */
static const rbs_method_info METHOD_INFO[] = {
    [RBS_METHOD_TRAD] = {NAME_TRAD, "traditional", "trad.", 1, 0xe08214u},
    [RBS_METHOD_VP] = {NAME_VP, "VP", "VP", 0, 0x1f4e9cu},
};
/* the pairs the report compares: {subject, reference} */
static const int METHOD_PAIRS[][2] = {{RBS_METHOD_VP, RBS_METHOD_TRAD}};
/* Floquet analysis: bifurcation types (RBS_BIF_*, rbs/periodic.h), criticality (RBS_CRIT_*), the event */
static const char *const BIF_NAMES[] = {"none", "neimark-sacker", "period-doubling", "fold"};
static const char *const CRIT_NAMES[] = {"undetermined", "supercritical", "subcritical"};
static const char *const HYST_NAMES[] = {"not determined", "none", "bracket", "located"}; /* RBS_HYST_* */
static const char *const STIFF_NAMES[] = {"rodas", "radau"}; /* RBS_STIFF_RODAS, RBS_STIFF_RADAU */
static const char SYNC_LOSS_KEY[] = "synchronous_stability_loss";

typedef struct name_table {
    const char *const *names;
    int n;
} name_table;

#define NT(a) {a, (int)(sizeof a / sizeof a[0])}
static const name_table TABLES[] = {
    [RBS_NAMES_MOTION] = NT(MOTION_NAMES), [RBS_NAMES_OUTCOME] = NT(OUTCOME_NAMES),
    [RBS_NAMES_EVENT] = NT(EVENT_KEYS),     [RBS_NAMES_MODE] = NT(MODE_NAMES),
    [RBS_NAMES_METHOD] = NT(METHOD_NAMES),  [RBS_NAMES_BIF] = NT(BIF_NAMES),
    [RBS_NAMES_CRIT] = NT(CRIT_NAMES),
    [RBS_NAMES_HYST] = NT(HYST_NAMES),
    [RBS_NAMES_STIFF] = NT(STIFF_NAMES),
};
#undef NT
_Static_assert(sizeof MOTION_NAMES / sizeof MOTION_NAMES[0] == RBS_MOTION_TRANSIENT + 1, "one name per motion");
_Static_assert(sizeof OUTCOME_NAMES / sizeof OUTCOME_NAMES[0] == RBS_OUTCOME_STIFF + 1, "one name per outcome");
_Static_assert(sizeof EVENT_KEYS / sizeof EVENT_KEYS[0] == RBS_NEVENTS, "one key per event");
_Static_assert(sizeof MODE_NAMES / sizeof MODE_NAMES[0] == RBS_MODE_COASTDOWN + 1, "one name per mode");
_Static_assert(sizeof METHOD_NAMES / sizeof METHOD_NAMES[0] == RBS_NMETHODS, "one name per method");
_Static_assert(sizeof METHOD_INFO / sizeof METHOD_INFO[0] == RBS_NMETHODS, "one identity per method");
_Static_assert(sizeof STIFF_NAMES / sizeof STIFF_NAMES[0] == 2, "one name per stiff method (rbs/integrator.h)");

static const name_table *table_of(int kind)
{
    return kind >= 0 && kind < (int)(sizeof TABLES / sizeof TABLES[0]) ? &TABLES[kind] : NULL;
}

const char *rbs_names_name(int kind, int i)
{
    const name_table *t = table_of(kind);
    return (!t || i < 0 || i >= t->n) ? "unknown" : t->names[i];
}

int rbs_names_parse(int kind, const char *s)
{
    const name_table *t = table_of(kind);
    if (!t || !s)
        return -1;
    for (int i = 0; i < t->n; i++)
        if (!strcmp(s, t->names[i]))
            return i;
    return -1;
}

char *rbs_names_join(int kind, char *buf, size_t len)
{
    const name_table *t = table_of(kind);
    size_t k = 0;
    if (len)
        buf[0] = '\0';
    for (int i = 0; t && i < t->n && k < len; i++) {
        int w = snprintf(buf + k, len - k, "%s%s", i ? ", " : "", t->names[i]);
        if (w < 0)
            break;
        k += (size_t)w;
    }
    return buf;
}

const char *rbs_motion_name(int motion) { return rbs_names_name(RBS_NAMES_MOTION, motion); }
int rbs_motion_parse(const char *s) { return rbs_names_parse(RBS_NAMES_MOTION, s); }
const char *rbs_event_key(int ev) { return ev == RBS_EV_SYNC_LOSS ? SYNC_LOSS_KEY : rbs_names_name(RBS_NAMES_EVENT, ev); }
const char *rbs_outcome_name(int outcome) { return rbs_names_name(RBS_NAMES_OUTCOME, outcome); }
int rbs_outcome_parse(const char *s) { return rbs_names_parse(RBS_NAMES_OUTCOME, s); }
const char *rbs_mode_name(int mode) { return rbs_names_name(RBS_NAMES_MODE, mode); }
int rbs_mode_parse(const char *s) { return rbs_names_parse(RBS_NAMES_MODE, s); }
const char *rbs_method_name(int method) { return rbs_names_name(RBS_NAMES_METHOD, method); }
int rbs_method_parse(const char *name) { return rbs_names_parse(RBS_NAMES_METHOD, name); }

const rbs_method_info *rbs_method_info_of(int method)
{
    return method >= 0 && method < RBS_NMETHODS ? &METHOD_INFO[method] : NULL;
}

size_t rbs_method_npairs(void) { return sizeof METHOD_PAIRS / sizeof METHOD_PAIRS[0]; }

int rbs_method_pair_ids(size_t k, int pair[2])
{
    if (k >= rbs_method_npairs())
        return 0;
    pair[0] = METHOD_PAIRS[k][0];
    pair[1] = METHOD_PAIRS[k][1];
    return 1;
}

size_t rbs_method_ids_ranked(int *ids, size_t cap)
{
    size_t n = 0;
    for (int rank = 0; rank < RBS_NMETHODS; rank++)
        for (int m = 0; m < RBS_NMETHODS; m++)
            if (METHOD_INFO[m].rank == rank && n < cap)
                ids[n++] = m;
    return n;
}
