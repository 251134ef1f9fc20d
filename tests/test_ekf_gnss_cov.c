/*
 * test_ekf_gnss_cov.c - the covariance analysis of mode ekf_gnss (ins_ekf_cov.h with GNSS fixes,
 * mc_predict_ekf.h's receiver terms, doc/gnss.md "Covariance analysis").
 *
 * The drive: 20 s at 72 km/h with two lane changes, then a 6 s stop, at 100 Hz (generated here,
 * the maneuver generator of `strapsim generate`); the receiver at 10 Hz with a 0.1 s latency
 * and a lever arm, the outage at 20 s.
 *
 * Expected values and why:
 * - the tangent model against the filter itself, with fixes, receiver errors and the latency:
 *   a run on perturbed inputs minus the noise-free run is the forward response to first order
 *   (the residual shrinks as the perturbation squared). Measured: 4.67e-4 m at the perturbation,
 *   7.13e-6 m at a tenth of it; with the filter's own row for the latency instead (about k,
 *   −L·δv) the tenth leaves 4.4e-5 m and the check fails. That the fall is 65 rather than 100 is
 *   in part the gains held where the noise-free innovation is not 0 (the rear axle's speed and
 *   side slip in the lane changes): without latency and lever arm it is 85;
 * - the adjoint is the transpose of the forward pass (the same scalar from both), receiver
 *   weights included;
 * - without a fix (a gap over the whole drive) the analysis of ekf_gnss is mode ekf's (the
 *   tuning is the same when the IMU has no bias instability and no turn-on bias): the same
 *   variance per term to 1e-9;
 * - the Gauss–Markov row against the brute-force double sum Σ_f Σ_f' w_f w_f' σ² φ^|j_f − j_f'|
 *   of the same weights (an independent O(n_fix²) computation of its recursion);
 * - the Monte Carlo of each term (the per-source budget, fixed seed) against the exact 1σ
 *   within 3 standard errors of σ̂, 1/√(2N), and the control variate's 1σ against the plain
 *   one likewise.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ins_ekf_cov.h"
#include "ins_gnss.h"
#include "mc_ekf.h"
#include "mc_load.h"
#include "mc_predict.h"
#include "mc_predict_ekf.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "test_drive.h"
#include "test_ekf_tangent.h"
#include "test_main.h"
#include "test_mc_fixture.h"
#include "test_tier.h"
#include "traj.h"
#include "traj_nav.h"

#define DRIVE_YAML                                                                                 \
    "name: short drive, then a stop\nfs_hz: 100\nduration_s: 26\n"                                 \
    "origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}\nroad: {heading_deg: 0}\n"                    \
    "speed:\n  v0_kmh: 72\n  stop: {start_s: 20, onset_s: 0.5, release_s: 0.5, at_s: 26}\n"        \
    "lateral:\n  path:\n    - {start_m: 60, length_m: 80, offset_m: 3.5}\n"                        \
    "    - {start_m: 240, length_m: 80, offset_m: -3.5}\n"

/* The receiver of every scene here (latency 0.1 s: ten samples; a Gauss–Markov error of 5 cm
 * and 20 s so that its row is not negligible). */
#define RECEIVER                                                                                   \
    "gnss: {preset: rtk, lever_arm_m: [1.0, 0.3, -1.2], latency_s: 0.1, gm_sigma_h_m: 0.05, "      \
    "gm_tau_s: 20, vel_sigma_h_mps: 0.05%s}\n"

static int setup(void **state)
{
    return test_drive_setup(state, "gnsscov", NULL, DRIVE_YAML, 0, "drive.csv");
}

/* Load the scene of imu (YAML lines), mode ekf_gnss, the receiver with extra keys gnss_extra,
 * and iterations; fails the test on an error. */
static void load_scene(const test_drive *f, const char *imu, const char *gnss_extra,
                       long iterations, mc_scene *sc, traj **tr)
{
    char path[160], receiver[256];
    snprintf(path, sizeof path, "%s/scene.yaml", f->dir);
    snprintf(receiver, sizeof receiver, RECEIVER, gnss_extra);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp,
            "name: ekf_gnss covariance test\ntrajectory: %s\niterations: %ld\nseed: 5\n%s"
            "odometry: {radius_error_pct: 0.5, speed_noise_mps: 0.02}\n"
            "navigation: {mode: ekf_gnss}\noutage_s: 20\n%s",
            f->drive_csv, iterations, imu, receiver);
    assert_int_equal(fclose(fp), 0);
    ins_err e;
    if (mc_load_inputs(path, NULL, sc, tr, NULL, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
}

#define WHITE_IMU "imu:\n  gyro: {arw_mdps_rthz: 5}\n  accel: {vrw_ug_rthz: 200}\n"

/* The filter's inputs at the ins level (test_ekf_tangent.h): mode ekf's tuning of the scene,
 * the true speed at each update, the fixes of the truth without their errors up to the outage
 * (2000). */
static void filter_case_make(const test_drive *f, test_ekf_case *c)
{
    mc_scene sc;
    traj *tr = NULL;
    load_scene(f, TEST_DRIVE_SEED_IMU, "", 10, &sc, &tr);
    test_ekf_case_make(tr, &sc, c);
    const size_t n = tr->n;
    ins_gnss_model m = sc.gnss.model;
    memset(m.pos_white_m, 0, sizeof m.pos_white_m);
    memset(m.pos_gm_m, 0, sizeof m.pos_gm_m);
    memset(m.vel_white_mps, 0, sizeof m.vel_white_mps);
    size_t stride = 0;
    ins_err e;
    assert_int_equal(ins_gnss_timing(&m, tr->dt_s, &stride, &c->g.latency_samples, &e), INS_OK);
    assert_int_equal(c->g.latency_samples, 10);
    c->fix = malloc(ins_gnss_max_fixes(n, stride) * sizeof *c->fix);
    assert_non_null(c->fix);
    const ins_gnss_truth truth = {n,           tr->dt_s,    tr->t_s[0],    tr->p_n_m,
                                  tr->v_n_mps, tr->att_rad, tr->gyro_radps};
    assert_int_equal(ins_gnss_fixes(&m, &truth, 1, 0, 2000, c->fix, &c->g.n_fix, &e), INS_OK);
    assert_true(c->g.n_fix > 150);
    c->g.fix = c->fix;
    for (int a = 0; a < 3; ++a) {
        c->g.lever_b_m[a] = m.lever_b_m[a];
        c->g.pos_sigma_m[a] = 0.05;
        c->g.vel_sigma_mps[a] = 0.05;
    }
}

/* The model against the filter with fixes: first order, the residual falls as eps²
 * (test_ekf_tangent_first_order; the response is centimetres). */
static void test_tangent_against_filter(void **state)
{
    test_ekf_case c;
    filter_case_make(*state, &c);
    (void)test_ekf_tangent_first_order(&c, "tangent with fixes");
    test_ekf_case_free(&c);
}

/* The same with the receiver's Gauss–Markov states and the tick rounding a state (2 cm ticks):
 * the filter's 20 states at once, which no mode runs (ekf_gnss keeps the white tick model), as
 * the library allows them. */
static void test_tangent_gm_and_ticks(void **state)
{
    test_ekf_case c;
    filter_case_make(*state, &c);
    c.t.tick_m = 0.02;
    for (int a = 0; a < 3; ++a) {
        c.g.gm_sigma_m[a] = 0.05;
    }
    c.g.gm_tau_s = 60.0;
    (void)test_ekf_tangent_first_order(&c, "tangent with fixes, GM and ticks");
    test_ekf_case_free(&c);
}

/* The adjoint's weights (receiver errors included) give the forward pass's output, with fixes
 * still to arrive (1500) and after the outage (the end). */
static void test_adjoint_is_transpose(void **state)
{
    test_ekf_case c;
    filter_case_make(*state, &c);
    const size_t outs[2] = {1500, c.tr->n - 1};
    test_ekf_adjoint_is_transpose(&c, outs, 2);
    test_ekf_case_free(&c);
}

/* Without a fix (a gap over the whole drive) ekf_gnss's analysis is mode ekf's, term by term. */
static void test_no_fix_is_mode_ekf(void **state)
{
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, WHITE_IMU, ", gaps_s: [0, 30]", 10, &sc, &tr);
    /* the two modes' defaults differ (mc_ekf_tuning): the NHC σ, and mode ekf predicts the
       braking slip where ekf_gnss's scale factor absorbs it (its prior, walk, speed floor and
       velocity floor, and the bias model's factor and walk, which this IMU without bias
       instability does not use); both filters given ekf_gnss's, on a tyre without slip */
    sc.ekf.nhc_sigma_mps = 0.02;
    sc.ekf.speed_sigma_mps = 0.01;
    sc.ekf.scale_sigma = 0.02;
    sc.ekf.scale_rw_rts = 0.01;
    sc.ekf.p0_vel_mps = 1e-3;
    sc.odo.slip_stiffness = 0.0;
    mc_predict pg, pe;
    ins_err e;
    assert_int_equal(mc_predict_run(&sc, tr, &pg, &e), INS_OK);
    mc_scene se = sc;
    se.nav_mode = MC_NAV_EKF;
    assert_int_equal(mc_predict_run(&se, tr, &pe, &e), INS_OK);
    const size_t k = tr->n - 1;
    size_t matched = 0;
    for (size_t i = 0; i < pg.n_terms; ++i) {
        for (size_t j = 0; j < pe.n_terms; ++j) {
            if (strcmp(pg.terms[i].label, pe.terms[j].label) != 0) {
                continue;
            }
            for (int ch = 0; ch < MC_N_CHAN; ++ch) {
                const double a = mc_predict_var(&pg, i, k, ch), b = mc_predict_var(&pe, j, k, ch);
                assert_true(isfinite(a) && b > 0.0);
                assert_true(fabs(a - b) <= 1e-9 * b);
            }
            ++matched;
        }
        if (pg.terms[i].gnss_row != 0) { /* no fix: the receiver costs nothing */
            assert_true(mc_predict_var(&pg, i, k, MC_CHAN_CROSS) == 0.0);
        }
    }
    assert_int_equal(matched, pe.n_terms); /* 6 white terms, radius and speed noise */
    assert_true(matched >= 8);
    mc_predict_free(&pg);
    mc_predict_free(&pe);
    traj_free(tr);
}

/* The Gauss–Markov row's variance against the double sum over the fixes of the same weights. */
static void test_gm_row_double_sum(void **state)
{
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, TEST_DRIVE_SEED_IMU, "", 10, &sc, &tr);
    traj_nav_input nav;
    ins_err e;
    assert_int_equal(traj_nav_input_make(tr, (traj_gravity)sc.gravity_on, &nav, &e), INS_OK);
    mc_ekf_model m;
    assert_int_equal(mc_ekf_model_make(&sc, &nav, NULL, 0, &m, &e), INS_OK);
    assert_true(m.n_fix > 150);
    mc_predict_term terms[MC_PREDICT_MAX_TERMS];
    const size_t nt = mc_predict_terms(&sc, terms, MC_PREDICT_MAX_TERMS);
    const mc_predict_term *gm = NULL;
    for (size_t i = 0; i < nt; ++i) {
        gm = terms[i].gnss_row == MC_GNSS_TERM_POS_GM ? &terms[i] : gm;
    }
    assert_non_null(gm);
    double *p = malloc(81 * m.n * sizeof *p);
    assert_non_null(p);
    assert_int_equal(mc_ekf_gnss_state_cov(&sc, &m, gm, p, &e), INS_OK);
    const mc_ekf_weights *w = &m.out[m.n_out - 1];
    const ins_gnss_model *g = &sc.gnss.model;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double v = 0.0, mag = 0.0;
            for (int a = 0; a < 3; ++a) {
                for (size_t f = 0; f < m.n_fix; ++f) {
                    for (size_t h = 0; h < m.n_fix; ++h) {
                        const double lag_s = fabs((double)m.k_fix[f] - (double)m.k_fix[h]) * m.dt_s;
                        const double t = w->w_g[i][6 * f + (size_t)a] *
                                         w->w_g[j][6 * h + (size_t)a] * g->pos_gm_m[a] *
                                         g->pos_gm_m[a] * exp(-lag_s / g->gm_tau_s);
                        v += t;
                        mag += fabs(t);
                    }
                }
            }
            const double got = p[81 * w->k_out + 9 * (size_t)i + (size_t)j];
            assert_true(mag > 0.0);
            assert_true(fabs(got - v) <= 1e-11 * mag);
        }
    }
    free(p);
    mc_ekf_model_free(&m);
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/* Every row of the per-source budget (its Monte Carlo, the filter tuned for all, the receiver's
 * rows among them) against the exact 1σ at the end of the stop, within 3 SE where it matters. */
static void test_budget_rows_against_exact(void **state)
{
    const long iters = test_tier_iterations(200, 60);
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, TEST_DRIVE_SEED_IMU, "", iters, &sc, &tr);
    size_t receiver = 0;
    test_ekf_budget_rows_against_exact(&sc, tr, iters, &receiver);
    assert_true(receiver >= 2); /* the Gauss–Markov and the velocity rows matter here */
    traj_free(tr);
}

/* The control variate of ekf_gnss (receiver errors included) at the outage and the end: the
 * residual under 2 % of σ, its 1σ within 3 SE of the plain one, its interval under a fifth. */
static void test_control_variate(void **state)
{
    const long iters = test_tier_iterations(100, 40);
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, TEST_DRIVE_SEED_IMU, "", iters, &sc, &tr);
    const size_t steps[2] = {2000, tr->n - 1};
    check_control_variate(&sc, tr, steps, 2, 2e-2, 0.2);
    traj_free(tr);
}

TEST_MAIN_WITH(setup, test_drive_teardown, cmocka_unit_test(test_tangent_against_filter),
               cmocka_unit_test(test_tangent_gm_and_ticks),
               cmocka_unit_test(test_adjoint_is_transpose),
               cmocka_unit_test(test_no_fix_is_mode_ekf), cmocka_unit_test(test_gm_row_double_sum),
               cmocka_unit_test(test_budget_rows_against_exact),
               cmocka_unit_test(test_control_variate))
