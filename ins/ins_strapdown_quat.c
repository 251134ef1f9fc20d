/*
 * ins_strapdown_quat.c - quaternion (rotation-vector) strap-down mechanism,
 * the Euler-to-quaternion hand-over and the mechanism table (see
 * ins_strapdown_quat.h for the scheme and its equations).
 */
#include "ins_strapdown_quat.h"

#include <math.h>
#include <string.h>

#include "ins_units.h"

/* Below this rotation angle (rad) the trigonometric ratios use their Taylor
 * series; the first omitted term is < 2e-18 there. */
#define QUAT_SERIES_RAD 1e-2

/* 3-point Gauss–Legendre on [0, 1] (Abramowitz & Stegun table 25.4):
 * nodes (1 ∓ √(3/5))/2 and 1/2, weights 5/18, 8/18, 5/18. */
static const double gl3_u[3] = {0.1127016653792583, 0.5, 0.8872983346207417};
static const double gl3_w[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

void ins_quat_mul(const double a[4], const double b[4], double out[4])
{
    const double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    const double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    const double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    const double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    out[0] = w;
    out[1] = x;
    out[2] = y;
    out[3] = z;
}

void ins_quat_from_rotvec(const double phi_rad[3], double q[4])
{
    const double t2 = phi_rad[0] * phi_rad[0] + phi_rad[1] * phi_rad[1] + phi_rad[2] * phi_rad[2];
    const double t = sqrt(t2);
    double c, s; /* cos(t/2), sin(t/2)/t */
    if (t < QUAT_SERIES_RAD) {
        c = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;
        s = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
    } else {
        c = cos(0.5 * t);
        s = sin(0.5 * t) / t;
    }
    q[0] = c;
    q[1] = s * phi_rad[0];
    q[2] = s * phi_rad[1];
    q[3] = s * phi_rad[2];
}

void ins_quat_from_euler(const double att_rad[3], double q[4])
{
    const double qx[4] = {cos(0.5 * att_rad[0]), sin(0.5 * att_rad[0]), 0.0, 0.0};
    const double qy[4] = {cos(0.5 * att_rad[1]), 0.0, sin(0.5 * att_rad[1]), 0.0};
    const double qz[4] = {cos(0.5 * att_rad[2]), 0.0, 0.0, sin(0.5 * att_rad[2])};
    double t[4];
    ins_quat_mul(qy, qx, t);
    ins_quat_mul(qz, t, q);
}

void ins_dcm_from_quat(const double q[4], double c[3][3])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    c[0][0] = 1.0 - 2.0 * (y * y + z * z);
    c[0][1] = 2.0 * (x * y - w * z);
    c[0][2] = 2.0 * (x * z + w * y);
    c[1][0] = 2.0 * (x * y + w * z);
    c[1][1] = 1.0 - 2.0 * (x * x + z * z);
    c[1][2] = 2.0 * (y * z - w * x);
    c[2][0] = 2.0 * (x * z - w * y);
    c[2][1] = 2.0 * (y * z + w * x);
    c[2][2] = 1.0 - 2.0 * (x * x + y * y);
}

void ins_euler_from_dcm(const double c[3][3], double att_rad[3])
{
    att_rad[0] = atan2(c[2][1], c[2][2]);
    att_rad[1] = atan2(-c[2][0], hypot(c[0][0], c[1][0]));
    att_rad[2] = atan2(c[1][0], c[0][0]);
}

double ins_attitude_error_rad(const double ca[3][3], const double cb[3][3])
{
    /* D = C_aᵀ·C_b; trace D = 1 + 2 cos θ, (D − Dᵀ)/2 = sin θ·[u×] */
    double d[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            d[i][j] = ca[0][i] * cb[0][j] + ca[1][i] * cb[1][j] + ca[2][i] * cb[2][j];
        }
    }
    const double sx = 0.5 * (d[2][1] - d[1][2]);
    const double sy = 0.5 * (d[0][2] - d[2][0]);
    const double sz = 0.5 * (d[1][0] - d[0][1]);
    const double cos_t = 0.5 * (d[0][0] + d[1][1] + d[2][2] - 1.0);
    return atan2(sqrt(sx * sx + sy * sy + sz * sz), cos_t);
}

/* ---- one step ---- */

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* out = R(φ)·v with R the rotation of rotation vector φ (Rodrigues:
 * R = I + (sin t/t)[φ×] + ((1 − cos t)/t²)[φ×]², t = |φ|). */
static void rotate_by_rotvec(const double phi[3], const double v[3], double out[3])
{
    const double t2 = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2];
    double s, c; /* sin t / t, (1 − cos t)/t² */
    if (t2 < QUAT_SERIES_RAD * QUAT_SERIES_RAD) {
        s = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
        c = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    } else {
        const double t = sqrt(t2);
        s = sin(t) / t;
        c = (1.0 - cos(t)) / t2;
    }
    double pv[3], ppv[3];
    cross3(phi, v, pv);
    cross3(phi, pv, ppv);
    for (int i = 0; i < 3; ++i) {
        out[i] = v[i] + s * pv[i] + c * ppv[i];
    }
}

/*
 * Velocity and position increments in b(t_k): dv = ∫₀ʰ R(φ(τ)) f(τ) dτ,
 * dp = ∫₀ʰ (h − τ) R(φ(τ)) f(τ) dτ, by 3-point Gauss–Legendre.
 */
static void body_increments(double h, const double w0[3], const double wdot[3],
                            const double coning[3], const double f0[3], const double f1[3],
                            double dv[3], double dp[3])
{
    for (int i = 0; i < 3; ++i) {
        dv[i] = dp[i] = 0.0;
    }
    for (int q = 0; q < 3; ++q) {
        const double tau = h * gl3_u[q];
        double phi[3], f[3], rf[3];
        for (int i = 0; i < 3; ++i) {
            phi[i] = w0[i] * tau + 0.5 * wdot[i] * tau * tau + tau * tau * tau * coning[i];
            f[i] = f0[i] + (f1[i] - f0[i]) * gl3_u[q];
        }
        rotate_by_rotvec(phi, f, rf);
        for (int i = 0; i < 3; ++i) {
            dv[i] += h * gl3_w[q] * rf[i];
            dp[i] += h * gl3_w[q] * (h - tau) * rf[i];
        }
    }
}

ins_status ins_strapdown_quat_step(const ins_strapdown_cfg *cfg, ins_quat_state *x,
                                   const double w0[3], const double f0[3], const double w1[3],
                                   const double f1[3])
{
    const double h = cfg->dt_s;
    double wdot[3], coning[3], phi[3], dv[3], dp[3];
    for (int i = 0; i < 3; ++i) {
        wdot[i] = (w1[i] - w0[i]) / h;
    }
    cross3(w0, wdot, coning); /* φ(τ) = α(τ) + τ³·(ω_k × ω̇)/12 */
    for (int i = 0; i < 3; ++i) {
        coning[i] /= 12.0;
    }
    body_increments(h, w0, wdot, coning, f0, f1, dv, dp);
    double c[3][3];
    ins_dcm_from_quat(x->q_bn, c);
    ins_quat_state y;
    for (int i = 0; i < 3; ++i) {
        const double cdv = c[i][0] * dv[0] + c[i][1] * dv[1] + c[i][2] * dv[2];
        const double cdp = c[i][0] * dp[0] + c[i][1] * dp[1] + c[i][2] * dp[2];
        const double g = cfg->g_n_mps2[i];
        y.v_n_mps[i] = x->v_n_mps[i] + cdv + g * h;
        y.p_n_m[i] = x->p_n_m[i] + x->v_n_mps[i] * h + cdp + 0.5 * g * h * h;
    }
    /* φ(h) = h(ω_k + ω_{k+1})/2 + (h²/12)·ω_k × ω_{k+1} */
    double wxw[3];
    cross3(w0, w1, wxw);
    for (int i = 0; i < 3; ++i) {
        phi[i] = 0.5 * h * (w0[i] + w1[i]) + h * h / 12.0 * wxw[i];
    }
    double dq[4];
    ins_quat_from_rotvec(phi, dq);
    ins_quat_mul(x->q_bn, dq, y.q_bn);
    const double norm = sqrt(y.q_bn[0] * y.q_bn[0] + y.q_bn[1] * y.q_bn[1] + y.q_bn[2] * y.q_bn[2] +
                             y.q_bn[3] * y.q_bn[3]);
    int finite = isfinite(norm) && norm > 0.0;
    for (int i = 0; i < 4; ++i) {
        y.q_bn[i] /= norm;
    }
    for (int i = 0; i < 3; ++i) {
        finite &= isfinite(y.p_n_m[i]) && isfinite(y.v_n_mps[i]);
    }
    if (!finite) {
        return INS_ERR_NUMERIC;
    }
    *x = y;
    return INS_OK;
}

/* ---- runs ---- */

/* Euler angles of q, roll and yaw continued from prev (no 2π jumps). */
static void nav_from_quat(const ins_quat_state *x, const double prev_att[3], ins_nav_state *s)
{
    double c[3][3], att[3];
    ins_dcm_from_quat(x->q_bn, c);
    ins_euler_from_dcm(c, att);
    memcpy(s->p_n_m, x->p_n_m, sizeof s->p_n_m);
    memcpy(s->v_n_mps, x->v_n_mps, sizeof s->v_n_mps);
    s->att_rad[0] = prev_att[0] + remainder(att[0] - prev_att[0], 2.0 * INS_PI);
    s->att_rad[1] = att[1];
    s->att_rad[2] = prev_att[2] + remainder(att[2] - prev_att[2], 2.0 * INS_PI);
}

ins_status ins_strapdown_quat_run(const ins_strapdown_cfg *cfg, const ins_nav_state *x0, size_t n,
                                  const double *gyro_radps, const double *fsp_mps2,
                                  ins_nav_state *out, ins_nav_state *last, ins_step_fn on_step,
                                  void *ctx, ins_err *err)
{
    if (n == 0) {
        ins_err_set(err, "strapdown needs at least one sample");
        return INS_ERR_INPUT;
    }
    ins_quat_state x;
    memcpy(x.p_n_m, x0->p_n_m, sizeof x.p_n_m);
    memcpy(x.v_n_mps, x0->v_n_mps, sizeof x.v_n_mps);
    ins_quat_from_euler(x0->att_rad, x.q_bn);
    ins_nav_state s = *x0;
    if (out != NULL) {
        out[0] = s;
    }
    if (on_step != NULL) {
        on_step(ctx, 0, &s);
    }
    for (size_t k = 0; k + 1 < n; ++k) {
        const double *w0 = gyro_radps + 3 * k, *f0 = fsp_mps2 + 3 * k;
        if (ins_strapdown_quat_step(cfg, &x, w0, f0, w0 + 3, f0 + 3) != INS_OK) {
            ins_err_set(err, "strapdown state turned non-finite at t = %.6g s",
                        cfg->t0_s + (double)(k + 1) * cfg->dt_s);
            return INS_ERR_NUMERIC;
        }
        nav_from_quat(&x, s.att_rad, &s); /* every step: roll and yaw stay unwrapped */
        if (out != NULL) {
            out[k + 1] = s;
        }
        if (on_step != NULL) {
            on_step(ctx, k + 1, &s);
        }
    }
    if (last != NULL) {
        /* n = 1: s is x0; otherwise the state at sample n − 1 */
        *last = s;
    }
    return INS_OK;
}

/* ---- the mechanism table ---- */

/* One mechanism's run with no hand-over: info zeroed, no per-sample output. */
typedef ins_status (*plain_run_fn)(const ins_strapdown_cfg *cfg, const ins_nav_state *x0, size_t n,
                                   const double *gyro, const double *fsp, ins_nav_state *out,
                                   ins_nav_state *last, ins_step_fn on_step, void *ctx,
                                   ins_err *err);

static ins_status run_plain(plain_run_fn run, const ins_strapdown_cfg *cfg, const ins_nav_state *x0,
                            size_t n, const double *gyro, const double *fsp, ins_step_fn on_step,
                            void *ctx, ins_nav_state *last, ins_mech_info *info, ins_err *err)
{
    if (info != NULL) {
        memset(info, 0, sizeof *info);
    }
    return run(cfg, x0, n, gyro, fsp, NULL, last, on_step, ctx, err);
}

static ins_status run_euler(const ins_strapdown_cfg *cfg, const ins_nav_state *x0, size_t n,
                            const double *gyro, const double *fsp, ins_step_fn on_step, void *ctx,
                            ins_nav_state *last, ins_mech_info *info, ins_err *err)
{
    return run_plain(ins_strapdown_euler_run, cfg, x0, n, gyro, fsp, on_step, ctx, last, info, err);
}

static ins_status run_quat(const ins_strapdown_cfg *cfg, const ins_nav_state *x0, size_t n,
                           const double *gyro, const double *fsp, ins_step_fn on_step, void *ctx,
                           ins_nav_state *last, ins_mech_info *info, ins_err *err)
{
    return run_plain(ins_strapdown_quat_run, cfg, x0, n, gyro, fsp, on_step, ctx, last, info, err);
}

/* Remembers the last Euler state and forwards to the caller's callback;
 * in the quaternion part it shifts k by offset and skips the repeated
 * hand-over sample. */
typedef struct handover_ctx {
    ins_step_fn user;
    void *user_ctx;
    int have;        /* a state was seen */
    size_t k;        /* its sample */
    ins_nav_state x; /* the state there */
    size_t offset;   /* quaternion part: sample of its k = 0 */
    int skip_first;  /* quaternion part: do not repeat sample offset */
} handover_ctx;

static void handover_record(void *vctx, size_t k, const ins_nav_state *x)
{
    handover_ctx *c = vctx;
    c->have = 1;
    c->k = k;
    c->x = *x;
    if (c->user != NULL) {
        c->user(c->user_ctx, k, x);
    }
}

static void handover_forward(void *vctx, size_t k, const ins_nav_state *x)
{
    const handover_ctx *c = vctx;
    if ((k > 0 || !c->skip_first) && c->user != NULL) {
        c->user(c->user_ctx, k + c->offset, x);
    }
}

/* 1 when the samples k and k+1 of both inputs are finite. */
static int inputs_finite(const double *gyro, const double *fsp, size_t n, size_t k)
{
    for (size_t j = k; j <= k + 1 && j < n; ++j) {
        for (int i = 0; i < 3; ++i) {
            if (!isfinite(gyro[3 * j + i]) || !isfinite(fsp[3 * j + i])) {
                return 0;
            }
        }
    }
    return 1;
}

static ins_status run_euler_handover(const ins_strapdown_cfg *cfg, const ins_nav_state *x0,
                                     size_t n, const double *gyro, const double *fsp,
                                     ins_step_fn on_step, void *ctx, ins_nav_state *last,
                                     ins_mech_info *info, ins_err *err)
{
    ins_mech_info inf = {0};
    handover_ctx hc = {.user = on_step, .user_ctx = ctx};
    ins_err e;
    ins_status st =
        ins_strapdown_euler_run(cfg, x0, n, gyro, fsp, NULL, last, handover_record, &hc, &e);
    const size_t k = hc.have ? hc.k : 0;
    if (st == INS_ERR_NUMERIC && inputs_finite(gyro, fsp, n, k)) {
        /* the singularity: carry on with the quaternion mechanism from sample k */
        const ins_nav_state xk = hc.have ? hc.x : *x0;
        ins_strapdown_cfg qcfg = *cfg;
        qcfg.t0_s = cfg->t0_s + (double)k * cfg->dt_s;
        hc.offset = k;
        hc.skip_first = hc.have;
        inf.handed_over = 1;
        inf.handover_k = k;
        inf.handover_t_s = qcfg.t0_s;
        inf.handover_pitch_rad = xk.att_rad[1];
        st = ins_strapdown_quat_run(&qcfg, &xk, n - k, gyro + 3 * k, fsp + 3 * k, NULL, last,
                                    handover_forward, &hc, &e);
    }
    if (st != INS_OK && err != NULL) {
        *err = e;
    }
    if (info != NULL) {
        *info = inf;
    }
    return st;
}

const ins_mechanism_type ins_mech_euler = {
    "euler", "euler (ZYX Euler angles, RK4, linearly interpolated inputs; stops at pitch +-90 deg)",
    run_euler};

const ins_mechanism_type ins_mech_euler_handover = {
    "euler+handover",
    "euler (ZYX Euler angles, RK4, linearly interpolated inputs), handing over to quaternion at "
    "pitch +-90 deg",
    run_euler_handover};

const ins_mechanism_type ins_mech_quaternion = {
    "quaternion",
    "quaternion (rotation vector with coning term, Gauss-Legendre velocity/position increments; "
    "linearly interpolated inputs)",
    run_quat};
