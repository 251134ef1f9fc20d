/*
 * mc_scene.h - scene files (YAML, DESIGN.md "Scene file"), read with libyaml.
 *
 * A scene names only what it uses; everything it omits is off. Values are
 * converted to SI on reading (ins_units.h). Paths inside a scene are relative
 * to the scene file's directory.
 *
 *   name: aggressive in-lane stop
 *   trajectory: ../trajectories/aggressive_in_lane_stop_10s.csv
 *   iterations: 3000
 *   seed: 1
 *   gravity: on                # on | off
 *   mechanism: euler           # euler (only one for now)
 *   imu:
 *     gyro:  {arw_mdps_rthz: [5, 5, 5], bis_dph: [5, 5, 5]}
 *     accel: {vrw_ug_rthz: [200, 200, 200], bis_ug: [50, 50, 50]}
 *   noise: {record_s: 540, pre_period_s: 180, pink: fft}
 *   outputs: [error_vs_time, summary]
 *
 * A noise value may be a list of three (x, y, z) or one number for all axes.
 */
#ifndef MC_SCENE_H
#define MC_SCENE_H

#include <stdint.h>

#include "ins_status.h"

#define MC_SCENE_PATH_BYTES 4096
#define MC_SCENE_NAME_BYTES 256

/* Output files a scene may request (bit mask). */
enum {
    MC_OUT_ERROR_VS_TIME = 1u << 0, /* error_vs_time.csv */
    MC_OUT_SUMMARY = 1u << 1        /* summary.csv */
};

typedef enum mc_pink_kind { MC_PINK_FFT = 0 } mc_pink_kind;

typedef struct mc_scene {
    char path[MC_SCENE_PATH_BYTES];            /* the scene file as given */
    char name[MC_SCENE_NAME_BYTES];            /* "name:", default: file stem */
    char trajectory_path[MC_SCENE_PATH_BYTES]; /* resolved against the scene's dir */
    long iterations;                           /* >= 1, default 1000 */
    uint64_t seed;                             /* default 1 */
    int gravity_on;                            /* 1 (default) or 0 */
    /* gyro, per body axis x,y,z; 0 = off */
    double gyro_arw_rad_rts[3]; /* angle random walk density (rad/s/√Hz = rad/√s) */
    double gyro_bis_radps[3];   /* bias instability Allan floor σ_BIS (rad/s) */
    /* accelerometer, per body axis; 0 = off */
    double accel_vrw_mps_rts[3]; /* velocity random walk density (m/s²/√Hz = m/s/√s) */
    double accel_bis_mps2[3];    /* bias instability Allan floor σ_BIS (m/s²) */
    /* noise record */
    double record_s;     /* noise record length (s), default 540 */
    double pre_period_s; /* offset-estimation pre-period (s), default 180; 0 = none */
    mc_pink_kind pink;   /* 1/f generator, default MC_PINK_FFT */
    unsigned outputs;    /* MC_OUT_* mask; default 0 (stdout and run.json only) */
} mc_scene;

/*
 * mc_scene_read - read and validate a scene file.
 * Rejects, with "path:line: what is wrong (expected ...)": YAML syntax errors,
 * unknown keys (at any level), wrong types (a list where a number belongs, a
 * non-numeric string, a fraction where an integer belongs), negative noise
 * densities, iterations < 1 or > 1e9, a record_s <= 0, a pre-period < 0 or
 * not shorter than the record, unknown outputs or pink kinds, a missing
 * trajectory key, duplicate keys. Does not open the trajectory file.
 * Returns INS_OK and fills *scene, or INS_ERR_INPUT / INS_ERR_IO with *scene
 * untouched.
 */
ins_status mc_scene_read(const char *path, mc_scene *scene, ins_err *err);

/* mc_scene_has_pink - 1 when any axis has a bias-instability term. */
int mc_scene_has_pink(const mc_scene *scene);

#endif
