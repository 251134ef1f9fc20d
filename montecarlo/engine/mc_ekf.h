/*
 * mc_ekf.h - navigation mode ekf (modes/ekf.c, its row mc_mode_ekf, mc_mode.h): the error-state
 * Kalman filter of ins_ekf.h on the noisy IMU, the rear wheel speed and the non-holonomic
 * constraints, tuned by the scene's `ekf:` section (doc/ekf.md "Tuning").
 *
 * Extra channels per sample (MC_N_CHAN + MC_EKF_X_*): the NEES of the horizontal position
 * (d = 2, against the truth the driver's errors use) and the filter's own along- and
 * cross-track variances (m², rotated with the true heading as the error channels are).
 */
#ifndef MC_EKF_H
#define MC_EKF_H

#include <stddef.h>

#include "ins_ekf.h"
#include "ins_ekf_cov.h"
#include "ins_odo.h"
#include "ins_status.h"
#include "mc_mode.h"
#include "mc_stats.h"
#include "traj_nav.h"

enum { MC_EKF_X_NEES = 0, MC_EKF_X_VAR_ALONG, MC_EKF_X_VAR_CROSS, MC_EKF_N_EXTRA };

/* The covariance propagations per second of mode ekf_gnss when ekf.propagate_hz is not given
 * (mode ekf: every sample), doc/gnss.md "Cost". */
#define MC_EKF_GNSS_PROPAGATE_HZ 20.0

/*
 * mc_ekf_tuning - the filter's tuning of scene for a trajectory of sample interval
 * dt_s: every `ekf:` key given, the others derived (doc/ekf.md): ARW, VRW from the IMU's
 * white noise (÷√redundancy), bias 1σ from its bias instability, scale-factor 1σ from the
 * radius error (and a slip allowance where the scale factor absorbs the braking slip: mode
 * ekf_gnss, an ABS cycle), the speed noise of one update from the wheel-speed noise and the
 * tick quantization averaged over the update interval, the lever arm to the rear axle from the
 * odometry's geometry; the wheel speed and NHC in the heading frame (ins_odo.h's vehicle
 * frame). P0: the scene's `initial:` covariance (ins_init_cov_lin at the true initial heading
 * yaw0_rad) plus a floor of 0.2 mm, 0.2 mm/s (1 mm/s where the slip is absorbed), 1e-5 rad, or
 * the p0_* keys where given, written into p0 (t->p0_full points to it). The slip's model needs
 * the trajectory's gravity: mc_ekf_nav_tuning. Returns INS_OK, or INS_ERR_INPUT naming
 * the scene when the update rate exceeds the IMU rate.
 */
ins_status mc_ekf_tuning(const mc_scene *scene, double dt_s, double yaw0_rad,
                         double p0[INS_EKF_NX * INS_EKF_NX], ins_ekf_tuning *t, ins_err *err);

/*
 * mc_ekf_nav_tuning - mc_ekf_tuning for the trajectory nav, with the input reference of the
 * calibration at rest in nav's initial attitude (ins_imu_rest: the signal-proportional errors
 * act on the signal less what the pre-period saw) and, in mode ekf without an ABS cycle, the
 * braking slip's model (ins_ekf_tuning.slip_model: the scene's tyre at nav's gravity, the
 * axle loads of the measurement). Every filter of a scene, the Monte Carlo's and the
 * covariance analysis's, is tuned by it, so both model the same filter.
 */
ins_status mc_ekf_nav_tuning(const mc_scene *scene, const traj_nav_input *nav,
                             double p0[INS_EKF_NX * INS_EKF_NX], ins_ekf_tuning *t, ins_err *err);

/* The part of the state every EKF mode holds: the tuning, the P0 it points to, the speeds. */
typedef struct mc_ekf_core {
    ins_ekf_tuning tuning;
    double p0[INS_EKF_NX * INS_EKF_NX];
    double *speed; /* [n], to free */
} mc_ekf_core;

/*
 * mc_ekf_core_init - what every EKF mode's init does first: the speeds of the n samples of
 * s->nav allocated, the scene's tuning (mc_ekf_tuning) and the input reference of the
 * calibration at rest in the initial attitude (ins_imu_rest: the signal-proportional errors act
 * on the signal less what it saw). c NULL (the mode's state could not be allocated) or no room:
 * INS_ERR_NOMEM, "out of memory for the MODE of n samples"; otherwise mc_ekf_tuning's status.
 * The caller frees c->speed in every case.
 */
ins_status mc_ekf_core_init(const mc_mode_setup *s, mc_ekf_core *c, const char *mode, ins_err *err);

/*
 * mc_ekf_update_speeds - the wheel speed the filter is updated with at sample j (speed[n], NaN:
 * none): the rear wheel's interval speeds (i−1, i] averaged over the m intervals around each
 * update sample j = l·m, (j − m/2, j + m/2] (the speed at j to second order in m·dt); NaN
 * elsewhere and where the span leaves the window. m = 1: the interval speed (i−1, i] at i.
 */
void mc_ekf_update_speeds(const ins_odo_meas *odo, size_t n, size_t m, double *speed);

/*
 * mc_ekf_update_speed_weights - the transpose of mc_ekf_update_speeds: from weights w_speed[j]
 * (j < len) on the update speeds, the weights w_interval[n] on the rear interval speeds
 * (the covariance analysis's, mc_predict_ekf.h).
 */
void mc_ekf_update_speed_weights(const double *w_speed, size_t len, size_t n, size_t m,
                                 double *w_interval);

/*
 * mc_ekf_nominal - the filter of scene (mc_ekf_tuning) on the noise-free inputs of nav: the
 * true IMU samples, the odometry of truth measured without its errors (ins_dr_nominal_model:
 * the tyre slip kept), the true initial state. Returned: its tangent-linear model *tan
 * (ins_ekf_cov.h; free with ins_ekf_tangent_free), the update speeds speed[n] it was given,
 * its positions pos_m[3n] (NULL: not wanted) and its update stride. Returns INS_OK,
 * INS_ERR_INPUT (the tuning's message), INS_ERR_NUMERIC (the filter fails), INS_ERR_NOMEM.
 */
ins_status mc_ekf_nominal(const mc_scene *scene, const traj_nav_input *nav,
                          const ins_odo_truth *truth, ins_ekf_tangent **tan, double *speed,
                          double *pos_m, size_t *stride, ins_err *err);

/*
 * mc_ekf_nominal_speeds - the update speeds speed[n] of the odometry of truth measured without
 * its errors (ins_dr_nominal_model: the tyre slip kept) at update stride stride. INS_OK or
 * INS_ERR_NOMEM.
 */
ins_status mc_ekf_nominal_speeds(const mc_scene *scene, const traj_nav_input *nav,
                                 const ins_odo_truth *truth, size_t stride, double *speed,
                                 ins_err *err);

/*
 * mc_ekf_gnss_nominal - mc_ekf_nominal of an ekf_gnss scene (modes/ekf_gnss.c): the filter tuned
 * as that mode tunes it, with the receiver's fixes of the truth without their errors up to the
 * outage, its tangent with the fixes' updates (ins_ekf_tangent_new_gnss). Returns as
 * mc_ekf_nominal, and the receiver timing's INS_ERR_INPUT.
 */
ins_status mc_ekf_gnss_nominal(const mc_scene *scene, const traj_nav_input *nav,
                               const ins_odo_truth *truth, ins_ekf_tangent **tan, double *speed,
                               double *pos_m, size_t *stride, ins_err *err);

/* The ekf row's control variate (mc_mode.cv_new, cv_free, cv_run; mc_ekf_cv.c): the tangent of
 * mc_ekf_nominal run forward on each iteration's covered IMU noise, update-speed errors and
 * initial error, from the noise-free run's error. */
ins_status mc_ekf_cv_new(const mc_mode_setup *s, void **cv, double **nominal_m, ins_err *err);
void mc_ekf_cv_free(void *cv);
ins_status mc_ekf_cv_run(const void *cv, void *state, const mc_mode_setup *s,
                         const mc_mode_iter *it, const double *du, double *l_m, ins_err *err);

/* mc_ekf_cv_run_gnss - mc_ekf_cv_run with the receiver's errors of the iteration, dg[6·n_fix]
 * (its fixes less the noise-free ones, ins_ekf_tangent_forward_gnss; NULL: none). */
ins_status mc_ekf_cv_run_gnss(const void *cv, const mc_mode_setup *s, const mc_mode_iter *it,
                              const double *du, const double *dg, double *l_m, ins_err *err);

/*
 * Navigation mode ekf_gnss (modes/ekf_gnss.c, doc/gnss.md): its extra channels per sample,
 * the ekf's three (MC_EKF_X_*) last, as mc_nees_lines reads them.
 */
enum {
    MC_GNSS_X_ERR = 0, /* 9: δp N E D (m), δv N E D (m/s), δφ δθ δψ (rad), truth − estimate */
    MC_GNSS_X_VAR = 9,    /* 15: the filter's variance of error states 0..14 */
    MC_GNSS_X_BHAT = 24,  /* 6: estimated gyro bias (rad/s), accelerometer bias (m/s²) */
    MC_GNSS_X_NEES9 = 30, /* NEES of the 9 navigation states */
    MC_GNSS_X_AIDED = 31, /* 1 while GNSS aids (before the outage sample), else 0 */
    MC_GNSS_X_REL = 32,   /* 2: the horizontal error since the outage, along and cross the true
                             heading (m): e(k) − e(k_outage), 0 before it */
    /* the hand-over's cross moments, one per pair, held in the first samples of a channel
       (the value of a pair is the same quantity at the outage whatever the sample that holds
       it; 0 at the other samples): slot s of pair (i, j), i < j, in row order (mc_gnss_pair) */
    MC_GNSS_X_XPROD = 34, /* δx_i·δx_j of the 9 navigation states at the outage (36 slots) */
    MC_GNSS_X_PCOV = 35,  /* the filter's P_ij of the 15 error states at the outage (105 slots) */
    MC_GNSS_X_EKF = 36,   /* the ekf's channels MC_EKF_X_* */
    MC_GNSS_N_EXTRA = MC_GNSS_X_EKF + MC_EKF_N_EXTRA
};

/* The navigation states (attitude, velocity, position) with a truth, and all error states
 * whose covariance the filter reports, in the order of MC_GNSS_X_ERR and of P. */
enum { MC_GNSS_N_NAV = 9, MC_GNSS_N_STATES = 15 };

/*
 * mc_gnss_outage_sample - the outage sample of a run's accumulator acc of mode ekf_gnss (x0:
 * its first extra channel): the first sample whose aided channel is 0; the sample count when
 * there is none.
 */
size_t mc_gnss_outage_sample(const mc_acc *acc, size_t x0);

/*
 * mc_gnss_handover_corr - the hand-over's covariance and correlation at the outage sample k
 * of a run's accumulator acc of mode ekf_gnss (x0: its first extra channel), row-major
 * [MC_GNSS_N_STATES²] in the order of P (position N E D, velocity N E D, roll pitch yaw, gyro
 * bias, accelerometer bias): the actual ones over the iterations (cov_mc, rho_mc: the sample
 * covariance with n − 1 of the errors truth − estimate, NaN in a row or column of a bias
 * state, whose truth the mode does not see) and the filter's own (cov_f: the mean of its P
 * over the iterations, rho_f = cov_f,ij / √(cov_f,ii·cov_f,jj)). NaN everywhere when k is
 * not a sample, or there are fewer samples than slots, or fewer than 2 iterations.
 */
void mc_gnss_handover_corr(const mc_acc *acc, size_t x0, size_t k, double *cov_mc, double *rho_mc,
                           double *cov_f, double *rho_f);

/* mc_gnss_pair - the slot of the pair (i, j), 0 <= i < j < n, in row order: (0,1) is 0,
 * (0,2) is 1, ..., (n-2, n-1) is n(n-1)/2 - 1. */
static inline size_t mc_gnss_pair(size_t i, size_t j, size_t n)
{
    return i * n - i * (i + 1) / 2 + (j - i - 1);
}

/*
 * mc_ekf_sample_extra - the ekf's extra channels of sample k (MC_EKF_X_*) into x[MC_EKF_N_EXTRA]:
 * the horizontal-position NEES of smp against the truth tr, the filter's along- and cross-track
 * variances in the frame of the true heading.
 */
void mc_ekf_sample_extra(const traj *tr, size_t k, const ins_ekf_sample *smp, double *x);

/*
 * mc_nees_verdict - the mean horizontal NEES nees (d = 2) of an EKF run of
 * iterations, and whether it is inside the two-sided 95 % band of a
 * consistent filter (N·NEES̄ ~ χ²(2N), Bar-Shalom et al. 2001 §5.4), into
 * buf: "1.927, consistent: inside the 95 % band 1.222 .. 2.967 for 20
 * iterations (d = 2)", or "1126.404, INCONSISTENT: above the 95 % band ...:
 * the filter's covariance is too small (overconfident)", "below ...: too
 * large (pessimistic)"; "- (not computed)" for a NaN. Returns buf.
 */
const char *mc_nees_verdict(double nees, long iterations, char *buf, size_t size);

/*
 * mc_nees_extremes - the samples of acc (an ekf run's accumulator, MC_N_CHAN + MC_EKF_X_NEES
 * the mean horizontal NEES) of the lowest and the highest finite NEES among 1 .. n−1, into
 * *lowest and *highest (n when none is finite, or n < 2). Sample 0 is left out: it holds the
 * initial error alone, exactly zero in a scene without initial errors, which says nothing of
 * the filter. The worst point of a run is one of the two: the farther outside the band.
 */
void mc_nees_extremes(const mc_acc *acc, size_t *lowest, size_t *highest);

/*
 * mc_nees_lines - the lines `run` and `modes` print of an ekf run's accumulator acc (sample k
 * at t0_s + k·dt_s) into buf: the NEES at the end, at its highest and at its lowest sample
 * (mc_nees_extremes), each with its verdict (mc_nees_verdict: the band, and INCONSISTENT when
 * outside it). Returns buf.
 */
const char *mc_nees_lines(const mc_acc *acc, double t0_s, double dt_s, char *buf, size_t size);

#endif
