/* ins_ekf_cov.c - tangent-linear model of the closed-loop EKF (see ins_ekf_cov.h). */
#include "ins_ekf_cov.h"
#include "ins_mem.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NX INS_EKF_NX
#define NXA INS_EKF_NX_MAX /* with the receiver's Gauss–Markov estimates and the tick rounding */
#define TICK INS_EKF_TICK
#define NGM INS_EKF_NGM
#define NU INS_LIN_NU
#define MAX_UPD 3 /* scalar updates per sample: speed and two NHC rows */
#define NPV 6     /* the position and velocity states, 0..5 */
#define NAB 6     /* the attitude and gyro-bias states a fix's prediction reads at k_meas */

/* An update's row on the biases reads the input errors of its sample, gyro then accelerometer. */
_Static_assert(INS_EKF_BA == INS_EKF_BG + 3 && INS_LIN_ACCEL_X == INS_LIN_GYRO_X + 3,
               "the bias states and the input columns in the same order");

/* One GNSS fix's updates: arriving at k, measured at k_meas; its six gains and rows, and the
 * prediction's dependence on the estimate recorded at k_meas (ins_ekf_gnss_fn). */
typedef struct tan_fix {
    size_t k, k_meas;
    unsigned n_got; /* scalar updates recorded */
    double gain[6][NXA], row[6][NXA], rows_meas[6][NX];
} tan_fix;

struct ins_ekf_tangent {
    size_t n;
    double *phi;          /* [(n−1)·256] Φ_k, bias and scale-factor rows the identity */
    double *b0, *b1;      /* [(n−1)·54] */
    unsigned char *n_upd; /* [n] scalar updates at k */
    unsigned char *meas;  /* [MAX_UPD·n] their INS_EKF_MEAS_* */
    double *gain, *row;   /* [MAX_UPD·n·20], the entries of states not carried 0 */
    int overflow;         /* more than MAX_UPD updates at one sample (never, by ins_ekf.c) */
    tan_fix *fix;         /* [n_fix] in order of arrival */
    size_t n_fix, cap_fix;
    size_t ring; /* the longest latency + 1 (samples): the records a fix looks back to */
    /* the receiver's Gauss–Markov estimates: carried (gm 1) until the last fix's updates, their
     * transition per sample e^(−dt/τ) (the analysis runs the filter at every sample) */
    int gm;
    size_t gm_n_fix; /* the fixes of the run: after the last one's six updates they drop */
    double gm_phi;
    /* the tick rounding ρ (ins_ekf.h, INS_EKF_TICK): carried (tick 1) with tick_m > 0, constant
     * between updates, replaced at each speed update, from its prior (perturbation 0) at a
     * speed update whose window does not continue the one of stride samples before */
    int tick;
    size_t stride;
};

/* What the filter's hooks write into. */
typedef struct rec_ctx {
    ins_ekf_tangent *m;
    double *pos;
} rec_ctx;

static void on_step(void *vctx, size_t k, const double *phi, const double *b0, const double *b1)
{
    ins_ekf_tangent *m = ((rec_ctx *)vctx)->m;
    double *f = m->phi + (size_t)NX * NX * k;
    memcpy(f, phi, NX * NX * sizeof *f);
    for (int i = 9; i < NX; ++i) { /* the estimate's biases and scale factor do not move */
        memset(f + NX * i, 0, NX * sizeof *f);
        f[NX * i + i] = 1.0;
    }
    memcpy(m->b0 + 54 * k, b0, 54 * sizeof(double));
    memcpy(m->b1 + 54 * k, b1, 54 * sizeof(double));
}

static void on_gnss(void *vctx, size_t k, size_t k_meas, const double *rows_meas)
{
    ins_ekf_tangent *m = ((rec_ctx *)vctx)->m;
    if (m->overflow) {
        return;
    }
    if (m->n_fix == m->cap_fix) {
        const size_t cap = m->cap_fix > 0 ? 2 * m->cap_fix : 64;
        tan_fix *f = realloc(m->fix, cap * sizeof *f);
        if (f == NULL) {
            m->overflow = 2;
            return;
        }
        m->fix = f;
        m->cap_fix = cap;
    }
    tan_fix *f = &m->fix[m->n_fix++];
    f->k = k;
    f->k_meas = k_meas;
    f->n_got = 0;
    memcpy(f->rows_meas, rows_meas, sizeof f->rows_meas);
    if (k - k_meas + 1 > m->ring) {
        m->ring = k - k_meas + 1;
    }
}

/* Whether the filter's updates carry the three Gauss–Markov states now (19 entries): from
 * the start until the last fix's six updates are made (ins_ekf_run_gnss drops them there). */
static int gm_active(const ins_ekf_tangent *m)
{
    return m->gm && !(m->n_fix == m->gm_n_fix && m->n_fix > 0 && m->fix[m->n_fix - 1].n_got == 6);
}

/* A gain or row of the filter into dst[20]: its 20 entries with the tick rounding, else its 19
 * while the Gauss–Markov states are carried, else its 16, the rest 0. */
static void copy_row(const ins_ekf_tangent *m, const double *src, double *dst)
{
    const int n = m->tick ? NXA : gm_active(m) ? INS_EKF_NX_GNSS : NX;
    memcpy(dst, src, (size_t)n * sizeof *dst);
    memset(dst + n, 0, (size_t)(NXA - n) * sizeof *dst);
}

/* A GNSS fix's scalar update i into the fix being recorded. */
static void gnss_gain(ins_ekf_tangent *m, int i, const double *gain, const double *row)
{
    tan_fix *f = m->n_fix > 0 ? &m->fix[m->n_fix - 1] : NULL;
    if (f == NULL || i < 0 || i >= 6 || f->n_got != (unsigned)i) {
        m->overflow = m->overflow ? m->overflow : 1;
        return;
    }
    copy_row(m, gain, f->gain[i]);
    copy_row(m, row, f->row[i]);
    f->n_got++;
}

static void on_gain(void *vctx, size_t k, int meas, const double *gain, const double *row)
{
    ins_ekf_tangent *m = ((rec_ctx *)vctx)->m;
    if (meas >= INS_EKF_MEAS_GNSS) {
        gnss_gain(m, meas - INS_EKF_MEAS_GNSS, gain, row);
        return;
    }
    const unsigned i = m->n_upd[k];
    if (i >= MAX_UPD) {
        m->overflow = 1;
        return;
    }
    m->meas[MAX_UPD * k + i] = (unsigned char)meas;
    copy_row(m, gain, m->gain + NXA * (MAX_UPD * k + i));
    copy_row(m, row, m->row + NXA * (MAX_UPD * k + i));
    m->n_upd[k] = (unsigned char)(i + 1);
}

static void on_sample(void *vctx, size_t k, const ins_ekf_sample *s)
{
    double *pos = ((rec_ctx *)vctx)->pos;
    if (pos != NULL) {
        memcpy(pos + 3 * k, s->x.p_n_m, 3 * sizeof *pos);
    }
}

void ins_ekf_tangent_free(ins_ekf_tangent *m)
{
    if (m == NULL) {
        return;
    }
    INS_FREE_EACH(m->phi, m->b0, m->b1, m->n_upd, m->meas, m->gain, m->row, m->fix, m);
}

size_t ins_ekf_tangent_n(const ins_ekf_tangent *m)
{
    return m->n;
}

size_t ins_ekf_tangent_n_fix(const ins_ekf_tangent *m)
{
    return m->n_fix;
}

size_t ins_ekf_tangent_fix_k_meas(const ins_ekf_tangent *m, size_t f)
{
    return f < m->n_fix ? m->fix[f].k_meas : m->n;
}

size_t ins_ekf_tangent_fix_k(const ins_ekf_tangent *m, size_t f)
{
    return f < m->n_fix ? m->fix[f].k : m->n;
}

ins_ekf_tangent *ins_ekf_tangent_new(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                                     const ins_nav_state *x0_est, size_t n,
                                     const double *gyro_radps, const double *fsp_mps2,
                                     const double *speed_meas_mps, double *pos_n_m, ins_err *err)
{
    return ins_ekf_tangent_new_gnss(t, cfg, x0_est, n, gyro_radps, fsp_mps2, speed_meas_mps, NULL,
                                    pos_n_m, err);
}

ins_ekf_tangent *ins_ekf_tangent_new_gnss(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                                          const ins_nav_state *x0_est, size_t n,
                                          const double *gyro_radps, const double *fsp_mps2,
                                          const double *speed_meas_mps, const ins_ekf_gnss *gnss,
                                          double *pos_n_m, ins_err *err)
{
    if (n < 2) {
        ins_err_set(err, "ekf covariance analysis: needs at least 2 samples (got %zu)", n);
        return NULL;
    }
    ins_ekf_tangent *m = calloc(1, sizeof *m);
    if (m != NULL) {
        m->n = n;
        m->phi = malloc((n - 1) * NX * NX * sizeof(double));
        m->b0 = malloc((n - 1) * 54 * sizeof(double));
        m->b1 = malloc((n - 1) * 54 * sizeof(double));
        m->n_upd = calloc(n, 1);
        m->meas = calloc(MAX_UPD * n, 1);
        m->gain = malloc(MAX_UPD * n * NXA * sizeof(double));
        m->row = malloc(MAX_UPD * n * NXA * sizeof(double));
    }
    if (m == NULL || !m->phi || !m->b0 || !m->b1 || !m->n_upd || !m->meas || !m->gain || !m->row) {
        ins_ekf_tangent_free(m);
        ins_err_set(err, "ekf covariance analysis of %zu samples: out of memory", n);
        return NULL;
    }
    rec_ctx ctx = {m, pos_n_m};
    m->ring = 1;
    m->tick = t->tick_m > 0.0;
    m->stride = t->update_stride;
    if (gnss != NULL && gnss->n_fix > 0 &&
        (gnss->gm_sigma_m[0] > 0.0 || gnss->gm_sigma_m[1] > 0.0 || gnss->gm_sigma_m[2] > 0.0)) {
        m->gm = 1;
        m->gm_n_fix = gnss->n_fix;
        m->gm_phi = exp(-cfg->dt_s / gnss->gm_tau_s);
    }
    const ins_ekf_out out = {.on_sample = on_sample,
                             .on_step = on_step,
                             .on_gain = on_gain,
                             .on_gnss = on_gnss,
                             .ctx = &ctx};
    const ins_status st = ins_ekf_run_gnss(t, cfg, x0_est, n, gyro_radps, fsp_mps2, speed_meas_mps,
                                           NULL, gnss, &out, err);
    for (size_t f = 0; st == INS_OK && !m->overflow && f < m->n_fix; ++f) {
        m->overflow = m->fix[f].n_got != 6;
    }
    if (st == INS_OK && m->overflow == 2) {
        ins_err_set(err, "ekf covariance analysis of %zu GNSS fixes: out of memory", m->n_fix);
    } else if (st == INS_OK && m->overflow) {
        ins_err_set(err,
                    "ekf covariance analysis: more than %d updates at one sample, or a "
                    "GNSS fix without its six updates",
                    MAX_UPD);
    }
    if (st != INS_OK || m->overflow) {
        ins_ekf_tangent_free(m);
        return NULL;
    }
    return m;
}

/* Whether sample k has a wheel-speed update. */
static int has_speed(const ins_ekf_tangent *m, size_t k)
{
    for (unsigned i = 0; i < m->n_upd[k]; ++i) {
        if (m->meas[MAX_UPD * k + i] == INS_EKF_MEAS_SPEED) {
            return 1;
        }
    }
    return 0;
}

/* Whether the filter starts ρ from its prior at sample k (ins_ekf.h): a speed update there whose
 * window does not continue the last one, the previous speed update not stride samples before. */
static int tick_restart(const ins_ekf_tangent *m, size_t k)
{
    return m->tick && has_speed(m, k) && !(k >= m->stride && has_speed(m, k - m->stride));
}

/* Whether update i at sample k replaces ρ by the window's end rounding (its gain entry). */
static int tick_swaps(const ins_ekf_tangent *m, size_t k, unsigned i)
{
    return m->tick && m->meas[MAX_UPD * k + i] == INS_EKF_MEAS_SPEED;
}

/* The scalar updates at sample k on D (forward): s = δz (speed) + h_b·δu (gyro, accelerometer); D
 * += g·(s − h·D), but D_ρ = g_ρ·(s − h·D) where the update replaces ρ (and D_ρ = 0 first where ρ
 * restarts). */
static void forward_updates(const ins_ekf_tangent *m, size_t k, const double *du, const double *dz,
                            double d[NXA])
{
    if (tick_restart(m, k)) {
        d[TICK] = 0.0;
    }
    for (unsigned i = 0; i < m->n_upd[k]; ++i) {
        const double *g = m->gain + NXA * (MAX_UPD * k + i), *h = m->row + NXA * (MAX_UPD * k + i);
        double y = m->meas[MAX_UPD * k + i] == INS_EKF_MEAS_SPEED && dz != NULL ? dz[k] : 0.0;
        for (int j = 0; j < 6 && du != NULL; ++j) { /* the gyro's and accelerometer's */
            y += h[INS_EKF_BG + j] * du[NU * k + INS_LIN_GYRO_X + j];
        }
        for (int j = 0; j < NXA; ++j) {
            y -= h[j] * d[j];
        }
        if (tick_swaps(m, k, i)) {
            d[TICK] = 0.0;
        }
        for (int j = 0; j < NXA; ++j) {
            d[j] += g[j] * y;
        }
    }
}

/* What the forward pass keeps of sample k at the GNSS record point (after its wheel-speed and
 * NHC updates): the mechanism's summed increments M (position, velocity) and the attitude and
 * gyro-bias part of D. */
typedef struct tan_rec {
    double m[NPV], ab[NAB];
} tan_rec;

/* The propagation k−1 → k of D (x → nx; the Gauss–Markov estimates by φ) and of the summed
 * mechanism increments sum_m. */
static void forward_step(const ins_ekf_tangent *m, size_t k, const double *du, double x[NXA],
                         double sum_m[NPV])
{
    const double *f = m->phi + (size_t)NX * NX * (k - 1);
    const double *b0 = m->b0 + 54 * (k - 1), *b1 = m->b1 + 54 * (k - 1);
    double nx[NX];
    for (int i = 0; i < NX; ++i) {
        double v = 0.0;
        for (int j = 0; j < NX; ++j) {
            v += f[NX * i + j] * x[j];
        }
        for (int j = 0; i < 9 && du != NULL && j < NU; ++j) {
            v += b0[NU * i + j] * du[NU * (k - 1) + j] + b1[NU * i + j] * du[NU * k + j];
        }
        nx[i] = v;
    }
    for (int i = 0; i < NPV; ++i) {
        sum_m[i] += nx[i] - x[i];
    }
    memcpy(x, nx, sizeof nx);
    for (int i = 0; i < NGM; ++i) {
        x[NX + i] *= m->gm_phi;
    }
}

/*
 * Fix f's updates on D (forward). Its prediction's exact perturbation, about D before them:
 * δẑ = D_pv − (M_now − M_rec) + R_meas·D_rec,ab − R_meas,bg·δω(k_meas) (+ δĝ on the position
 * rows while the Gauss–Markov states are carried); the filter's row h·D differs from it by
 * c = δẑ − h·D, so each scalar update is D += g·(δg − c − h·D).
 */
static void forward_fix(const tan_fix *f, const tan_rec *rec, const double sum_m[NPV],
                        const double *du, const double *dg, double d[NXA])
{
    double c[6];
    for (int i = 0; i < 6; ++i) {
        double v = d[i] - (sum_m[i] - rec->m[i]);
        if (i < NGM && f->row[i][NX + i] != 0.0) {
            v += d[NX + i];
        }
        for (int j = 0; j < NAB; ++j) {
            v += f->rows_meas[i][INS_EKF_ATT + j] * rec->ab[j];
        }
        for (int j = 0; j < 3 && du != NULL; ++j) {
            v -= f->rows_meas[i][INS_EKF_BG + j] * du[NU * f->k_meas + INS_LIN_GYRO_X + j];
        }
        for (int j = 0; j < NXA; ++j) {
            v -= f->row[i][j] * d[j];
        }
        c[i] = v;
    }
    for (int i = 0; i < 6; ++i) {
        double y = (dg != NULL ? dg[i] : 0.0) - c[i];
        for (int j = 0; j < NXA; ++j) {
            y -= f->row[i][j] * d[j];
        }
        for (int j = 0; j < NXA; ++j) {
            d[j] += f->gain[i][j] * y;
        }
    }
}

void ins_ekf_tangent_forward(const ins_ekf_tangent *m, const double dx0[9], const double *du,
                             const double *dz, double *d)
{
    ins_err err; /* without a fix nothing is allocated */
    (void)ins_ekf_tangent_forward_gnss(m, dx0, du, dz, NULL, d, &err);
}

ins_status ins_ekf_tangent_forward_gnss(const ins_ekf_tangent *m, const double dx0[9],
                                        const double *du, const double *dz, const double *dg,
                                        double *d, ins_err *err)
{
    double x[NXA] = {0}, sum_m[NPV] = {0};
    tan_rec *rec = m->n_fix > 0 ? malloc(m->ring * sizeof *rec) : NULL;
    if (m->n_fix > 0 && rec == NULL) {
        ins_err_set(err, "ekf covariance analysis: out of memory for %zu records", m->ring);
        return INS_ERR_NOMEM;
    }
    if (dx0 != NULL) {
        memcpy(x, dx0, 9 * sizeof *x);
    }
    size_t next = 0;
    for (size_t k = 0; k < m->n; ++k) {
        if (k > 0) {
            forward_step(m, k, du, x, sum_m);
        }
        forward_updates(m, k, du, dz, x);
        if (m->n_fix > 0) {
            tan_rec *r = &rec[k % m->ring];
            memcpy(r->m, sum_m, sizeof r->m);
            memcpy(r->ab, x + INS_EKF_ATT, sizeof r->ab);
        }
        for (; next < m->n_fix && m->fix[next].k == k; ++next) {
            const tan_fix *f = &m->fix[next];
            forward_fix(f, &rec[f->k_meas % m->ring], sum_m, du, dg != NULL ? dg + 6 * next : NULL,
                        x);
        }
        memcpy(d + NX * k, x, NX * sizeof *x);
    }
    free(rec);
    return INS_OK;
}

/* The scalar updates at sample k backwards: the weights on their inputs, λ ← (I − g hᵀ)ᵀ λ
 * (with λ_ρ 0 first where the update replaces ρ, and last where ρ restarts). */
static void adjoint_updates(const ins_ekf_tangent *m, size_t k, double lam[NXA], double *w_u,
                            double *w_z)
{
    for (unsigned ii = m->n_upd[k]; ii > 0; --ii) {
        const unsigned i = ii - 1;
        const double *g = m->gain + NXA * (MAX_UPD * k + i), *h = m->row + NXA * (MAX_UPD * k + i);
        double a = 0.0;
        for (int j = 0; j < NXA; ++j) {
            a += g[j] * lam[j];
        }
        if (m->meas[MAX_UPD * k + i] == INS_EKF_MEAS_SPEED && w_z != NULL) {
            w_z[k] += a;
        }
        for (int j = 0; j < 6 && w_u != NULL; ++j) {
            w_u[NU * k + INS_LIN_GYRO_X + j] += a * h[INS_EKF_BG + j];
        }
        if (tick_swaps(m, k, i)) {
            lam[TICK] = 0.0;
        }
        for (int j = 0; j < NXA; ++j) {
            lam[j] -= a * h[j];
        }
    }
    if (tick_restart(m, k)) {
        lam[TICK] = 0.0;
    }
}

/* The adjoint of forward_fix: λ of D before the fix, of M (lam_m) and, pending until the
 * backward pass reaches the record at k_meas, of that record (pend: M, then the ab part). */
static void adjoint_fix(const tan_fix *f, double lam[NXA], double lam_m[NPV], double pend[12],
                        double *w_u, double *w_g)
{
    double lc[6] = {0};
    for (int i = 6; i-- > 0;) {
        double a = 0.0;
        for (int j = 0; j < NXA; ++j) {
            a += f->gain[i][j] * lam[j];
        }
        if (w_g != NULL) {
            w_g[i] += a;
        }
        lc[i] = -a;
        for (int j = 0; j < NXA; ++j) {
            lam[j] -= a * f->row[i][j];
        }
    }
    for (int i = 0; i < 6; ++i) {
        lam[i] += lc[i];
        if (i < NGM && f->row[i][NX + i] != 0.0) {
            lam[NX + i] += lc[i];
        }
        for (int j = 0; j < NXA; ++j) {
            lam[j] -= lc[i] * f->row[i][j];
        }
        lam_m[i] -= lc[i];
        pend[i] += lc[i];
        for (int j = 0; j < NAB; ++j) {
            pend[NPV + j] += lc[i] * f->rows_meas[i][INS_EKF_ATT + j];
        }
        for (int j = 0; j < 3 && w_u != NULL; ++j) {
            w_u[NU * f->k_meas + INS_LIN_GYRO_X + j] -= lc[i] * f->rows_meas[i][INS_EKF_BG + j];
        }
    }
}

/* The adjoint of forward_step: λ of D⁺_{k−1} from λ of D⁻_k (and of M), the input weights. */
static void adjoint_step(const ins_ekf_tangent *m, size_t k, const double lam_m[NPV],
                         double lam[NXA], double *w_u)
{
    const double *f = m->phi + (size_t)NX * NX * (k - 1);
    const double *b0 = m->b0 + 54 * (k - 1), *b1 = m->b1 + 54 * (k - 1);
    double nl[NX];
    for (int i = 0; i < NPV; ++i) {
        lam[i] += lam_m[i];
    }
    for (int u = 0; u < NU && w_u != NULL; ++u) {
        double s0 = 0.0, s1 = 0.0;
        for (int i = 0; i < 9; ++i) {
            s0 += b0[NU * i + u] * lam[i];
            s1 += b1[NU * i + u] * lam[i];
        }
        w_u[NU * (k - 1) + u] += s0;
        w_u[NU * k + u] += s1;
    }
    for (int j = 0; j < NX; ++j) {
        double v = 0.0;
        for (int i = 0; i < NX; ++i) {
            v += f[NX * i + j] * lam[i];
        }
        nl[j] = v - (j < NPV ? lam_m[j] : 0.0);
    }
    memcpy(lam, nl, sizeof nl);
    for (int i = 0; i < NGM; ++i) {
        lam[NX + i] *= m->gm_phi;
    }
}

void ins_ekf_tangent_adjoint(const ins_ekf_tangent *m, size_t k_out, const double c[16],
                             double *w_u, double *w_z, double w_x0[9])
{
    ins_err err; /* without a fix nothing is allocated */
    (void)ins_ekf_tangent_adjoint_gnss(m, k_out, c, w_u, w_z, NULL, w_x0, &err);
}

ins_status ins_ekf_tangent_adjoint_gnss(const ins_ekf_tangent *m, size_t k_out, const double c[16],
                                        double *w_u, double *w_z, double *w_g, double w_x0[9],
                                        ins_err *err)
{
    double(*pend)[12] = m->n_fix > 0 ? calloc(m->ring, sizeof *pend) : NULL;
    if (m->n_fix > 0 && pend == NULL) {
        ins_err_set(err, "ekf covariance analysis: out of memory for %zu records", m->ring);
        return INS_ERR_NOMEM;
    }
    if (w_u != NULL) {
        memset(w_u, 0, NU * (k_out + 1) * sizeof *w_u);
    }
    if (w_z != NULL) {
        memset(w_z, 0, (k_out + 1) * sizeof *w_z);
    }
    if (w_g != NULL) {
        memset(w_g, 0, 6 * m->n_fix * sizeof *w_g);
    }
    double lam[NXA] = {0}, lam_m[NPV] = {0};
    memcpy(lam, c, NX * sizeof *lam);
    size_t next = m->n_fix; /* fixes [0, next) are still to be undone */
    while (next > 0 && m->fix[next - 1].k > k_out) {
        --next;
    }
    for (size_t k = k_out + 1; k-- > 0;) {
        for (; next > 0 && m->fix[next - 1].k == k; --next) {
            const tan_fix *f = &m->fix[next - 1];
            adjoint_fix(f, lam, lam_m, pend[f->k_meas % m->ring], w_u,
                        w_g != NULL ? w_g + 6 * (next - 1) : NULL);
        }
        if (m->n_fix > 0) { /* the record at k */
            double *p = pend[k % m->ring];
            for (int i = 0; i < NPV; ++i) {
                lam_m[i] += p[i];
                lam[INS_EKF_ATT + i] += p[NPV + i];
            }
            memset(p, 0, sizeof *pend);
        }
        adjoint_updates(m, k, lam, w_u, w_z);
        if (k == 0) {
            break;
        }
        adjoint_step(m, k, lam_m, lam, w_u);
    }
    if (w_x0 != NULL) {
        memcpy(w_x0, lam, 9 * sizeof *w_x0);
    }
    free(pend);
    return INS_OK;
}

/* Σ_i Σ_j a_i w_i · b_j w_j · r(|i−j|) over lags < n_r (w: the weighted case's signal, or 1). */
static double lag_sum(const ins_lin_noise_cov *cov, const double *a, const double *b, size_t stride,
                      size_t len)
{
    const double *w = cov->weight;
    double total = 0.0;
    for (size_t j = 0; j < len; ++j) {
        const double aj = a[j * stride] * (w != NULL ? w[j] : 1.0);
        if (aj == 0.0) {
            continue;
        }
        double s = cov->r[0] * b[j * stride] * (w != NULL ? w[j] : 1.0);
        for (size_t l = 1; l < cov->n_r; ++l) {
            if (j + l < len) {
                s += cov->r[l] * b[(j + l) * stride] * (w != NULL ? w[j + l] : 1.0);
            }
            if (j >= l) {
                s += cov->r[l] * b[(j - l) * stride] * (w != NULL ? w[j - l] : 1.0);
            }
        }
        total += aj * s;
    }
    return total;
}

double ins_ekf_cov_bilinear(const ins_lin_noise_cov *cov, const double *a, const double *b,
                            size_t stride, size_t len)
{
    if (cov->walk_step > 0.0) {
        /* the walk (ins_lin_cov_rrw): C(i, j) = walk_start + walk_step·(min(i, j) + 1), so the
         * sum is walk_start·(Σ a)(Σ b) + walk_step·Σ_m (Σ_{i≥m} a_i)(Σ_{j≥m} b_j) */
        double sa = 0.0, sb = 0.0, tails = 0.0;
        for (size_t j = len; j-- > 0;) {
            sa += a[j * stride];
            sb += b[j * stride];
            tails += sa * sb;
        }
        return cov->walk_start * sa * sb + cov->walk_step * tails;
    }
    if (cov->shape != NULL) { /* rank one: (Σ a·shape)(Σ b·shape) */
        double sa = 0.0, sb = 0.0;
        for (size_t j = 0; j < len; ++j) {
            sa += a[j * stride] * cov->shape[j];
            sb += b[j * stride] * cov->shape[j];
        }
        return sa * sb;
    }
    double v = cov->n_r > 0 ? lag_sum(cov, a, b, stride, len) : 0.0;
    if (cov->n_pre == 0) {
        return v;
    }
    /* the pre-period mean: −w_rest(w_i ρ_i + w_j ρ_j)/n_pre + w_rest² Π/n_pre² */
    const double *w = cov->weight;
    const double wr = w != NULL ? cov->w_rest : 1.0, np = (double)cov->n_pre;
    double sa = 0.0, sb = 0.0, ra = 0.0, rb = 0.0;
    for (size_t j = 0; j < len; ++j) {
        const double wj = w != NULL ? w[j] : 1.0, rho = cov->rho != NULL ? cov->rho[j] : 0.0;
        sa += a[j * stride];
        sb += b[j * stride];
        ra += a[j * stride] * wj * rho;
        rb += b[j * stride] * wj * rho;
    }
    return v - wr * (ra * sb + sa * rb) / np + wr * wr * cov->pi * sa * sb / (np * np);
}
