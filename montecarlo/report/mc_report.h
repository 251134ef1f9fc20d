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
#include "mc_departure_report.h"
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
    const mc_departure_in *departure; /* the departure probabilities (mc_departure_report.h),
                                         or NULL: none */
    const char *extra_json;           /* NULL, or more keys of run.json written as they are before
                                         "files", each line `  "key": value,` (ekf_gnss: its bridging
                                         time and sweep, mc_gnss_report.h) */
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
    const char *extra_json;   /* NULL, or more keys written as they are before "files", each
                                 line `  "key": value,` (compare: its candidates and limit) */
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
 * mc_report_print_json - the same as one JSON object (`run --json`, every
 * key in doc/output.md): {"scene", "iterations", "seed", "t_s", "channels":
 * {"north": {"mean_m", "sigma_m", "sigma_ci95_lo_m", "sigma_ci95_hi_m",
 * "3sigma_m", "cf_sigma_m", "lin_sigma_m", the control variate "cv_mean_m",
 * "cv_sigma_m", "cv_sigma_ci95_lo_m", "cv_sigma_ci95_hi_m", "resid_sigma_m",
 * the percentiles of |error| "p50_m", "p50_ci95_lo_m", ... "p99.73_ci95_hi_m",
 * the worst point "worst_3sigma_m", "worst_3sigma_t_s", each percentile's worst over the
 * stop "worst_stop_p50_m", "worst_stop_p50_t_s", ... "worst_stop_p99.73_t_s" (null for
 * north and east)}, ...}, "radial": {the percentiles, their worst over the stop}, with a lane "departure": {"left": {"margin_m", "p_mc",
 * "p_mc_ci95_lo", "p_mc_ci95_hi", "p_exact", "p_exact_err3", "n_times"}, "right",
 * "overrun"} (the asked ones, mc_departure_report.h), "output_dir"}, at the last
 * sample, as summary.csv's rows there; null where there is no value.
 */
void mc_report_print_json(FILE *out, const mc_report_in *in, const char *dir);

/* The percentile levels of summary.csv: 50, 95, 99 and 99.73 %. */
#define MC_REPORT_N_PCT 4

/*
 * mc_report_worst_stop - each percentile's worst point over the stop of in's run (in->tr,
 * in->res): summary.csv's and run --json's worst_stop_* values, the largest percentile j of
 * percentile channel c (MC_PCT_*: |along|, |cross|, |down|, radial) over the grid of the stop
 * and the report times into v_m[c][j] (m) and its time since the first sample into t_s[c][j]
 * (s; ties: the earliest). Returns 1, or 0 when the run kept no grid (a run without
 * percentiles, above MC_GRID_MAX_ROWS iteration-samples, resumed from an older checkpoint) or
 * memory is short: every value NaN then.
 */
int mc_report_worst_stop(const mc_report_in *in, double v_m[MC_PCT_N_CHAN][MC_REPORT_N_PCT],
                         double t_s[MC_PCT_N_CHAN][MC_REPORT_N_PCT]);

#endif
