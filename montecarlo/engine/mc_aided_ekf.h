/*
 * mc_aided_ekf.h - navigation mode ekf of the aided driver (mc_aided.h): the error-state
 * Kalman filter of ins_ekf.h on the noisy IMU, the rear wheel speed and the non-holonomic
 * constraints, tuned by the scene's `ekf:` section (doc/ekf.md "Tuning").
 *
 * Extra channels per sample (MC_N_CHAN + MC_EKF_X_*): the NEES of the horizontal position
 * (d = 2, against the truth the driver's errors use) and the filter's own along- and
 * cross-track variances (m², rotated with the true heading as the error channels are).
 */
#ifndef MC_AIDED_EKF_H
#define MC_AIDED_EKF_H

#include <stddef.h>

#include "ins_ekf.h"
#include "ins_status.h"
#include "mc_aided.h"
#include "mc_stats.h"

enum { MC_EKF_X_NEES = 0, MC_EKF_X_VAR_ALONG, MC_EKF_X_VAR_CROSS, MC_EKF_N_EXTRA };

/*
 * mc_aided_ekf_tuning - the filter's tuning of scene for a trajectory of sample interval
 * dt_s: every `ekf:` key given, the others derived (doc/ekf.md): ARW, VRW from the IMU's
 * white noise (÷√redundancy), bias 1σ from its bias instability, scale-factor 1σ from the
 * radius error and a slip allowance, the speed noise of one update from the wheel-speed
 * noise and the tick quantization averaged over the update interval, the lever arm to the
 * rear axle from the odometry's geometry; the wheel speed and NHC in the heading frame
 * (ins_odo.h's vehicle frame). P0: the scene's `initial:` covariance (ins_init_cov_lin at
 * the true initial heading yaw0_rad) plus a floor of 1 mm, 1 mm/s, 1e-5 rad, or the p0_* keys
 * where given, written into p0 (t->p0_full points to it). Returns INS_OK, or INS_ERR_INPUT naming
 * the scene when the update rate exceeds the IMU rate.
 */
ins_status mc_aided_ekf_tuning(const mc_scene *scene, double dt_s, double yaw0_rad,
                               double p0[INS_EKF_NX * INS_EKF_NX], ins_ekf_tuning *t, ins_err *err);

/* The mode's row functions (mc_aided_modes[]). */
ins_status mc_aided_ekf_init(const mc_aided_setup *s, void **state, ins_err *err);
ins_status mc_aided_ekf_run(void *state, const mc_aided_setup *s, const mc_aided_iter *it,
                            double *pos_n_m, double *extra, ins_err *err);
void mc_aided_ekf_fini(void *state);

/*
 * mc_aided_ekf_write - ekf_consistency.csv in dir: per sample t_s, the Monte-Carlo 1σ along
 * and cross, the filter's mean 1σ along and cross (√ of the mean variance), the mean NEES and
 * its two-sided 95 % χ² band for the iterations run (N·NEES̄ ~ χ²(2N)). acc: the driver's
 * accumulator (MC_N_CHAN + MC_EKF_N_EXTRA channels), t0_s, dt_s the trajectory's times.
 */
ins_status mc_aided_ekf_write(const mc_acc *acc, double t0_s, double dt_s, const char *dir,
                              ins_err *err);

#endif
