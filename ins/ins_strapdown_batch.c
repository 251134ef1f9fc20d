/*
 * ins_strapdown_batch.c - ins_strapdown_euler_run for INS_SD_LANES input
 * sets at once, structure of arrays (see ins_strapdown_batch.h).
 *
 * Every loop over the lanes below mirrors one piece of ins_strapdown.c and
 * keeps its operations and their order: the stage states x + h·k, the
 * derivative (dcm_from_trig, state_derivative, rates_from_trig), the
 * singularity rules of stage_derivative (|cos θ| >= cos_min, cos θ on the
 * same side as cos θ_k, finite stage pitch), the RK4 combination with
 * h/6, the end-of-step checks of rk4_step (all nine finite, the step did not
 * cross ±90°) and the reuse of the end state's sines and cosines for the next
 * step's first stage. The only differences are where nothing is observable:
 * a failed lane is not stopped but reset to the zero state (its outputs are
 * meaningless from then on and the caller re-runs it), and the sines and
 * cosines of a non-finite stage pitch are evaluated although the lane fails.
 *
 * Compiled with -ffp-contract=off (ins/meson.build), so that neither GCC nor
 * clang fuses a multiply and an add in any of the CPU-specific copies:
 * every copy rounds as the scalar mechanism does.
 */
#include "ins_strapdown_batch.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ins_trig.h"

#define LANES INS_SD_LANES

/* One copy of the integrator per instruction set, picked at load time
 * (-DSD_BATCH_CLONES= compiles one copy for the -m flags given instead). */
#if !defined(SD_BATCH_CLONES) && defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define SD_BATCH_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef SD_BATCH_CLONES
#define SD_BATCH_CLONES
#endif
/* The loop helpers are inlined into each copy, so they get its instruction set. */
#define SD_LANE_LOOP static inline __attribute__((always_inline))

/* Sines and cosines of roll φ, pitch θ, yaw ψ (index 0, 1, 2) per lane. */
typedef struct lanes_trig {
    double s[3][LANES];
    double c[3][LANES];
} lanes_trig;

/* The integrator's scratch: states [p, v, att] and derivatives per lane. */
typedef struct batch_work {
    double x[9][LANES];  /* state at sample k */
    double xs[9][LANES]; /* stage state, then the state at k+1 */
    double k1[9][LANES], k2[9][LANES], k3[9][LANES], k4[9][LANES]; /* RK4 slopes */
    lanes_trig tx;                                                 /* of x's angles */
    lanes_trig ts;                                                 /* of xs's angles */
    double cos0[LANES];                                            /* cos θ_k */
    double w0[3][LANES], f0[3][LANES];                             /* inputs at sample k */
    double w1[3][LANES], f1[3][LANES];                             /* inputs at sample k+1 */
    double wm[3][LANES], fm[3][LANES]; /* their means (midpoint stages) */
    uint64_t bad[LANES];               /* 1: the lane failed */
} batch_work;

/* euler_trig_of for every lane: ins_sincos's bits (ins_sincos_array). */
SD_LANE_LOOP void trig_of(const double att[3][LANES], lanes_trig *t)
{
    for (int a = 0; a < 3; ++a) {
        ins_sincos_array(att[a], t->s[a], t->c[a], LANES);
    }
}

/*
 * stage_derivative of ins_strapdown.c for every lane: the derivative dx at
 * the stage state xs (t = its angles' sines and cosines) for inputs (w, f),
 * and bad[l] set when the scalar mechanism would stop there (non-finite
 * pitch, cos θ not on cos θ_k's side, |cos θ| < cos_min).
 */
SD_LANE_LOOP void stage_derivative(const double xs[9][LANES], const lanes_trig *t,
                                   const double cos0[LANES], const double w[3][LANES],
                                   const double f[3][LANES], const double g_n_mps2[3],
                                   double cos_min, double dx[9][LANES], uint64_t bad[LANES])
{
    for (int l = 0; l < LANES; ++l) {
        const double sf = t->s[0][l], cf = t->c[0][l], st = t->s[1][l], ct = t->c[1][l];
        const double sp = t->s[2][l], cp = t->c[2][l];
        /* dcm_from_trig */
        const double c00 = ct * cp, c01 = sf * st * cp - cf * sp, c02 = cf * st * cp + sf * sp;
        const double c10 = ct * sp, c11 = sf * st * sp + cf * cp, c12 = cf * st * sp - sf * cp;
        const double c20 = -st, c21 = sf * ct, c22 = cf * ct;
        /* state_derivative */
        const double fx = f[0][l], fy = f[1][l], fz = f[2][l];
        dx[0][l] = xs[3][l];
        dx[1][l] = xs[4][l];
        dx[2][l] = xs[5][l];
        dx[3][l] = c00 * fx + c01 * fy + c02 * fz + g_n_mps2[0];
        dx[4][l] = c10 * fx + c11 * fy + c12 * fz + g_n_mps2[1];
        dx[5][l] = c20 * fx + c21 * fy + c22 * fz + g_n_mps2[2];
        /* rates_from_trig */
        const double p = w[0][l], q = w[1][l], r = w[2][l];
        const double qr = q * sf + r * cf;
        dx[6][l] = p + qr * (st / ct);
        dx[7][l] = q * cf - r * sf;
        dx[8][l] = qr / ct;
        const int ok = (fabs(xs[7][l]) <= DBL_MAX) & (ct * cos0[l] > 0.0) & (fabs(ct) >= cos_min);
        bad[l] |= (uint64_t)(ok == 0);
    }
}

/* axpy9 for every lane: out = x + h·k. */
SD_LANE_LOOP void axpy(const double x[9][LANES], double h, const double k[9][LANES],
                       double out[9][LANES])
{
    for (int i = 0; i < 9; ++i) {
        for (int l = 0; l < LANES; ++l) {
            out[i][l] = x[i][l] + h * k[i][l];
        }
    }
}

/* stage_at: derivative dx at x + h·k. */
SD_LANE_LOOP void stage_at(const ins_strapdown_cfg *cfg, batch_work *b, double h,
                           const double k[9][LANES], const double w[3][LANES],
                           const double f[3][LANES], double dx[9][LANES])
{
    axpy(b->x, h, k, b->xs);
    trig_of(b->xs + 6, &b->ts);
    stage_derivative(b->xs, &b->ts, b->cos0, w, f, cfg->g_n_mps2, cfg->cos_pitch_min, dx, b->bad);
}

/*
 * The end of rk4_step for every lane: xs = x + h/6·(k1 + 2k2 + 2k3 + k4),
 * failed unless all nine are finite and cos θ there is on cos θ_k's side;
 * then x, tx = xs and its sines and cosines, or the zero state for a
 * failed lane (keeps it finite and off the singularity; it is re-run).
 */
SD_LANE_LOOP void step_end(batch_work *b, double h)
{
    for (int i = 0; i < 9; ++i) {
        for (int l = 0; l < LANES; ++l) {
            b->xs[i][l] =
                b->x[i][l] +
                h / 6.0 * (b->k1[i][l] + 2.0 * b->k2[i][l] + 2.0 * b->k3[i][l] + b->k4[i][l]);
        }
    }
    for (int l = 0; l < LANES; ++l) {
        int finite = 1;
        for (int i = 0; i < 9; ++i) {
            finite &= fabs(b->xs[i][l]) <= DBL_MAX;
        }
        b->bad[l] |= (uint64_t)(finite == 0);
    }
    trig_of(b->xs + 6, &b->ts);
    for (int l = 0; l < LANES; ++l) {
        b->bad[l] |= (uint64_t) !(b->ts.c[1][l] * b->cos0[l] > 0.0);
    }
    for (int i = 0; i < 9; ++i) {
        for (int l = 0; l < LANES; ++l) {
            b->x[i][l] = b->bad[l] ? 0.0 : b->xs[i][l];
        }
    }
    for (int a = 0; a < 3; ++a) {
        for (int l = 0; l < LANES; ++l) {
            b->tx.s[a][l] = b->bad[l] ? 0.0 : b->ts.s[a][l];
            b->tx.c[a][l] = b->bad[l] ? 1.0 : b->ts.c[a][l];
        }
    }
}

/* Inputs of the interval [k, k+1] of the first `lanes` lanes, and their means. */
SD_LANE_LOOP void load_inputs(batch_work *b, size_t lanes, size_t k,
                              const double *const *gyro_radps, const double *const *fsp_mps2)
{
    for (size_t l = 0; l < lanes; ++l) {
        for (int i = 0; i < 3; ++i) {
            b->w0[i][l] = gyro_radps[l][3 * k + i];
            b->f0[i][l] = fsp_mps2[l][3 * k + i];
            b->w1[i][l] = gyro_radps[l][3 * k + 3 + i];
            b->f1[i][l] = fsp_mps2[l][3 * k + 3 + i];
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int l = 0; l < LANES; ++l) {
            b->wm[i][l] = 0.5 * (b->w0[i][l] + b->w1[i][l]);
            b->fm[i][l] = 0.5 * (b->f0[i][l] + b->f1[i][l]);
        }
    }
}

/* One RK4 step of every lane (rk4_step); the positions at k+1 of the first `lanes` lanes. */
SD_LANE_LOOP void batch_step(const ins_strapdown_cfg *cfg, batch_work *b, size_t lanes, size_t k,
                             const double *const *gyro_radps, const double *const *fsp_mps2,
                             double *const *pos_n_m)
{
    const double h = cfg->dt_s;
    load_inputs(b, lanes, k, gyro_radps, fsp_mps2);
    memcpy(b->cos0, b->tx.c[1], sizeof b->cos0);
    stage_derivative(b->x, &b->tx, b->cos0, b->w0, b->f0, cfg->g_n_mps2, cfg->cos_pitch_min, b->k1,
                     b->bad);
    stage_at(cfg, b, 0.5 * h, b->k1, b->wm, b->fm, b->k2);
    stage_at(cfg, b, 0.5 * h, b->k2, b->wm, b->fm, b->k3);
    stage_at(cfg, b, h, b->k3, b->w1, b->f1, b->k4);
    step_end(b, h);
    for (size_t l = 0; l < lanes; ++l) {
        for (int i = 0; i < 3; ++i) {
            pos_n_m[l][3 * (k + 1) + i] = b->x[i][l];
        }
    }
}

/* Lanes 0..lanes-1 through n samples; bad[l] = 1 where lane l failed. */
SD_BATCH_CLONES
static void batch_integrate(const ins_strapdown_cfg *cfg, size_t lanes, const ins_nav_state *x0,
                            size_t n, const double *const *gyro_radps,
                            const double *const *fsp_mps2, double *const *pos_n_m,
                            uint64_t bad[LANES])
{
    batch_work b;
    memset(&b, 0, sizeof b);
    for (size_t l = 0; l < lanes; ++l) {
        for (int i = 0; i < 3; ++i) {
            b.x[i][l] = x0[l].p_n_m[i];
            b.x[3 + i][l] = x0[l].v_n_mps[i];
            b.x[6 + i][l] = x0[l].att_rad[i];
            pos_n_m[l][i] = x0[l].p_n_m[i];
        }
    }
    trig_of(b.x + 6, &b.tx);
    for (int l = 0; l < LANES; ++l) {
        b.bad[l] = (uint64_t) !(fabs(b.tx.c[1][l]) >= cfg->cos_pitch_min);
    }
    for (size_t k = 0; k + 1 < n; ++k) {
        batch_step(cfg, &b, lanes, k, gyro_radps, fsp_mps2, pos_n_m);
        uint64_t all_bad = 1;
        for (size_t l = 0; l < lanes; ++l) {
            all_bad &= b.bad[l];
        }
        if (all_bad) {
            break;
        }
    }
    memcpy(bad, b.bad, sizeof b.bad);
}

ins_status ins_strapdown_euler_batch_run(const ins_strapdown_cfg *cfg, size_t lanes,
                                         const ins_nav_state *x0, size_t n,
                                         const double *const *gyro_radps,
                                         const double *const *fsp_mps2, double *const *pos_n_m,
                                         unsigned *failed_mask, ins_err *err)
{
    if (n == 0) {
        ins_err_set(err, "strapdown needs at least one sample");
        return INS_ERR_INPUT;
    }
    if (lanes < 1 || lanes > LANES) {
        ins_err_set(err, "batched strapdown takes 1 to %d lanes (got %zu)", LANES, lanes);
        return INS_ERR_INPUT;
    }
    uint64_t bad[LANES];
    batch_integrate(cfg, lanes, x0, n, gyro_radps, fsp_mps2, pos_n_m, bad);
    unsigned mask = 0;
    for (size_t l = 0; l < lanes; ++l) {
        mask |= bad[l] ? 1u << l : 0u;
    }
    *failed_mask = mask;
    return INS_OK;
}
