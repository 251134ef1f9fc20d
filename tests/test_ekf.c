/*
 * test_ekf.c - the error-state EKF (ins_ekf.h).
 *
 * The motion: a car whose rear-axle point has no lateral or vertical
 * velocity (the NHC hold exactly in continuous time), braking from 25 m/s
 * to 5 m/s over 20 s while weaving (yaw rate 0.15·sin(2πt/8) rad/s), level,
 * gravity on. Its IMU signals are written down in closed form; the truth is
 * the project's mechanism run of the clean signals (what every error of
 * strapsim is measured against), the true wheel speed the rear-axle forward
 * speed of that run.
 *
 * Expected values: the truth itself (zero noise); the χ² distribution of
 * the NEES summed over N independent iterations (N·NEES̄ ~ χ²(N·d) for a
 * consistent filter, Bar-Shalom, Li & Kirubarajan 2001 §5.4); the sample
 * variance against the filter's P (its standard error √(2/(N−1)));
 * central differences of ins_dcm_from_euler; ins_linear_step of a model.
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

#include "ins_ekf.h"
#include "ins_odo.h"
#include "ins_linear.h"
#include "ins_noise.h"
#include "ins_noise_terms.h"
#include "ins_rng.h"
#include "ins_strapdown.h"
#include "ins_units.h"
#include "test_main.h"
#include "test_tier.h"
#include "test_util.h"

#define G 9.81
#define FS_HZ 100.0
#define DUR_S 20.0
#define N_SAMPLES 2001
#define LEVER_X_M (-1.2) /* IMU → rear axle, forward (m) */
#define LEVER_Z_M 0.4    /* and down (m) */
#define MC_N 200         /* Monte-Carlo iterations */
#define SEED 20261217u
#define STREAM_TEST 0x7e4f0000u /* the test's own streams, far above ins_rng_stream_id's */

/* noise of the synthetic sensors (SI) */
#define ARW_RAD_RTS 8.7e-5 /* 5 mdps/√Hz, the seed's gyro */
#define VRW_MPS_RTS 2.0e-3 /* 200 µg/√Hz, the seed's accelerometer */
#define BG_SIGMA_RADPS 2e-4
#define BA_SIGMA_MPS2 0.03
#define SF_SIGMA 0.01
#define SPEED_SIGMA_MPS 0.05
#define NHC_SIGMA_MPS 0.01

typedef struct scenario {
    double gyro[3 * N_SAMPLES], fsp[3 * N_SAMPLES];
    ins_nav_state truth[N_SAMPLES];
    double v_fwd_mps[N_SAMPLES]; /* true rear-axle forward speed */
    ins_strapdown_cfg cfg;
} scenario;

/*
 * The IMU of the weaving stop: v_b = [u, w, 0] with w = −r·l_x (the rear
 * axle does not slip sideways), a_b = v̇_b + ω × v_b, f_b = a_b − g_b.
 */
static void make_scenario(scenario *sc)
{
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        const double t = (double)k / FS_HZ;
        const double u = 15.0 + 10.0 * cos(INS_PI * t / DUR_S);
        const double du = -10.0 * INS_PI / DUR_S * sin(INS_PI * t / DUR_S);
        const double r = 0.15 * sin(2.0 * INS_PI * t / 8.0);
        const double dr = 0.15 * 2.0 * INS_PI / 8.0 * cos(2.0 * INS_PI * t / 8.0);
        const double w = -r * LEVER_X_M;
        sc->gyro[3 * k] = 0.0;
        sc->gyro[3 * k + 1] = 0.0;
        sc->gyro[3 * k + 2] = r;
        sc->fsp[3 * k] = du - r * w;
        sc->fsp[3 * k + 1] = -dr * LEVER_X_M + r * u;
        sc->fsp[3 * k + 2] = -G;
    }
    ins_strapdown_cfg_init(&sc->cfg, 1.0 / FS_HZ, G);
    ins_nav_state x0 = {{0, 0, 0}, {25.0, -0.0, 0}, {0, 0, 0.3}};
    x0.v_n_mps[0] = 25.0 * cos(0.3);
    x0.v_n_mps[1] = 25.0 * sin(0.3);
    ins_err err;
    assert_int_equal(ins_strapdown_euler_run(&sc->cfg, &x0, N_SAMPLES, sc->gyro, sc->fsp, sc->truth,
                                             NULL, NULL, NULL, &err),
                     INS_OK);
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        double c[3][3];
        ins_dcm_from_euler(sc->truth[k].att_rad, c);
        const double *v = sc->truth[k].v_n_mps;
        /* forward: (C_n^b v)_x + (ω × l)_x, (ω × l)_x = ω_y l_z − ω_z l_y = 0 here */
        sc->v_fwd_mps[k] = c[0][0] * v[0] + c[1][0] * v[1] + c[2][0] * v[2];
    }
}

static void tuning_for_test(ins_ekf_tuning *t)
{
    ins_ekf_tuning_init(t);
    for (int i = 0; i < 3; ++i) {
        t->gyro_arw_rad_rts[i] = ARW_RAD_RTS;
        t->accel_vrw_mps_rts[i] = VRW_MPS_RTS;
        t->p0_sigma[INS_EKF_POS + i] = 0.5;
        t->p0_sigma[INS_EKF_VEL + i] = 0.2;
        t->p0_sigma[INS_EKF_ATT + i] = 3e-3;
        t->p0_sigma[INS_EKF_BG + i] = BG_SIGMA_RADPS;
        t->p0_sigma[INS_EKF_BA + i] = BA_SIGMA_MPS2;
    }
    t->p0_sigma[INS_EKF_SF] = SF_SIGMA;
    t->speed_sigma_mps = SPEED_SIGMA_MPS;
    t->nhc_sigma_mps = NHC_SIGMA_MPS;
    t->lever_rear_axle_b_m[0] = LEVER_X_M;
    t->lever_rear_axle_b_m[2] = LEVER_Z_M;
}

/*
 * Zero noise: clean IMU, true wheel speed, exact initial state. The filter
 * propagates with the same mechanism step as the truth run, so its only
 * innovations are the NHC residual ε of the discrete truth run (the
 * mechanism's RK4 error in the lateral axle velocity; asserted < 1e-5 m/s,
 * 4.6e-6 measured). The filter reads ε as a lateral velocity it explains by
 * a yaw error of about ε/v (v ≥ 5 m/s here): bounded by 5e-6 rad with a
 * margin of 2.5; that yaw over the 300 m path bounds the position (1.5e-3
 * m), over 25 m/s the velocity (1.25e-4 m/s), and the velocity error over
 * 5 m/s the scale factor (2.5e-5). A filter that drifts, or gains that
 * amplify, exceeds these by orders.
 */
static void zero_noise_frame(const scenario *sc, int frame);

static void test_zero_noise(void **state)
{
    (void)state;
    scenario *sc = malloc(sizeof *sc);
    assert_non_null(sc);
    make_scenario(sc);
    double max_nhc = 0.0;
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        double c[3][3];
        ins_dcm_from_euler(sc->truth[k].att_rad, c);
        const double *v = sc->truth[k].v_n_mps;
        const double vy =
            c[0][1] * v[0] + c[1][1] * v[1] + c[2][1] * v[2] + sc->gyro[3 * k + 2] * LEVER_X_M;
        max_nhc = fmax(max_nhc, fabs(vy));
    }
    assert_true(max_nhc < 1e-5);
    for (int frame = INS_EKF_FRAME_BODY; frame <= INS_EKF_FRAME_HEADING; ++frame) {
        zero_noise_frame(sc, frame);
    }
    free(sc);
}

/* one frame of test_zero_noise: the level motion has the body frame = the heading frame */
static void zero_noise_frame(const scenario *sc, int frame)
{
    ins_ekf_tuning t;
    tuning_for_test(&t);
    t.frame = frame;
    ins_nav_state *est = malloc(N_SAMPLES * sizeof *est);
    double *aux = malloc(7 * N_SAMPLES * sizeof *aux);
    assert_non_null(est);
    assert_non_null(aux);
    const ins_ekf_out out = {.x_est = est, .aux_est = aux};
    ins_err err;
    assert_int_equal(ins_ekf_run(&t, &sc->cfg, &sc->truth[0], N_SAMPLES, sc->gyro, sc->fsp,
                                 sc->v_fwd_mps, &out, &err),
                     INS_OK);
    double dev[4] = {0};
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        for (int i = 0; i < 3; ++i) {
            dev[0] = fmax(dev[0], fabs(est[k].p_n_m[i] - sc->truth[k].p_n_m[i]));
            dev[1] = fmax(dev[1], fabs(est[k].v_n_mps[i] - sc->truth[k].v_n_mps[i]));
            dev[2] = fmax(dev[2], fabs(est[k].att_rad[i] - sc->truth[k].att_rad[i]));
        }
        dev[3] = fmax(dev[3], fabs(aux[7 * k + 6]));
    }
    print_message(
        "zero noise, frame %d: max |dp| %.3g m, |dv| %.3g m/s, |datt| %.3g rad, |s| %.3g\n", frame,
        dev[0], dev[1], dev[2], dev[3]);
    assert_true(dev[0] < 1.5e-3);
    assert_true(dev[1] < 1.25e-4);
    assert_true(dev[2] < 5e-6);
    assert_true(dev[3] < 2.5e-5);
    free(aux);
    free(est);
}

/* ---- the Monte Carlo ---- */

typedef struct mc_acc {
    const scenario *sc;
    double bg[3], ba[3], sf; /* this iteration's true sensor errors */
    /* at the checkpoints: sums over iterations */
    double nees_pos[2], nees_nav[2], nees_all[2], nees_sf[2];
    double err_sq_ne[2][2], p_ne[2][2];
    double sf_err_sq, p_sf_end, p_sf_0;
} mc_acc;

static const size_t check_k[2] = {1000, 2000}; /* t = 10 s, 20 s */

static void on_sample(void *ctx, size_t k, const ins_ekf_sample *s)
{
    mc_acc *a = ctx;
    int c = (k == check_k[0]) ? 0 : (k == check_k[1]) ? 1 : -1;
    if (k == 0) {
        a->p_sf_0 = s->p[INS_EKF_NX * INS_EKF_SF + INS_EKF_SF];
    }
    if (c < 0) {
        return;
    }
    const ins_nav_state *tr = &a->sc->truth[k];
    double e[INS_EKF_NX];
    for (int i = 0; i < 3; ++i) {
        e[INS_EKF_POS + i] = s->x.p_n_m[i] - tr->p_n_m[i];
        e[INS_EKF_VEL + i] = s->x.v_n_mps[i] - tr->v_n_mps[i];
        e[INS_EKF_ATT + i] = s->x.att_rad[i] - tr->att_rad[i];
        e[INS_EKF_BG + i] = s->bg_radps[i] - a->bg[i];
        e[INS_EKF_BA + i] = s->ba_mps2[i] - a->ba[i];
    }
    e[INS_EKF_SF] = s->sf - a->sf;
    unsigned idx[INS_EKF_NX];
    for (unsigned i = 0; i < INS_EKF_NX; ++i) {
        idx[i] = i;
    }
    a->nees_pos[c] += ins_ekf_nees(s->p, INS_EKF_NX, idx, 3, e);
    a->nees_nav[c] += ins_ekf_nees(s->p, INS_EKF_NX, idx, 9, e);
    a->nees_all[c] += ins_ekf_nees(s->p, INS_EKF_NX, idx, INS_EKF_NX, e);
    const unsigned isf = INS_EKF_SF;
    a->nees_sf[c] += ins_ekf_nees(s->p, INS_EKF_NX, &isf, 1, e + INS_EKF_SF);
    for (int i = 0; i < 2; ++i) {
        a->err_sq_ne[c][i] += e[i] * e[i];
        a->p_ne[c][i] += s->p[INS_EKF_NX * i + i];
    }
    if (c == 1) {
        a->sf_err_sq += e[INS_EKF_SF] * e[INS_EKF_SF];
        a->p_sf_end += s->p[INS_EKF_NX * INS_EKF_SF + INS_EKF_SF];
    }
}

/* One iteration: noisy IMU (the project's generators), noisy scaled wheel speed, initial error. */
static void run_iteration(const scenario *sc, const ins_ekf_tuning *t, ins_noise_gen *gen,
                          uint64_t it, mc_acc *acc, double *gyro, double *fsp, double *speed)
{
    double col[N_SAMPLES], nhc[2 * N_SAMPLES];
    memcpy(gyro, sc->gyro, sizeof sc->gyro);
    memcpy(fsp, sc->fsp, sizeof sc->fsp);
    ins_rng rng;
    for (unsigned ax = 0; ax < 3; ++ax) {
        for (int sens = 0; sens < 2; ++sens) {
            double *dst = sens == 0 ? gyro : fsp;
            const ins_sensor sid = sens == 0 ? INS_SENSOR_GYRO : INS_SENSOR_ACCEL;
            memset(col, 0, sizeof col);
            ins_rng_init(&rng, SEED, it, ins_rng_stream_id(sid, ax, INS_SOURCE_WHITE));
            ins_noise_add_white(gen, &rng, sens == 0 ? ARW_RAD_RTS : VRW_MPS_RTS, col);
            double bias[N_SAMPLES] = {0};
            ins_rng_init(&rng, SEED, it, ins_rng_stream_id(sid, ax, INS_SOURCE_TURN_ON));
            ins_noise_add_turn_on(gen, &rng, sens == 0 ? BG_SIGMA_RADPS : BA_SIGMA_MPS2, bias);
            (sens == 0 ? acc->bg : acc->ba)[ax] = bias[0];
            for (size_t k = 0; k < N_SAMPLES; ++k) {
                dst[3 * k + ax] += col[k] + bias[k];
            }
        }
    }
    ins_rng_init(&rng, SEED, it, STREAM_TEST);
    acc->sf = SF_SIGMA * ins_rng_gauss(&rng);
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        speed[k] = (1.0 + acc->sf) * sc->v_fwd_mps[k] + SPEED_SIGMA_MPS * ins_rng_gauss(&rng);
    }
    ins_nav_state x0 = sc->truth[0];
    for (int i = 0; i < 3; ++i) { /* initial error drawn from P0 (diagonal) */
        x0.p_n_m[i] += t->p0_sigma[INS_EKF_POS + i] * ins_rng_gauss(&rng);
        x0.v_n_mps[i] += t->p0_sigma[INS_EKF_VEL + i] * ins_rng_gauss(&rng);
        x0.att_rad[i] += t->p0_sigma[INS_EKF_ATT + i] * ins_rng_gauss(&rng);
    }
    for (size_t k = 0; k < 2 * N_SAMPLES; ++k) { /* the NHC noise the filter assumes */
        nhc[k] = NHC_SIGMA_MPS * ins_rng_gauss(&rng);
    }
    const ins_ekf_out out = {.on_sample = on_sample, .ctx = acc};
    ins_err err;
    assert_int_equal(
        ins_ekf_run_nhc(t, &sc->cfg, &x0, N_SAMPLES, gyro, fsp, speed, nhc, &out, &err), INS_OK);
}

/*
 * The tick rounding as a state (ins_ekf.h, INS_EKF_TICK): a straight level drive north at a
 * constant speed v_i = 10 m/s + 0.5 m/s·z_i (per iteration, so that the windows' fractions of a
 * tick, and so their roundings, are spread over the iterations), the seed's accelerometer white
 * noise (VRW 200 µg/√Hz, the filter's own), a clean gyro, and the rear wheel's distance counted
 * in ticks of 2π·0.31 m/96 from a random phase of the tone wheel (uniform over a tick, as
 * ins_odo.h); the speed at the update j (10 Hz) is the count difference over the window
 * (j − 5, j + 5] over T = 0.1 s, as mode ekf gives it. Nothing else errs. The count holds the
 * distance from the first window's start within the two roundings at its ends, each tick/√12, so
 * the along error stays about tick/√6 = 8.3 mm whatever t (a white rounding per update instead,
 * tick²/(6T²), makes the filter's position a random walk, √2 from 10 s to 20 s).
 */
#define TICK_M (2.0 * INS_PI * 0.31 / 96.0)
#define TICK_STRIDE 10
#define TICK_FLOOR_MPS 1e-4 /* the white speed noise the filter is told (the truth has none) */

typedef struct tick_acc {
    double v_mps;       /* this iteration's true speed */
    double p_along[2];  /* the filter's along variance at check_k (summed over iterations) */
    double e2_along[2]; /* the squared along error at check_k (summed) */
    long n;             /* iterations */
} tick_acc;

static void tick_on_sample(void *ctx, size_t k, const ins_ekf_sample *s)
{
    tick_acc *a = ctx;
    const int c = (k == check_k[0]) ? 0 : (k == check_k[1]) ? 1 : -1;
    if (c >= 0) {
        const double e = s->x.p_n_m[0] - a->v_mps * (double)k / FS_HZ; /* north = along */
        a->p_along[c] += s->p[0];
        a->e2_along[c] += e * e;
    }
}

/* The tick count's speed at the update samples (NaN elsewhere) of a drive at v from phase φ. */
static void tick_speeds(double v_mps, double phase, double *speed)
{
    const size_t h = TICK_STRIDE / 2;
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        speed[k] = NAN;
        if (k % TICK_STRIDE == 0 && k >= h && k + h < N_SAMPLES) {
            const double c0 = floor(phase + v_mps * (double)(k - h) / FS_HZ / TICK_M);
            const double c1 = floor(phase + v_mps * (double)(k + h) / FS_HZ / TICK_M);
            speed[k] = (c1 - c0) * TICK_M / ((double)TICK_STRIDE / FS_HZ);
        }
    }
}

/* n iterations of the filter of tick_m (0: the rounding as white noise in its speed σ). */
static void tick_monte_carlo(double tick_m, long n, tick_acc *a)
{
    ins_ekf_tuning t;
    ins_ekf_tuning_init(&t);
    for (int i = 0; i < 3; ++i) {
        t.accel_vrw_mps_rts[i] = VRW_MPS_RTS;
        t.p0_sigma[INS_EKF_POS + i] = 1e-3;
        t.p0_sigma[INS_EKF_VEL + i] = 1e-3;
        t.p0_sigma[INS_EKF_ATT + i] = 1e-5;
        t.p0_sigma[INS_EKF_BG + i] = 1e-9;
        t.p0_sigma[INS_EKF_BA + i] = 1e-9;
    }
    t.p0_sigma[INS_EKF_SF] = 1e-9;
    t.update_stride = TICK_STRIDE;
    t.tick_m = tick_m;
    const double win_s = (double)TICK_STRIDE / FS_HZ;
    t.speed_sigma_mps = sqrt(TICK_FLOOR_MPS * TICK_FLOOR_MPS +
                             (tick_m > 0.0 ? 0.0 : TICK_M * TICK_M / (6.0 * win_s * win_s)));
    t.nhc_sigma_mps = NHC_SIGMA_MPS;
    double *fsp = malloc(3 * N_SAMPLES * sizeof *fsp), *gyro = calloc(3 * N_SAMPLES, sizeof *gyro);
    double *speed = malloc(N_SAMPLES * sizeof *speed);
    assert_true(fsp && gyro && speed);
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, 1.0 / FS_HZ, G);
    memset(a, 0, sizeof *a);
    a->n = n;
    for (uint64_t it = 0; it < (uint64_t)n; ++it) {
        ins_rng rng;
        ins_rng_init(&rng, SEED, it, STREAM_TEST + 1);
        a->v_mps = 10.0 + 0.5 * ins_rng_gauss(&rng);
        const double u = 0.5 * erfc(-ins_rng_gauss(&rng) / sqrt(2.0));
        tick_speeds(a->v_mps, u < 1.0 ? u : 0.0, speed);
        const double q = VRW_MPS_RTS * sqrt(FS_HZ); /* per-sample 1σ, the filter's q²·fs */
        for (size_t k = 0; k < N_SAMPLES; ++k) {
            fsp[3 * k] = q * ins_rng_gauss(&rng);
            fsp[3 * k + 1] = q * ins_rng_gauss(&rng);
            fsp[3 * k + 2] = -G + q * ins_rng_gauss(&rng);
        }
        ins_nav_state x0 = {{0, 0, 0}, {a->v_mps, 0, 0}, {0, 0, 0}};
        for (int i = 0; i < 3; ++i) { /* initial error drawn from P0 */
            x0.p_n_m[i] += t.p0_sigma[INS_EKF_POS + i] * ins_rng_gauss(&rng);
            x0.v_n_mps[i] += t.p0_sigma[INS_EKF_VEL + i] * ins_rng_gauss(&rng);
        }
        const ins_ekf_out out = {.on_sample = tick_on_sample, .ctx = a};
        ins_err err;
        assert_int_equal(ins_ekf_run(&t, &cfg, &x0, N_SAMPLES, gyro, fsp, speed, &out, &err),
                         INS_OK);
    }
    free(fsp), free(gyro), free(speed);
}

/*
 * Expected: with the rounding a state, the filter's along 1σ at 10 s and 20 s below the count's
 * own tick/√6 (the inertial information joins many windows' counts, so it is smaller: 2.9 and
 * 3.0 mm measured) and within 10 % of each other (a random walk grows by √2 = 1.41); the Monte
 * Carlo's along σ̂ over 800 iterations (200 in the quick tier) within 3 standard errors of the
 * filter's (σ̂'s relative SE 1/√(2N), 2.5 %: a filter 10 % off fails). The white model, run the
 * same way, grows by more than 1.3 from 10 s to 20 s (2.2 measured): the check tells them apart.
 */
static void test_tick_rounding_state(void **state)
{
    (void)state;
    tick_acc a;
    tick_monte_carlo(TICK_M, test_tier_iterations(800, 200), &a);
    const double ref = TICK_M / sqrt(6.0), se = 1.0 / sqrt(2.0 * (double)a.n);
    double ekf[2], mc[2];
    for (int c = 0; c < 2; ++c) {
        ekf[c] = sqrt(a.p_along[c] / (double)a.n);
        mc[c] = sqrt(a.e2_along[c] / (double)a.n);
        print_message("tick state, t = %zu s: along 1 sigma filter %.5f m, Monte Carlo %.5f m "
                      "(tick/sqrt(6) %.4f m)\n",
                      check_k[c] / (size_t)FS_HZ, ekf[c], mc[c], ref);
        assert_true(ekf[c] < ref);
        assert_true(fabs(mc[c] / ekf[c] - 1.0) < 3.0 * se);
    }
    assert_true(fabs(ekf[1] / ekf[0] - 1.0) < 0.1);
    tick_monte_carlo(0.0, 20, &a); /* the filter's P: the same in every iteration */
    const double w10 = sqrt(a.p_along[0] / (double)a.n), w20 = sqrt(a.p_along[1] / (double)a.n);
    print_message("white rounding: along 1 sigma filter %.4f m at 10 s, %.4f m at 20 s\n", w10,
                  w20);
    assert_true(w20 / w10 > 1.3);
}

/* two-sided 99.9 % band of χ²(dof)/N, the mean NEES of N iterations */
static void assert_nees_band(double sum, unsigned d, const char *what)
{
    const double dof = (double)MC_N * d;
    const double lo = gsl_cdf_chisq_Pinv(0.0005, dof), hi = gsl_cdf_chisq_Pinv(0.9995, dof);
    print_message("NEES %-22s mean %.3f (d = %u; 99.9 %% band %.3f .. %.3f)\n", what, sum / MC_N, d,
                  lo / MC_N, hi / MC_N);
    assert_true(sum > lo);
    assert_true(sum < hi);
}

static void test_monte_carlo(void **state)
{
    (void)state;
    scenario *sc = malloc(sizeof *sc);
    double *gyro = malloc(3 * N_SAMPLES * sizeof *gyro);
    double *fsp = malloc(3 * N_SAMPLES * sizeof *fsp);
    double *speed = malloc(N_SAMPLES * sizeof *speed);
    assert_non_null(sc);
    assert_non_null(gyro);
    assert_non_null(fsp);
    assert_non_null(speed);
    make_scenario(sc);
    ins_ekf_tuning t;
    tuning_for_test(&t);
    ins_noise_cfg ncfg;
    ins_err err;
    assert_int_equal(ins_noise_cfg_init(&ncfg, FS_HZ, DUR_S + 1.0, 0.0, N_SAMPLES, &err), INS_OK);
    ins_noise_gen *gen = ins_noise_gen_new(&ncfg, 0, &err);
    assert_non_null(gen);
    mc_acc acc = {.sc = sc};
    for (uint64_t it = 0; it < MC_N; ++it) {
        run_iteration(sc, &t, gen, it, &acc, gyro, fsp, speed);
    }
    /*
     * Consistency: for a consistent filter the NEES of d states summed over
     * MC_N independent iterations is χ²(MC_N·d); the band holds it with
     * probability 99.9 % each (8 checks: a false alarm below 1 %).
     */
    const char *names[2] = {"10 s", "20 s"};
    for (int c = 0; c < 2; ++c) {
        char w[64];
        snprintf(w, sizeof w, "position %s", names[c]);
        assert_nees_band(acc.nees_pos[c], 3, w);
        snprintf(w, sizeof w, "p, v, att %s", names[c]);
        assert_nees_band(acc.nees_nav[c], 9, w);
        snprintf(w, sizeof w, "all 16 %s", names[c]);
        assert_nees_band(acc.nees_all[c], INS_EKF_NX, w);
        snprintf(w, sizeof w, "scale factor %s", names[c]);
        assert_nees_band(acc.nees_sf[c], 1, w);
    }
    /*
     * P against the spread: the mean squared north/east error over MC_N
     * iterations estimates the mean P with relative standard error
     * √(2/(MC_N−1)) = 10 % (Gaussian errors); 3 standard errors.
     */
    const double se = sqrt(2.0 / (MC_N - 1));
    for (int c = 0; c < 2; ++c) {
        for (int i = 0; i < 2; ++i) {
            const double ratio = acc.err_sq_ne[c][i] / acc.p_ne[c][i];
            print_message("spread/P %s axis %d: %.3f (1 ± %.3f)\n", names[c], i, ratio, 3 * se);
            assert_true(fabs(ratio - 1.0) < 3.0 * se);
        }
    }
    /*
     * Convergence of the scale factor: over 20 s of 100 Hz speed of σ 0.05
     * m/s at 5–25 m/s, the information alone gives σ_s ≈ 0.05/(15·√2000)
     * ≈ 8e-5 (position/velocity coupling makes it larger); asserting P_ss
     * below (0.1·σ_0)² = (1e-3)² and the RMS error below 3× its √P (the
     * MC mean of e² estimates P within 10 %).
     */
    const double p_sf = acc.p_sf_end / MC_N, rms = sqrt(acc.sf_err_sq / MC_N);
    print_message("scale factor: sqrt(P) %.3g -> %.3g, rms error %.3g\n", sqrt(acc.p_sf_0),
                  sqrt(p_sf), rms);
    assert_true(p_sf < 1e-6);
    assert_true(rms < 3.0 * sqrt(p_sf));
    ins_noise_gen_free(gen);
    free(speed);
    free(fsp);
    free(gyro);
    free(sc);
}

/* ---- pieces ---- */

/* NEES known answer: P = diag(4, 9) with e = (2, 3) gives 1 + 1 = 2; a 2×2
 * correlated block [[2, 1], [1, 2]] with e = (1, 1): eᵀP⁻¹e = 2/3 (P⁻¹ =
 * [[2, −1], [−1, 2]]/3). Exact to rounding: 1e-14. */
static void test_nees_known(void **state)
{
    (void)state;
    double p[9] = {4, 0, 0, 0, 9, 0, 0, 0, 1};
    const unsigned idx[2] = {0, 1};
    const double e[2] = {2, 3};
    assert_close(ins_ekf_nees(p, 3, idx, 2, e), 2.0, 1e-14);
    double q[4] = {2, 1, 1, 2};
    const double e1[2] = {1, 1};
    assert_close(ins_ekf_nees(q, 2, idx, 2, e1), 2.0 / 3.0, 1e-14);
    double bad[4] = {1, 2, 2, 1};
    assert_true(isnan(ins_ekf_nees(bad, 2, idx, 2, e1)));
    /* the memo: the same known answers while the block is held, a changed block factored
     * again (diag(4, 9) → diag(1, 1): eᵀe = 13), a non-PD one NaN, then PD again */
    ins_ekf_nees_memo m = {.d = 0};
    assert_close(ins_ekf_nees_memo_eval(&m, p, 3, idx, 2, e), 2.0, 1e-14);
    assert_close(ins_ekf_nees_memo_eval(&m, p, 3, idx, 2, e1), 1.0 / 4.0 + 1.0 / 9.0, 1e-14);
    p[0] = p[4] = 1.0;
    assert_close(ins_ekf_nees_memo_eval(&m, p, 3, idx, 2, e), 13.0, 1e-14);
    assert_true(isnan(ins_ekf_nees_memo_eval(&m, bad, 2, idx, 2, e1)));
    assert_true(isnan(ins_ekf_nees_memo_eval(&m, bad, 2, idx, 2, e)));
    assert_close(ins_ekf_nees_memo_eval(&m, q, 2, idx, 2, e1), 2.0 / 3.0, 1e-14);
}

/* ∂C/∂angle against central differences of ins_dcm_from_euler (ε = 1e-6:
 * truncation ε²/6 ≈ 2e-13, rounding 1e-16/ε = 1e-10; tolerance 1e-9). */
static void test_dcm_partials(void **state)
{
    (void)state;
    const double att[3] = {0.1, -0.2, 2.5};
    double dc[3][3][3];
    ins_linear_dcm_partials(att, dc);
    for (int a = 0; a < 3; ++a) {
        double ap[3], am[3], cp[3][3], cm[3][3];
        memcpy(ap, att, sizeof ap);
        memcpy(am, att, sizeof am);
        ap[a] += 1e-6;
        am[a] -= 1e-6;
        ins_dcm_from_euler(ap, cp);
        ins_dcm_from_euler(am, cm);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                assert_close(dc[a][i][j], (cp[i][j] - cm[i][j]) / 2e-6, 1e-9);
            }
        }
    }
}

/* ins_linear_step_at at a model's nominal state and inputs is that model's step (bitwise). */
static void test_step_at(void **state)
{
    (void)state;
    scenario *sc = malloc(sizeof *sc);
    assert_non_null(sc);
    make_scenario(sc);
    ins_err err;
    ins_linear *lin = ins_linear_new(&sc->cfg, &sc->truth[0], 50, sc->gyro, sc->fsp, &err);
    assert_non_null(lin);
    const size_t k = 37;
    double a[81], b0[54], b1[54], a2[81], b02[54], b12[54], u0[6], u1[6];
    ins_linear_step(lin, k, a, b0, b1);
    memcpy(u0, sc->gyro + 3 * k, 3 * sizeof *u0);
    memcpy(u0 + 3, sc->fsp + 3 * k, 3 * sizeof *u0);
    memcpy(u1, sc->gyro + 3 * (k + 1), 3 * sizeof *u1);
    memcpy(u1 + 3, sc->fsp + 3 * (k + 1), 3 * sizeof *u1);
    ins_linear_step_at(&sc->cfg, &sc->truth[k], u0, u1, a2, b02, b12);
    assert_memory_equal(a, a2, sizeof a);
    assert_memory_equal(b0, b02, sizeof b0);
    assert_memory_equal(b1, b12, sizeof b1);
    ins_linear_free(lin);
    free(sc);
}

/* Bad tuning is refused with a message naming the parameter. */
static void expect_refused(const ins_ekf_tuning *t, const char *name)
{
    ins_err err = {{0}};
    assert_int_equal(ins_ekf_tuning_check(t, &err), INS_ERR_INPUT);
    if (strstr(err.msg, name) == NULL) {
        fail_msg("message \"%s\" does not name %s", err.msg, name);
    }
}

/* counts the on_step calls of a run */
static void count_step(void *ctx, size_t k, const double *phi, const double *b0, const double *b1)
{
    (void)k, (void)phi, (void)b0, (void)b1;
    ++*(size_t *)ctx;
}

/*
 * propagate_stride on a level drive at constant velocity (ω = 0, f = −g, no update) with
 * the accelerometer's white noise q only: the velocity variance is P0 + q²·t exactly at full
 * rate and at one propagation per M = 5 samples alike (the interval's injection g·(q²/T)·gᵀ
 * has g = T for the velocity: q²·T). The tilt and accelerometer-bias σ of 1e-9 add at most
 * (g·t·1e-9)² = 1.4e-14 m²/s² over the 12.03 s against P0 = 0.01 m²/s²; asserted to 1e-9
 * relative (the rounding of 1203 sums is a few 1e-13). Between propagation points P is that
 * of the last one (bit for bit); the last sample (1203, not a multiple of M) is propagated
 * to; an on_step hook (an analysis attached) forces every step: N − 1 calls.
 */
static void test_propagate_stride(void **state)
{
    (void)state;
    enum { N = 1204, M = 5 };
    const double q = 0.02, dt_s = 1.0 / FS_HZ;
    double *gyro = calloc(3 * N, sizeof *gyro), *fsp = calloc(3 * N, sizeof *fsp);
    double *pd[2] = {malloc(INS_EKF_NX * N * sizeof(double)),
                     malloc(INS_EKF_NX * N * sizeof(double))};
    assert_true(gyro != NULL && fsp != NULL && pd[0] != NULL && pd[1] != NULL);
    for (size_t k = 0; k < N; ++k) {
        fsp[3 * k + 2] = -G;
    }
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, dt_s, G);
    const ins_nav_state x0 = {{0, 0, 0}, {20.0, 0, 0}, {0, 0, 0}};
    ins_ekf_tuning t;
    ins_ekf_tuning_init(&t);
    t.use_speed = t.use_nhc = 0;
    for (int i = 0; i < 3; ++i) {
        t.accel_vrw_mps_rts[i] = q;
        t.p0_sigma[INS_EKF_ATT + i] = 1e-9;
        t.p0_sigma[INS_EKF_BG + i] = 1e-9;
        t.p0_sigma[INS_EKF_BA + i] = 1e-9;
    }
    ins_err err;
    for (int r = 0; r < 2; ++r) {
        t.propagate_stride = r == 0 ? 1 : M;
        const ins_ekf_out out = {.p_diag = pd[r]};
        assert_int_equal(ins_ekf_run(&t, &cfg, &x0, N, gyro, fsp, NULL, &out, &err), INS_OK);
    }
    const double p0 = t.p0_sigma[INS_EKF_VEL] * t.p0_sigma[INS_EKF_VEL];
    for (size_t k = 0; k < N; ++k) {
        const size_t k_prop = k + 1 == N ? k : k - k % M; /* the last propagation point */
        for (int i = 0; i < 3; ++i) {
            const int v = INS_EKF_NX * (int)k + INS_EKF_VEL + i;
            const double want_full = p0 + q * q * (double)k * dt_s;
            const double want_sub = p0 + q * q * (double)k_prop * dt_s;
            assert_true(fabs(pd[0][v] - want_full) <= 1e-9 * want_full);
            assert_true(fabs(pd[1][v] - want_sub) <= 1e-9 * want_sub);
        }
        for (int i = 0; i < INS_EKF_NX && k != k_prop; ++i) {
            assert_true(pd[1][INS_EKF_NX * k + i] == pd[1][INS_EKF_NX * k_prop + i]);
        }
    }
    size_t steps = 0;
    const ins_ekf_out hooked = {.on_step = count_step, .ctx = &steps};
    assert_int_equal(ins_ekf_run(&t, &cfg, &x0, N, gyro, fsp, NULL, &hooked, &err), INS_OK);
    assert_int_equal(steps, N - 1);
    free(pd[1]);
    free(pd[0]);
    free(fsp);
    free(gyro);
}

static void test_bad_tuning(void **state)
{
    (void)state;
    ins_ekf_tuning t;
    ins_err err;
    tuning_for_test(&t);
    assert_int_equal(ins_ekf_tuning_check(&t, &err), INS_OK);
    t.gyro_arw_rad_rts[1] = -1e-5;
    expect_refused(&t, "gyro_arw_rad_rts[1]");
    tuning_for_test(&t);
    t.accel_vrw_mps_rts[2] = NAN;
    expect_refused(&t, "accel_vrw_mps_rts[2]");
    tuning_for_test(&t);
    t.speed_sigma_mps = 0.0;
    expect_refused(&t, "speed_sigma_mps");
    tuning_for_test(&t);
    t.nhc_sigma_mps = -0.1;
    expect_refused(&t, "nhc_sigma_mps");
    tuning_for_test(&t);
    t.p0_sigma[INS_EKF_SF] = 0.0;
    expect_refused(&t, "p0_sigma[15]");
    tuning_for_test(&t);
    t.gyro_bias_tau_s = 0.0;
    expect_refused(&t, "gyro_bias_tau_s");
    tuning_for_test(&t);
    t.update_stride = 0;
    expect_refused(&t, "update_stride");
    tuning_for_test(&t);
    t.propagate_stride = 0;
    expect_refused(&t, "propagate_stride");
    tuning_for_test(&t);
    t.lever_rear_axle_b_m[0] = INFINITY;
    expect_refused(&t, "lever_rear_axle_b_m[0]");
    /* the braking slip's model: its gravity and the car its axle loads divide by */
    ins_odo_model tyre;
    ins_odo_model_default(&tyre);
    tuning_for_test(&t);
    t.slip_model = &tyre;
    t.slip_g_mps2 = G;
    assert_int_equal(ins_ekf_tuning_check(&t, &err), INS_OK);
    t.slip_g_mps2 = NAN;
    expect_refused(&t, "slip_g_mps2");
    t.slip_g_mps2 = -1.0;
    expect_refused(&t, "slip_g_mps2");
    t.slip_g_mps2 = G;
    tyre.mass_kg = 0.0;
    expect_refused(&t, "slip_model with mass 0 kg");
    /* a full P0 with the block [[1, 2], [2, 1]] (eigenvalues 3, −1): not PD */
    double p0[INS_EKF_NX * INS_EKF_NX] = {0};
    for (int i = 0; i < INS_EKF_NX; ++i) {
        p0[INS_EKF_NX * i + i] = 1.0;
    }
    p0[1] = 2.0;
    p0[INS_EKF_NX] = 2.0;
    tuning_for_test(&t);
    t.p0_full = p0;
    expect_refused(&t, "p0_full is not positive definite");
    p0[1] = 0.5; /* PD but not symmetric */
    expect_refused(&t, "p0_full is not symmetric");
    p0[INS_EKF_NX] = 0.5;
    assert_int_equal(ins_ekf_tuning_check(&t, &err), INS_OK);
    /* the run refuses too, before touching outputs */
    t.speed_sigma_mps = -1.0;
    double pe[6] = {7, 7, 7, 7, 7, 7};
    const ins_ekf_out out = {.p_est_m = pe};
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, 0.01, G);
    const double zero[6] = {0};
    const ins_nav_state x0 = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    assert_int_equal(ins_ekf_run(&t, &cfg, &x0, 2, zero, zero, NULL, &out, &err), INS_ERR_INPUT);
    assert_true(pe[0] == 7.0 && pe[5] == 7.0);
}

TEST_MAIN(cmocka_unit_test(test_nees_known), cmocka_unit_test(test_dcm_partials),
          cmocka_unit_test(test_step_at), cmocka_unit_test(test_propagate_stride),
          cmocka_unit_test(test_bad_tuning), cmocka_unit_test(test_zero_noise),
          cmocka_unit_test(test_monte_carlo), cmocka_unit_test(test_tick_rounding_state))
