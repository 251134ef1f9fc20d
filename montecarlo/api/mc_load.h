/*
 * mc_load.h - private to montecarlo/: the one loader of a scene and its
 * inputs, and where the shipped scenes are. Used by the command line
 * (cli/mc_inputs.c) and by the public API (strapsim.h); prints nothing.
 */
#ifndef MC_LOAD_H
#define MC_LOAD_H

#include <stddef.h>

#include "ins_status.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_nav.h"

/* The scene run when none is given, a file of DATA_DIR/scenarios/. */
#define MC_DEFAULT_SCENE "aggressive_in_lane_stop.yaml"

/*
 * mc_load_inputs - read the scene at scene_path (with the --set overrides
 * sets, NULL for none: mc_scene_read_set), its trajectory with the
 * scene's gravity applied once (traj_geo.h) and, when nav is not NULL, the
 * prepared navigation input (traj_nav.h).
 * Returns INS_OK with *scene, *tr (free with traj_free) and *nav (free with
 * traj_nav_input_free), or: INS_ERR_INPUT for a scene or trajectory file that
 * cannot be read or is wrong (the reader's "file:line: ..." message; a
 * trajectory's is followed by "\n  (trajectory of scene PATH)"),
 * INS_ERR_NOMEM, or the status of the gravity or the prepared input (the
 * gravity's message is prefixed by the scene file). Nothing to free then.
 */
ins_status mc_load_inputs(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                          traj **tr, traj_nav_input *nav, ins_err *err);

/*
 * mc_load_inputs_ex - mc_load_inputs with the load-time checks of the
 * trajectory spelled out: its sample rate is always checked
 * (MC_MIN_SAMPLE_RATE_HZ .. MC_MAX_SAMPLE_RATE_HZ, mc_limits.h: a 0.2 Hz
 * file of time stamps in milliseconds blamed the noise record), and with
 * consistency its IMU columns against its positions: the scene's mechanism
 * without noise (mc_check_noise_free, as `strapsim check` runs it) may
 * drift at most MC_LOAD_TRAJ_CONSISTENT_M from the trajectory's own
 * positions, else INS_ERR_INPUT (it reported a 180 m mean error without a
 * word). `strapsim check` loads with consistency 0: reporting that drift is
 * its purpose. mc_load_inputs is consistency 1.
 */
#define MC_LOAD_TRAJ_CONSISTENT_M 1.0
ins_status mc_load_inputs_ex(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                             traj **tr, traj_nav_input *nav, int consistency, ins_err *err);

/*
 * mc_load_stop - the stop of a drive before the outage (a scene in navigation mode ekf_gnss,
 * whose trajectory drive the loader kept whole): a new trajectory of drive's samples from the
 * one nearest to scene->outage_s on, its time since then, as the loader cuts the trajectory of
 * a scene in any other mode, and its prepared input (traj_nav.h) with the scene's gravity.
 * Returns INS_OK with *stop (traj_free) and *nav (traj_nav_input_free), or INS_ERR_NOMEM
 * (nothing to free then). The scene of `strapsim modes`' other rows (cli/cmd_modes.c).
 */
ins_status mc_load_stop(const mc_scene *scene, const traj *drive, traj **stop, traj_nav_input *nav,
                        ins_err *err);

/*
 * mc_data_dir - the folder that holds the shipped scenarios/ and
 * trajectories/, into buf (size bytes): $STRAPSIM_DATA_DIR when set and not
 * empty; else, for the executable of the build tree, the source tree; else
 * the installed one (DATADIR/strapsim, fixed at configuration) when it has
 * scenarios/; else the source tree when it is there (a program linked
 * against the uninstalled library); else the installed one. Returns buf.
 */
const char *mc_data_dir(char *buf, size_t size);

/*
 * mc_default_scene - the default scene's path into buf: scenarios/
 * MC_DEFAULT_SCENE of the working directory when it is there (relative, as
 * strapsim always printed it), else mc_data_dir's. Returns buf.
 */
const char *mc_default_scene(char *buf, size_t size);

#endif
