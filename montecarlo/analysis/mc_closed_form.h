/*
 * mc_closed_form.h - the closed-form σ (m) of a scene's position error per
 * channel at a sample of its trajectory: the column "cf" of the run's table,
 * the budget and the prediction (doc/DESIGN.md, doc/odometry.md "The
 * closed-form column").
 */
#ifndef MC_CLOSED_FORM_H
#define MC_CLOSED_FORM_H

#include <stddef.h>

#include "ins_noise_kinds.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

/*
 * mc_closed_form_has - 1 when mc_closed_form has a formula for
 * kind on sensor s, body axis: the kind's own (gravity coupling, seed eqs
 * 2.22/2.23) or a braking closed form (ins_cf_braking_*: accelerometer x
 * scale factor, accelerometer y and z misalignment onto x, roll-gyro
 * g-sensitivity).
 */
int mc_closed_form_has(const ins_noise_kind *kind, ins_sensor s, unsigned axis);

/*
 * mc_closed_form - closed-form σ (m) per channel at sample k (time
 * t_k − t_0 since the start): along, cross, down from ins_imu_model_cf_position;
 * north and east by projecting along/cross with the true heading ψ_k
 * (σ_N² = cos²ψ·σ_a² + sin²ψ·σ_c², σ_E² = sin²ψ·σ_a² + cos²ψ·σ_c²).
 */
void mc_closed_form(const mc_scene *scene, const traj *tr, size_t k, double sigma_m[MC_N_CHAN]);

/*
 * mc_closed_form_mode - the closed-form σ of the scene's navigation mode: free inertial
 * mc_closed_form; dead reckoning its own (doc/odometry.md "The closed-form column": the
 * wheel radius and white speed noise along, the yaw gyro's white noise across, down 0; NaN in a
 * channel none of whose terms is on); the ekf none (NaN).
 */
void mc_closed_form_mode(const mc_scene *scene, const traj *tr, size_t k,
                         double sigma_m[MC_N_CHAN]);

#endif
