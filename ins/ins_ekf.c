/*
 * ins_ekf.c - error-state EKF of the Euler strap-down mechanism with wheel
 * speed and non-holonomic constraints (see ins_ekf.h and doc/ekf.md).
 */
#include "ins_ekf.h"
#include "ins_mat.h"
#include "ins_linear.h"
#include "ins_odo.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define NX INS_EKF_NX
#define NGM INS_EKF_NGM
#define NXA INS_EKF_NX_MAX /* the most states: the 16, the receiver's three, the tick rounding */
#define NEXT (NXA - NX)    /* the states after the 16 */
#define TICK INS_EKF_TICK

void ins_ekf_tuning_init(ins_ekf_tuning *t)
{
    memset(t, 0, sizeof *t);
    t->gyro_bias_tau_s = INFINITY;
    t->accel_bias_tau_s = INFINITY;
    t->speed_sigma_mps = 0.05;
    t->nhc_sigma_mps = 0.1;
    t->use_speed = 1;
    t->use_nhc = 1;
    t->update_stride = 1;
    t->propagate_stride = 1;
    static const double sig[5] = {0.1, 0.1, 1e-3, 1e-4, 1e-2};
    for (int i = 0; i < 15; ++i) {
        t->p0_sigma[i] = sig[i / 3];
    }
    t->p0_sigma[INS_EKF_SF] = 1e-2;
    t->p0_full = NULL;
    t->sf0 = 0.0;
}

/* ---- small dense algebra ---- */

/* Cholesky of the n×n matrix a (leading dimension ld) into l (n×n); 0 when not PD. */
static int cholesky(const double *a, int ld, int n, double *l)
{
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j <= i; ++j) {
            double s = a[ld * i + j];
            for (int k = 0; k < j; ++k) {
                s -= l[n * i + k] * l[n * j + k];
            }
            if (i == j) {
                if (!(s > 0.0) || !isfinite(s)) {
                    return 0;
                }
                l[n * i + i] = sqrt(s);
            } else {
                l[n * i + j] = s / l[n * j + j];
            }
        }
        for (int j = i + 1; j < n; ++j) {
            l[n * i + j] = 0.0;
        }
    }
    return 1;
}

double ins_ekf_nees_memo_eval(ins_ekf_nees_memo *m, const double *p, unsigned ld,
                              const unsigned *idx, unsigned d, const double *e)
{
    if (d == 0 || d > NX) {
        return NAN;
    }
    double blk[NX * NX];
    for (unsigned i = 0; i < d; ++i) {
        for (unsigned j = 0; j < d; ++j) {
            blk[d * i + j] = p[ld * idx[i] + idx[j]];
        }
    }
    if (m->d != d || memcmp(blk, m->blk, (size_t)d * d * sizeof *blk) != 0) {
        memcpy(m->blk, blk, (size_t)d * d * sizeof *blk);
        m->d = d;
        m->pd = cholesky(blk, (int)d, (int)d, m->l);
    }
    if (!m->pd) {
        return NAN;
    }
    const double *l = m->l;
    double y[NX], q = 0.0;
    for (unsigned i = 0; i < d; ++i) { /* L y = e: q = |y|² */
        double s = e[i];
        for (unsigned k = 0; k < i; ++k) {
            s -= l[d * i + k] * y[k];
        }
        y[i] = s / l[d * i + i];
        q += y[i] * y[i];
    }
    return q;
}

double ins_ekf_nees(const double *p, unsigned ld, const unsigned *idx, unsigned d, const double *e)
{
    ins_ekf_nees_memo m;
    m.d = 0; /* nothing kept: the rest is not read */
    return ins_ekf_nees_memo_eval(&m, p, ld, idx, d, e);
}

/* ---- tuning checks ---- */

static int check_nonneg(const char *name, const double *v, int n, ins_err *err)
{
    for (int i = 0; i < n; ++i) {
        if (!isfinite(v[i]) || v[i] < 0.0) {
            ins_err_set(err, "ekf tuning: %s[%d] = %g (expected a finite value >= 0)", name, i,
                        v[i]);
            return 0;
        }
    }
    return 1;
}

static int check_finite(const char *name, const double *v, int n, ins_err *err)
{
    for (int i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            ins_err_set(err, "ekf tuning: %s[%d] = %g (expected a finite value)", name, i, v[i]);
            return 0;
        }
    }
    return 1;
}

static int check_positive(const char *name, double v, int allow_inf, ins_err *err)
{
    if (!(v > 0.0) || (!allow_inf && !isfinite(v))) {
        ins_err_set(err, "ekf tuning: %s = %g (expected a %svalue > 0)", name, v,
                    allow_inf ? "" : "finite ");
        return 0;
    }
    return 1;
}

static int check_p0(const ins_ekf_tuning *t, ins_err *err)
{
    if (t->p0_full == NULL) {
        for (int i = 0; i < NX; ++i) {
            if (!(t->p0_sigma[i] > 0.0) || !isfinite(t->p0_sigma[i])) {
                ins_err_set(err,
                            "ekf tuning: p0_sigma[%d] = %g (expected a finite value > 0: "
                            "P0 must be positive definite)",
                            i, t->p0_sigma[i]);
                return 0;
            }
        }
        return 1;
    }
    double scale = 0.0, l[NX * NX];
    for (int i = 0; i < NX * NX; ++i) {
        scale = fmax(scale, fabs(t->p0_full[i]));
    }
    for (int i = 0; i < NX; ++i) {
        for (int j = 0; j < i; ++j) {
            /* symmetric to rounding of the numbers that made it */
            if (fabs(t->p0_full[NX * i + j] - t->p0_full[NX * j + i]) > 1e-12 * scale) {
                ins_err_set(err,
                            "ekf tuning: p0_full is not symmetric at [%d][%d] (expected "
                            "a symmetric positive definite matrix)",
                            i, j);
                return 0;
            }
        }
    }
    if (!cholesky(t->p0_full, NX, NX, l)) {
        ins_err_set(err, "ekf tuning: p0_full is not positive definite (expected a symmetric "
                         "positive definite matrix)");
        return 0;
    }
    return 1;
}

/* The braking slip's model, where one is given: its gravity finite and >= 0, and a car of
 * positive mass and wheelbase, whose axle loads the slip divides by. */
static ins_status check_slip(const ins_ekf_tuning *t, ins_err *err)
{
    const struct ins_odo_model *m = t->slip_model;
    if (m == NULL) {
        return INS_OK;
    }
    if (!(t->slip_g_mps2 >= 0.0) || !isfinite(t->slip_g_mps2)) {
        ins_err_set(err, "ekf tuning: slip_g_mps2 = %g (expected a finite value >= 0)",
                    t->slip_g_mps2);
        return INS_ERR_INPUT;
    }
    const double wheelbase_m = m->cg_to_front_m + m->cg_to_rear_m;
    if (!(m->mass_kg > 0.0) || !(wheelbase_m > 0.0) || !isfinite(m->mass_kg * wheelbase_m)) {
        ins_err_set(err,
                    "ekf tuning: slip_model with mass %g kg and wheelbase %g m (expected both "
                    "finite and > 0)",
                    m->mass_kg, wheelbase_m);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

ins_status ins_ekf_tuning_check(const ins_ekf_tuning *t, ins_err *err)
{
    const int ok = check_nonneg("gyro_arw_rad_rts", t->gyro_arw_rad_rts, 3, err) &&
                   check_nonneg("accel_vrw_mps_rts", t->accel_vrw_mps_rts, 3, err) &&
                   check_nonneg("gyro_bias_rw_radps_rts", t->gyro_bias_rw_radps_rts, 3, err) &&
                   check_nonneg("accel_bias_rw_mps2_rts", t->accel_bias_rw_mps2_rts, 3, err) &&
                   check_positive("gyro_bias_tau_s", t->gyro_bias_tau_s, 1, err) &&
                   check_positive("accel_bias_tau_s", t->accel_bias_tau_s, 1, err) &&
                   check_nonneg("sf_rw_rts", &t->sf_rw_rts, 1, err) &&
                   check_positive("speed_sigma_mps", t->speed_sigma_mps, 0, err) &&
                   check_nonneg("tick_m", &t->tick_m, 1, err) &&
                   check_positive("nhc_sigma_mps", t->nhc_sigma_mps, 0, err) &&
                   check_nonneg("nhc_slip_gain_s2pm", &t->nhc_slip_gain_s2pm, 1, err) &&
                   check_nonneg("nhc_slip_floor_radps", &t->nhc_slip_floor_radps, 1, err) &&
                   check_finite("lever_rear_axle_b_m", t->lever_rear_axle_b_m, 3, err) &&
                   check_nonneg("input_rel_sigma", t->input_rel_sigma[0], 36, err) &&
                   check_finite("input_ref", t->input_ref, 6, err) &&
                   check_nonneg("input_err_span_s", &t->input_err_span_s, 1, err) &&
                   check_p0(t, err);
    if (!ok) {
        return INS_ERR_INPUT;
    }
    if (t->frame != INS_EKF_FRAME_BODY && t->frame != INS_EKF_FRAME_HEADING) {
        ins_err_set(err, "ekf tuning: frame = %d (expected INS_EKF_FRAME_BODY or _HEADING)",
                    t->frame);
        return INS_ERR_INPUT;
    }
    if (t->update_stride == 0) {
        ins_err_set(err, "ekf tuning: update_stride = 0 (expected >= 1 samples)");
        return INS_ERR_INPUT;
    }
    if (t->propagate_stride == 0) {
        ins_err_set(err, "ekf tuning: propagate_stride = 0 (expected >= 1 samples)");
        return INS_ERR_INPUT;
    }
    if (!isfinite(t->sf0) || t->sf0 <= -1.0) {
        ins_err_set(err, "ekf tuning: sf0 = %g (expected a finite value > -1)", t->sf0);
        return INS_ERR_INPUT;
    }
    return check_slip(t, err);
}

/* ---- the filter ---- */

/*
 * The filter's state: the nominal state and P of the 16 error states, and the states after them
 * (ins_ekf.h): while a GNSS run carries them (n_gm 3, else 0) the receiver's Gauss–Markov
 * states, and with a tick-counted speed (tick 1) the rounding ρ; their covariance with the 16
 * (p_xg, 16×4) and among themselves (p_gg, 4×4), kept apart so that the propagation of the 16
 * is that of mode ekf. The receiver's entries are 0 while they are not carried.
 */
typedef struct ekf_state {
    ins_nav_state x;
    double bg[3], ba[3], sf;
    double p[NX * NX];
    int n_gm;
    double gm_m[NGM]; /* the estimated Gauss–Markov position error N, E, D (m) */
    double p_xg[NX * NEXT], p_gg[NEXT * NEXT];
    double gm_var_m2[NGM]; /* its stationary variance σ² per axis (m²) */
    double gm_tau_s;       /* its correlation time τ (s) */
    int tick;              /* the tick rounding is a state (tuning tick_m > 0) */
    double rho_m;          /* its estimate: the rounding at the speed window's start (m) */
    size_t last_speed_k;   /* the sample of the last speed update (SIZE_MAX: none yet) */
    double win_s;          /* the speed window T = update_stride·dt (s) */
    double dt_s;           /* the sample interval (s) */
} ekf_state;

/* the n×n matrix p (leading dimension n) made symmetric: the mean of its two triangles */
static void symmetrize(double *p, int n)
{
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < i; ++j) {
            const double m = 0.5 * (p[n * i + j] + p[n * j + i]);
            p[n * i + j] = m;
            p[n * j + i] = m;
        }
    }
}

static void init_p(const ins_ekf_tuning *t, double *p)
{
    if (t->p0_full != NULL) {
        memcpy(p, t->p0_full, NX * NX * sizeof *p);
        symmetrize(p, NX);
        return;
    }
    memset(p, 0, NX * NX * sizeof *p);
    for (int i = 0; i < NX; ++i) {
        p[NX * i + i] = t->p0_sigma[i] * t->p0_sigma[i];
    }
}

/* corrected input u = [ω − b_g, f − b_a] of sample k */
static void corrected_input(const ekf_state *s, const double *gyro, const double *fsp, size_t k,
                            double u[6])
{
    for (int i = 0; i < 3; ++i) {
        u[i] = gyro[3 * k + i] - s->bg[i];
        u[3 + i] = fsp[3 * k + i] - s->ba[i];
    }
}

/* Gauss–Markov transition φ and driving variance per step of density q, time τ. */
static void gauss_markov(double q, double tau_s, double dt_s, double *phi, double *var)
{
    if (isinf(tau_s)) {
        *phi = 1.0;
        *var = q * q * dt_s;
        return;
    }
    *phi = exp(-dt_s / tau_s);
    *var = q * q * 0.5 * tau_s * -expm1(-2.0 * dt_s / tau_s);
}

/* transition Φ (16×16) and process noise Q of one step from the mechanism's Jacobians */
static void transition(const ins_ekf_tuning *t, double dt_s, const double a[81],
                       const double b0[54], const double b1[54], double *phi, double *q)
{
    memset(phi, 0, NX * NX * sizeof *phi);
    memset(q, 0, NX * NX * sizeof *q);
    double g[54], w[6];
    for (int i = 0; i < 54; ++i) {
        g[i] = b0[i] + b1[i];
    }
    for (int j = 0; j < 3; ++j) { /* per-sample variance of white noise: q²·fs */
        w[j] = t->gyro_arw_rad_rts[j] * t->gyro_arw_rad_rts[j] / dt_s;
        w[3 + j] = t->accel_vrw_mps_rts[j] * t->accel_vrw_mps_rts[j] / dt_s;
    }
    for (int i = 0; i < 9; ++i) {
        memcpy(phi + NX * i, a + 9 * i, 9 * sizeof *phi);
        for (int j = 0; j < 6; ++j) {
            phi[NX * i + 9 + j] = -g[6 * i + j];
        }
        for (int j = 0; j < 9; ++j) {
            double s = 0.0;
            for (int u = 0; u < 6; ++u) {
                s += g[6 * i + u] * w[u] * g[6 * j + u];
            }
            q[NX * i + j] = s;
        }
    }
    for (int j = 0; j < 3; ++j) {
        double f, v;
        gauss_markov(t->gyro_bias_rw_radps_rts[j], t->gyro_bias_tau_s, dt_s, &f, &v);
        phi[NX * (9 + j) + 9 + j] = f;
        q[NX * (9 + j) + 9 + j] = v;
        gauss_markov(t->accel_bias_rw_mps2_rts[j], t->accel_bias_tau_s, dt_s, &f, &v);
        phi[NX * (12 + j) + 12 + j] = f;
        q[NX * (12 + j) + 12 + j] = v;
    }
    phi[NX * INS_EKF_SF + INS_EKF_SF] = 1.0;
    q[NX * INS_EKF_SF + INS_EKF_SF] = t->sf_rw_rts * t->sf_rw_rts * dt_s;
}

/*
 * The white input noise that carries the signal-proportional input errors (ins_ekf.h,
 * input_rel_sigma): per-sample variance span·Σ_j (σ_ij·(u_j − ref_j))²/dt on input i at the
 * step's mean corrected input u, through the step's input Jacobian B0 + B1 into Q's
 * navigation block. A random constant c times a signal x integrates to (c·∫x)², which
 * Cauchy–Schwarz bounds by σ_c²·t·∫x² ≤ σ_c²·span·∫x² for t ≤ span: the white noise's.
 */
static void add_input_error_noise(const ins_ekf_tuning *t, double dt_s, double span_s,
                                  const double u[6], const double b0[54], const double b1[54],
                                  double *q)
{
    double w[6], any = 0.0;
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int j = 0; j < 6; ++j) {
            const double e = t->input_rel_sigma[i][j] * (u[j] - t->input_ref[j]);
            s += e * e;
        }
        w[i] = span_s * s / dt_s;
        any += w[i];
    }
    if (!(any > 0.0)) {
        return;
    }
    for (int i = 0; i < 9; ++i) {
        for (int j = 0; j < 9; ++j) {
            double s = 0.0;
            for (int v = 0; v < 6; ++v) {
                s += (b0[6 * i + v] + b1[6 * i + v]) * w[v] * (b0[6 * j + v] + b1[6 * j + v]);
            }
            q[NX * i + j] += s;
        }
    }
}

/*
 * P = Φ P Φᵀ + Q. Φ is mostly zeros (the bias and scale-factor rows are diagonal, no
 * navigation row reaches the scale factor): each row's nonzero columns are listed first and
 * only their terms summed, in the dense product's order. The terms left out are ±0, and
 * x + ±0 is x for the sums here (they start at +0 or at Q's entry and never hold −0), so the
 * result has the dense product's bits (golden unchanged). Each product runs a whole row
 * (Φ P) or column (of (Φ P) Φᵀ, through the transpose of Φ P) at once, so that each entry's
 * sum keeps its order and the compiler can vectorize across the entries.
 */
static void propagate_cov(const double *phi, const double *q, double *p)
{
    int nz[NX][NX], n_nz[NX];
    for (int i = 0; i < NX; ++i) {
        n_nz[i] = 0;
        for (int k = 0; k < NX; ++k) {
            if (phi[NX * i + k] != 0.0) {
                nz[i][n_nz[i]++] = k;
            }
        }
    }
    double tmp_t[NX * NX]; /* (Φ P)ᵀ */
    for (int i = 0; i < NX; ++i) {
        double row[NX] = {0.0};
        for (int m = 0; m < n_nz[i]; ++m) {
            const double f = phi[NX * i + nz[i][m]];
            const double *pk = p + NX * nz[i][m];
            for (int j = 0; j < NX; ++j) {
                row[j] += f * pk[j];
            }
        }
        for (int j = 0; j < NX; ++j) {
            tmp_t[NX * j + i] = row[j];
        }
    }
    for (int j = 0; j < NX; ++j) {
        double col[NX];
        for (int i = j; i < NX; ++i) {
            col[i] = q[NX * i + j];
        }
        for (int m = 0; m < n_nz[j]; ++m) {
            const double f = phi[NX * j + nz[j][m]];
            const double *tk = tmp_t + NX * nz[j][m];
            for (int i = j; i < NX; ++i) {
                col[i] += tk[i] * f;
            }
        }
        for (int i = j; i < NX; ++i) {
            p[NX * i + j] = col[i];
            p[NX * j + i] = col[i];
        }
    }
}

/*
 * Velocity of the rear-axle point in b, v_P = C_n^b v_n + ω̂ × l, and its
 * Jacobian rows h[3][16] with respect to e = truth − estimate.
 */
static void axle_velocity_heading(const ekf_state *s, const double w_radps[3], const double l[3],
                                  double v_p[3], double h[3][NX])
{
    const double psi = s->x.att_rad[2], c = cos(psi), sn = sin(psi);
    const double *v = s->x.v_n_mps;
    const double rz[3][3] = {{c, -sn, 0}, {sn, c, 0}, {0, 0, 1}};
    const double drz[3][3] = {{-sn, -c, 0}, {c, -sn, 0}, {0, 0, 0}};
    const double lw[3] = {-l[1], l[0], 0.0}; /* ∂(ω_z × l)/∂ω_z, horizontal */
    memset(h, 0, 3 * NX * sizeof h[0][0]);
    for (int i = 0; i < 3; ++i) {
        v_p[i] = rz[0][i] * v[0] + rz[1][i] * v[1] + rz[2][i] * v[2] + w_radps[2] * lw[i];
        for (int j = 0; j < 3; ++j) {
            h[i][INS_EKF_VEL + j] = rz[j][i];
        }
        h[i][INS_EKF_ATT + 2] = drz[0][i] * v[0] + drz[1][i] * v[1] + drz[2][i] * v[2];
        h[i][INS_EKF_BG + 2] = -lw[i]; /* truth ω_z = ω̂_z − δb_gz */
    }
}

static void axle_velocity(const ekf_state *s, const double w_radps[3], const double l[3],
                          double v_p[3], double h[3][NX])
{
    double c[3][3], dc[3][3][3];
    ins_dcm_from_euler(s->x.att_rad, c);
    ins_linear_dcm_partials(s->x.att_rad, dc);
    const double *v = s->x.v_n_mps;
    const double wxl[3] = {w_radps[1] * l[2] - w_radps[2] * l[1],
                           w_radps[2] * l[0] - w_radps[0] * l[2],
                           w_radps[0] * l[1] - w_radps[1] * l[0]};
    /* [l]×: truth ω = ω̂ − δb_g, so ∂(ω × l)/∂δb_g = −(−[l]×) = [l]× */
    const double lx[3][3] = {{0, -l[2], l[1]}, {l[2], 0, -l[0]}, {-l[1], l[0], 0}};
    memset(h, 0, 3 * NX * sizeof h[0][0]);
    for (int i = 0; i < 3; ++i) {
        v_p[i] = c[0][i] * v[0] + c[1][i] * v[1] + c[2][i] * v[2] + wxl[i];
        for (int j = 0; j < 3; ++j) {
            h[i][INS_EKF_VEL + j] = c[j][i];
            h[i][INS_EKF_ATT + j] = dc[j][0][i] * v[0] + dc[j][1][i] * v[1] + dc[j][2][i] * v[2];
            h[i][INS_EKF_BG + j] = lx[i][j];
        }
    }
}

/*
 * One scalar Joseph-form update of the n error states (n×n P, leading dimension n): innovation
 * y (already net of h·ê), row h, noise variance r. ê += K·y, P = (I − K hᵀ) P (I − K hᵀ)ᵀ +
 * r K Kᵀ; the gain K into k. Returns 0 when the innovation variance is not positive and finite.
 */
static int scalar_update(double *p, int n, double *e_hat, const double *h, double y, double r,
                         double *k, double *s_out)
{
    double ph[NXA], mh[NXA];
    double s = r;
    ins_mat_mul(p, h, ph, n, n, 1);
    for (int i = 0; i < n; ++i) {
        s += h[i] * ph[i];
    }
    if (!(s > 0.0) || !isfinite(s)) {
        return 0;
    }
    *s_out = s;
    for (int i = 0; i < n; ++i) {
        k[i] = ph[i] / s;
        e_hat[i] += k[i] * y;
    }
    /* M = P − K (P h)ᵀ; P' = M − (M h) Kᵀ + r K Kᵀ */
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            p[n * i + j] -= k[i] * ph[j];
        }
    }
    ins_mat_mul(p, h, mh, n, n, 1);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            p[n * i + j] += -mh[i] * k[j] + r * k[i] * k[j];
        }
    }
    symmetrize(p, n);
    return 1;
}

/* The states of the updates now: the 16, the receiver's three while carried, all 20 with the
 * tick rounding (the receiver's entries then 0 when not carried). */
static int n_states(const ekf_state *s)
{
    return s->tick ? NXA : NX + s->n_gm;
}

/* The full nx×nx covariance (leading dimension nx) of the 16 and the first nx − 16 states after
 * them, from their blocks. */
static void ext_join(const ekf_state *s, int nx, double *pa)
{
    const int ne = nx - NX;
    for (int i = 0; i < NX; ++i) {
        memcpy(pa + nx * i, s->p + NX * i, NX * sizeof *pa);
        memcpy(pa + nx * i + NX, s->p_xg + NEXT * i, (size_t)ne * sizeof *pa);
    }
    for (int i = 0; i < ne; ++i) {
        for (int j = 0; j < NX; ++j) {
            pa[nx * (NX + i) + j] = s->p_xg[NEXT * j + i];
        }
        memcpy(pa + nx * (NX + i) + NX, s->p_gg + NEXT * i, (size_t)ne * sizeof *pa);
    }
}

/* The blocks back from the (symmetric) nx×nx covariance pa. */
static void ext_split(ekf_state *s, int nx, const double *pa)
{
    const int ne = nx - NX;
    for (int i = 0; i < NX; ++i) {
        memcpy(s->p + NX * i, pa + nx * i, NX * sizeof *pa);
        memcpy(s->p_xg + NEXT * i, pa + nx * i + NX, (size_t)ne * sizeof *pa);
    }
    for (int i = 0; i < ne; ++i) {
        memcpy(s->p_gg + NEXT * i, pa + nx * (NX + i) + NX, (size_t)ne * sizeof *pa);
    }
}

/* The tick rounding ρ from its prior (ins_ekf.h): estimate tick/2, variance tick²/12,
 * uncorrelated with the others. */
static void tick_reset(ekf_state *s, double tick_m)
{
    const int r = TICK - NX;
    s->rho_m = 0.5 * tick_m;
    for (int i = 0; i < NX; ++i) {
        s->p_xg[NEXT * i + r] = 0.0;
    }
    for (int i = 0; i < NEXT; ++i) {
        s->p_gg[NEXT * i + r] = s->p_gg[NEXT * r + i] = 0.0;
    }
    s->p_gg[NEXT * r + r] = tick_m * tick_m / 12.0;
}

/* The receiver's states dropped after the last fix (ins_ekf.h): their entries 0, so that an
 * update of the 20 with the tick rounding leaves them out exactly. */
static void gm_drop(ekf_state *s)
{
    s->n_gm = 0;
    for (int i = 0; i < NGM; ++i) {
        s->gm_m[i] = 0.0;
        for (int j = 0; j < NX; ++j) {
            s->p_xg[NEXT * j + i] = 0.0;
        }
        for (int j = 0; j < NEXT; ++j) {
            s->p_gg[NEXT * i + j] = s->p_gg[NEXT * j + i] = 0.0;
        }
    }
}

/*
 * The states after the 16 over one interval of span_s whose transition of the 16 is phi: no row
 * of the 16 reaches them and theirs reach none. The receiver's Gauss–Markov states: ĝ ← φ·ĝ,
 * P_xg ← Φ·P_xg·φ, P_gg ← φ·P_gg·φ + q with φ = e^(−T/τ) and q = σ²·(1 − φ²) over the
 * interval's T (φ diagonal), exact for any T; the tick rounding is constant (φ = 1, no noise).
 * Nothing when the run has none.
 */
static void ext_propagate(ekf_state *s, const double *phi, double span_s)
{
    if (s->n_gm == 0 && !s->tick) {
        return;
    }
    const double f = s->n_gm > 0 ? exp(-span_s / s->gm_tau_s) : 1.0;
    const double q = s->n_gm > 0 ? -expm1(-2.0 * span_s / s->gm_tau_s) : 0.0;
    double fe[NEXT], t[NX * NEXT];
    for (int j = 0; j < NEXT; ++j) {
        fe[j] = j < NGM ? f : 1.0;
    }
    for (int i = 0; i < NX; ++i) {
        for (int j = 0; j < NEXT; ++j) {
            double sum = 0.0;
            for (int m = 0; m < NX; ++m) {
                sum += phi[NX * i + m] * s->p_xg[NEXT * m + j];
            }
            t[NEXT * i + j] = sum * fe[j];
        }
    }
    memcpy(s->p_xg, t, sizeof t);
    for (int i = 0; i < NEXT; ++i) {
        for (int j = 0; j < NEXT; ++j) {
            s->p_gg[NEXT * i + j] *= fe[i] * fe[j];
        }
    }
    for (int i = 0; i < s->n_gm; ++i) {
        s->p_gg[NEXT * i + i] += s->gm_var_m2[i] * q;
        s->gm_m[i] *= f;
    }
}

static void inject(ekf_state *s, const double *e_hat)
{
    for (int i = 0; i < s->n_gm; ++i) {
        s->gm_m[i] += e_hat[INS_EKF_GM + i];
    }
    for (int i = 0; i < 3; ++i) {
        s->x.p_n_m[i] += e_hat[INS_EKF_POS + i];
        s->x.v_n_mps[i] += e_hat[INS_EKF_VEL + i];
        s->x.att_rad[i] += e_hat[INS_EKF_ATT + i];
        s->bg[i] += e_hat[INS_EKF_BG + i];
        s->ba[i] += e_hat[INS_EKF_BA + i];
    }
    s->sf += e_hat[INS_EKF_SF];
    if (s->tick) {
        s->rho_m += e_hat[TICK];
    }
}

/* The scalar measurements of one update: row (16 entries, 19 with the receiver's states, 20
 * with the tick rounding; the rest 0), measured z, predicted ẑ, noise variance r and the kind
 * (INS_EKF_MEAS_*) of each of the first m; swap the one whose window's end rounding replaces ρ
 * (−1: none), of a tick of tick_m (m) over a window of win_s (s). */
typedef struct meas_set {
    int m;
    int meas[6];
    double rows[6][NXA], z[6], zhat[6], r[6];
    int swap;
    double tick_m, win_s;
} meas_set;

/*
 * After the tick-counted speed update of gain k, innovation y and its variance sv (the rounding
 * at the window's end r_b, prior mean tick/2 and variance V, in it as −r_b/T): ρ becomes r_b.
 * Its posterior (the joint Gaussian update of the states and r_b): estimate tick/2 + g·y with
 * g = −V/(T·sv), covariance K·V/T with each other state and V − V²/(T²·sv) itself. In p (nx×nx,
 * nx = 20) and ê, whose ρ entry is then the new ρ's error estimate about the nominal tick/2;
 * k[TICK] becomes g (what the covariance analysis reads, ins_ekf.h).
 */
static void tick_swap(ekf_state *s, const meas_set *ms, double *p, int nx, double *e_hat, double *k,
                      double y, double sv)
{
    const double v = ms->tick_m * ms->tick_m / 12.0, t = ms->win_s;
    const double g = -v / (t * sv);
    for (int j = 0; j < nx; ++j) {
        p[nx * TICK + j] = p[nx * j + TICK] = k[j] * v / t;
    }
    p[nx * TICK + TICK] = v - v * v / (t * t * sv);
    s->rho_m = 0.5 * ms->tick_m;
    e_hat[TICK] = g * y;
    k[TICK] = g;
}

/*
 * The m updates of ms one after the other, each on its innovation net of the ê so far, then ê
 * into the state; each gain to out->on_gain at sample k (out NULL: none). With the receiver's
 * states the updates are of the 19 (P joined from its blocks and split again). Returns 0, or −1
 * with "WHO innovation variance not positive ..." when one is not positive and finite.
 */
static int apply_meas(ekf_state *s, const meas_set *ms, size_t k, double time_s, const char *who,
                      const ins_ekf_out *out, ins_err *err)
{
    const int nx = n_states(s);
    double e_hat[NXA] = {0}, gain[NXA], pa[NXA * NXA], *p = s->p;
    if (nx > NX) {
        ext_join(s, nx, pa);
        p = pa;
    }
    for (int i = 0; i < ms->m; ++i) {
        double y = ms->z[i] - ms->zhat[i], sv = 0.0;
        for (int j = 0; j < nx; ++j) {
            y -= ms->rows[i][j] * e_hat[j];
        }
        if (!scalar_update(p, nx, e_hat, ms->rows[i], y, ms->r[i], gain, &sv)) {
            ins_err_set(err, "%s innovation variance not positive and finite at t = %.6g s", who,
                        time_s);
            return -1;
        }
        if (i == ms->swap) {
            tick_swap(s, ms, p, nx, e_hat, gain, y, sv);
        }
        if (out != NULL && out->on_gain != NULL) {
            out->on_gain(out->ctx, k, ms->meas[i], gain, ms->rows[i]);
        }
    }
    if (nx > NX) {
        ext_split(s, nx, pa);
    }
    inject(s, e_hat);
    return 0;
}

/*
 * The rear axle's side slip a linear single-track car has in a steady turn at the filter's own
 * speed v̂_x and yaw rate ω̂_z: the rear lateral force m·a_y·a/L over the cornering stiffness C_r
 * is the slip angle α_r, the lateral velocity α_r·v̂_x with a_y = v̂_x·ω̂_z (doc/ekf.md
 * "Tuning"): c·v̂_x²·|ω̂_z|. 0 when the gain is 0.
 */
static double rear_side_slip_mps(const ins_ekf_tuning *t, double vx_mps, double wz_radps)
{
    return t->nhc_slip_gain_s2pm * vx_mps * vx_mps * fabs(wz_radps);
}

/*
 * The yaw rate of the slip term at update sample k: the sample's own w_z (nhc_slip_lag_samples
 * 0), or the largest |mean of gyro z − b̂_gz| over the update intervals (j − M, j] ending at
 * j = k, k − M, ... ≥ k − lag (M the update stride), less nhc_slip_floor_radps: the
 * truth's slip follows the yaw rate about 0.1 s late, and the interval mean and the floor keep
 * the white gyro noise out of the σ (a σ that follows the noise makes the gain depend on it).
 */
static double slip_yaw_rate_radps(const ins_ekf_tuning *t, const double *gyro, size_t k,
                                  double bg_z_radps, double wz_radps)
{
    const size_t lag = t->nhc_slip_lag_samples, m = t->update_stride;
    if (lag == 0) {
        return wz_radps;
    }
    double worst = 0.0;
    for (size_t back = 0; back <= lag && back <= k; back += m) {
        const size_t j = k - back, first = j + 1 > m ? j + 1 - m : 0, len = j + 1 - first;
        double sum = 0.0;
        for (size_t i = first; i <= j; ++i) {
            sum += gyro[3 * i + 2];
        }
        /* an interval cut by the run's start has fewer samples: its noise floor is larger */
        const double floor_radps = t->nhc_slip_floor_radps * sqrt((double)m / (double)len);
        worst = fmax(worst, fabs(sum / (double)len - bg_z_radps) - floor_radps);
    }
    return worst;
}

/*
 * The tick rounding in the speed update i of ms at sample k (ins_ekf.h, INS_EKF_TICK): ρ from its
 * prior unless the last speed update was one window before; the prediction's (ρ̂ − tick/2)/T,
 * the row's 1/T, the end rounding's variance tick²/(12·T²) in the noise, and the swap after it.
 */
static void tick_speed(const ins_ekf_tuning *t, ekf_state *s, size_t k, meas_set *ms, int i)
{
    const double win_s = s->win_s;
    if (s->last_speed_k == SIZE_MAX || s->last_speed_k + t->update_stride != k) {
        tick_reset(s, t->tick_m);
    }
    s->last_speed_k = k;
    ms->rows[i][TICK] = 1.0 / win_s;
    ms->zhat[i] += (s->rho_m - 0.5 * t->tick_m) / win_s;
    ms->r[i] += t->tick_m * t->tick_m / (12.0 * win_s * win_s);
    ms->swap = i;
    ms->tick_m = t->tick_m;
    ms->win_s = win_s;
}

/*
 * The braking slip in the speed row i of ms at sample k (ins_ekf_tuning.slip_model): â_x = a·f̂,
 * a = [cθ, sθ·sφ, sθ·cφ] the first row of Ry(θ)·Rx(φ) (the heading frame's forward direction in
 * b), f̂ = f − b̂_a; the prediction times (1 + κ(â_x)); the row: the rest times (1 + κ), on the
 * accelerometer bias −c·a and on roll and pitch c·∂a/∂(φ, θ)·f̂, c = (1 + ŝ)·v_P,x·κ'(â_x); the
 * variance c²·Σ_j a_j²·q_j²/dt of the accelerometer's white noise in â_x.
 */
static void slip_speed(const ins_ekf_tuning *t, const ekf_state *s, const double *fsp, size_t k,
                       double vx_mps, meas_set *ms, int i)
{
    const double phi = s->x.att_rad[0], theta = s->x.att_rad[1];
    const double cp = cos(phi), sp = sin(phi), ct = cos(theta), st = sin(theta);
    const double a[3] = {ct, st * sp, st * cp};
    const double da_dphi[3] = {0.0, st * cp, -st * sp}, da_dtheta[3] = {-st, ct * sp, ct * cp};
    double ax = 0.0, dphi = 0.0, dtheta = 0.0, noise = 0.0;
    for (int j = 0; j < 3; ++j) {
        const double f = fsp[3 * k + j] - s->ba[j];
        ax += a[j] * f;
        dphi += da_dphi[j] * f;
        dtheta += da_dtheta[j] * f;
        noise += a[j] * a[j] * t->accel_vrw_mps_rts[j] * t->accel_vrw_mps_rts[j];
    }
    double dkappa = 0.0;
    const double kappa = ins_odo_rear_slip(t->slip_model, ax, t->slip_g_mps2, &dkappa);
    const double c = (1.0 + s->sf) * vx_mps * dkappa;
    for (int j = 0; j < NX; ++j) {
        ms->rows[i][j] *= 1.0 + kappa;
    }
    for (int j = 0; j < 3; ++j) {
        ms->rows[i][INS_EKF_BA + j] = -c * a[j];
    }
    ms->rows[i][INS_EKF_ATT] += c * dphi;
    ms->rows[i][INS_EKF_ATT + 1] += c * dtheta;
    ms->zhat[i] *= 1.0 + kappa;
    ms->r[i] += c * c * noise / s->dt_s;
}

/* the measurement update at sample k; returns 1 when one was made, −1 on failure */
static int update(const ins_ekf_tuning *t, ekf_state *s, const double *gyro, const double *fsp,
                  size_t k, const double *speed, const double *nhc, double time_s,
                  const ins_ekf_out *out, ins_err *err)
{
    const int have_speed = t->use_speed && speed != NULL && !isnan(speed[k]);
    if (!have_speed && !t->use_nhc) {
        return 0;
    }
    double w[3], v_p[3], h[3][NX];
    for (int i = 0; i < 3; ++i) {
        w[i] = gyro[3 * k + i] - s->bg[i];
    }
    if (t->frame == INS_EKF_FRAME_HEADING) {
        axle_velocity_heading(s, w, t->lever_rear_axle_b_m, v_p, h);
    } else {
        axle_velocity(s, w, t->lever_rear_axle_b_m, v_p, h);
    }
    meas_set ms = {.m = 0, .swap = -1}; /* the receiver's columns 0 */
    int m = 0;
    if (have_speed) {
        ms.meas[m] = INS_EKF_MEAS_SPEED;
        for (int j = 0; j < NX; ++j) {
            ms.rows[m][j] = (1.0 + s->sf) * h[0][j];
        }
        ms.rows[m][INS_EKF_SF] = v_p[0];
        ms.z[m] = speed[k];
        ms.zhat[m] = (1.0 + s->sf) * v_p[0];
        ms.r[m] = t->speed_sigma_mps * t->speed_sigma_mps;
        if (t->slip_model != NULL) {
            slip_speed(t, s, fsp, k, v_p[0], &ms, m);
        }
        if (s->tick) {
            tick_speed(t, s, k, &ms, m);
        }
        ++m;
    }
    if (t->use_nhc) {
        const double slip_mps =
            rear_side_slip_mps(t, v_p[0], slip_yaw_rate_radps(t, gyro, k, s->bg[2], w[2]));
        for (int c = 1; c <= 2; ++c) {
            ms.meas[m] = c == 1 ? INS_EKF_MEAS_NHC_LAT : INS_EKF_MEAS_NHC_VERT;
            memcpy(ms.rows[m], h[c], sizeof h[c]);
            ms.z[m] = nhc != NULL ? nhc[2 * k + c - 1] : 0.0;
            ms.zhat[m] = v_p[c];
            ms.r[m++] = t->nhc_sigma_mps * t->nhc_sigma_mps + (c == 1 ? slip_mps * slip_mps : 0.0);
        }
    }
    ms.m = m;
    return apply_meas(s, &ms, k, time_s, "ekf:", out, err) == 0 ? 1 : -1;
}

static void emit(const ekf_state *s, size_t k, int updated, const ins_ekf_out *out)
{
    if (out == NULL) {
        return;
    }
    if (out->x_est != NULL) {
        out->x_est[k] = s->x;
    }
    if (out->p_est_m != NULL) {
        memcpy(out->p_est_m + 3 * k, s->x.p_n_m, 3 * sizeof(double));
    }
    if (out->p_diag != NULL) {
        for (int i = 0; i < NX; ++i) {
            out->p_diag[NX * k + i] = s->p[NX * i + i];
        }
    }
    if (out->p_pos != NULL) {
        for (int i = 0; i < 3; ++i) {
            memcpy(out->p_pos + 9 * k + 3 * i, s->p + NX * i, 3 * sizeof(double));
        }
    }
    if (out->aux_est != NULL) {
        double *a = out->aux_est + 7 * k;
        memcpy(a, s->bg, 3 * sizeof *a);
        memcpy(a + 3, s->ba, 3 * sizeof *a);
        a[6] = s->sf;
    }
    if (out->on_sample != NULL) {
        ins_ekf_sample smp = {.x = s->x, .sf = s->sf, .p = s->p, .updated = updated};
        memcpy(smp.bg_radps, s->bg, sizeof smp.bg_radps);
        memcpy(smp.ba_mps2, s->ba, sizeof smp.ba_mps2);
        out->on_sample(out->ctx, k, &smp);
    }
}

/* The propagation interval of P not yet made: from sample k0 (estimate x0) over len steps, the
 * sums of the corrected inputs at the steps' starts (su0) and ends (su1). */
typedef struct cov_interval {
    size_t k0, len;
    ins_nav_state x0;
    double su0[6], su1[6];
} cov_interval;

/* propagate the nominal state from sample k to k+1; the step joins the interval iv */
static ins_status predict(const ins_strapdown_cfg *cfg, ekf_state *s, const double *gyro,
                          const double *fsp, size_t k, cov_interval *iv, ins_err *err)
{
    double u0[6], u1[6], g2[6], f2[6];
    corrected_input(s, gyro, fsp, k, u0);
    corrected_input(s, gyro, fsp, k + 1, u1);
    if (iv->len++ == 0) {
        iv->k0 = k;
        iv->x0 = s->x;
        memcpy(iv->su0, u0, sizeof u0);
        memcpy(iv->su1, u1, sizeof u1);
    } else {
        for (int i = 0; i < 6; ++i) {
            iv->su0[i] += u0[i];
            iv->su1[i] += u1[i];
        }
    }
    memcpy(g2, u0, 3 * sizeof *g2);
    memcpy(g2 + 3, u1, 3 * sizeof *g2);
    memcpy(f2, u0 + 3, 3 * sizeof *f2);
    memcpy(f2 + 3, u1 + 3, 3 * sizeof *f2);
    ins_strapdown_cfg step_cfg = *cfg;
    step_cfg.t0_s = cfg->t0_s + (double)k * cfg->dt_s;
    ins_nav_state next;
    const ins_status st =
        ins_strapdown_euler_run(&step_cfg, &s->x, 2, g2, f2, NULL, &next, NULL, NULL, err);
    if (st == INS_OK) {
        s->x = next;
    }
    return st;
}

/*
 * P over the interval iv (none when empty): one mechanism step of its length T = len·dt from
 * its first estimate, with its inputs linear from the mean of the steps' start inputs to the
 * mean of their end inputs (so their mean is the interval's trapezoidal mean), gives Φ, and Q
 * the white noise over T through the same input Jacobian (transition). For len = 1 this is
 * the step's own transition, bit for bit.
 */
static void propagate_interval(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg, double span_s,
                               ekf_state *s, cov_interval *iv, const ins_ekf_out *out)
{
    if (iv->len == 0) {
        return;
    }
    double u0[6], u1[6], um[6];
    for (int i = 0; i < 6; ++i) {
        u0[i] = iv->su0[i] / (double)iv->len;
        u1[i] = iv->su1[i] / (double)iv->len;
        um[i] = 0.5 * (u0[i] + u1[i]);
    }
    ins_strapdown_cfg int_cfg = *cfg;
    int_cfg.dt_s = (double)iv->len * cfg->dt_s;
    double a[81], b0[54], b1[54], phi[NX * NX], q[NX * NX];
    ins_linear_step_at(&int_cfg, &iv->x0, u0, u1, a, b0, b1);
    transition(t, int_cfg.dt_s, a, b0, b1, phi, q);
    add_input_error_noise(t, int_cfg.dt_s, span_s, um, b0, b1, q);
    propagate_cov(phi, q, s->p);
    ext_propagate(s, phi, int_cfg.dt_s);
    if (out != NULL && out->on_step != NULL) {
        out->on_step(out->ctx, iv->k0, phi, b0, b1);
    }
    iv->len = 0;
}

ins_status ins_ekf_run(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                       const ins_nav_state *x0_est, size_t n, const double *gyro_radps,
                       const double *fsp_mps2, const double *speed_meas_mps, const ins_ekf_out *out,
                       ins_err *err)
{
    return ins_ekf_run_nhc(t, cfg, x0_est, n, gyro_radps, fsp_mps2, speed_meas_mps, NULL, out, err);
}

ins_status ins_ekf_run_nhc(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                           const ins_nav_state *x0_est, size_t n, const double *gyro_radps,
                           const double *fsp_mps2, const double *speed_meas_mps,
                           const double *nhc_meas_mps, const ins_ekf_out *out, ins_err *err)
{
    return ins_ekf_run_gnss(t, cfg, x0_est, n, gyro_radps, fsp_mps2, speed_meas_mps, nhc_meas_mps,
                            NULL, out, err);
}

/* ---- GNSS updates (ins_ekf_run_gnss) ---- */

/* What the GNSS update needs of sample k: the mechanism's increments summed from sample 0
 * (the corrections left out), the antenna's offsets Ĉ·l and Ĉ·(ω̂ × l) of the estimate. */
typedef struct gnss_hist {
    double cum_p[3], cum_v[3], lev_p[3], lev_v[3];
    double att_rad[3], w_radps[3]; /* the estimate's attitude and corrected rate (on_gnss) */
} gnss_hist;

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* sample k's entry h from the previous one (NULL at k = 0) and the step's increments */
static void gnss_record(const ekf_state *s, const double *gyro, size_t k, const double l[3],
                        const gnss_hist *prev, const double inc_p[3], const double inc_v[3],
                        gnss_hist *h)
{
    double c[3][3], w[3], wxl[3];
    ins_dcm_from_euler(s->x.att_rad, c);
    for (int i = 0; i < 3; ++i) {
        w[i] = gyro[3 * k + i] - s->bg[i];
    }
    cross3(w, l, wxl);
    for (int i = 0; i < 3; ++i) {
        h->cum_p[i] = (prev != NULL ? prev->cum_p[i] : 0.0) + inc_p[i];
        h->cum_v[i] = (prev != NULL ? prev->cum_v[i] : 0.0) + inc_v[i];
        h->lev_p[i] = c[i][0] * l[0] + c[i][1] * l[1] + c[i][2] * l[2];
        h->lev_v[i] = c[i][0] * wxl[0] + c[i][1] * wxl[1] + c[i][2] * wxl[2];
        h->att_rad[i] = s->x.att_rad[i];
        h->w_radps[i] = w[i];
    }
}

/* The six rows of a fix (ins_ekf.h, ins_ekf_run_gnss) about the estimate at the sample of
 * gyro sample w_radps (corrected), latency lat_s; with the receiver's Gauss–Markov states, 1 in
 * their columns of the position rows. */
static void gnss_rows(const ekf_state *s, const double w_radps[3], const double l[3], double lat_s,
                      double rows[6][NXA])
{
    double c[3][3], dc[3][3][3], wxl[3];
    ins_dcm_from_euler(s->x.att_rad, c);
    ins_linear_dcm_partials(s->x.att_rad, dc);
    cross3(w_radps, l, wxl);
    const double lx[3][3] = {{0, -l[2], l[1]}, {l[2], 0, -l[0]}, {-l[1], l[0], 0}};
    memset(rows, 0, 6 * NXA * sizeof rows[0][0]);
    for (int i = 0; i < 3; ++i) {
        rows[i][INS_EKF_POS + i] = 1.0;
        if (s->n_gm > 0) {
            rows[i][INS_EKF_GM + i] = 1.0;
        }
        rows[i][INS_EKF_VEL + i] = -lat_s;
        rows[3 + i][INS_EKF_VEL + i] = 1.0;
        for (int j = 0; j < 3; ++j) {
            double sp = 0.0, sv = 0.0, sb = 0.0;
            for (int m = 0; m < 3; ++m) {
                sp += dc[j][i][m] * l[m];
                sv += dc[j][i][m] * wxl[m];
                sb += c[i][m] * lx[m][j];
            }
            rows[i][INS_EKF_ATT + j] = sp;
            rows[3 + i][INS_EKF_ATT + j] = sv;
            rows[3 + i][INS_EKF_BG + j] = sb;
        }
    }
}

/* The prediction's dependence on the estimate at k_meas (on_gnss): the attitude and gyro-bias
 * columns of the rows about the state recorded then, latency 0. */
static void gnss_rows_meas(const gnss_hist *then, const double l[3], const ins_ekf_out *out,
                           size_t k, size_t k_meas)
{
    ekf_state at = {0}; /* no Gauss–Markov states: their columns are not read at k_meas */
    double rows[6][NXA], rows16[6][NX];
    memcpy(at.x.att_rad, then->att_rad, sizeof at.x.att_rad);
    gnss_rows(&at, then->w_radps, l, 0.0, rows);
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < NX; ++j) {
            rows16[i][j] = j < INS_EKF_ATT ? 0.0 : rows[i][j];
        }
    }
    out->on_gnss(out->ctx, k, k_meas, &rows16[0][0]);
}

/* the update of fix f at sample k (entries now of k, then of f->k_meas); 0, or −1 on failure */
static int gnss_update(ekf_state *s, const ins_ekf_gnss *g, const ins_gnss_fix *f,
                       const gnss_hist *now, const gnss_hist *then, const double *gyro, size_t k,
                       double dt_s, double time_s, const ins_ekf_out *out, ins_err *err)
{
    double w[3];
    meas_set ms = {.m = 6, .swap = -1};
    for (int i = 0; i < 3; ++i) {
        w[i] = gyro[3 * k + i] - s->bg[i];
    }
    gnss_rows(s, w, g->lever_b_m, (double)g->latency_samples * dt_s, ms.rows);
    if (out != NULL && out->on_gnss != NULL) {
        gnss_rows_meas(then, g->lever_b_m, out, k, f->k_meas);
    }
    for (int i = 0; i < 6; ++i) {
        ms.meas[i] = INS_EKF_MEAS_GNSS + i;
    }
    for (int i = 0; i < 3; ++i) {
        ms.zhat[i] = s->x.p_n_m[i] - (now->cum_p[i] - then->cum_p[i]) + then->lev_p[i];
        if (s->n_gm > 0) {
            ms.zhat[i] += s->gm_m[i];
        }
        ms.zhat[3 + i] = s->x.v_n_mps[i] - (now->cum_v[i] - then->cum_v[i]) + then->lev_v[i];
        ms.z[i] = f->p_n_m[i];
        ms.z[3 + i] = f->v_n_mps[i];
        ms.r[i] = g->pos_sigma_m[i] * g->pos_sigma_m[i];
        ms.r[3 + i] = g->vel_sigma_mps[i] * g->vel_sigma_mps[i];
    }
    return apply_meas(s, &ms, k, time_s, "ekf: GNSS", out, err);
}

/* 1 when the receiver's Gauss–Markov error is to be carried as states: a σ above 0 */
static int gnss_has_gm(const ins_ekf_gnss *g)
{
    return g->gm_sigma_m[0] > 0.0 || g->gm_sigma_m[1] > 0.0 || g->gm_sigma_m[2] > 0.0;
}

static ins_status gnss_check(const ins_ekf_gnss *g, size_t n, ins_err *err)
{
    const int gm = gnss_has_gm(g);
    for (int i = 0; i < 3; ++i) {
        /* the innovation variance of a position fix holds the Gauss–Markov σ² when it is a state */
        const int pos_ok =
            g->pos_sigma_m[i] > 0.0 || (g->pos_sigma_m[i] == 0.0 && gm && g->gm_sigma_m[i] > 0.0);
        if (!pos_ok || !(g->vel_sigma_mps[i] > 0.0) ||
            !isfinite(g->pos_sigma_m[i] + g->vel_sigma_mps[i])) {
            ins_err_set(err, "ekf: GNSS 1-sigma of axis %d not positive and finite", i);
            return INS_ERR_INPUT;
        }
        if (!(g->gm_sigma_m[i] >= 0.0) || !isfinite(g->gm_sigma_m[i])) {
            ins_err_set(err,
                        "ekf: GNSS Gauss-Markov 1-sigma of axis %d = %g (expected a finite "
                        "value >= 0 m)",
                        i, g->gm_sigma_m[i]);
            return INS_ERR_INPUT;
        }
    }
    if (gm && (!(g->gm_tau_s > 0.0) || !isfinite(g->gm_tau_s))) {
        ins_err_set(err, "ekf: GNSS gm_tau_s = %g (expected a finite time > 0 s)", g->gm_tau_s);
        return INS_ERR_INPUT;
    }
    for (size_t j = 0; j < g->n_fix; ++j) {
        const ins_gnss_fix *f = &g->fix[j];
        if (f->k_avail >= n || f->k_avail != f->k_meas + g->latency_samples ||
            (j > 0 && f->k_avail < g->fix[j - 1].k_avail)) {
            ins_err_set(err,
                        "ekf: GNSS fix %zu (measured at sample %zu, arriving at %zu) is out of "
                        "order, beyond the %zu samples, or not %zu samples late",
                        j, f->k_meas, f->k_avail, n, g->latency_samples);
            return INS_ERR_INPUT;
        }
    }
    return INS_OK;
}

/* The fixes arriving at k: their updates (after the history entry of k). 1 when one was made,
 * −1 on failure. */
static int gnss_at(ekf_state *s, const ins_ekf_gnss *g, const gnss_hist *hist, size_t ring,
                   size_t *next, const double *gyro, size_t k, double dt_s, double time_s,
                   const ins_ekf_out *out, ins_err *err)
{
    int made = 0;
    while (*next < g->n_fix && g->fix[*next].k_avail == k) {
        const ins_gnss_fix *f = &g->fix[(*next)++];
        if (gnss_update(s, g, f, &hist[k % ring], &hist[f->k_meas % ring], gyro, k, dt_s, time_s,
                        out, err) < 0) {
            return -1;
        }
        made = 1;
    }
    return made;
}

/* Whether sample k may update (update, gnss_at): a wheel-speed or NHC update or a fix. */
static int update_due(const ins_ekf_tuning *t, const double *speed, const ins_ekf_gnss *g,
                      size_t next_fix, size_t k)
{
    const int odo = k % t->update_stride == 0 && (g == NULL || g->odo_end == 0 || k < g->odo_end) &&
                    ((t->use_speed && speed != NULL && !isnan(speed[k])) || t->use_nhc);
    return odo || (g != NULL && next_fix < g->n_fix && g->fix[next_fix].k_avail == k);
}

/* The receiver's Gauss–Markov states at the start (ins_ekf.h): estimate 0, P0 = σ² on the
 * diagonal (stationary), uncorrelated with the 16; gm_propagate takes them over an interval. */
static void gm_init(ekf_state *s, const ins_ekf_gnss *g)
{
    s->n_gm = NGM;
    s->gm_tau_s = g->gm_tau_s;
    for (int i = 0; i < NGM; ++i) {
        const double var = g->gm_sigma_m[i] * g->gm_sigma_m[i];
        s->gm_m[i] = 0.0;
        s->gm_var_m2[i] = var;
        for (int j = 0; j < NGM; ++j) {
            s->p_gg[NEXT * i + j] = i == j ? var : 0.0;
        }
    }
    memset(s->p_xg, 0, sizeof s->p_xg);
}

/* The filter's state at the start: the estimate x0 and sf0, P0, the receiver's states when gm
 * is not NULL (its fixes carry them), the tick rounding from its prior when tick_m > 0. */
static void state_init(const ins_ekf_tuning *t, double dt_s, const ins_nav_state *x0,
                       const ins_ekf_gnss *gm, ekf_state *s)
{
    memset(s, 0, sizeof *s);
    s->x = *x0;
    s->sf = t->sf0;
    init_p(t, s->p);
    if (gm != NULL) {
        gm_init(s, gm);
    }
    s->last_speed_k = SIZE_MAX;
    s->win_s = (double)t->update_stride * dt_s;
    s->dt_s = dt_s;
    if (t->tick_m > 0.0) {
        s->tick = 1;
        tick_reset(s, t->tick_m);
    }
}

ins_status ins_ekf_run_gnss(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                            const ins_nav_state *x0_est, size_t n, const double *gyro_radps,
                            const double *fsp_mps2, const double *speed_meas_mps,
                            const double *nhc_meas_mps, const ins_ekf_gnss *gnss,
                            const ins_ekf_out *out, ins_err *err)
{
    ins_status st = ins_ekf_tuning_check(t, err);
    if (st != INS_OK) {
        return st;
    }
    if (n < 2) {
        ins_err_set(err, "ekf: needs at least 2 samples (got %zu)", n);
        return INS_ERR_INPUT;
    }
    const int use_gnss = gnss != NULL && gnss->n_fix > 0;
    if (use_gnss && (st = gnss_check(gnss, n, err)) != INS_OK) {
        return st;
    }
    const size_t ring = use_gnss ? gnss->latency_samples + 1 : 0;
    gnss_hist *hist = use_gnss ? calloc(ring, sizeof *hist) : NULL;
    if (use_gnss && hist == NULL) {
        ins_err_set(err, "ekf: out of memory for the GNSS history of %zu samples", ring);
        return INS_ERR_NOMEM;
    }
    ekf_state s;
    state_init(t, cfg->dt_s, x0_est, use_gnss && gnss_has_gm(gnss) ? gnss : NULL, &s);
    const double span_s =
        t->input_err_span_s > 0.0 ? t->input_err_span_s : (double)(n - 1) * cfg->dt_s;
    size_t next_fix = 0;
    /* an analysis attached (on_step) sees every step's transition */
    const size_t stride = out != NULL && out->on_step != NULL ? 1 : t->propagate_stride;
    cov_interval iv = {0};
    for (size_t k = 0; k < n && st == INS_OK; ++k) {
        double inc_p[3] = {0}, inc_v[3] = {0};
        if (k > 0) {
            memcpy(inc_p, s.x.p_n_m, sizeof inc_p);
            memcpy(inc_v, s.x.v_n_mps, sizeof inc_v);
            st = predict(cfg, &s, gyro_radps, fsp_mps2, k - 1, &iv, err);
            if (st != INS_OK) {
                break;
            }
            for (int i = 0; i < 3; ++i) {
                inc_p[i] = s.x.p_n_m[i] - inc_p[i];
                inc_v[i] = s.x.v_n_mps[i] - inc_v[i];
            }
            /* P reaches k at the interval's end, before an update and at the last sample */
            if (k % stride == 0 || k + 1 == n || update_due(t, speed_meas_mps, gnss, next_fix, k)) {
                propagate_interval(t, cfg, span_s, &s, &iv, out);
            }
        }
        const double time_s = cfg->t0_s + (double)k * cfg->dt_s;
        int upd = 0;
        if (k % t->update_stride == 0 &&
            (gnss == NULL || gnss->odo_end == 0 || k < gnss->odo_end)) {
            upd = update(t, &s, gyro_radps, fsp_mps2, k, speed_meas_mps, nhc_meas_mps, time_s, out,
                         err);
        }
        if (upd >= 0 && use_gnss) {
            gnss_record(&s, gyro_radps, k, gnss->lever_b_m, k > 0 ? &hist[(k - 1) % ring] : NULL,
                        inc_p, inc_v, &hist[k % ring]);
            const int g = gnss_at(&s, gnss, hist, ring, &next_fix, gyro_radps, k, cfg->dt_s, time_s,
                                  out, err);
            upd = g < 0 ? -1 : (upd || g);
            if (next_fix == gnss->n_fix) {
                gm_drop(&s); /* the last fix made: the receiver's states are dropped (ins_ekf.h) */
            }
        }
        if (upd < 0) {
            st = INS_ERR_NUMERIC;
            break;
        }
        emit(&s, k, upd, out);
    }
    free(hist);
    return st;
}
