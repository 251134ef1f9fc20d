/*
 * ins_pink_filter.c - the fast 1/f generator (see ins_pink_filter.h and
 * ins/PINK.md for the derivation of every constant below).
 *
 * Section i, per unit B (everything scales with B):
 *   x_0 ~ N(0, s²),  x_{j+1} = a·x_j + c·z_j,  c² = s²(1 − a²),  a = e^{−τ0/τ}.
 * Over a pre-period of n samples, with e_x = x_n − aⁿx_0 and
 * e_S = Σ_{j<n} x_j − g_n·x_0 (g_n = Σ_{m<n} a^m), both independent of x_0:
 *   Var e_x = s²(1 − a^{2n}),
 *   Var e_S = c²·Σ_{q=1}^{n−1} h_q²,   Cov = c²·Σ_{q=1}^{n−1} a^q·h_q,
 *   h_q = Σ_{m<q} a^m  (h_1 = 1, h_{q+1} = 1 + a·h_q).
 * The sums are taken by that recursion (positive terms, no cancellation even
 * for τ ≫ nτ0, where closed forms in 1 − a lose every digit), once per
 * generator; a^n, g_n and 1 − a^{2n} come from expm1.
 */
#include "ins_pink_filter.h"

#include <math.h>
#include <stdlib.h>

#define PF_PI 3.14159265358979323846

/* One section's constants, per unit B. */
typedef struct pf_section {
    double a;     /* AR(1) coefficient exp(−τ0/τ) */
    double tau_s; /* time constant τ (s) */
    double var;   /* stationary variance s² = ln r/π */
    double c;     /* innovation standard deviation s·√(1 − a²) */
    double a_n;   /* a^n_pre */
    double g_n;   /* Σ_{m<n_pre} a^m */
    double l11;   /* Cholesky factor of Cov(e_x, e_S): [l11 0; l21 l22] */
    double l21;
    double l22;
} pf_section;

struct ins_pink_filter {
    ins_noise_cfg cfg;
    size_t k;                                     /* sections */
    pf_section sec[INS_PINK_FILTER_MAX_SECTIONS]; /* constants */
    double *z;                                    /* n_nav + 2 normals of one section */
};

/*
 * section_pre - the pre-period constants of s for n = n_pre samples
 * (formulas in the file comment). n = 0 leaves them zero.
 */
static void section_pre(pf_section *s, double tau0_s, size_t n)
{
    if (n == 0) {
        return;
    }
    const double x = tau0_s / s->tau_s;
    const double nd = (double)n;
    s->a_n = exp(-nd * x);
    s->g_n = expm1(-nd * x) / expm1(-x);
    const double var_x = -s->var * expm1(-2.0 * nd * x);
    double sum_h2 = 0.0, sum_ah = 0.0, h = 1.0, aq = s->a;
    for (size_t q = 1; q < n; q++) {
        sum_h2 += h * h;
        sum_ah += aq * h;
        h = 1.0 + s->a * h;
        aq *= s->a;
    }
    const double c2 = s->c * s->c;
    const double var_s = c2 * sum_h2, cov = c2 * sum_ah;
    s->l11 = sqrt(var_x);
    s->l21 = s->l11 > 0.0 ? cov / s->l11 : 0.0;
    const double rest = var_s - s->l21 * s->l21;
    s->l22 = rest > 0.0 ? sqrt(rest) : 0.0;
}

/* bank_design - the sections of the band f_lo .. fs/2 (ins_pink_filter.h). */
static ins_status bank_design(ins_pink_filter *pf, ins_err *err)
{
    const ins_noise_cfg *cfg = &pf->cfg;
    const double t_rec_s = (double)cfg->record_samples / cfg->fs_hz;
    const double f_lo = INS_PINK_FILTER_LOW_EDGE / t_rec_s, f_hi = 0.5 * cfg->fs_hz;
    const double band = log(f_hi / f_lo);
    const double kd = ceil(band / log(10.0) * INS_PINK_FILTER_PER_DECADE - 1e-9);
    if (!(kd >= 1.0 && kd <= INS_PINK_FILTER_MAX_SECTIONS)) {
        ins_err_set(err, "1/f filter bank: band %g .. %g Hz needs %g sections (expected 1 .. %d)",
                    f_lo, f_hi, kd, INS_PINK_FILTER_MAX_SECTIONS);
        return INS_ERR_INPUT;
    }
    pf->k = (size_t)kd;
    const double ln_r = band / kd, tau0_s = 1.0 / cfg->fs_hz;
    for (size_t i = 0; i < pf->k; i++) {
        pf_section *s = &pf->sec[i];
        const double f_c = f_lo * exp(ln_r * ((double)i + 0.5));
        s->tau_s = 1.0 / (2.0 * PF_PI * f_c);
        s->a = exp(-tau0_s / s->tau_s);
        s->var = ln_r / PF_PI;
        s->c = sqrt(-s->var * expm1(-2.0 * tau0_s / s->tau_s));
        section_pre(s, tau0_s, cfg->pre_samples);
    }
    return INS_OK;
}

/* ins_pink_filter_new - see ins_pink_filter.h. */
ins_pink_filter *ins_pink_filter_new(const ins_noise_cfg *cfg, ins_err *err)
{
    if (cfg == NULL || !isfinite(cfg->fs_hz) || cfg->fs_hz <= 0.0 || cfg->record_samples < 2 ||
        cfg->nav_samples == 0 || cfg->pre_samples > cfg->record_samples ||
        cfg->nav_samples > cfg->record_samples - cfg->pre_samples) {
        ins_err_set(err, "1/f filter bank: inconsistent record geometry (expected one filled by "
                         "ins_noise_cfg_init, at least 2 samples)");
        return NULL;
    }
    ins_pink_filter *pf = calloc(1, sizeof *pf);
    if (pf == NULL) {
        ins_err_set(err, "1/f filter bank: out of memory");
        return NULL;
    }
    pf->cfg = *cfg;
    if (bank_design(pf, err) != INS_OK) {
        free(pf);
        return NULL;
    }
    pf->z = malloc((cfg->nav_samples + 2) * sizeof *pf->z);
    if (pf->z == NULL) {
        ins_err_set(err, "1/f filter bank for %zu samples: out of memory", cfg->nav_samples);
        free(pf);
        return NULL;
    }
    return pf;
}

/* ins_pink_filter_free - see ins_pink_filter.h. */
void ins_pink_filter_free(ins_pink_filter *pf)
{
    if (pf == NULL) {
        return;
    }
    free(pf->z);
    free(pf);
}

/* ins_pink_filter_sections - see ins_pink_filter.h. */
size_t ins_pink_filter_sections(const ins_pink_filter *pf)
{
    return pf->k;
}

/* ins_pink_filter_section - see ins_pink_filter.h. */
ins_status ins_pink_filter_section(const ins_pink_filter *pf, size_t i, double *a, double *tau_s,
                                   double *var_per_b2)
{
    if (i >= pf->k) {
        return INS_ERR_INPUT;
    }
    *a = pf->sec[i].a;
    *tau_s = pf->sec[i].tau_s;
    *var_per_b2 = pf->sec[i].var;
    return INS_OK;
}

/*
 * section_add - one section's window into out, scaled by b; returns its
 * pre-period sum (0 with n_pre = 0). Draws as ins_pink_filter_add states.
 */
static double section_add(ins_pink_filter *pf, const pf_section *s, ins_rng *rng, double b,
                          double *out)
{
    const size_t n_pre = pf->cfg.pre_samples, n_nav = pf->cfg.nav_samples;
    const size_t head = n_pre > 0 ? 3 : 1;
    double *z = pf->z;
    ins_rng_gauss_fill(rng, z, head + n_nav - 1);
    double x = b * sqrt(s->var) * z[0];
    double sum_pre = 0.0;
    if (n_pre > 0) {
        const double e_x = b * s->l11 * z[1];
        const double e_s = b * (s->l21 * z[1] + s->l22 * z[2]);
        sum_pre = s->g_n * x + e_s;
        x = s->a_n * x + e_x;
    }
    const double *zi = z + head - 1; /* zi[j] drives the step to window sample j */
    const double a = s->a, c = b * s->c;
    out[0] += x;
    for (size_t j = 1; j < n_nav; j++) {
        x = a * x + c * zi[j];
        out[j] += x;
    }
    return sum_pre;
}

/* ins_pink_filter_add - see ins_pink_filter.h. */
void ins_pink_filter_add(ins_pink_filter *pf, ins_rng *rng, double b, double *out)
{
    if (b == 0.0) {
        return;
    }
    double sum_pre = 0.0;
    for (size_t i = 0; i < pf->k; i++) {
        sum_pre += section_add(pf, &pf->sec[i], rng, b, out);
    }
    const size_t n_pre = pf->cfg.pre_samples;
    if (n_pre > 0) {
        const double mean = sum_pre / (double)n_pre;
        for (size_t j = 0; j < pf->cfg.nav_samples; j++) {
            out[j] -= mean;
        }
    }
}
