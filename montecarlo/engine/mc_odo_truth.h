/*
 * mc_odo_truth.h - the true odometry of a scene's run: the trajectory's odometry columns
 * (trajectories/README.md "Odometry columns"), checked against the kinematics of the scene's
 * vehicle geometry (doc/odometry.md "Where the truth comes from").
 */
#ifndef MC_ODO_TRUTH_H
#define MC_ODO_TRUTH_H

#include <stddef.h>

#include "ins_odo.h"
#include "ins_status.h"
#include "mc_mode.h"
#include "mc_scene.h"
#include "traj.h"

/*
 * Relative tolerance of a column against the kinematics: |column − kinematic| <=
 * MC_ODO_COLUMN_RTOL·max(1, |kinematic|) (m/s or rad). A column written by strapsim reads back
 * as the same double (15 to 17 digits), and the same geometry gives the same double: 0. A file
 * from another program that evaluates doc/odometry.md's formulas in its own order agrees to a
 * few ulp (1e-14 at 40 m/s) and, printed with 10 significant digits, to 5e-10 relative: 1e-9
 * accepts both. A vehicle of another geometry disagrees far beyond it wherever the vehicle
 * turns: ∂δ_sw/∂i_s = δ (a 1 % steering ratio error is 0.16·δ, 5e-3 rad at δ = 2°), and
 * ∂v_f/∂a = r·sin δ (0.1 m of a at r = 0.1 rad/s, δ = 1° is 1.7e-4 m/s).
 */
#define MC_ODO_COLUMN_RTOL 1e-9

/*
 * mc_odo_columns_check - for a scene whose mode (the row `mode`, usually the scene's:
 * mc_mode_of) needs the odometry (mode->needs & MC_NEEDS_ODO): tr must carry the odometry columns,
 * each within MC_ODO_COLUMN_RTOL of the kinematics of m's vehicle geometry (cg_to_front_m,
 * cg_to_rear_m, steering_ratio). Nothing is checked for a mode that does not need them
 * (free_inertial), or for a trajectory made in memory (tr->source "") without them. Returns INS_OK;
 * INS_ERR_INPUT with "trajectory.csv:LINE: ..." (the header's line for missing columns, the row's
 * for a disagreement); INS_ERR_NOMEM.
 */
ins_status mc_odo_columns_check(const mc_mode *mode, const ins_odo_model *m, const traj *tr,
                                ins_err *err);

/*
 * mc_odo_truth_of - the true odometry of the first n <= tr->n samples for model m: the
 * kinematics (ins_odo_truth_make: v_x, v_y, r, a_x), with the rolling speeds, road-wheel and
 * steering-wheel angles taken from tr's odometry columns when it has them (after
 * mc_odo_columns_check for `mode`). A trajectory read from a file without them is refused (the
 * check's message); one made in memory without them keeps the kinematics. Returns INS_OK and
 * *out (ins_odo_truth_free), INS_ERR_INPUT, INS_ERR_NOMEM.
 */
ins_status mc_odo_truth_of(const mc_mode *mode, const ins_odo_model *m, const traj *tr, size_t n,
                           ins_odo_truth *out, ins_err *err);

#endif
