/*
 * ins_ekf_cov.h - covariance analysis of the closed-loop error-state EKF of ins_ekf.h: its
 * tangent-linear model along one run (doc/ekf.md "Covariance analysis").
 *
 * Linearised about the filter's own run on the noise-free inputs (the true IMU samples, the
 * noise-free wheel speed, the true initial state), the filter is a linear time-varying system in
 * the perturbation D = [δp̂, δv̂, δ(φ̂,θ̂,ψ̂), δb̂_g, δb̂_a, δŝ] (16, ins_ekf.h's order) of what it
 * holds after the update at sample k, driven by the input errors δu_k (gyro, accelerometer, the
 * INS_LIN_* columns of ins_linear.h), the wheel-speed errors δz_k and the initial error δx0:
 *
 *   propagation k → k+1:  D⁻ = Φ_k D + [B0_k δu_k + B1_k δu_{k+1}; 0]
 *   each scalar update at k (gain g, row h, in the filter's order):
 *                         D ← D + g·(δz_k [speed only] + h_b·δu_k − h·D)
 *
 * with Φ_k, B0_k, B1_k, g and h those the filter computed on that run (its own transition,
 * Jacobians and Joseph-form gains, ins_ekf_out.on_step / on_gain): the gains are held fixed
 * (their change with the noise is of second order where the noise-free innovation is 0), the
 * bias and scale-factor rows of Φ are the identity (the filter holds its estimates constant
 * between updates; its Gauss–Markov φ models the truth), and h_b·δu, h_b the row's entries on
 * the gyro and accelerometer biases, is the measurement prediction's dependence on the sample's
 * inputs: on the gyro through ω̂ × l, on the accelerometer through the braking slip's
 * acceleration (ins_ekf_tuning.slip_model). D_0 = [δx0; 0] before the update at
 * sample 0. The error of the filter's position is its noise-free error plus D's position part.
 *
 * While a GNSS run carries the receiver's Gauss–Markov states (ins_ekf_gnss.gm_sigma_m, until its
 * last fix's updates) D has three more components, the perturbation δĝ of their estimate: 0 at
 * the start, δĝ ← φ·δĝ per sample (φ = e^(−dt/τ)), updated by the gains' three further entries,
 * and read by a fix's position rows (ẑ_p holds ĝ). The outputs stay the 16 above.
 *
 * With the tick rounding a state (ins_ekf_tuning.tick_m > 0, ins_ekf.h INS_EKF_TICK) D has the
 * perturbation δρ̂ of its estimate too: constant between updates, read by the speed rows (1/T),
 * replaced at each speed update by g_ρ·(δz + h_b·δu − h·D) (the gain onto the window's end
 * rounding) and 0 where the filter starts ρ from its prior (a speed update whose window does not
 * follow the one of update_stride samples before).
 */
#ifndef INS_EKF_COV_H
#define INS_EKF_COV_H

#include <stddef.h>

#include "ins_ekf.h"
#include "ins_linear.h"
#include "ins_status.h"
#include "ins_strapdown.h"

/* The tangent-linear model of one filter run (opaque, immutable once made). */
typedef struct ins_ekf_tangent ins_ekf_tangent;

/*
 * ins_ekf_tangent_new - run the filter (ins_ekf_run, the same arguments) and record its
 * linearisation. Given: the filter's tuning t, cfg, the initial estimate x0_est, n >= 2 samples
 * of gyro_radps[3n], fsp_mps2[3n] and speed_meas_mps[n] (NaN: none at k), the point the model
 * is linearised about (the noise-free inputs). Returned: the model (free with
 * ins_ekf_tangent_free) and, when pos_n_m is not NULL, the filter's position per sample
 * [3n] (m) on that run; NULL with the filter's message on failure, or out of memory.
 * Cost: one filter run, memory ≈ 3.3 kB per sample.
 */
ins_ekf_tangent *ins_ekf_tangent_new(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                                     const ins_nav_state *x0_est, size_t n,
                                     const double *gyro_radps, const double *fsp_mps2,
                                     const double *speed_meas_mps, double *pos_n_m, ins_err *err);

/*
 * ins_ekf_tangent_new_gnss - the same for ins_ekf_run_gnss with the fixes of gnss (NULL: none;
 * the noise-free fixes of the truth for the point linearised about). Each fix's six scalar
 * updates join the model with its exact latency: the prediction p̂(k) − Δp̂ + Ĉ(k_meas)·l (and
 * likewise the velocity) perturbs as
 *   δẑ = D_pv(k) − (M(k) − M(k_meas)) + R·D_ab(k_meas) − R_bg·δω(k_meas),
 * M the summed perturbations of the mechanism's own increments, D_ab the attitude and gyro-bias
 * part of D as the filter recorded it at k_meas (after its wheel-speed and NHC updates), R the
 * prediction's partials there (ins_ekf_gnss_fn); the filter's own row (about k, −L·δv) only
 * sets its gain. The receiver's error per fix (position N, E, D, velocity N, E, D: the
 * measurement minus the noise-free one) is an input of the model. Memory ≈ 2.3 kB per fix more.
 */
ins_ekf_tangent *ins_ekf_tangent_new_gnss(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                                          const ins_nav_state *x0_est, size_t n,
                                          const double *gyro_radps, const double *fsp_mps2,
                                          const double *speed_meas_mps, const ins_ekf_gnss *gnss,
                                          double *pos_n_m, ins_err *err);

/* ins_ekf_tangent_n_fix - the GNSS fixes of the model (0 without GNSS). */
size_t ins_ekf_tangent_n_fix(const ins_ekf_tangent *m);

/* ins_ekf_tangent_fix_k_meas, _fix_k - the sample fix f was measured at, and arrived at (n for
 * an f out of range). */
size_t ins_ekf_tangent_fix_k_meas(const ins_ekf_tangent *m, size_t f);
size_t ins_ekf_tangent_fix_k(const ins_ekf_tangent *m, size_t f);

/* ins_ekf_tangent_free - release; _free(NULL) does nothing. */
void ins_ekf_tangent_free(ins_ekf_tangent *m);

/* ins_ekf_tangent_n - the samples of the model. */
size_t ins_ekf_tangent_n(const ins_ekf_tangent *m);

/*
 * ins_ekf_tangent_forward - the response D_k (k = 0..n−1, after each update) to one set of
 * errors: dx0[9] (the initial estimate's, ins_linear.h's order; NULL: 0), du[6n] (input errors
 * per sample, the INS_LIN_* columns; NULL: 0), dz[n] (wheel-speed errors, read at the samples
 * with a speed update; NULL: 0). Returned: d[16n] (d[16k + i], ins_ekf.h's order). O(n).
 */
void ins_ekf_tangent_forward(const ins_ekf_tangent *m, const double dx0[9], const double *du,
                             const double *dz, double *d);

/*
 * ins_ekf_tangent_forward_gnss - ins_ekf_tangent_forward with the receiver's errors dg[6·n_fix]
 * (fix f: position N, E, D (m), velocity N, E, D (m/s) at dg[6f ..]; NULL: 0). The forms
 * without _gnss are those with no receiver error. Returns INS_OK, or INS_ERR_NOMEM (the records
 * of the longest latency; without a fix nothing is allocated).
 */
ins_status ins_ekf_tangent_forward_gnss(const ins_ekf_tangent *m, const double dx0[9],
                                        const double *du, const double *dz, const double *dg,
                                        double *d, ins_err *err);

/*
 * ins_ekf_tangent_adjoint - the weights of the scalar output y = c·D_K on every error, by one
 * backward pass (the transpose of ins_ekf_tangent_forward). Given: k_out = K < n, c[16].
 * Returned: w_u[(K+1)·6] (∂y/∂δu_j, column u at w_u[6j + u]), w_z[K+1] (∂y/∂δz_j; 0 where no
 * speed update), w_x0[9] (∂y/∂δx0); any may be NULL. O(K).
 */
void ins_ekf_tangent_adjoint(const ins_ekf_tangent *m, size_t k_out, const double c[16],
                             double *w_u, double *w_z, double w_x0[9]);

/* ins_ekf_tangent_adjoint_gnss - the same with the weights on the receiver's errors,
 * w_g[6·n_fix] (0 for the fixes arriving after k_out; NULL: not wanted). INS_OK, or
 * INS_ERR_NOMEM as ins_ekf_tangent_forward_gnss. */
ins_status ins_ekf_tangent_adjoint_gnss(const ins_ekf_tangent *m, size_t k_out, const double c[16],
                                        double *w_u, double *w_z, double *w_g, double w_x0[9],
                                        ins_err *err);

/*
 * ins_ekf_cov_bilinear - Cov(Σ_j a_j u_j, Σ_j b_j u_j) for a noise sequence u of statistics cov
 * (every case of ins_lin_noise_cov: stationary with the pre-period mean, rank one, weighted,
 * the walk of ins_lin_cov_rrw) and weights a[j·stride], b[j·stride], j = 0..len−1 (len <=
 * cov->n). a = b: the variance of the weighted sum. Cost O(len·n_r) (the lag sum done
 * directly); O(len) for rank one and the walk.
 */
double ins_ekf_cov_bilinear(const ins_lin_noise_cov *cov, const double *a, const double *b,
                            size_t stride, size_t len);

#endif
