/*
 * ins_pink_filter.h - the fast 1/f generator: a bank of first-order
 * Gauss-Markov sections, one per decade (scene `noise: {pink: filter}`).
 *
 * 1/f noise as the sum of independent relaxation processes whose time
 * constants are spread evenly in log time (seed §A.2, after [81]; [78]: one
 * pole-zero pair per decade is good to 5 %). Section i is a first-order
 * Gauss-Markov process of time constant τ_i and variance σ_i², one-sided PSD
 * 4σ_i²τ_i/(1 + (2πfτ_i)²); with corners spaced by a factor r in frequency
 * and σ_i² = B²·ln r/π the sum approximates S1(f) = B²/(π f) (doc/DESIGN.md,
 * eq 2.11) between the outer corners. Derivation and the band choice:
 * ins/PINK.md.
 *
 * Same record geometry as the reference (ins_noise.h): the navigation
 * window is record samples [n_pre, n_pre + n_nav) less the mean of the
 * pre-period [0, n_pre). Unlike the FFT generator it produces only the
 * window: each section starts in its stationary distribution, and its
 * pre-period sum and its state at the end of the pre-period are drawn
 * jointly from their exact Gaussian distribution (two variates). The rest
 * of the window, given that state, is drawn with ONE normal per sample by
 * the Kalman innovations form of the whole bank (the sum of the sections
 * as one K-state model observed without noise): y_j = 1ᵀA m_{j−1} +
 * s_j·z_j, m_j = A m_{j−1} + k_j·z_j, with s_j and the K-vector k_j taken
 * once per generator from the Riccati recursion (ins/PINK.md: an exact
 * change of representation of the same Gaussian process, not an
 * approximation). Cost per record: 3K + n_nav − 1 normals (K + n_nav − 1
 * without a pre-period) and O(K·n_nav) flops, not O(M log M); memory
 * n_nav·(K + 1) doubles of (s_j, k_j) plus the normals' scratch.
 *
 * Each section is discretised exactly (the sampled Gauss-Markov process is
 * the AR(1) recursion x' = a·x + σ√(1 − a²)·z, a = exp(−τ0/τ_i)), so a band
 * of many decades (τ_i ≫ τ0) loses nothing to the discretisation.
 *
 * An ins_pink_filter holds the section constants and the innovations of
 * one record geometry and a scratch buffer: not thread-safe, make one per
 * thread.
 */
#ifndef INS_PINK_FILTER_H
#define INS_PINK_FILTER_H

#include <stddef.h>

#include "ins_noise.h"
#include "ins_rng.h"
#include "ins_status.h"

/* Sections per decade of the band (ins/PINK.md). */
#define INS_PINK_FILTER_PER_DECADE 1.0
/* Lower band edge f_lo = this / T_rec (Hz); the upper edge is fs/2 (ins/PINK.md). */
#define INS_PINK_FILTER_LOW_EDGE 0.1
/* Most sections a band may need (fs/2 over 0.1/T_rec spans at most ~17 decades in practice). */
#define INS_PINK_FILTER_MAX_SECTIONS 64

typedef struct ins_pink_filter ins_pink_filter;

/*
 * ins_pink_filter_new - the bank for the record geometry cfg (filled by
 * ins_noise_cfg_init). Band: f_lo = INS_PINK_FILTER_LOW_EDGE/T_rec to
 * f_hi = fs/2, K = ⌈log10(f_hi/f_lo)·INS_PINK_FILTER_PER_DECADE⌉ sections,
 * ln r = ln(f_hi/f_lo)/K, corner i at f_lo·r^(i+1/2), τ_i = 1/(2π f_c,i).
 * Also takes the innovations s_j, k_j (j = 1..n_nav−1) by the Riccati
 * recursion in long double (ins/PINK.md), O(K²·n_nav) once, and checks
 * at every step that the covariance stays positive semi-definite (the
 * prior P_{j+1}⁻ above Q/2).
 * Returns NULL with a message on a bad cfg (record shorter than 2 samples),
 * if that check fails, or when out of memory.
 */
ins_pink_filter *ins_pink_filter_new(const ins_noise_cfg *cfg, ins_err *err);

/* ins_pink_filter_free - release; _free(NULL) does nothing. */
void ins_pink_filter_free(ins_pink_filter *pf);

/* ins_pink_filter_sections - the number K of sections of the bank. */
size_t ins_pink_filter_sections(const ins_pink_filter *pf);

/*
 * ins_pink_filter_section - constants of section i < K: *a = exp(−τ0/τ_i)
 * (the AR(1) coefficient per sample), *tau_s = τ_i (s), *var_per_b2 =
 * σ_i²/B² = ln r/π (dimensionless). For tests and predictions: the
 * autocovariance of the bank at lag d samples is B²·Σ_i var_per_b2·a^|d|.
 * Returns INS_ERR_INPUT (outputs untouched) when i >= K.
 */
ins_status ins_pink_filter_section(const ins_pink_filter *pf, size_t i, double *a, double *tau_s,
                                   double *var_per_b2);

/*
 * ins_pink_filter_innovation - the innovations form's constants of window
 * sample j = 1..n_nav−1, per unit B (ins/PINK.md): *s_per_b = s_j (the
 * standard deviation of y_j given y_0..y_{j−1} and the window start) and
 * k_per_b[0..K) = k_j (the filtered state's response to z_j). For tests:
 * with m_0 the state at the window start, y_j = Σ_i a_i m_{j−1,i} + B s_j z_j
 * and m_j = A m_{j−1} + B k_j z_j. Returns INS_ERR_INPUT (outputs
 * untouched) when j = 0 or j >= n_nav.
 */
ins_status ins_pink_filter_innovation(const ins_pink_filter *pf, size_t j, double *s_per_b,
                                      double *k_per_b);

/*
 * ins_pink_filter_variates - the standard normals ins_pink_filter_add draws
 * per record with b ≠ 0: 3K + n_nav − 1 with a pre-period, K + n_nav − 1
 * without (K sections).
 */
size_t ins_pink_filter_variates(const ins_pink_filter *pf);

/*
 * ins_pink_filter_add - add 1/f noise of coefficient b (one-sided PSD
 * B²/(π f), as ins_noise_add_pink) to out[0..n_nav): the bank's values at
 * record indices n_pre .. n_pre+n_nav−1 less the mean of indices 0..n_pre−1
 * (none with n_pre = 0). b = 0 adds and draws nothing.
 * Random-number order (ins_pink_filter_variates normals from rng, in one
 * sequence): first every section's start variates, section by section
 * (i = 0..K−1): x_0 ~ N(0, σ_i²) and, when n_pre > 0, two variates giving
 * (x_{n_pre}, Σ_{j<n_pre} x_j) given x_0; then the n_nav − 1 innovations
 * z_1..z_{n_nav−1} of window samples 1..n_nav−1 (ins_pink_filter_innovation).
 * Window sample 0 is Σ_i x_{n_pre,i}. The pre-period mean is the sum of the
 * sections' sums over n_pre, subtracted from every window sample.
 */
void ins_pink_filter_add(ins_pink_filter *pf, ins_rng *rng, double b, double *out);

/*
 * ins_pink_filter_add_raw - as ins_pink_filter_add (the same draws), but the
 * window is added without the subtraction and the pre-period mean is
 * returned in *pre_mean (0 with n_pre = 0 or b = 0): for a kind that
 * multiplies the record by a signal (the 1/f scale-factor instability).
 */
void ins_pink_filter_add_raw(ins_pink_filter *pf, ins_rng *rng, double b, double *out,
                             double *pre_mean);

#endif
