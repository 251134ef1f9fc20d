/*
 * mc_report.h - what a run writes: error_vs_time.csv, summary.csv, run.json
 * and the table on stdout (doc/DESIGN.md "Outputs").
 *
 * Files are written to temporary names in the output directory, checked
 * (every write, flush and close), and renamed only when all of them were
 * written: a reader never sees half a file, and a failed run leaves none.
 */
#ifndef MC_REPORT_H
#define MC_REPORT_H

#include <stdint.h>
#include <stdio.h>

#include "ins_status.h"
#include "mc_run.h"
#include "mc_samples.h"

/* Everything a report shows. */
typedef struct mc_report_in {
    const mc_scene *scene;
    const traj *tr;
    const mc_result *res;
    uint64_t seed;
    const char *version;            /* strapsim version string */
    const mc_samples *samples;      /* sample paths; required when the scene asks for samples */
    const double *lin_sigma_m;      /* [n·MC_N_CHAN] exact linear 1σ (m, mc_budget.h), NaN where a
                                       term has none; NULL: error_vs_time.csv has no such columns */
    const char *const *other_files; /* NULL-terminated names of the files the caller writes
                                       into the directory too (run.json lists them), or NULL */
} mc_report_in;

/*
 * mc_report_write - write the files the scene asks for (error_vs_time.csv,
 * summary.csv) and run.json into dir, creating dir (and parents) if needed.
 * Returns INS_OK or INS_ERR_IO with the file and the reason in err; on
 * failure no file of this run is left in dir.
 */
ins_status mc_report_write(const char *dir, const mc_report_in *in, ins_err *err);

/* What run.json says of a command other than `run` (budget, tradeoff, allan). */
typedef struct mc_report_meta {
    const char *command;      /* "budget" */
    const mc_scene *scene;    /* its scene (name, file, --set, IMU), or NULL */
    const char *name;         /* without a scene: what was analysed (a log's stem) */
    long iterations;          /* per Monte Carlo, 0: none */
    uint64_t seed;            /* with iterations */
    const char *const *files; /* NULL-terminated names written beside run.json */
} mc_report_meta;

/*
 * mc_report_write_meta - dir/run.json for a command other than run:
 * strapsim_version, versions, command, scene_name (or name), scene_file,
 * set, iterations and seed (when there are), imu, files. It names the
 * scene in the figures' titles (mc_plot.h). INS_OK or INS_ERR_IO.
 */
ins_status mc_report_write_meta(const char *dir, const mc_report_meta *m, ins_err *err);

/* mc_report_print - the readable final-time table (1σ, 3σ, CI, closed form). */
void mc_report_print(FILE *out, const mc_report_in *in);

/*
 * mc_report_print_json - the same as one JSON object (`run --json`):
 * {"scene", "iterations", "seed", "t_s", "channels": {"north": {"mean_m",
 * "sigma_m", "sigma_ci95_lo_m", "sigma_ci95_hi_m", "3sigma_m", "cf_sigma_m",
 * "lin_sigma_m"}, ...}, "output_dir"}; null where there is no value.
 */
void mc_report_print_json(FILE *out, const mc_report_in *in, const char *dir);

/*
 * mc_report_has_closed_form - 1 when mc_report_closed_form has a formula for
 * kind on sensor s, body axis: the kind's own (gravity coupling, seed eqs
 * 2.22/2.23) or a braking closed form (ins_cf_braking_*: accelerometer x
 * scale factor, accelerometer y and z misalignment onto x, roll-gyro
 * g-sensitivity).
 */
int mc_report_has_closed_form(const ins_noise_kind *kind, ins_sensor s, unsigned axis);

/*
 * mc_report_closed_form - closed-form σ (m) per channel at sample k (time
 * t_k − t_0 since the start): along, cross, down from ins_imu_model_cf_position;
 * north and east by projecting along/cross with the true heading ψ_k
 * (σ_N² = cos²ψ·σ_a² + sin²ψ·σ_c², σ_E² = sin²ψ·σ_a² + cos²ψ·σ_c²).
 */
void mc_report_closed_form(const mc_scene *scene, const traj *tr, size_t k,
                           double sigma_m[MC_N_CHAN]);

/*
 * mc_report_mode_closed_form - the closed-form σ of the scene's navigation mode: free inertial
 * mc_report_closed_form; dead reckoning its own (doc/odometry.md "The closed-form column": the
 * wheel radius and white speed noise along, the yaw gyro's white noise across, down 0; NaN in a
 * channel none of whose terms is on); the ekf none (NaN).
 */
void mc_report_mode_closed_form(const mc_scene *scene, const traj *tr, size_t k,
                                double sigma_m[MC_N_CHAN]);

#endif
