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

/*
 * The exact linear prediction of dead reckoning (doc/odometry.md "Linear prediction"): the
 * recursion above linearised about the noise-free run (ins_dr_nominal) as an ins_linear model
 * of ins_linear.h's form, so that its covariance machinery applies unchanged. State slots:
 * δN (0), δE (1), δψ (8); the others are carried as identity (not navigated). Per step k−1 → k,
 * with c, s = cos, sin ψ̄_k, u = u_k, v_y = b·ω̄_k and g = dt·(−s·b − (u s + v_y c)·dt/2,
 * c·b + (u c − v_y s)·dt/2, 1) the response to δω̄:
 *   δψ_k = δψ_k−1 + g_ψ δω̄,  δN_k = δN_k−1 − dt(u s + v_y c)δψ_k−1 + g_N δω̄ + dt·c·δu_k,
 *   δE_k = δE_k−1 + dt(u c − v_y s)δψ_k−1 + g_E δω̄ + dt·s·δu_k,
 *   δω̄ = (δω_z,k−1 + δω_z,k)/2 (gyro heading), or
 *       = tan δ̄/L·δu_k + u/(L cos²δ̄)·(δsw_k−1 + δsw_k)/(2 i_s) (steering heading);
 * with speed_from mean, u = (u_r + u_f cos δ̄)/2 reads the steering angle too: δu_k gains
 * −u_f·sin δ̄/(4 i_s)·(δsw_k−1 + δsw_k) (its response that of δu_k).
 * Input columns: INS_DR_IN_IMU: the yaw gyro on INS_LIN_GYRO_Z (every other column 0, so an IMU
 * noise term on any other axis has no effect); INS_DR_IN_ODO: δu_k (the speed error of interval
 * k) on INS_DR_LIN_SPEED and δsw_k (the steering-wheel angle error) on INS_DR_LIN_STEER.
 */
enum { INS_DR_LIN_SPEED = 0, INS_DR_LIN_STEER = 1 };
typedef enum ins_dr_inputs { INS_DR_IN_IMU = 0, INS_DR_IN_ODO = 1 } ins_dr_inputs;

/* ins_dr_nominal_model - m with every random and quantizing error off (the slip kept). */
void ins_dr_nominal_model(const ins_odo_model *m, ins_odo_model *out);

/*
 * ins_dr_linear_new - the model of inputs `in` about the DR run of the true gyro gyro_radps[3n]
 * and the noise-free measurements meas (ins_odo_measure of the nominal model) from yaw0_rad.
 * Returns the model (ins_linear_free) or NULL with a message.
 */
ins_linear *ins_dr_linear_new(const ins_odo_model *m, size_t n, double dt_s,
                              const double *gyro_radps, const ins_odo_meas *meas, double yaw0_rad,
                              ins_dr_inputs in, ins_err *err);

#endif
