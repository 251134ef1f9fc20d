/*
 * test_ekf_mode.c - navigation mode ekf through the one driver (mc_ekf.h, mc_mode.h) on the
 * generated in-lane stop (traj_generate_stop: the single-track vehicle with roll and pitch).
 *
 * Expected values: the free-inertial run of the same noise-free IMU (the mechanism's own
 * discretisation against the trajectory's truth: the floor any mode navigating on that IMU
 * sits on); the χ² band of the NEES averaged over N iterations; bit equality over thread
 * counts (the driver's block order).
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
#include <gsl/gsl_cdf.h>

#include "ins_units.h"
#include "mc_mode.h"
#include "mc_ekf.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

#include "test_main.h"
#include "test_mc_fixture.h"
#include "test_tier.h"

/* An ekf scene: ideal odometry (no slip, errors off), no pre-period, white IMU noise only. */
static mc_scene ekf_scene(double arw_mdps, double vrw_ug, long iterations)
{
    mc_scene s = odo_scene_named("ekf test", iterations, 11, MC_NAV_EKF);
    set_white_noise(&s, arw_mdps, vrw_ug);
    return s;
}

static double max_abs_horizontal(const double *err, size_t n)
{
    double m = 0.0;
    for (size_t k = 0; k < n; ++k) {
        m = fmax(m, fmax(fabs(err[MC_N_CHAN * k + MC_CHAN_NORTH]),
                         fabs(err[MC_N_CHAN * k + MC_CHAN_EAST])));
    }
    return m;
}

/*
 * Zero noise: every measurement exact, so the filter's corrections only pull towards the
 * truth the wheel speed and the NHC describe. Its horizontal error may not exceed the
 * free-inertial run's on the same noise-free IMU (the mechanism's discretisation against the
 * trajectory, the floor) by more than 1 cm (the NHC's residual in the heading frame during
 * the pitch and roll modes, 0.1 m/s assumed noise, cannot move the estimate further in 10 s).
 */
static void test_zero_noise(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = ekf_scene(0.0, 0.0, 1);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 1, .seed = 11, .threads = 1};
    const size_t len = tr->n * MC_N_CHAN;
    double *a = malloc(len * sizeof(double)), *b = malloc(len * sizeof(double));
    assert_non_null(a);
    assert_non_null(b);
    ins_err e;
    cfg.mode = &mc_mode_ekf;
    assert_int_equal(mc_iteration_errors(&cfg, 0, a, &e), INS_OK);
    cfg.mode = &mc_mode_free_inertial;
    assert_int_equal(mc_iteration_errors(&cfg, 0, b, &e), INS_OK);
    const double ekf = max_abs_horizontal(a, tr->n), fi = max_abs_horizontal(b, tr->n);
    fprintf(stderr, "# zero noise: max horizontal error ekf %.3g m, free inertial %.3g m\n", ekf,
            fi);
    assert_true(ekf <= fi + 0.01);
    free(a);
    free(b);
    traj_free(tr);
}

/*
 * Consistency on the vehicle's own path: the seed's white noise (5 mdps/√Hz, 200 µg/√Hz), a
 * 0.5 % radius error, 0.02 m/s speed noise per interval, no ticks or slip: the mean NEES of the
 * horizontal position over N = 300 iterations (100 in the quick tier, tests/test_tier.h) at 5 s
 * and 10 s lies in the two-sided 99.9 % band of χ²(2N)/N. The wheel speed is the interval speed
 * centred on the update (second order in the 0.1 s span: 3.6 m/s² · (0.1 s)² / 24 ≈ 1.5e-3 m/s
 * bias, below the 0.02/√20 m/s noise).
 */
static void test_nees(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    const long iters = test_tier_iterations(300, 100);
    mc_scene sc = ekf_scene(5.0, 200.0, iters);
    sc.odo.radius_sigma = 0.005;
    sc.odo.speed_noise_mps = 0.02;
    /* the tuning that matches: 0.02/√20 m/s per 20-interval update, 0.5 %, no slip to follow */
    sc.ekf.speed_sigma_mps = 0.02 / sqrt(20.0);
    sc.ekf.scale_sigma = 0.005;
    sc.ekf.scale_rw_rts = 1e-9;
    sc.ekf.nhc_sigma_mps = 0.01;
    /* and the initial velocity's 1 mm/s: this drive's noise-free run has a mean along error of
       5.4 mm at 5 s against a 1σ of 6.4 mm (doc/ekf.md "Measured"), which that prior covers; the
       default floor of 0.2 mm/s, made for the stops whose slip the filter predicts, leaves
       this scene at 2.63 at 5 s (300 iterations, above its band) */
    sc.ekf.p0_vel_mps = 1e-3;
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = iters, .seed = 11, .threads = 2};
    mc_result res;
    ins_err e;
    assert_int_equal(mc_run_resumable(&cfg, NULL, &res, &e), INS_OK);
    const double lo = gsl_cdf_chisq_Pinv(0.0005, 2.0 * iters) / iters;
    const double hi = gsl_cdf_chisq_Pinv(0.9995, 2.0 * iters) / iters;
    const size_t ks[2] = {(tr->n - 1) / 2, tr->n - 1};
    for (int i = 0; i < 2; ++i) {
        const double nees = mc_acc_mean(res.acc, ks[i], MC_N_CHAN + MC_EKF_X_NEES);
        fprintf(stderr,
                "# NEES at sample %zu: %.3f (band %.3f .. %.3f); sigma along MC %.4g "
                "ekf %.4g m\n",
                ks[i], nees, lo, hi, mc_acc_sigma(res.acc, ks[i], MC_CHAN_ALONG),
                sqrt(mc_acc_mean(res.acc, ks[i], MC_N_CHAN + MC_EKF_X_VAR_ALONG)));
        assert_true(nees > lo && nees < hi);
    }
    mc_result_free(&res);
    traj_free(tr);
}

/* The ekf's result, extra channels included, does not depend on the thread count (1 vs 3):
 * 110 iterations are 3 blocks of MC_BLOCK_ITERATIONS (50, 50, 10), so the 3-thread run
 * really uses 3 workers (the driver clamps the workers to the blocks). */
static void test_threads(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = ekf_scene(5.0, 200.0, 110);
    mc_result r1, r3;
    ins_err e;
    assert_true(110 > 2 * MC_BLOCK_ITERATIONS);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 110, .seed = 3, .threads = 1};
    assert_int_equal(mc_run_resumable(&cfg, NULL, &r1, &e), INS_OK);
    cfg.threads = 3;
    assert_int_equal(mc_run_resumable(&cfg, NULL, &r3, &e), INS_OK);
    const double *m1, *s1, *m3, *s3;
    mc_acc_moments(r1.acc, &m1, &s1);
    mc_acc_moments(r3.acc, &m3, &s3);
    const size_t len = tr->n * (MC_N_CHAN + MC_EKF_N_EXTRA) * sizeof(double);
    assert_memory_equal(m1, m3, len);
    assert_memory_equal(s1, s3, len);
    mc_result_free(&r1);
    mc_result_free(&r3);
    traj_free(tr);
}

/* A p0_pos_m key replaces the position rows and columns of an initial covariance
 * that correlates position with attitude: P0 stays symmetric (it was refused as
 * "p0_full is not symmetric" when only the rows were replaced). Known answer: the
 * key's variance on the position diagonal, 0 where position meets the other groups,
 * the file's value between attitude and velocity. */
static void test_p0_key_replaces_group(void **state)
{
    (void)state;
    mc_scene sc = ekf_scene(5.0, 200.0, 2);
    sc.initial.on = 1;
    sc.initial.from_file = 1;
    for (int i = 0; i < INS_INIT_NX; ++i) {
        sc.initial.cov[INS_INIT_NX * i + i] = 1e-4;
    }
    for (int i = 0; i < INS_INIT_NX; ++i) { /* every pair correlated 0.3 */
        for (int j = 0; j < INS_INIT_NX; ++j) {
            if (i != j) {
                sc.initial.cov[INS_INIT_NX * i + j] = 0.3e-4;
            }
        }
    }
    sc.ekf.p0_pos_m = 2.0;
    double p0[INS_EKF_NX * INS_EKF_NX];
    ins_ekf_tuning t;
    ins_err e;
    assert_int_equal(mc_ekf_tuning(&sc, 0.005, 0.0, p0, &t, &e), INS_OK);
    for (int i = 0; i < INS_EKF_NX; ++i) {
        for (int j = 0; j < INS_EKF_NX; ++j) {
            assert_true(p0[INS_EKF_NX * i + j] == p0[INS_EKF_NX * j + i]);
        }
    }
    int kept = 0; /* δp is states 0..2, δv 3..5, δatt 6..8 (ins_ekf.h) */
    for (int i = 0; i < 3; ++i) {
        assert_true(p0[INS_EKF_NX * i + i] == 4.0); /* (2 m)², nothing of the file */
        for (int j = 3; j < 9; ++j) {
            assert_true(p0[INS_EKF_NX * i + j] == 0.0);
        }
    }
    for (int i = 3; i < 6; ++i) {
        for (int j = 6; j < 9; ++j) {
            kept += p0[INS_EKF_NX * i + j] != 0.0;
        }
    }
    assert_true(kept > 0); /* the file's velocity–attitude correlation stays */
    traj *tr = in_lane_stop();
    mc_result r;
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 2, .seed = 3, .threads = 1};
    assert_int_equal(mc_run_resumable(&cfg, NULL, &r, &e), INS_OK);
    mc_result_free(&r);
    traj_free(tr);
}

/* The scene's update rate above the IMU's is refused, naming the scene. */
static void test_rate_refused(void **state)
{
    (void)state;
    mc_scene sc = ekf_scene(5.0, 200.0, 1);
    sc.ekf.update_rate_hz = 500.0;
    ins_ekf_tuning t;
    double p0[INS_EKF_NX * INS_EKF_NX];
    ins_err e = {{0}};
    assert_int_equal(mc_ekf_tuning(&sc, 1.0 / 200.0, 0.0, p0, &t, &e), INS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "ekf test: ekf: update_rate_hz 500"));
    sc.ekf.update_rate_hz = 0.0; /* default 10 Hz: 20 samples per update at 200 Hz */
    assert_int_equal(mc_ekf_tuning(&sc, 1.0 / 200.0, 0.0, p0, &t, &e), INS_OK);
    assert_int_equal(t.update_stride, 20);
}

/*
 * The covariance propagation's stride (doc/ekf.md "Sub-rate propagation") at 200 Hz with updates
 * at 10 Hz (stride 20): every sample in mode ekf unless given; 20 Hz in mode ekf_gnss
 * (MC_EKF_GNSS_PROPAGATE_HZ: 10 samples); a given 50 Hz: 4; below the update rate: the update
 * stride; above the IMU rate: refused, naming the key.
 */
static void test_propagate_stride(void **state)
{
    (void)state;
    mc_scene sc = ekf_scene(5.0, 200.0, 1);
    ins_ekf_tuning t;
    double p0[INS_EKF_NX * INS_EKF_NX];
    ins_err e = {{0}};
    static const struct {
        int mode;
        double hz;
        size_t stride;
    } cases[] = {{MC_NAV_EKF, 0.0, 1},
                 {MC_NAV_EKF_GNSS, 0.0, 10},
                 {MC_NAV_EKF, 50.0, 4},
                 {MC_NAV_EKF, 1.0, 20},
                 {MC_NAV_EKF, 200.0, 1}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        sc.nav_mode = cases[i].mode;
        sc.ekf.propagate_hz = cases[i].hz;
        assert_int_equal(mc_ekf_tuning(&sc, 1.0 / 200.0, 0.0, p0, &t, &e), INS_OK);
        assert_int_equal(t.propagate_stride, cases[i].stride);
    }
    sc.ekf.propagate_hz = 400.0;
    assert_int_equal(mc_ekf_tuning(&sc, 1.0 / 200.0, 0.0, p0, &t, &e), INS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "ekf.propagate_hz = 400 is above the trajectory's rate 200 Hz"));
}

TEST_MAIN(cmocka_unit_test(test_zero_noise), cmocka_unit_test(test_nees),
          cmocka_unit_test(test_threads), cmocka_unit_test(test_p0_key_replaces_group),
          cmocka_unit_test(test_rate_refused), cmocka_unit_test(test_propagate_stride))
