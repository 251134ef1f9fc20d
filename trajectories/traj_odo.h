/*
 * traj_odo.h - the odometry columns of a trajectory from its kinematics
 * (trajectories/README.md "Odometry columns", doc/odometry.md "True wheel
 * speeds and steering angle").
 */
#ifndef TRAJ_ODO_H
#define TRAJ_ODO_H

#include "ins_status.h"
#include "traj.h"

/* The vehicle geometry the odometry columns are made with (m, m, ratio). */
typedef struct traj_odo_geometry {
    double cg_to_front_m;  /* a */
    double cg_to_rear_m;   /* b; wheelbase L = a + b */
    double steering_ratio; /* i_s: steering-wheel angle per road-wheel angle */
} traj_odo_geometry;

/*
 * traj_odo_attach - give tr the four odometry columns: the kinematic single
 * track's rolling speeds v_r, v_f, road-wheel angle δ and steering-wheel
 * angle δ_sw of ins_odo_truth_make (ins_odo.h) for geometry g, from tr's
 * v_n, attitude and ω_b; and the notes lines "odometry_cg_to_front_m: a",
 * "odometry_cg_to_rear_m: b", "odometry_steering_ratio: i_s" (17 digits).
 * A wheel speed below 0 (the vehicle moving backwards, or rounding at
 * standstill of at most 1e-9 m/s, written as 0) is refused. Returns INS_OK,
 * INS_ERR_INPUT (a geometry that is not finite and positive, a backwards
 * wheel, notes full) or INS_ERR_NOMEM; tr is unchanged on failure.
 */
ins_status traj_odo_attach(traj *tr, const traj_odo_geometry *g, ins_err *err);

#endif
