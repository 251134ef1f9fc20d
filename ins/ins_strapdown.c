/*
 * ins_strapdown.c - Euler-angle strap-down mechanism, RK4 per sample
 * interval with linearly interpolated inputs (see ins_strapdown.h).
 */
#include "ins_strapdown.h"

#include <math.h>
#include <string.h>

#include "ins_trig.h"
#include "ins_units.h"

void ins_strapdown_cfg_init(ins_strapdown_cfg *cfg, double dt_s, double g_mps2)
{
    cfg->dt_s = dt_s;
    cfg->g_n_mps2[0] = 0.0;
    cfg->g_n_mps2[1] = 0.0;
    cfg->g_n_mps2[2] = g_mps2;
    cfg->cos_pitch_min = INS_EULER_COS_PITCH_MIN;
    cfg->t0_s = 0.0;
}

/*
 * sin and cos of one angle (rad). Every trigonometric evaluation of the
 * mechanism goes through here: ins_sincos (ins_trig.h), within 2 ulp of the
 * exact values and several times cheaper than libm's sincos; libm is used for
 * |angle| > 1e5 rad and for non-finite angles.
 */
static inline void sin_cos(double a_rad, double *sin_a, double *cos_a)
{
    ins_sincos(a_rad, sin_a, cos_a);
}

/* Sines and cosines of roll φ, pitch θ and yaw ψ, each evaluated once. */
typedef struct euler_trig {
    double sf, cf; /* sin φ, cos φ */
    double st, ct; /* sin θ, cos θ */
    double sp, cp; /* sin ψ, cos ψ */
} euler_trig;

static inline void euler_trig_of(const double att_rad[3], euler_trig *t)
{
    sin_cos(att_rad[0], &t->sf, &t->cf);
    sin_cos(att_rad[1], &t->st, &t->ct);
    sin_cos(att_rad[2], &t->sp, &t->cp);
}

/* C_b^n = Rz(ψ)·Ry(θ)·Rx(φ) from precomputed sines and cosines. */
static inline void dcm_from_trig(const euler_trig *t, double c[3][3])
{
    const double sf = t->sf, cf = t->cf, st = t->st, ct = t->ct, sp = t->sp, cp = t->cp;
    c[0][0] = ct * cp;
    c[0][1] = sf * st * cp - cf * sp;
    c[0][2] = cf * st * cp + sf * sp;
    c[1][0] = ct * sp;
    c[1][1] = sf * st * sp + cf * cp;
    c[1][2] = cf * st * sp - sf * cp;
    c[2][0] = -st;
    c[2][1] = sf * ct;
    c[2][2] = cf * ct;
}

/* ZYX Euler rates from precomputed sines and cosines of φ and θ (ψ unused);
 * tan θ = sin θ / cos θ. INS_ERR_NUMERIC when |cos θ| < cos_min. */
static inline ins_status rates_from_trig(const euler_trig *t, const double omega_b_radps[3],
                                         double cos_min, double rates_radps[3])
{
    const double sf = t->sf, cf = t->cf, ct = t->ct;
    if (!(fabs(ct) >= cos_min)) {
        return INS_ERR_NUMERIC;
    }
    const double p = omega_b_radps[0], q = omega_b_radps[1], r = omega_b_radps[2];
    const double qr = q * sf + r * cf;
    rates_radps[0] = p + qr * (t->st / ct);
    rates_radps[1] = q * cf - r * sf;
    rates_radps[2] = qr / ct;
    return INS_OK;
}

void ins_dcm_from_euler(const double att_rad[3], double c[3][3])
{
    euler_trig t;
    euler_trig_of(att_rad, &t);
    dcm_from_trig(&t, c);
}

ins_status ins_euler_rates(const double att_rad[3], const double omega_b_radps[3], double cos_min,
                           double rates_radps[3])
{
    euler_trig t = {0};
    sin_cos(att_rad[0], &t.sf, &t.cf);
    sin_cos(att_rad[1], &t.st, &t.ct);
    return rates_from_trig(&t, omega_b_radps, cos_min, rates_radps);
}

/* Time derivative of the 9-element state [p, v, att] for inputs (ω, f). */
typedef struct deriv9 {
    double d[9];
} deriv9;

static ins_status state_derivative(const ins_strapdown_cfg *cfg, const double x[9],
                                   const euler_trig *t, const double omega[3], const double fsp[3],
                                   deriv9 *dx)
{
    double c[3][3];
    dcm_from_trig(t, c);
    for (int i = 0; i < 3; ++i) {
        dx->d[i] = x[3 + i];
        dx->d[3 + i] = c[i][0] * fsp[0] + c[i][1] * fsp[1] + c[i][2] * fsp[2] + cfg->g_n_mps2[i];
    }
    return rates_from_trig(t, omega, cfg->cos_pitch_min, dx->d + 6);
}

static void state_pack(const ins_nav_state *s, double x[9])
{
    memcpy(x, s->p_n_m, sizeof s->p_n_m);
    memcpy(x + 3, s->v_n_mps, sizeof s->v_n_mps);
    memcpy(x + 6, s->att_rad, sizeof s->att_rad);
}

static void state_unpack(const double x[9], ins_nav_state *s)
{
    memcpy(s->p_n_m, x, sizeof s->p_n_m);
    memcpy(s->v_n_mps, x + 3, sizeof s->v_n_mps);
    memcpy(s->att_rad, x + 6, sizeof s->att_rad);
}

/* x_out = x + h·dx */
static void axpy9(const double x[9], double h, const deriv9 *dx, double out[9])
{
    for (int i = 0; i < 9; ++i) {
        out[i] = x[i] + h * dx->d[i];
    }
}

/* Outcome of one RK4 step. */
typedef enum step_result { STEP_OK = 0, STEP_SINGULAR, STEP_NONFINITE } step_result;

/*
 * Derivative at the stage state xs, t = the sines and cosines of its angles.
 * Singular when |cos θ| there is below the bound, or when θ is on the other
 * side of ±90° than at the step's start (cos0 = cos θ_k): a stage can step
 * over the narrow band |cos θ| < cos_min when the pitch moves more than the
 * band's width per stage, and the Euler rates would then be integrated
 * straight through the singularity. A non-finite stage pitch is a non-finite
 * state, not a singularity.
 */
static step_result stage_derivative(const ins_strapdown_cfg *cfg, const double xs[9],
                                    const euler_trig *t, double cos0, const double w[3],
                                    const double f[3], deriv9 *dx)
{
    if (!isfinite(xs[7])) {
        return STEP_NONFINITE;
    }
    if (!(t->ct * cos0 > 0.0)) {
        return STEP_SINGULAR;
    }
    return state_derivative(cfg, xs, t, w, f, dx) == INS_OK ? STEP_OK : STEP_SINGULAR;
}

/* stage_derivative at xs = x + h·k: the angles' sines and cosines evaluated
 * once (not at all for a non-finite pitch, which stage_derivative refuses). */
static step_result stage_at(const ins_strapdown_cfg *cfg, const double x[9], double h,
                            const deriv9 *k, double cos0, const double w[3], const double f[3],
                            deriv9 *dx)
{
    double xs[9];
    euler_trig t = {0};
    axpy9(x, h, k, xs);
    if (isfinite(xs[7])) {
        euler_trig_of(xs + 6, &t);
    }
    return stage_derivative(cfg, xs, &t, cos0, w, f, dx);
}

/*
 * One RK4 step over [t_k, t_k+dt] with inputs (w0,f0) at t_k and (w1,f1) at
 * t_k+dt, linearly interpolated (midpoint stages use the mean). tx = the
 * sines and cosines of x's angles on entry (stage 1 and cos0 = cos θ_k use
 * them, so each step evaluates them only for stages 2-4 and its end state). On STEP_OK x and tx
 * hold the state at k+1 and its sines and cosines; on STEP_SINGULAR both stay at sample k.
 */
static step_result rk4_step(const ins_strapdown_cfg *cfg, double x[9], euler_trig *tx,
                            const double w0[3], const double f0[3], const double w1[3],
                            const double f1[3])
{
    const double h = cfg->dt_s, cos0 = tx->ct;
    double wm[3], fm[3], xs[9];
    for (int i = 0; i < 3; ++i) {
        wm[i] = 0.5 * (w0[i] + w1[i]);
        fm[i] = 0.5 * (f0[i] + f1[i]);
    }
    deriv9 k1, k2, k3, k4;
    step_result st = stage_derivative(cfg, x, tx, cos0, w0, f0, &k1);
    if (st == STEP_OK) {
        st = stage_at(cfg, x, 0.5 * h, &k1, cos0, wm, fm, &k2);
    }
    if (st == STEP_OK) {
        st = stage_at(cfg, x, 0.5 * h, &k2, cos0, wm, fm, &k3);
    }
    if (st == STEP_OK) {
        st = stage_at(cfg, x, h, &k3, cos0, w1, f1, &k4);
    }
    if (st != STEP_OK) {
        return st;
    }
    int finite = 1;
    for (int i = 0; i < 9; ++i) {
        xs[i] = x[i] + h / 6.0 * (k1.d[i] + 2.0 * k2.d[i] + 2.0 * k3.d[i] + k4.d[i]);
        finite &= isfinite(xs[i]) != 0;
    }
    if (finite) {
        euler_trig t1;
        euler_trig_of(xs + 6, &t1); /* stage 1 of the next step uses them */
        if (!(t1.ct * cos0 > 0.0)) {
            return STEP_SINGULAR; /* the step itself crossed ±90°; x stays at sample k */
        }
        *tx = t1;
    }
    memcpy(x, xs, sizeof xs);
    return finite ? STEP_OK : STEP_NONFINITE;
}

static void report_failure(const ins_strapdown_cfg *cfg, size_t k, const double x[9],
                           step_result why, ins_err *err)
{
    const double t_s = cfg->t0_s + (double)k * cfg->dt_s;
    if (why == STEP_SINGULAR) {
        ins_err_set(err,
                    "Euler mechanism singular at t = %.6g s: pitch %.6g deg reaches within %.3g "
                    "deg of +-90 deg, or crosses it, in the next step (|cos(pitch)| < %.3g)",
                    t_s, x[7] / INS_RAD_PER_DEG, 90.0 - acos(cfg->cos_pitch_min) / INS_RAD_PER_DEG,
                    cfg->cos_pitch_min);
    } else {
        ins_err_set(err, "strapdown state turned non-finite at t = %.6g s", t_s);
    }
}

ins_status ins_strapdown_euler_run(const ins_strapdown_cfg *cfg, const ins_nav_state *x0, size_t n,
                                   const double *gyro_radps, const double *fsp_mps2,
                                   ins_nav_state *out, ins_nav_state *last, ins_step_fn on_step,
                                   void *ctx, ins_err *err)
{
    double x[9];
    state_pack(x0, x);
    if (n == 0) {
        ins_err_set(err, "strapdown needs at least one sample");
        return INS_ERR_INPUT;
    }
    euler_trig tx;
    euler_trig_of(x + 6, &tx);
    if (!(fabs(tx.ct) >= cfg->cos_pitch_min)) {
        report_failure(cfg, 0, x, STEP_SINGULAR, err);
        return INS_ERR_NUMERIC;
    }
    if (out != NULL) {
        out[0] = *x0;
    }
    if (on_step != NULL) {
        on_step(ctx, 0, x0);
    }
    for (size_t k = 0; k + 1 < n; ++k) {
        const double *w0 = gyro_radps + 3 * k, *f0 = fsp_mps2 + 3 * k;
        step_result st = rk4_step(cfg, x, &tx, w0, f0, w0 + 3, f0 + 3);
        if (st != STEP_OK) {
            /* x is the state at sample k (a failing stage leaves it), or
             * the non-finite state at k+1 */
            report_failure(cfg, st == STEP_SINGULAR ? k : k + 1, x, st, err);
            return INS_ERR_NUMERIC;
        }
        if (out != NULL || on_step != NULL) {
            ins_nav_state s;
            state_unpack(x, &s);
            if (out != NULL) {
                out[k + 1] = s;
            }
            if (on_step != NULL) {
                on_step(ctx, k + 1, &s);
            }
        }
    }
    if (last != NULL) {
        state_unpack(x, last);
    }
    return INS_OK;
}
