/* sim_util.h — a one-speed simulation rig for the tests of rbs_sim_run (tests/test_sim.c): a rotor of one
 * method at one speed, an integrator, a result made for given options, and the static equilibrium there as
 * the start state. Include after cmocka.h. */
#ifndef RBS_TEST_SIM_UTIL_H
#define RBS_TEST_SIM_UTIL_H

#include "rbs/integrator.h"
#include "rbs/rotor.h"
#include "rbs/sim.h"
#include "rbs/variant.h"

typedef struct sim_rig {
    rbs_rotor *r;
    rbs_integrator *it;
    rbs_sim_result *res;
    double y0[RBS_NSTATE]; /* static equilibrium at the speed (SI) */
} sim_rig;

/* Rotor r moved to speed [rad/s] (VP tables) with its static equilibrium there in y0 (SI). */
static inline void sim_rotor_at(rbs_rotor *r, double speed, double *y0)
{
    assert_int_equal(rbs_rotor_set_speed(r, speed, 1, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(r, y0, NULL, NULL), RBS_OK);
}

static inline void sim_rig_open(sim_rig *g, const rbs_model *m, int method, const rbs_sim_opts *o, double speed)
{
    g->r = NULL, g->it = NULL, g->res = NULL;
    assert_int_equal(rbs_rotor_new(&g->r, m, method, NULL), RBS_OK);
    assert_int_equal(rbs_integrator_new(&g->it, RBS_NSTATE, NULL), RBS_OK);
    assert_int_equal(rbs_sim_result_new(&g->res, o, NULL), RBS_OK);
    sim_rotor_at(g->r, speed, g->y0);
}

static inline void sim_rig_close(sim_rig *g)
{
    rbs_sim_result_free(g->res);
    rbs_integrator_free(g->it);
    rbs_rotor_free(g->r);
    g->r = NULL, g->it = NULL, g->res = NULL;
}

/* pump-default (test_variant_file of testutil.h) at one speed: the rig and a second result b for the same
 * options (a reference run). */
static inline void sim_pair_open(sim_rig *g, rbs_sim_result **b, rbs_variant *var, int method,
                                 const rbs_sim_opts *o, double speed)
{
    assert_int_equal(rbs_variant_load(var, test_variant_file("pump-default.ini"), NULL), RBS_OK);
    sim_rig_open(g, &var->model, method, o, speed);
    *b = NULL;
    assert_int_equal(rbs_sim_result_new(b, o, NULL), RBS_OK);
}

static inline void sim_pair_close(sim_rig *g, rbs_sim_result *b, rbs_variant *var)
{
    rbs_sim_result_free(b);
    sim_rig_close(g);
    rbs_variant_release(var);
}

#endif
