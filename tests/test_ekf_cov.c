/*
 * test_ekf_cov.c - the covariance analysis of the closed-loop EKF (ins_ekf_cov.h,
 * mc_predict_ekf.h).
 *
 * Expected values and why:
 * - the tangent model against the filter itself: a run on perturbed inputs minus the noise-free
 *   run is the forward response to first order (the residual shrinks as the perturbation
 *   squared);
 * - the adjoint is the transpose of the forward pass (the same scalar from both);
 * - without an update the closed loop is the open mechanism: the weights give
 *   ins_linear_state_cov's and ins_linear_initial_cov's covariance (an independent algorithm);
 * - a straight constant-velocity drive with accelerometer white noise and a speed measurement is
 *   a scalar filter on the along-track velocity: the textbook steady state (the algebraic
 *   Riccati equation) for the filter's own P, and the scalar loop's variance with the truth's
 *   noise for the analysis;
 * - the Monte Carlo of each term (the per-source budget, fixed seed) against the exact 1σ within
 *   3 standard errors of σ̂, 1/√(2N); the control variate's 1σ against the plain one likewise.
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
#include "ins_linear.h"
#include "ins_odo.h"
#include "ins_units.h"
#include "mc_ekf.h"
#include "mc_mode.h"
#include "mc_predict.h"
#include "mc_run.h"
#include "mc_stats.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_nav.h"

#include "test_ekf_tangent.h"
#include "test_main.h"
#include "test_mc_fixture.h"
#include "test_tier.h"

/* An ekf scene with white noise and bias instability on every axis, radius error and speed
 * noise (no slip, no ticks, no initial error). */
static mc_scene noisy_scene(long iterations)
{
    mc_scene s = ekf_bis_scene_named("ekf covariance test", iterations, 11);
    for (int a = 0; a < 3; ++a) {
        s.imu.value[INS_SENSOR_GYRO][INS_KIND_WHITE][a] = 0.005 * INS_PI / 180.0; /* rad/√s */
        s.imu.value[INS_SENSOR_ACCEL][INS_KIND_WHITE][a] = 200.0 * INS_MPS2_PER_UG;
    }
    return s;
}

/* tick_m > 0: the filter carries the tick rounding of a speed counted in ticks of tick_m
 * (ins_ekf.h, INS_EKF_TICK); updates 0: no wheel-speed or NHC update */
static void fixture_make_ticks(test_ekf_case *f, int updates, double tick_m)
{
    const mc_scene sc = noisy_scene(10);
    test_ekf_case_make(ekf_short_stop(), &sc, f);
    f->t.use_speed = updates;
    f->t.use_nhc = updates;
    f->t.tick_m = tick_m;
}

static void fixture_make(test_ekf_case *f, int updates)
{
    fixture_make_ticks(f, updates, 0.0);
}

/* The model against the filter of tick_m (0: none): first order, the residual falls as eps²
 * (test_ekf_tangent_first_order); the response is decimetres, and at a tenth of eps the
 * residual is also under 0.3 % of it. */
static void tangent_against_filter(double tick_m)
{
    test_ekf_case f;
    fixture_make_ticks(&f, 1, tick_m);
    const test_ekf_residuals r = test_ekf_tangent_first_order(&f, "tangent");
    assert_true(r.r2 < 3e-3 * r.s2);
    test_ekf_case_free(&f);
}

static void test_tangent_against_filter(void **state)
{
    (void)state;
    tangent_against_filter(0.0);
}

/* The same with the tick rounding a state (a 2 cm tick, 96 per revolution of a 0.31 m wheel):
 * its estimate and its replacement at every speed update in the model (a model that leaves ρ out
 * has a residual of 8 % of the response at eps, falling only as eps: it fails) */
static void test_tangent_against_filter_ticks(void **state)
{
    (void)state;
    tangent_against_filter(2.0 * INS_PI * 0.31 / 96.0);
}

/* The adjoint's weights give the forward pass's output at mid-way (filter of tick_m, 0: none). */
static void adjoint_is_transpose(double tick_m)
{
    test_ekf_case f;
    fixture_make_ticks(&f, 1, tick_m);
    const size_t k_out = f.tr->n / 2;
    test_ekf_adjoint_is_transpose(&f, &k_out, 1);
    test_ekf_case_free(&f);
}

static void test_adjoint_is_transpose(void **state)
{
    (void)state;
    adjoint_is_transpose(0.0);
}

static void test_adjoint_is_transpose_ticks(void **state)
{
    (void)state;
    adjoint_is_transpose(2.0 * INS_PI * 0.31 / 96.0);
}

/* The fixture with the braking slip predicted (ins_ekf_tuning.slip_model: the shipped brush tyre,
 * its model odo kept by the caller) and the noise-free speed slipping as that tyre does, at the
 * trajectory's deceleration (central differences of its speed). */
static void fixture_make_slip(test_ekf_case *f, ins_odo_model *odo)
{
    const mc_scene sc = noisy_scene(10);
    *odo = sc.odo;
    ins_odo_model tyre;
    ins_odo_model_default(&tyre);
    odo->slip_stiffness = tyre.slip_stiffness; /* the shipped tyre's: 1.7 % at 3.75 m/s² */
    test_ekf_case_make(ekf_short_stop(), &sc, f);
    f->t.slip_model = odo;
    f->t.slip_g_mps2 = f->nav.g_mps2;
    const size_t n = f->tr->n;
    for (size_t k = 0; k < n; ++k) {
        const size_t k0 = k > 0 ? k - 1 : 0, k1 = k + 1 < n ? k + 1 : n - 1;
        const double *v0 = f->tr->v_n_mps + 3 * k0, *v1 = f->tr->v_n_mps + 3 * k1;
        const double ax = (hypot(v1[0], v1[1]) - hypot(v0[0], v0[1])) / ((k1 - k0) * f->tr->dt_s);
        f->speed[k] *= 1.0 + ins_odo_rear_slip(odo, ax, f->nav.g_mps2, NULL);
    }
}

/* The model against the filter that predicts the braking slip from its own acceleration: the
 * prediction reads the update sample's accelerometer, so the model carries that input error
 * through the speed row's accelerometer-bias entries (a model without it has a residual that
 * falls only as eps: it fails); first order as tangent_against_filter. */
static void test_tangent_against_filter_slip(void **state)
{
    (void)state;
    test_ekf_case f;
    ins_odo_model odo;
    fixture_make_slip(&f, &odo);
    const test_ekf_residuals r = test_ekf_tangent_first_order(&f, "tangent, slip");
    assert_true(r.r2 < 3e-3 * r.s2);
    test_ekf_case_free(&f);
}

static void test_adjoint_is_transpose_slip(void **state)
{
    (void)state;
    test_ekf_case f;
    ins_odo_model odo;
    fixture_make_slip(&f, &odo);
    const size_t k_out = f.tr->n / 2;
    test_ekf_adjoint_is_transpose(&f, &k_out, 1);
    test_ekf_case_free(&f);
}

/* Position covariance at k_out from the adjoint weights of a term of statistics cov on u. */
static void closed_loop_pos_cov(const ins_ekf_tangent *m, size_t k_out, unsigned u,
                                const ins_lin_noise_cov *cov, double v[3][3])
{
    double *w[3];
    for (int i = 0; i < 3; ++i) {
        double sel[16] = {0};
        sel[i] = 1.0;
        w[i] = malloc(6 * (k_out + 1) * sizeof(double));
        assert_non_null(w[i]);
        ins_ekf_tangent_adjoint(m, k_out, sel, w[i], NULL, NULL);
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            v[i][j] = ins_ekf_cov_bilinear(cov, w[i] + u, w[j] + u, 6, k_out + 1);
        }
    }
    for (int i = 0; i < 3; ++i) {
        free(w[i]);
    }
}

/* |a − b| <= tol·(scale of the 3×3 block), entry by entry. */
static void assert_block_close(const double v[3][3], const double *p81, double tol)
{
    double scale = 0.0;
    for (int i = 0; i < 3; ++i) {
        scale = fmax(scale, fabs(p81[9 * i + i]));
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (!(fabs(v[i][j] - p81[9 * i + j]) <= tol * scale)) {
                fail_msg("[%d][%d]: closed loop %.12g, open mechanism %.12g", i, j, v[i][j],
                         p81[9 * i + j]);
            }
        }
    }
}

/* No update: the closed loop is the mechanism; white, 1/f and initial errors as ins_linear. */
static void test_no_update_is_free_inertial(void **state)
{
    (void)state;
    test_ekf_case f;
    fixture_make(&f, 0);
    const size_t n = f.tr->n;
    ins_err e;
    ins_ekf_tangent *m = ins_ekf_tangent_new(&f.t, &f.cfg, &f.nav.x0, n, f.tr->gyro_radps,
                                             f.nav.f_b_mps2, f.speed, NULL, &e);
    ins_linear *lin = ins_linear_new(&f.cfg, &f.nav.x0, n, f.tr->gyro_radps, f.nav.f_b_mps2, &e);
    assert_non_null(m);
    assert_non_null(lin);
    ins_noise_cfg nc;
    assert_int_equal(ins_noise_cfg_init(&nc, 1.0 / f.tr->dt_s, 20.0, 1.0, n, &e), INS_OK);
    ins_lin_noise_cov white = {0}, pink = {0};
    assert_int_equal(ins_lin_cov_white(&nc, 1e-4, &white, &e), INS_OK);
    assert_int_equal(ins_lin_cov_pink(&nc, 1e-4, &pink, &e), INS_OK);
    double *p = malloc(81 * n * sizeof *p), v[3][3];
    assert_non_null(p);
    const unsigned cols[2] = {INS_LIN_GYRO_Z, INS_LIN_ACCEL_Y};
    const ins_lin_noise_cov *covs[2] = {&white, &pink};
    for (int c = 0; c < 2; ++c) {
        for (int s = 0; s < 2; ++s) {
            assert_int_equal(ins_linear_state_cov(lin, cols[c], covs[s], p, &e), INS_OK);
            closed_loop_pos_cov(m, n - 1, cols[c], covs[s], v);
            /* the factorised algorithm agrees with the adjoint to 1e-9 (ins/LINEAR.md) */
            assert_block_close(v, p + 81 * (n - 1), 1e-7);
        }
    }
    double p0[81] = {0}, wx[3][9];
    for (int i = 0; i < 9; ++i) {
        p0[9 * i + i] = i < 3 ? 1.0 : i < 6 ? 0.01 : 1e-6;
    }
    assert_int_equal(ins_linear_initial_cov(lin, p0, p, &e), INS_OK);
    for (int i = 0; i < 3; ++i) {
        double sel[16] = {0};
        sel[i] = 1.0;
        ins_ekf_tangent_adjoint(m, n - 1, sel, NULL, NULL, wx[i]);
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            v[i][j] = 0.0;
            for (int a = 0; a < 9; ++a) {
                v[i][j] += wx[i][a] * p0[9 * a + a] * wx[j][a];
            }
        }
    }
    assert_block_close(v, p + 81 * (n - 1), 1e-9);
    free(p);
    ins_lin_cov_free(&white);
    ins_lin_cov_free(&pink);
    ins_linear_free(lin);
    ins_ekf_tangent_free(m);
    test_ekf_case_free(&f);
}

/*
 * A straight drive north at 20 m/s, level, 100 Hz, speed update every M = 10 samples with
 * noise σ_r, accelerometer x white noise of density q; every other state's P0 tiny and no other
 * process noise, no NHC: a scalar filter on v_N. Per update interval the filter's process noise
 * is Q = M·q²·dt; its steady prior P⁻ = (Q + √(Q² + 4QR))/2, K = P⁻/(P⁻ + R), P⁺ = (1 − K)P⁻.
 * The truth's increment over an interval, dt·Σ (δf_k + δf_{k+1})/2, has variance
 * q²·dt·(M − 1/2) and a covariance q²·dt/4 with the next one (the shared end sample), so the
 * loop e⁺ = a(e⁺ + W) − K v (a = 1 − K) settles at V = [a²(σ_W² + 2a·c) + K²R]/(1 − a²).
 */
static void test_scalar_steady_state(void **state)
{
    (void)state;
    const size_t n = 6001, m_upd = 10;
    const double dt = 0.01, v0 = 20.0, q = 0.01, sr = 0.05, g = 9.80665;
    double *gyro = calloc(3 * n, sizeof(double)), *fsp = calloc(3 * n, sizeof(double));
    double *speed = malloc(n * sizeof(double)), *wu = malloc(6 * n * sizeof(double));
    double *wz = malloc(n * sizeof(double));
    assert_true(gyro && fsp && speed && wu && wz);
    for (size_t k = 0; k < n; ++k) {
        fsp[3 * k + 2] = -g;
        speed[k] = k % m_upd == 0 ? v0 : NAN;
    }
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, dt, g);
    ins_nav_state x0 = {.v_n_mps = {v0, 0.0, 0.0}};
    ins_ekf_tuning t;
    ins_ekf_tuning_init(&t);
    t.accel_vrw_mps_rts[0] = q;
    t.speed_sigma_mps = sr;
    t.use_nhc = 0;
    t.update_stride = m_upd;
    for (int i = 0; i < INS_EKF_NX; ++i) {
        t.p0_sigma[i] = 1e-9;
    }
    t.p0_sigma[INS_EKF_VEL] = 0.1;
    double p_end = NAN;
    ins_ekf_out out = {.p_diag = malloc(16 * n * sizeof(double))};
    assert_non_null(out.p_diag);
    ins_err e;
    assert_int_equal(ins_ekf_run(&t, &cfg, &x0, n, gyro, fsp, speed, &out, &e), INS_OK);
    p_end = out.p_diag[16 * (n - 1) + INS_EKF_VEL];
    ins_ekf_tangent *m = ins_ekf_tangent_new(&t, &cfg, &x0, n, gyro, fsp, speed, NULL, &e);
    assert_non_null(m);
    double sel[16] = {0}, wx[9];
    sel[INS_EKF_VEL] = 1.0;
    ins_ekf_tangent_adjoint(m, n - 1, sel, wu, wz, wx);
    ins_noise_cfg nc;
    assert_int_equal(ins_noise_cfg_init(&nc, 1.0 / dt, 61.0, 0.0, n, &e), INS_OK);
    ins_lin_noise_cov white = {0};
    assert_int_equal(ins_lin_cov_white(&nc, q, &white, &e), INS_OK);
    double var = ins_ekf_cov_bilinear(&white, wu + INS_LIN_ACCEL_X, wu + INS_LIN_ACCEL_X, 6, n);
    for (size_t j = 0; j < n; ++j) {
        var += wz[j] * wz[j] * sr * sr;
    }
    var += wx[3] * wx[3] * 0.01; /* the initial velocity error, decayed by 1e-50 */
    const double Q = (double)m_upd * q * q * dt, R = sr * sr;
    const double pm = 0.5 * (Q + sqrt(Q * Q + 4.0 * Q * R)), K = pm / (pm + R), a = 1.0 - K;
    const double sw2 = q * q * dt * ((double)m_upd - 0.5), c = q * q * dt / 4.0;
    const double v_true = (a * a * (sw2 + 2.0 * a * c) + K * K * R) / (1.0 - a * a);
    fprintf(stderr, "# scalar: P+ %.9g (filter %.9g), truth V %.9g (analysis %.9g)\n",
            (1.0 - K) * pm, p_end, v_true, var);
    /* 60 s is hundreds of the loop's time constants (1/K updates): steady to rounding; the
       tiny P0 of the other states couples at 1e-9 relative */
    assert_true(fabs(p_end - (1.0 - K) * pm) <= 1e-6 * p_end);
    assert_true(fabs(var - v_true) <= 1e-6 * v_true);
    ins_lin_cov_free(&white);
    ins_ekf_tangent_free(m);
    free(out.p_diag), free(gyro), free(fsp), free(speed), free(wu), free(wz);
}

/* Every row of the per-source budget (its Monte Carlo, the filter tuned for all) against the
 * exact 1σ of the covariance analysis, within 3 SE where the term matters; mode ekf has no
 * receiver rows. */
static void test_budget_rows_against_exact(void **state)
{
    (void)state;
    const long iters = test_tier_iterations(400, 100);
    traj *tr = ekf_short_stop();
    const mc_scene sc = noisy_scene(iters);
    size_t receiver = 0;
    test_ekf_budget_rows_against_exact(&sc, tr, iters, &receiver);
    assert_int_equal(receiver, 0);
    traj_free(tr);
}

/*
 * The ekf's control variate (mc_ekf_cv_run: the tangent run forward on each iteration's errors)
 * on the short stop at mid-way and the end (report steps, the covariance analysis made there,
 * mc_predict_run_at), 200 iterations (seed 11): the residual e − l is second order (σ under 2 %
 * of the error's, along and cross), the control-variate 1σ agrees with the plain sample 1σ
 * within 3 standard errors 1/√(2N), and its 95 % interval is under a fifth of the plain one's.
 */
static void test_control_variate(void **state)
{
    (void)state;
    const long iters = test_tier_iterations(200, 60);
    traj *tr = ekf_short_stop();
    const mc_scene sc = noisy_scene(iters);
    const size_t steps[2] = {tr->n / 2, tr->n - 1};
    check_control_variate(&sc, tr, steps, 2, 2e-2, 0.2);
    traj_free(tr);
}

TEST_MAIN(cmocka_unit_test(test_tangent_against_filter),
          cmocka_unit_test(test_tangent_against_filter_ticks),
          cmocka_unit_test(test_adjoint_is_transpose),
          cmocka_unit_test(test_adjoint_is_transpose_ticks),
          cmocka_unit_test(test_tangent_against_filter_slip),
          cmocka_unit_test(test_adjoint_is_transpose_slip),
          cmocka_unit_test(test_no_update_is_free_inertial),
          cmocka_unit_test(test_scalar_steady_state),
          cmocka_unit_test(test_budget_rows_against_exact), cmocka_unit_test(test_control_variate))
