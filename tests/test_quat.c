/*
 * test_quat.c - the quaternion (rotation-vector) mechanism, the Euler
 * hand-over and the mechanism table (ins_strapdown_quat.h).
 *
 * Expected values come from constructions independent of the code under
 * test: elementary rotations, a fixed-axis spin whose attitude and velocity
 * are closed forms, and analytic trajectories (a coning motion and the smooth
 * manoeuvre of test_analytic.h) whose IMU samples are computed from
 * closed-form derivatives with the textbook body-rate relation.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ins_strapdown.h"
#include "ins_strapdown_quat.h"
#include "ins_units.h"
#include "test_util.h"

#define G 9.81

#include "test_analytic.h"
#define EPS 2.220446049250313e-16

/* ---- kernels ---- */

/* q from Euler angles gives the DCM of ins_dcm_from_euler (checked itself
 * against elementary rotations in test_strapdown.c); 8 ulp of 1. Euler angles
 * from the DCM give the angles back within 1e-14 rad away from ±90°. */
static void test_quat_kernels(void **state)
{
    (void)state;
    static const double att[][3] = {
        {0.3, -0.2, 1.1}, {-1.2, 0.9, -2.8}, {2.9, -1.3, 0.4}, {1.5, 1.4, -1.5}, {0.0, 0.0, 0.0}};
    for (size_t i = 0; i < sizeof att / sizeof att[0]; ++i) {
        double q[4], cq[3][3], ce[3][3], back[3];
        ins_quat_from_euler(att[i], q);
        ins_dcm_from_quat(q, cq);
        ins_dcm_from_euler(att[i], ce);
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                assert_close(cq[r][c], ce[r][c], 8 * EPS);
            }
        }
        ins_euler_from_dcm(ce, back);
        for (int k = 0; k < 3; ++k) {
            assert_close(back[k], att[i][k], 1e-14);
        }
        assert_close(ins_attitude_error_rad(ce, cq), 0.0, 1e-15);
    }
}

/* A rotation vector of angle t about a unit axis u is the quaternion
 * [cos(t/2), sin(t/2)·u]; both branches (series below 1e-2 rad, trig above)
 * within 2 ulp; the attitude-error angle of two rotations about one axis is
 * the difference of their angles (1e-15 rad, atan2 form). */
static void test_rotvec(void **state)
{
    (void)state;
    const double u[3] = {0.48, -0.6, 0.64}; /* unit: 0.2304 + 0.36 + 0.4096 = 1 */
    const double angles[] = {1e-9, 3e-3, 0.00999999, 0.0100001, 0.7, 3.0};
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; ++i) {
        const double t = angles[i];
        const double phi[3] = {t * u[0], t * u[1], t * u[2]};
        double q[4];
        ins_quat_from_rotvec(phi, q);
        assert_close(q[0], cos(t / 2), 2 * EPS);
        for (int k = 0; k < 3; ++k) {
            assert_close(q[k + 1], sin(t / 2) * u[k], 2 * EPS);
        }
    }
    const double pa[3] = {0.1 * u[0], 0.1 * u[1], 0.1 * u[2]};
    const double pb[3] = {0.1000004 * u[0], 0.1000004 * u[1], 0.1000004 * u[2]};
    double qa[4], qb[4], ca[3][3], cb[3][3];
    ins_quat_from_rotvec(pa, qa);
    ins_quat_from_rotvec(pb, qb);
    ins_dcm_from_quat(qa, ca);
    ins_dcm_from_quat(qb, cb);
    assert_close(ins_attitude_error_rad(ca, cb), 4e-7, 1e-15);
}

/* ---- a fixed-axis spin: exact answers ---- */

/* 1000 °/s about body x for 1 s at 200 Hz, gravity off, constant specific
 * force in body axes f_b = [a_x, a_y, a_z]: the inputs are constant, so the
 * linear interpolation is exact and the motion is a closed form. With
 * φ = Ω·t, R_x(φ)·f_b = [a_x, a_y cos φ − a_z sin φ, a_y sin φ + a_z cos φ],
 *   v = [a_x t, (a_y sin φ + a_z (cos φ − 1))/Ω, (a_y (1 − cos φ) + a_z sin φ)/Ω],
 *   p = [a_x t²/2, (a_y (1 − cos φ)/Ω + a_z (sin φ/Ω − t))/Ω,
 *        (a_y (t − sin φ/Ω) + a_z (1 − cos φ)/Ω)/Ω].
 * Quaternion mechanism: the rotation about a fixed axis is exact (φ(τ) ∥ ω),
 * so roll agrees to rounding (200 steps × a few ulp of 17 rad: 1e-11 rad);
 * velocity and position carry only the 3-point Gauss–Legendre error of
 * ∫R f over one step, ~(Ωh)⁶/2e6 relative per step (bounds 1e-9 m/s, 1e-9 m).
 * Euler mechanism (pitch 0: roll rate = p exactly): RK4 with exact inputs,
 * Simpson-like error T·h⁴·Ω⁴·|a|/2880 ≈ 2e-8·|a| (bound 1e-6 m/s, m). */
static void test_fixed_axis_spin(void **state)
{
    (void)state;
    enum { N = 201 };
    const double omega = 1000.0 * INS_RAD_PER_DEG, dt = 0.005, t = (N - 1) * dt;
    const double ax = 1.5, ay = -2.0, az = 4.0;
    static double gyro[3 * N], fsp[3 * N];
    for (size_t k = 0; k < N; ++k) {
        gyro[3 * k] = omega;
        fsp[3 * k] = ax;
        fsp[3 * k + 1] = ay;
        fsp[3 * k + 2] = az;
    }
    const double phi = omega * t, sp = sin(phi), cp = cos(phi);
    const double v[3] = {ax * t, (ay * sp + az * (cp - 1)) / omega,
                         (ay * (1 - cp) + az * sp) / omega};
    const double p[3] = {ax * t * t / 2, (ay * (1 - cp) / omega + az * (sp / omega - t)) / omega,
                         (ay * (t - sp / omega) + az * (1 - cp) / omega) / omega};
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, dt, 0.0);
    const ins_nav_state x0 = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    const ins_mechanism_type *mechs[2] = {&ins_mech_quaternion, &ins_mech_euler};
    const double tol[2] = {1e-9, 1e-6};
    for (int m = 0; m < 2; ++m) {
        ins_nav_state last;
        ins_err e;
        assert_int_equal(mechs[m]->run(&cfg, &x0, N, gyro, fsp, NULL, NULL, &last, NULL, &e),
                         INS_OK);
        print_message("spin %s: roll %.17g (expected %.17g), dv %.3g m/s, dp %.3g m\n",
                      mechs[m]->name, last.att_rad[0], phi, fabs(last.v_n_mps[1] - v[1]),
                      fabs(last.p_n_m[2] - p[2]));
        assert_close(last.att_rad[0], phi, 1e-11); /* unwrapped roll */
        assert_close(last.att_rad[1], 0.0, 1e-11);
        assert_close(last.att_rad[2], 0.0, 1e-11);
        for (int i = 0; i < 3; ++i) {
            assert_close(last.v_n_mps[i], v[i], tol[m]);
            assert_close(last.p_n_m[i], p[i], tol[m]);
        }
    }
}

/* ---- analytic trajectories ---- */

/* Coning: a spin Ω = 10 rad/s about body x with the x axis pitched 0.3 rad
 * and precessing about the vertical at 0.8 rad/s: the body rates q, r
 * oscillate at Ω (a cone swept by ω in the body). The vehicle moves on a
 * smooth curve p = [15t + sin(0.4t), 2 sin(0.6t), −0.3 sin(t)]. */
static void coning(double t, double att[3], double er[3], double p[3], double v[3], double a[3])
{
    att[0] = 10.0 * t;
    att[1] = 0.3;
    att[2] = 0.8 * t;
    er[0] = 10.0;
    er[1] = 0.0;
    er[2] = 0.8;
    p[0] = 15 * t + sin(0.4 * t);
    p[1] = 2 * sin(0.6 * t);
    p[2] = -0.3 * sin(t);
    v[0] = 15 + 0.4 * cos(0.4 * t);
    v[1] = 1.2 * cos(0.6 * t);
    v[2] = -0.3 * cos(t);
    a[0] = -0.16 * sin(0.4 * t);
    a[1] = -0.72 * sin(0.6 * t);
    a[2] = 0.3 * sin(t);
}

/* Final errors of one mechanism on an analytic trajectory. */
typedef struct final_err {
    double pos_m, vel_mps, att_rad;
    ins_nav_state last;
} final_err;

static final_err run_analytic(const ins_mechanism_type *mech, analytic_fn f, double dt,
                              double t_end)
{
    double *gyro, *fsp, er[3], ta[3], att[3], p[3], v[3];
    const size_t n = make_analytic_imu(f, dt, t_end, &gyro, &fsp);
    ins_nav_state x0;
    f(0.0, x0.att_rad, er, x0.p_n_m, x0.v_n_mps, ta);
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, dt, G);
    ins_err e;
    final_err r;
    assert_int_equal(mech->run(&cfg, &x0, n, gyro, fsp, NULL, NULL, &r.last, NULL, &e), INS_OK);
    f((double)(n - 1) * dt, att, er, p, v, ta);
    double ct[3][3], ce[3][3];
    ins_dcm_from_euler(att, ct);
    ins_dcm_from_euler(r.last.att_rad, ce);
    r.pos_m = r.vel_mps = 0.0;
    for (int i = 0; i < 3; ++i) {
        r.pos_m = fmax(r.pos_m, fabs(r.last.p_n_m[i] - p[i]));
        r.vel_mps = fmax(r.vel_mps, fabs(r.last.v_n_mps[i] - v[i]));
    }
    r.att_rad = ins_attitude_error_rad(ct, ce);
    free(gyro);
    free(fsp);
    return r;
}

/* Observed order log2(e(dt)/e(dt/2)) of both mechanisms on the coning
 * trajectory, three halvings from 20 ms (Ω·dt = 0.2 rad) over 10 s. Both
 * schemes are second order in the sample interval (linear input
 * interpolation), so each observed order must lie in [1.8, 2.3] (a
 * first-order slip, e.g. a missing coning term, would give ≈ 1). */
static void test_order_coning(void **state)
{
    (void)state;
    const ins_mechanism_type *mechs[2] = {&ins_mech_euler, &ins_mech_quaternion};
    for (int m = 0; m < 2; ++m) {
        final_err r[4];
        for (int i = 0; i < 4; ++i) {
            r[i] = run_analytic(mechs[m], coning, 0.02 / pow(2.0, i), 10.0);
        }
        for (int i = 0; i + 1 < 4; ++i) {
            const double op = log2(r[i].pos_m / r[i + 1].pos_m);
            const double ov = log2(r[i].vel_mps / r[i + 1].vel_mps);
            const double oa = log2(r[i].att_rad / r[i + 1].att_rad);
            print_message("%-10s dt %.4g s: errors %.3e m %.3e m/s %.3e rad, orders %.3f %.3f "
                          "%.3f\n",
                          mechs[m]->name, 0.02 / pow(2.0, i), r[i].pos_m, r[i].vel_mps,
                          r[i].att_rad, op, ov, oa);
            assert_true(op > 1.8 && op < 2.3);
            assert_true(ov > 1.8 && ov < 2.3);
            assert_true(oa > 1.8 && oa < 2.3);
        }
    }
}

/* Euler against quaternion away from the singularity: on both analytic
 * trajectories at 200 Hz over 20 s, the two mechanisms' final states differ
 * by no more than the sum of their own errors against the analytic truth
 * (triangle inequality, a consistency check) and by less than 1 mm,
 * 1 mm/s and 1 µrad (physical bound: the seed's error budget is resolved to
 * mm, so the choice of mechanism must not show at that level). */
static void test_euler_vs_quaternion(void **state)
{
    (void)state;
    const analytic_fn fs[2] = {coning, manoeuvre};
    for (int t = 0; t < 2; ++t) {
        const final_err re = run_analytic(&ins_mech_euler, fs[t], 0.005, 20.0);
        const final_err rq = run_analytic(&ins_mech_quaternion, fs[t], 0.005, 20.0);
        double dp = 0, dv = 0, ce[3][3], cq[3][3];
        for (int i = 0; i < 3; ++i) {
            dp = fmax(dp, fabs(re.last.p_n_m[i] - rq.last.p_n_m[i]));
            dv = fmax(dv, fabs(re.last.v_n_mps[i] - rq.last.v_n_mps[i]));
        }
        ins_dcm_from_euler(re.last.att_rad, ce);
        ins_dcm_from_euler(rq.last.att_rad, cq);
        const double da = ins_attitude_error_rad(ce, cq);
        print_message("trajectory %d: euler-quaternion %.3e m %.3e m/s %.3e rad\n", t, dp, dv, da);
        assert_true(dp <= re.pos_m + rq.pos_m + 1e-12);
        assert_true(da <= re.att_rad + rq.att_rad + 1e-15);
        assert_true(dp < 1e-3);
        assert_true(dv < 1e-3);
        assert_true(da < 1e-6);
    }
}

/* ---- long runs ---- */

/* One hour at 100 Hz (360 000 steps) of a slow tumble (rates on all axes,
 * pitch staying within ±0.45 rad): the quaternion stays normalised within
 * 4 ulp at every step (renormalised each step; the check is that nothing
 * else rescales it), and the Euler and quaternion attitudes stay bounded and
 * together: they differ at the end by less than 1e-6 rad (both second-order
 * schemes at Ω·dt ≈ 3e-3 rad; rounding over 3.6e5 steps is ≈ 1e-11 rad). */
static void test_long_run_attitude(void **state)
{
    (void)state;
    const double dt = 0.01;
    const size_t n = 360001;
    double *gyro = malloc(3 * n * sizeof(double)), *fsp = calloc(3 * n, sizeof(double));
    assert_non_null(gyro);
    assert_non_null(fsp);
    for (size_t k = 0; k < n; ++k) {
        const double t = (double)k * dt;
        const double att[3] = {0.0, 0.45 * sin(0.01 * t), 0.0};
        const double er[3] = {0.3 + 0.1 * sin(0.2 * t), 0.0045 * cos(0.01 * t), 0.05};
        body_rates(att, er, gyro + 3 * k);
    }
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, dt, 0.0);
    ins_quat_state xq = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0, 0}};
    double max_dev = 0.0;
    for (size_t k = 0; k + 1 < n; ++k) {
        assert_int_equal(ins_strapdown_quat_step(&cfg, &xq, gyro + 3 * k, fsp + 3 * k,
                                                 gyro + 3 * k + 3, fsp + 3 * k + 3),
                         INS_OK);
        const double *q = xq.q_bn;
        max_dev = fmax(max_dev, fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1));
    }
    ins_nav_state x0 = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, le;
    assert_int_equal(ins_strapdown_euler_run(&cfg, &x0, n, gyro, fsp, NULL, &le, NULL, NULL, NULL),
                     INS_OK);
    double ce[3][3], cq[3][3];
    ins_dcm_from_euler(le.att_rad, ce);
    ins_dcm_from_quat(xq.q_bn, cq);
    const double da = ins_attitude_error_rad(ce, cq);
    print_message("1 h: max ||q|^2 - 1| = %.3g, euler roll %.6g rad, euler-quaternion %.3g rad\n",
                  max_dev, le.att_rad[0], da);
    assert_true(max_dev <= 4 * EPS);
    for (int i = 0; i < 3; ++i) {
        assert_true(isfinite(le.att_rad[i]));
    }
    assert_true(fabs(le.att_rad[1]) < 0.46);
    assert_true(da < 1e-6);
    free(gyro);
    free(fsp);
}

/* At rest for one hour at 100 Hz with gravity, level: the quaternion
 * mechanism stays at rest within the rounding of 3.6e5 velocity sums
 * (each |δv| ≤ a few ulp of g·h ≈ 1e-17 m/s: bounds 1e-9 m/s and 1e-5 m). */
static void test_long_rest(void **state)
{
    (void)state;
    const size_t n = 360001;
    double *gyro = calloc(3 * n, sizeof(double)), *fsp = calloc(3 * n, sizeof(double));
    assert_non_null(gyro);
    assert_non_null(fsp);
    for (size_t k = 0; k < n; ++k) {
        fsp[3 * k + 2] = -G;
    }
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, 0.01, G);
    const ins_nav_state x0 = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0.7}};
    ins_nav_state last;
    assert_int_equal(ins_strapdown_quat_run(&cfg, &x0, n, gyro, fsp, NULL, &last, NULL, NULL, NULL),
                     INS_OK);
    print_message("1 h at rest: v_d %.3g m/s, p_d %.3g m\n", last.v_n_mps[2], last.p_n_m[2]);
    for (int i = 0; i < 3; ++i) {
        assert_close(last.v_n_mps[i], 0.0, 1e-9);
        assert_close(last.p_n_m[i], 0.0, 1e-5);
    }
    assert_close(last.att_rad[2], 0.7, 1e-15);
    free(gyro);
    free(fsp);
}

/* ---- the singularity ---- */

/* Pitching up at 1 rad/s from rest, gravity off: ω_b = [0, 1, 0], f_b = 0. */
static void make_pitch_up(size_t n, double *gyro, double *fsp)
{
    memset(gyro, 0, 3 * n * sizeof(double));
    memset(fsp, 0, 3 * n * sizeof(double));
    for (size_t k = 0; k < n; ++k) {
        gyro[3 * k + 1] = 1.0;
    }
}

/* Step recorder for the hand-over test: checks every sample comes once, in order. */
typedef struct seq_ctx {
    size_t next;
    int in_order;
    ins_nav_state last;
} seq_ctx;

static void seq_step(void *vctx, size_t k, const ins_nav_state *x)
{
    seq_ctx *c = vctx;
    c->in_order &= k == c->next;
    c->next = k + 1;
    c->last = *x;
}

/* Pitching up from 80° at 1 rad/s for 0.2 s to 91.46° (through 90°). The
 * Euler mechanism stops (the message names the time and pitch; the bound
 * |cos θ| < 1e-3 is reached at θ = 89.943°, t ≈ 0.1735 s); with the hand-over
 * it carries on as the quaternion mechanism, reports the sample, time and
 * pitch of the hand-over, calls on_step once per sample in order, and ends
 * at the true attitude Ry(91.46°) within 1e-9 rad (the pitch rate is constant
 * about a fixed axis: both mechanisms are exact up to rounding there;
 * the Euler part before the hand-over is exact too, since θ̇ = q). */
static void test_handover(void **state)
{
    (void)state;
    enum { N = 20001 };
    const double dt = 1e-5;
    static double gyro[3 * N], fsp[3 * N];
    make_pitch_up(N, gyro, fsp);
    const ins_nav_state x0 = {{0, 0, 0}, {0, 0, 0}, {0, 80 * INS_RAD_PER_DEG, 0}};
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, dt, 0.0);
    cfg.t0_s = 100.0;
    ins_err e = {{0}};
    ins_mech_info info;
    ins_nav_state last;
    assert_int_equal(ins_mech_euler.run(&cfg, &x0, N, gyro, fsp, NULL, NULL, &last, &info, &e),
                     INS_ERR_NUMERIC);
    assert_non_null(strstr(e.msg, "singular at t = 100.17"));
    assert_int_equal(info.handed_over, 0);

    seq_ctx sq = {.next = 0, .in_order = 1};
    assert_int_equal(
        ins_mech_euler_handover.run(&cfg, &x0, N, gyro, fsp, seq_step, &sq, &last, &info, &e),
        INS_OK);
    print_message("handed over at k = %zu, t = %.9g s, pitch %.6f deg\n", info.handover_k,
                  info.handover_t_s, info.handover_pitch_rad / INS_RAD_PER_DEG);
    assert_int_equal(info.handed_over, 1);
    assert_true(sq.in_order);
    assert_int_equal(sq.next, N);
    assert_memory_equal(&sq.last, &last, sizeof last);
    /* the bound: θ + one step reaches acos(1e-3); k = floor(...) within 1 sample */
    const double k_bound = (acos(1e-3) - 80 * INS_RAD_PER_DEG) / dt;
    assert_true(fabs((double)info.handover_k - k_bound) <= 1.0);
    /* time from the sample index, no accumulated t += dt: exact */
    assert_true(info.handover_t_s == 100.0 + (double)info.handover_k * dt);
    assert_true(info.handover_pitch_rad < 0.5 * INS_PI);
    double ct[3][3], ce[3][3];
    const double truth[3] = {0.0, 80 * INS_RAD_PER_DEG + (N - 1) * dt, 0.0};
    ins_dcm_from_euler(truth, ct);
    ins_dcm_from_euler(last.att_rad, ce);
    assert_close(ins_attitude_error_rad(ct, ce), 0.0, 1e-9);
    /* ZYX form of a pitch beyond 90°: π − θ, roll and yaw ±180° */
    assert_close(last.att_rad[1], INS_PI - truth[1], 1e-9);
    assert_close(fabs(remainder(last.att_rad[0], 2 * INS_PI)), INS_PI, 1e-9);

    /* A start inside the bound is handed over at sample 0. */
    const ins_nav_state x1 = {{0, 0, 0}, {0, 0, 0}, {0, 89.99 * INS_RAD_PER_DEG, 0}};
    assert_int_equal(
        ins_mech_euler_handover.run(&cfg, &x1, N, gyro, fsp, NULL, NULL, &last, &info, &e), INS_OK);
    assert_int_equal(info.handed_over, 1);
    assert_int_equal(info.handover_k, 0);
}

/* Stepping over the singular band: from 89.5° at 1 rad/s and h = 10 ms
 * (0.57° per step) the RK4 stages land at 89.79° and 90.07°, both outside
 * |cos θ| < 1e-3 (±0.057°). The Euler mechanism must still refuse (the pitch
 * crossed 90° between two evaluations) rather than integrate through the
 * singularity; the hand-over then follows the true attitude Ry(89.5° + t)
 * (a fixed-axis rate: exact to rounding, 1e-12 rad). */
static void test_singular_band_not_stepped_over(void **state)
{
    (void)state;
    enum { N = 101 };
    static double gyro[3 * N], fsp[3 * N];
    make_pitch_up(N, gyro, fsp);
    const ins_nav_state x0 = {{0, 0, 0}, {0, 0, 0}, {0, 89.5 * INS_RAD_PER_DEG, 0}};
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, 0.01, 0.0);
    ins_err e = {{0}};
    ins_mech_info info;
    ins_nav_state last;
    assert_int_equal(ins_mech_euler.run(&cfg, &x0, N, gyro, fsp, NULL, NULL, &last, &info, &e),
                     INS_ERR_NUMERIC);
    print_message("%s\n", e.msg);
    assert_non_null(strstr(e.msg, "singular at t = 0 s"));
    assert_int_equal(
        ins_mech_euler_handover.run(&cfg, &x0, N, gyro, fsp, NULL, NULL, &last, &info, &e), INS_OK);
    assert_int_equal(info.handover_k, 0);
    const double truth[3] = {0.0, 89.5 * INS_RAD_PER_DEG + 1.0, 0.0};
    double ct[3][3], ce[3][3];
    ins_dcm_from_euler(truth, ct);
    ins_dcm_from_euler(last.att_rad, ce);
    assert_close(ins_attitude_error_rad(ct, ce), 0.0, 1e-12);
}

/* A NaN input is not a singularity: the hand-over mechanism reports the
 * Euler mechanism's non-finite failure and does not hand over. */
static void test_handover_not_for_nan(void **state)
{
    (void)state;
    enum { N = 101 };
    static double gyro[3 * N], fsp[3 * N];
    gyro[3 * 50] = NAN;
    const ins_nav_state x0 = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, 0.01, 0.0);
    ins_err e = {{0}};
    ins_mech_info info;
    assert_int_equal(
        ins_mech_euler_handover.run(&cfg, &x0, N, gyro, fsp, NULL, NULL, NULL, &info, &e),
        INS_ERR_NUMERIC);
    print_message("%s\n", e.msg);
    assert_int_equal(info.handed_over, 0);
    /* the Euler mechanism's own report: a non-finite state, not a singularity */
    assert_non_null(strstr(e.msg, "non-finite at t = 0.5"));
    assert_int_equal(ins_mech_quaternion.run(&cfg, &x0, N, gyro, fsp, NULL, NULL, NULL, &info, &e),
                     INS_ERR_NUMERIC);
    assert_non_null(strstr(e.msg, "non-finite at t = 0.5"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quat_kernels),
        cmocka_unit_test(test_rotvec),
        cmocka_unit_test(test_fixed_axis_spin),
        cmocka_unit_test(test_order_coning),
        cmocka_unit_test(test_euler_vs_quaternion),
        cmocka_unit_test(test_long_run_attitude),
        cmocka_unit_test(test_long_rest),
        cmocka_unit_test(test_handover),
        cmocka_unit_test(test_singular_band_not_stepped_over),
        cmocka_unit_test(test_handover_not_for_nan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
