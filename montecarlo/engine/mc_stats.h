/*
 * mc_stats.h - streaming statistics per time step and channel.
 *
 * An accumulator holds, for n_steps × n_chan values, the count, mean and sum
 * of squared deviations (Welford 1962; merge of two accumulators by Chan,
 * Golub & LeVeque 1979). Memory is fixed at creation: it does not grow with
 * the number of iterations added. Adding and merging are deterministic: the
 * same sequence of operations gives the same bits.
 */
#ifndef MC_STATS_H
#define MC_STATS_H

#include <stddef.h>

typedef struct mc_acc mc_acc;

/* mc_acc_new - an empty accumulator; NULL when memory is short or sizes overflow. */
mc_acc *mc_acc_new(size_t n_steps, size_t n_chan);

/* mc_acc_free - release; _free(NULL) does nothing. */
void mc_acc_free(mc_acc *acc);

/* mc_acc_reset - back to empty (count 0). */
void mc_acc_reset(mc_acc *acc);

/*
 * mc_acc_add - add one iteration: x[step·n_chan + chan] for all steps and
 * channels (Welford's update).
 */
void mc_acc_add(mc_acc *acc, const double *x);

/*
 * mc_acc_merge - into ← into ∪ from (Chan et al.'s pairwise update). Both
 * must have the same shape. Merging in a fixed order gives fixed bits.
 */
void mc_acc_merge(mc_acc *into, const mc_acc *from);

/* mc_acc_count - number of iterations added. */
long mc_acc_count(const mc_acc *acc);

/* mc_acc_shape - the accumulator's n_steps and n_chan, as given to mc_acc_new. */
void mc_acc_shape(const mc_acc *acc, size_t *n_steps, size_t *n_chan);

/*
 * mc_acc_moments - read-only views of the running mean and of the sum of
 * squared deviations m2, n_steps·n_chan values each, value (step, chan) at
 * [step·n_chan + chan]. For saving the exact state (mc_checkpoint.h).
 */
void mc_acc_moments(const mc_acc *acc, const double **mean, const double **m2);

/*
 * mc_acc_restore - set the state to count iterations with the given mean and
 * m2 arrays (n_steps·n_chan values each, copied bit for bit): the inverse of
 * mc_acc_count + mc_acc_moments, so that adding and merging afterwards give
 * the same bits as on the accumulator that was saved. Returns 0, or -1 (acc
 * unchanged) when count < 0.
 */
int mc_acc_restore(mc_acc *acc, long count, const double *mean, const double *m2);

/* mc_acc_mean - sample mean at (step, chan). */
double mc_acc_mean(const mc_acc *acc, size_t step, size_t chan);

/*
 * mc_acc_sigma - sample standard deviation at (step, chan), with the n−1
 * divisor; 0 when count < 2.
 */
double mc_acc_sigma(const mc_acc *acc, size_t step, size_t chan);

/*
 * mc_chisq_quantile - the p quantile of χ² with dof degrees of freedom:
 * GSL's where it has one; where its inversion fails (from a few 1e4
 * degrees of freedom on, erratically: 49999 fails, 199999 does not) the
 * Wilson–Hilferty approximation dof·(1 − 2/(9 dof) + z_p·√(2/(9 dof)))³.
 * Its relative error against the exact quantile is 1.4e-9 at 99999 and
 * 4e-14 at 999999 degrees of freedom for p = 0.025 and 0.975 (mpmath, 30
 * digits), falling fast with dof; every quantile GSL returns is unchanged.
 */
double mc_chisq_quantile(double p, double dof);

/*
 * mc_sigma_ci - two-sided confidence interval of a Gaussian standard
 * deviation estimated as sigma from n samples (n−1 degrees of freedom):
 *   [σ̂·√((n−1)/χ²_{1−α/2}), σ̂·√((n−1)/χ²_{α/2})],  α = 1 − level
 * (χ² quantiles from GSL). Exact for Gaussian errors, which the position
 * errors are to first order (linear in Gaussian noise). n < 2 gives [0, inf].
 */
void mc_sigma_ci(double sigma, long n, double level, double *lo, double *hi);

/*
 * The control-variate estimate of one channel at one step (doc/statistics.md):
 * from the accumulator's means and m2 of d = e² − l², r = e − l and d·r
 * (count N) and the exact E[l] = lin_mean, Var(l) = lin_var:
 *   μ_cv  = lin_mean + mean(r)
 *   σ²_cv = lin_var + lin_mean² + mean(d) − μ_cv² + s_r²/N   (unbiased)
 *   Var(σ²_cv) ≈ (s_d² − 4μ_cv·s_dr + 4μ_cv²·s_r²)/N          (delta method)
 * σ_cv = √σ²_cv with the interval σ_cv ± z·√Var(σ²_cv)/(2σ_cv), z the
 * two-sided normal quantile of level; the mean's interval μ_cv ± z·s_r/√N;
 * resid_sigma = s_r, the residual's own σ. N < 2: NaN.
 */
typedef struct mc_cv_est {
    double mean, mean_lo, mean_hi;
    double sigma, lo, hi;
    double resid_sigma;
} mc_cv_est;

void mc_cv_estimate(const mc_acc *acc, size_t step, size_t ch_d, size_t ch_r, size_t ch_dr,
                    double lin_var, double lin_mean, double level, mc_cv_est *out);

/*
 * mc_quantile_ci - the p-quantile of n values sorted ascending, x[0..n): the
 * order statistic x_(j), j = ⌈n·p⌉ (1-based), and the distribution-free
 * interval [x_(l), x_(u)] with B ~ Binomial(n, p) and
 *   l = the largest j with P(B ≤ j − 1) ≤ α/2,  u = the smallest j with
 *   P(B ≤ j − 1) ≥ 1 − α/2,
 * so P(x_(l) ≤ ξ_p < x_(u)) = P(l ≤ B ≤ u − 1) ≥ level (α = 1 − level).
 * l < 1: *lo = −inf; u > n: *hi = +inf. n = 0: all NaN.
 */
void mc_quantile_ci(const double *x, size_t n, double p, double level, double *q, double *lo,
                    double *hi);

#endif
