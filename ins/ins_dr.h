/*
 * ins_dr.h - 2-D dead reckoning from wheel speed and the yaw gyro (or the steering angle)
 * (doc/odometry.md "Dead reckoning"). Pure: no I/O.
 *
 * From the initial position N_0, E_0 and heading ψ_0, per sample interval k−1 → k (dt):
 *   ω̄_k = (ω_z,k−1 + ω_z,k)/2              (yaw gyro; 2-D: the body z axis taken as vertical)
 *     or  u_k·tan(δ̄_k)/L, δ̄_k = (δ_sw,k−1 + δ_sw,k)/(2·i_s)   (steering, single-track kinematics)
 *   ψ_k = ψ_k−1 + ω̄_k·dt,  ψ̄_k = (ψ_k−1 + ψ_k)/2
 *   u_k = the rear axle's interval speed, or the mean of rear and front·cos δ̄_k
 *   v_y = b·ω̄_k                              (kinematic single track: no rear-axle side slip)
 *   N_k = N_k−1 + (u_k cos ψ̄_k − v_y sin ψ̄_k)·dt,  E_k = E_k−1 + (u_k sin ψ̄_k + v_y cos ψ̄_k)·dt
 * Down is not navigated: the caller holds the truth's height (error 0).
 */
#ifndef INS_DR_H
#define INS_DR_H

#include <stddef.h>

#include "ins_linear.h"
#include "ins_odo.h"
#include "ins_status.h"

/*
 * ins_dr_run - dead-reckon n samples: gyro_radps[3n] (the z column is used), the measured
 * odometry meas (interval speeds, steering angle), model m (speed and heading source,
 * geometry), p0_n_m[2] and yaw0_rad; positions into pos_ne_m[2n] (N, E per sample) and, when
 * yaw_rad is non-NULL, the heading per sample into yaw_rad[n].
 */
void ins_dr_run(const ins_odo_model *m, size_t n, double dt_s, const double *gyro_radps,
                const ins_odo_meas *meas, const double p0_n_m[2], double yaw0_rad, double *pos_ne_m,
                double *yaw_rad);

#endif
