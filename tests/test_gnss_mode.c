/*
 * test_gnss_mode.c - navigation mode ekf_gnss (montecarlo/engine/modes/ekf_gnss.c,
 * doc/gnss.md): the GNSS-aided filter over the drive of
 * trajectories/drives/highway_drive_then_in_lane_stop.yaml (120 s of cruise with lane
 * changes, then the in-lane stop), the loader keeping the drive, its refusals.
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

#include "ins_dr.h"
#include "ins_ekf.h"
#include "ins_gnss.h"
#include "mc_ekf.h"
#include "mc_load.h"
#include "mc_mode.h"
#include "mc_odo_truth.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "test_drive.h"
#include "test_main.h"
#include "test_tier.h"
#include "test_util.h"
#include "traj.h"
#include "traj_nav.h"

static int setup(void **state)
{
    return test_drive_setup(state, "gnss", TEST_DRIVE_SHIPPED, NULL, 0, "drive.csv");
}

/* A scene in the fixture's directory: the drive, the seed's MEMS, then body (YAML lines). */
static void write_scene(const test_drive *f, const char *body, char *path, size_t size)
{
    test_drive_scene(f, "scene.yaml", path, size, TEST_DRIVE_SEED_IMU "%s", body);
}

/* A scene with body only (its own imu:). */
static void write_scene_imu(const test_drive *f, const char *body, char *path, size_t size)
{
    test_drive_scene(f, "scene.yaml", path, size, "%s", body);
}

/* The scene file path and its inputs (nav NULL: none); fails the test on an error. */
static void load_or_fail(const char *path, mc_scene *sc, traj **tr, traj_nav_input *nav)
{
    ins_err e;
    if (mc_load_inputs(path, NULL, sc, tr, nav, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
}

/*
 * The fixes of sc's receiver without its noise (white and Gauss-Markov position, velocity) on
 * the truth of tr, measured up to sample k_end (malloc'd, to free); their latency in samples
 * into *lat, their count into *n_fix.
 */
static ins_gnss_fix *noise_free_fixes(const mc_scene *sc, const traj *tr, size_t k_end, size_t *lat,
                                      size_t *n_fix)
{
    ins_gnss_model m = sc->gnss.model;
    memset(m.pos_white_m, 0, sizeof m.pos_white_m);
    memset(m.pos_gm_m, 0, sizeof m.pos_gm_m);
    memset(m.vel_white_mps, 0, sizeof m.vel_white_mps);
    size_t stride = 0;
    ins_err e;
    assert_int_equal(ins_gnss_timing(&m, tr->dt_s, &stride, lat, &e), INS_OK);
    ins_gnss_fix *fix = malloc(ins_gnss_max_fixes(tr->n, stride) * sizeof *fix);
    assert_non_null(fix);
    const ins_gnss_truth truth = {tr->n,       tr->dt_s,    tr->t_s[0],    tr->p_n_m,
                                  tr->v_n_mps, tr->att_rad, tr->gyro_radps};
    *n_fix = 0;
    assert_int_equal(ins_gnss_fixes(&m, &truth, 1, 0, k_end, fix, n_fix, &e), INS_OK);
    return fix;
}

#define FUSED "navigation: {mode: ekf_gnss}\noutage_s: 120\n"

/* The largest horizontal |p̂ − p| over samples 0 .. n−1 of a filter run's positions. */
static double max_h_error(const traj *tr, const double *p_est)
{
    double m = 0.0;
    for (size_t k = 0; k < tr->n; ++k) {
        m = fmax(m,
                 hypot(p_est[3 * k] - tr->p_n_m[3 * k], p_est[3 * k + 1] - tr->p_n_m[3 * k + 1]));
    }
    return m;
}

/*
 * Zero noise reproduces the truth: on the true IMU samples, with noise-free fixes of an RTK
 * receiver (latency 0.02 s = 4 samples, antenna 1.0 m ahead and 1.2 m above the IMU), GNSS
 * the only aid, the filter's position stays on the truth through drive and stop within
 * 1 mm, as the mechanism alone does (measured: 8e-6 m with the fixes, 4.8e-4 m by the
 * mechanism alone over the 130 s, the trajectory file's own consistency). A fix compared with the
 * filter's position at its arrival instead of its measurement (latency ignored) is 36 m/s × 0.02 s
 * = 0.7 m off, a lever arm ignored 1 m.
 */
static void test_zero_noise_truth(void **state)
{
    test_drive *f = *state;
    char path[256];
    write_scene(f, FUSED "gnss: {preset: rtk, lever_arm_m: [1.0, 0.0, -1.2]}\n", path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    traj_nav_input nav;
    ins_err e;
    load_or_fail(path, &sc, &tr, &nav);
    assert_int_equal(tr->n, 26001);      /* the drive is kept */
    assert_true(sc.pre_period_s == 0.0); /* no standstill pre-period in this mode */
    size_t lat = 0, n_fix = 0;
    ins_gnss_fix *fix = noise_free_fixes(&sc, tr, 24000, &lat, &n_fix);
    assert_int_equal(lat, 4);
    double *p_est = malloc(3 * tr->n * sizeof *p_est);
    assert_non_null(p_est);
    assert_int_equal(n_fix, 1200); /* 10 Hz over the 120 s drive */
    ins_ekf_tuning t;
    double p0[INS_EKF_NX * INS_EKF_NX];
    assert_int_equal(mc_ekf_tuning(&sc, tr->dt_s, nav.x0.att_rad[2], p0, &t, &e), INS_OK);
    t.use_speed = 0;
    t.use_nhc = 0;
    const ins_ekf_gnss g = {.fix = fix,
                            .n_fix = n_fix,
                            .latency_samples = lat,
                            .lever_b_m = {1.0, 0.0, -1.2},
                            .pos_sigma_m = {0.01, 0.01, 0.02},
                            .vel_sigma_mps = {0.02, 0.02, 0.03}};
    ins_strapdown_cfg cfg;
    traj_nav_strapdown_cfg(&nav, 1, &cfg);
    const ins_ekf_out out = {.p_est_m = p_est};
    double err_m[2];
    for (int with = 0; with < 2; ++with) {
        if (ins_ekf_run_gnss(&t, &cfg, &nav.x0, tr->n, tr->gyro_radps, nav.f_b_mps2, NULL, NULL,
                             with ? &g : NULL, &out, &e) != INS_OK) {
            fail_msg("%s", e.msg);
        }
        err_m[with] = max_h_error(tr, p_est);
    }
    print_message("zero noise: largest horizontal error %.3g m with GNSS, %.3g m without\n",
                  err_m[1], err_m[0]);
    assert_true(err_m[1] < 1e-3);
    assert_true(err_m[0] < 1e-3);
    free(fix);
    free(p_est);
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/* gyro, fsp from sample k0 on: the true IMU of tr, nav plus the constant biases bg, ba. */
static void biased_imu(const traj *tr, const traj_nav_input *nav, const double bg[3],
                       const double ba[3], size_t k0, double *gyro, double *fsp)
{
    for (size_t k = k0; k < tr->n; ++k) {
        for (int a = 0; a < 3; ++a) {
            gyro[3 * k + a] = tr->gyro_radps[3 * k + a] + bg[a];
            fsp[3 * k + a] = nav->f_b_mps2[3 * k + a] + ba[a];
        }
    }
}

/* Samples k0 .. n−1 of gyro, fsp plus bg, ba (x + (−y) is x − y to the bit). */
static void biased_imu_add(size_t k0, size_t n, const double bg[3], const double ba[3],
                           double *gyro, double *fsp)
{
    for (size_t k = k0; k < n; ++k) {
        for (int a = 0; a < 3; ++a) {
            gyro[3 * k + a] += bg[a];
            fsp[3 * k + a] += ba[a];
        }
    }
}

/* The largest |p_est − p| over k0 .. n−1 against the mechanism alone from x0 at k0 on the
 * samples k0.. of gyro, fsp (x_free: room for n − k0 states). */
static double mechanism_gap(const ins_strapdown_cfg *cfg, const ins_nav_state *x0, size_t k0,
                            size_t n, const double *gyro, const double *fsp, const double *p_est,
                            ins_nav_state *x_free)
{
    ins_strapdown_cfg free_cfg = *cfg;
    free_cfg.t0_s = cfg->t0_s + (double)k0 * cfg->dt_s;
    ins_err e;
    if (ins_strapdown_euler_run(&free_cfg, x0, n - k0, gyro + 3 * k0, fsp + 3 * k0, x_free, NULL,
                                NULL, NULL, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    double worst = 0.0;
    for (size_t k = k0; k < n; ++k) {
        for (int a = 0; a < 3; ++a) {
            worst = fmax(worst, fabs(p_est[3 * k + a] - x_free[k - k0].p_n_m[a]));
        }
    }
    return worst;
}

/*
 * The stop from the filter's hand-over (gnss: stop: free_inertial, ins_ekf_gnss.odo_end): on
 * the true IMU plus constant biases (gyro (1, −2, 3)·1e-4 rad/s, accelerometer (2, −1, 3)·1e-2
 * m/s²), noise-free RTK fixes and the NHC up to the outage (sample 24000), the filter's
 * positions after the outage are those of the mechanism alone (ins_strapdown_euler_run) from
 * the filter's state at the outage on the IMU corrected by its bias estimates there: an
 * independent computation, equal to 1e-9 m (measured: 0, the same operations; with the NHC
 * going on after the outage they differ by 0.5 mm). With a perfect GNSS the drive (lane
 * changes, curves) makes all six biases observable: each estimate within 1 % of its bias at
 * the outage (measured: 0.1 % at most, the accelerometer x).
 */
static void test_stop_from_handover(void **state)
{
    test_drive *f = *state;
    char path[256];
    write_scene(f, FUSED "gnss: {preset: rtk, stop: free_inertial}\n", path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    traj_nav_input nav;
    ins_err e;
    load_or_fail(path, &sc, &tr, &nav);
    assert_int_equal(sc.gnss.stop, MC_GNSS_STOP_FREE_INERTIAL);
    const size_t n = tr->n, k_out = 24000;
    size_t lat = 0, n_fix = 0;
    ins_gnss_fix *fix = noise_free_fixes(&sc, tr, k_out, &lat, &n_fix);
    double *gyro = malloc(3 * n * sizeof *gyro), *fsp = malloc(3 * n * sizeof *fsp);
    double *aux = malloc(7 * n * sizeof *aux), *p_est = malloc(3 * n * sizeof *p_est);
    ins_nav_state *x_est = malloc(n * sizeof *x_est), *x_free = malloc(n * sizeof *x_free);
    assert_true(fix && gyro && fsp && aux && p_est && x_est && x_free);
    static const double bg[3] = {1e-4, -2e-4, 3e-4}, ba[3] = {2e-2, -1e-2, 3e-2};
    biased_imu(tr, &nav, bg, ba, 0, gyro, fsp);
    ins_ekf_tuning t;
    double p0[INS_EKF_NX * INS_EKF_NX];
    assert_int_equal(mc_ekf_tuning(&sc, tr->dt_s, nav.x0.att_rad[2], p0, &t, &e), INS_OK);
    for (int i = INS_EKF_BG; i < INS_EKF_BA + 3; ++i) { /* room for the biases in P0 */
        p0[INS_EKF_NX * i + i] += i < INS_EKF_BA ? 1e-6 : 1e-2;
    }
    t.use_speed = 0; /* the NHC stays: odo_end must end it at the outage */
    const ins_ekf_gnss g = {.fix = fix,
                            .n_fix = n_fix,
                            .latency_samples = lat,
                            .pos_sigma_m = {0.01, 0.01, 0.02},
                            .vel_sigma_mps = {0.02, 0.02, 0.03},
                            .odo_end = k_out};
    ins_strapdown_cfg cfg;
    traj_nav_strapdown_cfg(&nav, 1, &cfg);
    const ins_ekf_out out = {.x_est = x_est, .p_est_m = p_est, .aux_est = aux};
    if (ins_ekf_run_gnss(&t, &cfg, &nav.x0, n, gyro, fsp, NULL, NULL, &g, &out, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    const double *b = aux + 7 * k_out;
    print_message("bias estimate errors at the outage: gyro %.2e %.2e %.2e rad/s, accel %.2e "
                  "%.2e %.2e m/s^2\n",
                  b[0] - bg[0], b[1] - bg[1], b[2] - bg[2], b[3] - ba[0], b[4] - ba[1],
                  b[5] - ba[2]);
    for (int a = 0; a < 3; ++a) { /* all six observable over the drive: within 1 % */
        assert_true(fabs(b[a] - bg[a]) < 0.01 * fabs(bg[a]));
        assert_true(fabs(b[3 + a] - ba[a]) < 0.01 * fabs(ba[a]));
    }
    const double minus_b[6] = {-b[0], -b[1], -b[2], -b[3], -b[4], -b[5]};
    biased_imu_add(k_out, n, minus_b, minus_b + 3, gyro, fsp); /* corrected from the outage */
    const double worst = mechanism_gap(&cfg, &x_est[k_out], k_out, n, gyro, fsp, p_est, x_free);
    print_message("stop from the hand-over against the mechanism alone: %.3g m\n", worst);
    assert_true(worst < 1e-9);
    free(fix), free(gyro), free(fsp), free(aux), free(p_est), free(x_est), free(x_free);
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/* One iteration of the ekf_gnss row on gyro, fsp and odometry meas of scene sc (its stop as
 * read), called as the driver's step calls it: positions into pos[3n], channels into x. */
static void mode_iteration(const mc_scene *sc, const traj *tr, const traj_nav_input *nav,
                           const ins_odo_truth *ot, const double *gyro, const double *fsp,
                           const ins_odo_meas *meas, double *pos, double *x)
{
    const mc_mode_setup s = {.scene = sc, .tr = tr, .nav = nav, .odo_truth = ot};
    const mc_mode_iter it = {
        .k = 0, .x0 = &nav->x0, .gyro_radps = gyro, .fsp_mps2 = fsp, .odo = meas};
    const mc_mode *row = mc_mode_of(MC_NAV_EKF_GNSS);
    void *state = NULL;
    ins_err e;
    if (row->init(&s, &state, &e) != INS_OK || row->run(state, &s, &it, pos, x, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    row->fini(state);
}

/*
 * The dead-reckoned stop from the filter's hand-over (gnss: stop: dead_reckoning): on the true
 * IMU plus constant biases (those of test_stop_from_handover), the scene's RTK fixes and its
 * odometry measurements (iteration 0), the row's positions after the outage (sample 24000) are
 * those of ins_dr_run run here from the filter's position and heading at the outage (its
 * position channel, and the truth less its heading-error channel) on the gyro less its bias
 * estimate there and the odometry from the outage on: an independent computation of the same
 * recursion, equal to 1e-9 m (the heading read back from its error may be an ulp off:
 * measured 0). The drive is that of stop: free_inertial to the bit (the filter stops at the
 * outage with the whole run's input-error span), the stop is not (dead reckoning, not the
 * mechanism: more than 1 mm apart at the end), and the height error stays the hand-over's.
 */
static void test_stop_dead_reckoned(void **state)
{
    test_drive *f = *state;
    char path[256];
    write_scene(f, FUSED "gnss: {preset: rtk, stop: dead_reckoning}\n", path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    traj_nav_input nav;
    ins_err e;
    load_or_fail(path, &sc, &tr, &nav);
    assert_int_equal(sc.gnss.stop, MC_GNSS_STOP_DEAD_RECKONING);
    const size_t n = tr->n, k0 = 24000, m = n - k0, nx = MC_GNSS_N_EXTRA;
    ins_odo_truth ot;
    if (mc_odo_truth_of(mc_mode_of(MC_NAV_EKF_GNSS), &sc.odo, tr, n, &ot, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    double *buf = malloc(3 * n * sizeof *buf), *gyro = malloc(3 * n * sizeof *gyro);
    double *fsp = malloc(3 * n * sizeof *fsp), *pos = malloc(6 * n * sizeof *pos);
    double *x = malloc(2 * nx * n * sizeof *x), *g_dr = malloc(3 * m * sizeof *g_dr);
    double *ne = malloc(2 * m * sizeof *ne);
    assert_true(buf && gyro && fsp && pos && x && g_dr && ne);
    ins_odo_meas meas = {.interval_mps = {buf, buf + n}, .steer_wheel_rad = buf + 2 * n};
    ins_odo_measure(&sc.odo, &ot, nav.g_mps2, sc.seed, 0, &meas);
    static const double bg[3] = {1e-4, -2e-4, 3e-4}, ba[3] = {2e-2, -1e-2, 3e-2};
    biased_imu(tr, &nav, bg, ba, 0, gyro, fsp);
    mode_iteration(&sc, tr, &nav, &ot, gyro, fsp, &meas, pos, x);
    mc_scene sc_free = sc;
    sc_free.gnss.stop = MC_GNSS_STOP_FREE_INERTIAL;
    mode_iteration(&sc_free, tr, &nav, &ot, gyro, fsp, &meas, pos + 3 * n, x + nx * n);
    assert_memory_equal(pos, pos + 3 * n, 3 * (k0 + 1) * sizeof *pos);
    assert_memory_equal(x, x + nx * n, nx * (k0 + 1) * sizeof *x);
    const double *h = x + nx * k0;
    const double yaw0 = tr->att_rad[3 * k0 + 2] - h[MC_GNSS_X_ERR + 8];
    for (size_t j = 0; j < m; ++j) {
        for (int a = 0; a < 3; ++a) {
            g_dr[3 * j + a] = gyro[3 * (k0 + j) + a] - h[MC_GNSS_X_BHAT + a];
        }
    }
    const ins_odo_meas from_k0 = {.interval_mps = {buf + k0, buf + n + k0},
                                  .steer_wheel_rad = buf + 2 * n + k0};
    ins_dr_run(&sc.odo, m, tr->dt_s, g_dr, &from_k0, pos + 3 * k0, yaw0, ne, NULL);
    double worst = 0.0;
    for (size_t j = 0; j < m; ++j) {
        worst = fmax(worst, fmax(fabs(pos[3 * (k0 + j)] - ne[2 * j]),
                                 fabs(pos[3 * (k0 + j) + 1] - ne[2 * j + 1])));
    }
    const double *xe = x + nx * (n - 1);
    const double apart = hypot(pos[3 * (n - 1)] - pos[3 * n + 3 * (n - 1)],
                               pos[3 * (n - 1) + 1] - pos[3 * n + 3 * (n - 1) + 1]);
    print_message("dead-reckoned stop against ins_dr_run from the hand-over: %.3g m; %.3g m from "
                  "the free-inertial stop at the end\n",
                  worst, apart);
    assert_true(worst < 1e-9);
    assert_true(apart > 1e-3);
    assert_true(fabs(xe[MC_GNSS_X_ERR + 2] - h[MC_GNSS_X_ERR + 2]) < 1e-9);  /* height held */
    assert_true(isnan(xe[MC_GNSS_X_ERR + 3]) && isnan(xe[MC_GNSS_X_NEES9])); /* no filter */
    assert_true(xe[MC_GNSS_X_AIDED] == 0.0);
    free(buf), free(gyro), free(fsp), free(pos), free(x), free(g_dr), free(ne);
    ins_odo_truth_free(&ot);
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/* A dead-reckoned stop needs the filter's state at an outage after the first sample: an outage
 * that rounds to sample 0 is refused by the row's set-up, naming the gnss: section's place. */
static void test_stop_dead_reckoned_refused(void **state)
{
    test_drive *f = *state;
    char path[256], want[320];
    write_scene(f, "navigation: {mode: ekf_gnss}\noutage_s: 0.001\ngnss: {stop: dead_reckoning}\n",
                path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    traj_nav_input nav;
    load_or_fail(path, &sc, &tr, &nav);
    const mc_mode_setup s = {.scene = &sc, .tr = tr, .nav = &nav};
    void *st = NULL;
    ins_err e;
    assert_int_equal(mc_mode_of(MC_NAV_EKF_GNSS)->init(&s, &st, &e), INS_ERR_INPUT);
    assert_null(st);
    snprintf(want, sizeof want, "%s:7: gnss: stop: dead_reckoning needs a drive before outage_s",
             path);
    if (strstr(e.msg, want) == NULL) {
        fail_msg("expected \"%s\" in\n%s", want, e.msg);
    }
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/*
 * The mean NEES of N = 60 iterations (20 in the quick tier) of the scene's drive with receiver
 * gnss (a gnss: section's flow mapping) at the middle of the drive (60 s) and at the outage
 * (120 s): the horizontal position's (d = 2) inside the two-sided 99.9 % band of χ²(d·N)/N
 * (1.26 .. 2.96 for 60 iterations: N·NEES̄ ~ χ²(d·N) for a consistent filter; Bar-Shalom et
 * al. 2001 §5.4), so that a filter 25 % over- or underconfident in position (NEES × 1.56 or
 * × 0.64) fails it; the 9 navigation states' below the band's upper end (10.91 for d = 9), and
 * with all9 above its lower end (7.31) too. Not all9: the filter is underconfident in down when
 * the fixes tell it little there (doc/gnss.md: the NHC's 2 cm/s taken as white noise integrates
 * into 0.068 m over the drive against 0.01 to 0.02 m actual), which pulls the 9-state NEES
 * towards 8.
 */
static void assert_nees_inside(const test_drive *f, const char *gnss, int all9)
{
    char path[256], body[512];
    snprintf(body, sizeof body, FUSED "gnss: %s\n", gnss);
    write_scene(f, body, path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    traj_nav_input nav;
    ins_err e;
    load_or_fail(path, &sc, &tr, &nav);
    const long iters = test_tier_iterations(60, 20);
    mc_run_cfg cfg = {
        .scene = &sc, .tr = tr, .nav = &nav, .iterations = iters, .seed = 1, .threads = 2};
    mc_result res;
    if (mc_run_resumable(&cfg, NULL, &res, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    size_t n = 0, nc = 0;
    mc_acc_shape(res.acc, &n, &nc);
    const size_t x_ekf = nc - MC_EKF_N_EXTRA, x0 = nc - MC_GNSS_N_EXTRA;
    const double it = (double)iters;
    const double lo9 = mc_chisq_quantile(0.0005, 9 * it) / it,
                 hi9 = mc_chisq_quantile(0.9995, 9 * it) / it;
    const double lo2 = mc_chisq_quantile(0.0005, 2 * it) / it,
                 hi2 = mc_chisq_quantile(0.9995, 2 * it) / it;
    const size_t ks[2] = {12000, 24000};
    for (int i = 0; i < 2; ++i) {
        assert_true(mc_acc_mean(res.acc, ks[i] - 1, x0 + MC_GNSS_X_AIDED) ==
                    1.0); /* GNSS aided before */
        const double nees9 = mc_acc_mean(res.acc, ks[i], x0 + MC_GNSS_X_NEES9);
        const double nees2 = mc_acc_mean(res.acc, ks[i], x_ekf + MC_EKF_X_NEES);
        print_message("gnss %s: NEES at t = %.0f s: 9-state %.3f (band %.3f .. %.3f), "
                      "horizontal %.3f (band %.3f .. %.3f)\n",
                      gnss, (double)ks[i] * tr->dt_s, nees9, lo9, hi9, nees2, lo2, hi2);
        assert_true(nees9 < hi9 && (!all9 || nees9 > lo9));
        assert_true(nees2 > lo2 && nees2 < hi2);
    }
    assert_true(mc_acc_mean(res.acc, 24000, x0 + MC_GNSS_X_AIDED) == 0.0); /* the outage sample */
    mc_result_free(&res);
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/* NEES over the drive with a receiver whose error is white (the Gauss–Markov part at 1 µm),
 * 1.4 cm horizontal and 2.8 cm vertical: consistent in all 9 states (assert_nees_inside). */
static void test_nees_white_receiver(void **state)
{
    assert_nees_inside(*state,
                       "{preset: rtk, gm_sigma_h_m: 1e-6, gm_sigma_v_m: 1e-6, "
                       "pos_sigma_h_m: 0.014, pos_sigma_v_m: 0.028, "
                       "lever_arm_m: [1.0, 0.0, -1.2]}",
                       1);
}

/*
 * NEES over the drive with each preset, whose position error is mostly Gauss–Markov (τ 60 to
 * 300 s, doc/gnss.md): consistent in horizontal position and not overconfident in the 9
 * states, as the filter carries that error as three states of the receiver's σ and τ
 * (assert_nees_inside). Measured at the outage, 60 iterations: horizontal 2.14 (spp), 1.91
 * (dgnss), 2.19 (rtk); 9-state 8.30, 7.45, 8.66. A filter without those states, the
 * Gauss–Markov variance added to the white one, gave 9-state 44.5, 210 and 44.3 (position 2.5
 * to 9 times overconfident).
 */
static void test_nees_presets(void **state)
{
    static const char *const presets[3] = {"spp", "dgnss", "rtk"};
    char gnss[128];
    for (int i = 0; i < 3; ++i) {
        snprintf(gnss, sizeof gnss, "{preset: %s, lever_arm_m: [1.0, 0.0, -1.2]}", presets[i]);
        assert_nees_inside(*state, gnss, 0);
    }
}

/* ins_ekf_run_gnss over the first n samples of the drive of sc with g's receiver on the true
 * IMU (the fixes arriving before n); its status, the message into msg. */
static ins_status run_first(const mc_scene *sc, const traj *tr, const traj_nav_input *nav, size_t n,
                            ins_ekf_gnss g, char *msg, size_t len)
{
    ins_ekf_tuning t;
    double p0[INS_EKF_NX * INS_EKF_NX];
    ins_err e;
    assert_int_equal(mc_ekf_tuning(sc, tr->dt_s, nav->x0.att_rad[2], p0, &t, &e), INS_OK);
    while (g.n_fix > 0 && g.fix[g.n_fix - 1].k_avail >= n) {
        --g.n_fix;
    }
    ins_strapdown_cfg cfg;
    traj_nav_strapdown_cfg(nav, 1, &cfg);
    e.msg[0] = '\0';
    const ins_status st = ins_ekf_run_gnss(&t, &cfg, &nav->x0, n, tr->gyro_radps, nav->f_b_mps2,
                                           NULL, NULL, &g, NULL, &e);
    snprintf(msg, len, "%s", e.msg);
    return st;
}

/*
 * The receiver's Gauss–Markov parameters of ins_ekf_run_gnss (ins_ekf.h): a negative σ, or a
 * τ of 0 with a σ above 0, is refused naming it; a white position σ of 0 is refused without
 * Gauss–Markov states and accepted with them (the innovation variance then holds their σ²).
 */
static void test_gm_refused(void **state)
{
    test_drive *f = *state;
    char path[256], msg[512];
    write_scene(f, FUSED "gnss: {preset: rtk}\n", path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    traj_nav_input nav;
    load_or_fail(path, &sc, &tr, &nav);
    size_t lat = 0, n_fix = 0;
    ins_gnss_fix *fix = noise_free_fixes(&sc, tr, 24000, &lat, &n_fix);
    const ins_ekf_gnss g = {.fix = fix,
                            .n_fix = n_fix,
                            .latency_samples = lat,
                            .pos_sigma_m = {0.01, 0.01, 0.02},
                            .vel_sigma_mps = {0.02, 0.02, 0.03},
                            .gm_sigma_m = {0.5, 0.5, 0.5},
                            .gm_tau_s = 100.0};
    ins_ekf_gnss b = g;
    b.gm_sigma_m[1] = -1.0;
    assert_int_equal(run_first(&sc, tr, &nav, 2000, b, msg, sizeof msg), INS_ERR_INPUT);
    assert_non_null(strstr(msg, "Gauss-Markov 1-sigma of axis 1 = -1"));
    b = g;
    b.gm_tau_s = 0.0;
    assert_int_equal(run_first(&sc, tr, &nav, 2000, b, msg, sizeof msg), INS_ERR_INPUT);
    assert_non_null(strstr(msg, "gm_tau_s = 0"));
    b = g;
    memset(b.pos_sigma_m, 0, sizeof b.pos_sigma_m);
    assert_int_equal(run_first(&sc, tr, &nav, 2000, b, msg, sizeof msg), INS_OK);
    memset(b.gm_sigma_m, 0, sizeof b.gm_sigma_m);
    assert_int_equal(run_first(&sc, tr, &nav, 2000, b, msg, sizeof msg), INS_ERR_INPUT);
    assert_non_null(strstr(msg, "1-sigma of axis 0 not positive"));
    free(fix);
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/* The 1σ of channel ch at the last sample of a run of the scene file path (iters iterations). */
static double last_sigma(const char *path, long iters, int gnss_rel, size_t ch)
{
    mc_scene sc;
    traj *tr = NULL;
    ins_err e;
    load_or_fail(path, &sc, &tr, NULL);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = iters, .seed = 1, .threads = 2};
    mc_result res;
    if (mc_run_resumable(&cfg, NULL, &res, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    size_t n = 0, nc = 0;
    mc_acc_shape(res.acc, &n, &nc);
    const double s = mc_acc_sigma(res.acc, n - 1, gnss_rel ? nc - MC_GNSS_N_EXTRA + ch : ch);
    mc_result_free(&res);
    traj_free(tr);
    return s;
}

/*
 * A data sheet's turn-on offsets (0.5 °/s, 20 mg, the consumer part) on the seed's MEMS:
 * with no pre-period the free-inertial stop from the outage is off by metres (measured 17 m
 * 1σ cross at 10 s, 200 iterations: the offsets integrate unseen); after the SPP-aided drive,
 * whose filter estimates them, the free-inertial stop's cross-track error since the outage is
 * above 0 and below 5 % of that (measured 0.27 m, 1.6 %; N = 20 gives σ̂ within ±16 % at 1 SE).
 */
static void test_turn_on_far_below(void **state)
{
    test_drive *f = *state;
    char path[256];
    static const char *const ton = "imu:\n  gyro: {arw_mdps_rthz: 5, bis_dph: 5, turn_on_bias_dps: "
                                   "0.5}\n  accel: {vrw_ug_rthz: 200, bis_ug: 50, turn_on_bias_mg: "
                                   "20}\n";
    char body[512];
    snprintf(body, sizeof body, "%snoise: {pre_period_s: 0}\noutage_s: 120\n", ton);
    write_scene_imu(f, body, path, sizeof path);
    const double free_cross = last_sigma(path, 50, 0, MC_CHAN_CROSS);
    snprintf(body, sizeof body, "%s" FUSED "gnss: {preset: spp, stop: free_inertial}\n", ton);
    write_scene_imu(f, body, path, sizeof path);
    const double fused_cross = last_sigma(path, 20, 1, MC_GNSS_X_REL + 1);
    print_message("turn-on offsets: 1 sigma cross at the end of the stop %.3f m free inertial "
                  "without pre-period, %.3f m since the outage after the SPP drive\n",
                  free_cross, fused_cross);
    assert_true(free_cross > 5.0);
    assert_true(fused_cross > 0.01 && fused_cross < 0.05 * free_cross);
}

/* One refused scene: INS_ERR_INPUT, no trajectory, the message holding want (a "%s" in it is
 * the scene's path). */
static void expect_refused(const test_drive *f, const char *body, const char *want)
{
    char path[256], msg[512];
    write_scene(f, body, path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    ins_err e;
    assert_int_equal(mc_load_inputs(path, NULL, &sc, &tr, NULL, &e), INS_ERR_INPUT);
    assert_null(tr);
    snprintf(msg, sizeof msg, want, path);
    if (strstr(e.msg, msg) == NULL) {
        fail_msg("expected \"%s\" in\n%s", msg, e.msg);
    }
}

/* Bad input names file and line: a rate that does not divide the IMU rate (judged by the
 * loader at the rate's line), an unknown preset, a σ or τ of 0, an unknown stop, a
 * standstill pre-period, gnss: without the mode, the mode without outage_s. */
static void test_refused(void **state)
{
    test_drive *f = *state;
    expect_refused(
        f, FUSED "gnss:\n  preset: spp\n  rate_hz: 3\n",
        "%s:9: gnss: rate_hz 3 does not divide the IMU rate 200 Hz (expected a fix every "
        "whole number of IMU samples, e.g. 2 Hz)");
    expect_refused(f, FUSED "gnss: {preset: ppp}\n", "%s:7: gnss.preset:");
    expect_refused(f, FUSED "gnss:\n  gm_tau_s: 0\n", "%s:8: gnss.gm_tau_s: 0 is out of range");
    expect_refused(f, FUSED "gnss:\n  pos_sigma_h_m: -1\n",
                   "%s:8: gnss.pos_sigma_h_m: -1 is out of range");
    expect_refused(f, FUSED "gnss: {stop: coast}\n", "%s:7: gnss.stop:");
    expect_refused(
        f, FUSED "gnss: {preset: rtk}\nnoise: {pre_period_s: 180}\n",
        "%s:8: noise.pre_period_s: 180 s: navigation mode ekf_gnss estimates the biases");
    expect_refused(f, "gnss: {preset: rtk}\n", "%s:5: gnss: applies to navigation mode ekf_gnss");
    expect_refused(f, "navigation: {mode: ekf_gnss}\ngnss: {preset: rtk}\n",
                   "%s:5: navigation mode ekf_gnss needs a gnss: section and outage_s > 0");
}

TEST_MAIN_WITH(setup, test_drive_teardown, cmocka_unit_test(test_zero_noise_truth),
               cmocka_unit_test(test_stop_from_handover), cmocka_unit_test(test_stop_dead_reckoned),
               cmocka_unit_test(test_stop_dead_reckoned_refused),
               cmocka_unit_test(test_nees_white_receiver), cmocka_unit_test(test_nees_presets),
               cmocka_unit_test(test_gm_refused), cmocka_unit_test(test_turn_on_far_below),
               cmocka_unit_test(test_refused))
