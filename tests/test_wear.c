/* test_wear.c — the seal wear margin (doc/method.md §8.2).
 *
 * Independent reference: the located factor f* is checked by direct iteration of the stroboscopic map — no
 * variational equations, no Newton: the period-1 orbit found by shooting at f* (1 ∓ 4 %) is perturbed by
 * 1e-6 of the clearance and mapped 600 revolutions by plain time integration; below f* the perturbation
 * decays, above it grows (max |μ| < 1 and > 1 seen in the motion itself). The linear factor is checked
 * against the smallest log decrement of the linearised model on either side. Bounds: a small f_max gives
 * "above" with the factor f_max; a requirement the as-new rotor misses gives "as-new". */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "rbs/periodic.h"
#include "rbs/rotor.h"
#include "rbs/stability.h"
#include "rbs/variant.h"
#include "rbs/wear.h"
#include "testutil.h"

static rbs_variant V;
static double SP[64];
static size_t NSP;

static int setup(void **state)
{
    (void)state;
    rbs_error e;
    rbs_error_clear(&e);
    if (rbs_variant_load(&V, test_variant_file("pump-default.ini"), &e) != RBS_OK) {
        fprintf(stderr, "%s\n", e.msg);
        return -1;
    }
    for (double w = V.operating.min; w < V.operating.trip && NSP < 63; w += 10)
        SP[NSP++] = w;
    SP[NSP++] = V.operating.trip;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rbs_variant_release(&V);
    return 0;
}

static void opts(rbs_wear_opts *o)
{
    rbs_wear_opts_default(o);
    o->trip = V.operating.trip;
    o->speeds = SP;
    o->n_speeds = NSP;
    o->required = V.criteria.min_log_decrement;
}

/* growth of a 1e-6 C perturbation of the period-1 orbit at factor f over n revolutions of plain mapping */
static double growth(int method, double f, unsigned n)
{
    rbs_model m = V.model;
    m.seal.clearance *= f;
    rbs_rotor *rot = NULL;
    rbs_periodic *p = NULL;
    rbs_error e;
    rbs_error_clear(&e);
    assert_int_equal(rbs_rotor_new(&rot, &m, method, &e), RBS_OK);
    assert_int_equal(rbs_periodic_new_rotor(&p, rot, 1, &e), RBS_OK);
    assert_int_equal(rbs_periodic_set_param(p, V.operating.trip, &e), RBS_OK);
    double zre[6], zim[6], eq[RBS_NSTATE], x[RBS_NSTATE], y[RBS_NSTATE];
    rbs_rotor_set_unbalance(rot, 0);
    assert_int_equal(rbs_stability_unbalance_response(rot, zre, zim, eq, &e), RBS_OK);
    rbs_rotor_set_unbalance(rot, 1);
    for (int j = 0; j < 6; j++) {
        x[j] = eq[j] + zre[j];
        x[6 + j] = -V.operating.trip * zim[j];
    }
    rbs_periodic_opts po;
    rbs_periodic_opts_default(&po);
    rbs_periodic_orbit orb;
    if (rbs_periodic_solve(p, &po, x, &orb, &e) != RBS_OK)
        fail_msg("no orbit at %gx: %s", f, e.msg);
    const double *sc = rbs_periodic_scale(p);
    double d0 = 0, d1 = 0;
    for (int j = 0; j < RBS_NSTATE; j++)
        x[j] = orb.x0[j] + (j == 1 ? 1e-6 * sc[j] : 0.0);
    for (unsigned k = 0; k < n; k++) {
        assert_int_equal(rbs_periodic_map(p, &po, x, y, NULL, NULL, NULL, &e), RBS_OK);
        memcpy(x, y, sizeof x);
    }
    for (int j = 0; j < RBS_NSTATE; j++) {
        const double d = (x[j] - orb.x0[j]) / sc[j];
        d1 = fmax(d1, fabs(d));
    }
    d0 = 1e-6;
    rbs_periodic_free(p);
    rbs_rotor_free(rot);
    return d1 / d0;
}

static double min_logdec(int method, double f)
{
    rbs_model m = V.model;
    m.seal.clearance *= f;
    rbs_rotor *rot = NULL;
    rbs_error e;
    rbs_error_clear(&e);
    assert_int_equal(rbs_rotor_new(&rot, &m, method, &e), RBS_OK);
    rbs_rotor_set_unbalance(rot, 0);
    double lo = INFINITY;
    for (size_t i = 0; i < NSP; i++) {
        rbs_modes md;
        assert_int_equal(rbs_rotor_set_speed(rot, SP[i], 1, &e), RBS_OK);
        assert_int_equal(rbs_stability_modes(rot, &md, NULL, &e), RBS_OK);
        for (size_t k = 0; k < md.n; k++)
            lo = fmin(lo, md.logdec[k]);
    }
    rbs_rotor_free(rot);
    return lo;
}

static void test_orbit_factor(void **state)
{
    (void)state;
    for (int method = 0; method < 2; method++) {
        rbs_wear_opts o;
        opts(&o);
        rbs_wear_result r;
        rbs_error e;
        rbs_error_clear(&e);
        assert_int_equal(rbs_wear_margin(&V.model, method, &o, &r, &e), RBS_OK);
        if (r.orbit_kind != RBS_WEAR_FOUND)
            fail_msg("%s: orbit factor %s (%s)", rbs_method_name(method), rbs_wear_kind_name(r.orbit_kind), r.reason);
        assert_true(r.orbit_factor > 1.0 && r.orbit_factor < 4.0);
        assert_true(r.orbit_mu_new < 1.0);
        const double below = growth(method, r.orbit_factor * 0.96, 600),
                     above = growth(method, r.orbit_factor * 1.04, 600);
        if (!(below < 0.5 && above > 2.0))
            fail_msg("%s: f* = %.4f: perturbation grows %.3g below (0.96 f*) and %.3g above (1.04 f*) in 600 revolutions",
                     rbs_method_name(method), r.orbit_factor, below, above);
        /* the linear factor straddles the requirement */
        if (r.linear_kind == RBS_WEAR_FOUND) {
            assert_true(min_logdec(method, r.linear_factor - 2e-3) > o.required);
            assert_true(min_logdec(method, r.linear_factor + 2e-3) <= o.required);
        } else
            assert_int_equal(r.linear_kind, RBS_WEAR_AS_NEW); /* pump-default traditional: 0.080 < 0.1 as new */
        assert_true(r.linear_kind != RBS_WEAR_AS_NEW || r.logdec_new <= o.required);
    }
}

static void test_bounds(void **state)
{
    (void)state;
    rbs_wear_opts o;
    opts(&o);
    o.f_max = 1.1; /* VP keeps a stable orbit past 1.1x */
    o.required = 0.0;
    rbs_wear_result r;
    rbs_error e;
    rbs_error_clear(&e);
    assert_int_equal(rbs_wear_margin(&V.model, RBS_METHOD_VP, &o, &r, &e), RBS_OK);
    assert_int_equal(r.orbit_kind, RBS_WEAR_ABOVE);
    assert_true(r.orbit_factor == 1.1);
    assert_int_equal(r.linear_kind, RBS_WEAR_ABOVE);
    opts(&o);
    o.required = 5.0; /* no rotor has a log decrement of 5 */
    assert_int_equal(rbs_wear_margin(&V.model, RBS_METHOD_VP, &o, &r, &e), RBS_OK);
    assert_int_equal(r.linear_kind, RBS_WEAR_AS_NEW);
    assert_true(r.linear_factor == 1.0);
    /* bad options */
    opts(&o);
    o.trip = 0;
    assert_int_equal(rbs_wear_margin(&V.model, RBS_METHOD_VP, &o, &r, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "trip"));
    opts(&o);
    o.f_max = 0.9;
    rbs_error_clear(&e);
    assert_int_equal(rbs_wear_margin(&V.model, RBS_METHOD_VP, &o, &r, &e), RBS_EINVAL);
    assert_string_equal(rbs_wear_kind_name(RBS_WEAR_AS_NEW), "as-new");
}

TEST_MAIN_SETUP(setup, teardown, cmocka_unit_test(test_orbit_factor), cmocka_unit_test(test_bounds))
