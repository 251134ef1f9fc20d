/*
 * strapsim.h - the public C API of libstrapsim (pkg-config strapsim): open a
 * scene, run its Monte Carlo, predict it exactly, make its error budget.
 *
 *   strapsim_scene *s;
 *   strapsim_error err;
 *   if (strapsim_scene_open("scene.yaml", &s, &err) != STRAPSIM_OK) {
 *       fprintf(stderr, "%s\n", err.message);   // "scene.yaml:12: ... (expected ...)"
 *   }
 *   strapsim_run_options opt = {.iterations = 200};
 *   strapsim_run_result r;
 *   strapsim_run(s, &opt, &r, &err);          // r.sigma_m[STRAPSIM_CROSS] ...
 *   strapsim_scene_free(s);
 *
 * Stable: this header is the whole published interface (the library's other
 * symbols are hidden); a change that breaks a program raises the soname.
 * Every function returns a strapsim_status and, on failure, fills the
 * caller's strapsim_error with the message strapsim's command line prints
 * ("file:line: what is wrong (expected ...)"); outputs are untouched then.
 * The library never prints and never ends the process: a NULL where a
 * scene, a path or an out pointer is needed is STRAPSIM_ERR_INPUT ("CALL:
 * ... must not be NULL"), err and opt may be NULL; the scene getters of a
 * NULL scene return NULL, 0 or NaN. The functions may be called from
 * several threads at once on different scenes, or on the same scene (it is
 * only read); strapsim_scene_free must not run while another call on that
 * scene does (the Python module waits for the call to end).
 *
 * Positions are in metres in the local North-East-Down frame of the
 * trajectory; along and cross are the horizontal error in the frame of the
 * true heading (cross > 0: right of the path); all at the trajectory's last
 * sample (t_s since its start). The method and the columns: doc/DESIGN.md
 * and doc/api.md.
 */
#ifndef STRAPSIM_H
#define STRAPSIM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Version of this interface: what strapsim_api_version() returns. */
#define STRAPSIM_API_VERSION 6

/* Outcome of a call; the values of the library's ins_status. */
typedef enum strapsim_status {
    STRAPSIM_OK = 0,
    STRAPSIM_ERR_INPUT = 1,  /* bad input: a file's contents, an option (the CLI's exit 2) */
    STRAPSIM_ERR_NOMEM = 2,  /* out of memory, or sizes that would overflow */
    STRAPSIM_ERR_IO = 3,     /* a file could not be read or written */
    STRAPSIM_ERR_NUMERIC = 4 /* a numerical failure (a singularity, a non-finite result) */
} strapsim_status;

/* Room for a message, NUL included (several "file:line: ..." lines). */
#define STRAPSIM_MESSAGE_BYTES 4096

/* Caller-allocated: the status and the message of a failed call. */
typedef struct strapsim_error {
    int status; /* a strapsim_status */
    char message[STRAPSIM_MESSAGE_BYTES];
} strapsim_error;

/* The five error channels, the index of every per-axis array. */
enum { STRAPSIM_NORTH = 0, STRAPSIM_EAST, STRAPSIM_DOWN, STRAPSIM_ALONG, STRAPSIM_CROSS };
#define STRAPSIM_N_AXES 5

/* strapsim_version - "0.1.0", the library's version. */
const char *strapsim_version(void);

/* strapsim_api_version - STRAPSIM_API_VERSION of the library that is loaded. */
int strapsim_api_version(void);

/* strapsim_axis_name - "north", "east", "down", "along", "cross"; NULL outside [0, 5). */
const char *strapsim_axis_name(int axis);

/*
 * strapsim_data_dir, strapsim_default_scene - the folder of the shipped
 * scenarios/ and trajectories/ (the installed DATADIR/strapsim, or
 * $STRAPSIM_DATA_DIR when set; the source tree for an uninstalled build),
 * and the scene `strapsim run` runs when given none, into buf (size bytes).
 * Return the length of the path, or -1 when it does not fit (buf is then
 * cut and NUL-terminated).
 */
int strapsim_data_dir(char *buf, size_t size);
int strapsim_default_scene(char *buf, size_t size);

/* A scene, its trajectory and prepared input: opaque. */
typedef struct strapsim_scene strapsim_scene;

/*
 * strapsim_scene_open - read the scene file at path (YAML, scenarios/README.md)
 * and its trajectory. Returns STRAPSIM_OK and *out (free with
 * strapsim_scene_free), or STRAPSIM_ERR_INPUT (the reader's message),
 * STRAPSIM_ERR_NOMEM, STRAPSIM_ERR_NUMERIC.
 */
strapsim_status strapsim_scene_open(const char *path, strapsim_scene **out, strapsim_error *err);

/* At most this many overrides in one strapsim_scene_open_set. */
#define STRAPSIM_SETS_MAX 32

/*
 * strapsim_scene_open_set - strapsim_scene_open with n_sets overrides, each
 * sets[i] a "KEY=VALUE" text as `strapsim run --set KEY=VALUE` takes it
 * (`imu.gyro.arw_mdps_rthz=[2, 2, 4]`, `iterations=200`, `imu=FILE`): VALUE
 * is a YAML value put at the dotted KEY as if the file held it there, then
 * checked as the file's values are; its problems read "--set KEY: ...".
 * n_sets 0 is strapsim_scene_open (sets may then be NULL); more than
 * STRAPSIM_SETS_MAX, or a NULL text, is STRAPSIM_ERR_INPUT.
 */
strapsim_status strapsim_scene_open_set(const char *path, const char *const *sets, size_t n_sets,
                                        strapsim_scene **out, strapsim_error *err);

/*
 * strapsim_scene_open_mode - strapsim_scene_open_set, then the scene run in
 * navigation mode mode ("free_inertial", "dead_reckoning", "ekf",
 * "ekf_gnss"; NULL: the scene's own) as `strapsim modes` runs it: the
 * scene's odometry: and ekf: sections kept, only its mode replaced (a
 * free-inertial scene file may not hold an odometry: section; here the
 * scene of an aided one runs free inertial with it). "ekf_gnss" is the
 * mode of a scene in that mode only, and such a scene takes no other (its
 * trajectory holds the drive before outage_s; doc/gnss.md). Returns as
 * strapsim_scene_open_set, or STRAPSIM_ERR_INPUT for another mode name or
 * one of those two cross-overs. Since API version 3.
 */
strapsim_status strapsim_scene_open_mode(const char *path, const char *const *sets, size_t n_sets,
                                         const char *mode, strapsim_scene **out,
                                         strapsim_error *err);

/* strapsim_scene_free - release; NULL does nothing. */
void strapsim_scene_free(strapsim_scene *scene);

/* The scene's name (its name: key, else the file stem) and file as given; NULL of NULL. */
const char *strapsim_scene_name(const strapsim_scene *scene);
const char *strapsim_scene_path(const strapsim_scene *scene);

/* The trajectory's samples, its duration (s, last minus first time), the scene's iterations
 * and seed (its iterations:, seed: keys); 0 (duration NaN) of NULL. */
size_t strapsim_scene_samples(const strapsim_scene *scene);
double strapsim_scene_duration_s(const strapsim_scene *scene);
long strapsim_scene_iterations(const strapsim_scene *scene);
unsigned long long strapsim_scene_seed(const strapsim_scene *scene);

/* How to run; all zero = the scene's iterations and seed, one thread per CPU, no files. */
typedef struct strapsim_run_options {
    long iterations;         /* 0: the scene's; else 1 .. 1e9 */
    int use_seed;            /* 0: the scene's seed; 1: seed below */
    unsigned long long seed; /* the Philox key of the run */
    int threads;             /* 0: one per CPU (at most 256); else 1 .. 256 */
    const char *output_dir;  /* NULL: write nothing; else the files of `strapsim run -o DIR`
                                (the scene's outputs: and run.json; no checkpoint), created */
} strapsim_run_options;

/* Per axis at the last sample, as `strapsim run` prints them and summary.csv holds them. */
typedef struct strapsim_run_result {
    long iterations;
    unsigned long long seed;
    int threads;
    double wall_s;                           /* wall time of the iterations (s) */
    double t_s;                              /* time of the last sample since the first (s) */
    double mean_m[STRAPSIM_N_AXES];          /* mean error (m) */
    double sigma_m[STRAPSIM_N_AXES];         /* 1 sigma over the iterations (n−1 divisor) */
    double sigma_ci95_lo_m[STRAPSIM_N_AXES]; /* its 95 % chi-square confidence interval */
    double sigma_ci95_hi_m[STRAPSIM_N_AXES];
    double cf_sigma_m[STRAPSIM_N_AXES];  /* the closed form's 1 sigma */
    double lin_sigma_m[STRAPSIM_N_AXES]; /* the exact linear 1 sigma, NaN where none */
} strapsim_run_result;

/*
 * strapsim_run - the Monte Carlo of the scene (`strapsim run`): the same
 * numbers, bit for bit, for the same iterations and seed at any thread
 * count. Returns STRAPSIM_OK and *out, or STRAPSIM_ERR_INPUT (options, a
 * scene that does not fit its trajectory or the machine's limits),
 * STRAPSIM_ERR_NOMEM, STRAPSIM_ERR_NUMERIC, STRAPSIM_ERR_IO (output_dir).
 * opt NULL: all defaults.
 */
strapsim_status strapsim_run(const strapsim_scene *scene, const strapsim_run_options *opt,
                             strapsim_run_result *out, strapsim_error *err);

/* A run's statistics at every sample of the trajectory: arrays owned (strapsim_series_free),
 * the per-axis ones row-major [n][STRAPSIM_N_AXES], row k at t_s[k]. */
typedef struct strapsim_series {
    size_t n;            /* samples */
    double *t_s;         /* [n] time since the first sample (s) */
    double *mean_m;      /* [n * 5] mean error (m) */
    double *sigma_m;     /* [n * 5] 1 sigma over the iterations (n−1 divisor) */
    double *lin_sigma_m; /* [n * 5] the exact linear 1 sigma, all NaN where none */
} strapsim_series;

/*
 * strapsim_run_series - strapsim_run that also fills *series with the 1 sigma
 * at every sample (error_vs_time.csv's columns); *out and *series are
 * untouched on failure. Same numbers as strapsim_run for the same options.
 */
strapsim_status strapsim_run_series(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    strapsim_run_result *out, strapsim_series *series,
                                    strapsim_error *err);

/* strapsim_series_free - release what a series holds; a zeroed struct is fine. */
void strapsim_series_free(strapsim_series *series);

/* One term of a budget (a noise kind on one sensor axis, or an initial error), or all. */
typedef struct strapsim_term {
    char name[32];                       /* "gyro x ARW"; "all" for the last row */
    char label[32];                      /* "gyro_x_arw"; "all" */
    double lin_sigma_m[STRAPSIM_N_AXES]; /* exact linear 1 sigma (m) at the last sample, NaN:
                                            none (a mechanism or source it does not cover) */
    double mc_sigma_m[STRAPSIM_N_AXES];  /* the Monte Carlo of this term alone (budget), NaN in a
                                            prediction */
} strapsim_term;

/* A prediction or budget: n_terms terms then one row of all terms (terms[n_terms]). */
typedef struct strapsim_budget {
    double t_s;           /* time of the last sample since the first (s) */
    size_t n_terms;       /* terms, without the all row */
    strapsim_term *terms; /* [n_terms + 1], owned */
    long iterations;      /* per Monte Carlo (budget), 0 in a prediction */
    double wall_s;        /* wall time (s) */
    char note[256];       /* "" or a note: e.g. the scene runs a mechanism other than the one
                             linearised */
} strapsim_budget;

/*
 * strapsim_predict - the exact linear prediction of every term (`strapsim
 * predict`; no Monte Carlo). Returns STRAPSIM_OK and *out (free with
 * strapsim_budget_free), or an error.
 */
strapsim_status strapsim_predict(const strapsim_scene *scene, strapsim_budget *out,
                                 strapsim_error *err);

/*
 * strapsim_budget_run - the error budget (`strapsim budget`): the prediction
 * and one Monte Carlo per term and one with all, each with opt's
 * iterations, seed and threads; with opt->output_dir, budget.csv and the
 * others there. Returns as strapsim_predict.
 */
strapsim_status strapsim_budget_run(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    strapsim_budget *out, strapsim_error *err);

/* strapsim_budget_free - release what a prediction or budget holds; a zeroed struct is fine. */
void strapsim_budget_free(strapsim_budget *b);

/* ---- since API version 3: compare and tradeoff, their results as the commands' --json ---- */

/* At most this many report times in one comparison or trade-off. */
#define STRAPSIM_MAX_TIMES 8

/* What a comparison asks of every candidate; opt NULL: the end, no Monte Carlo, no limit, cross. */
typedef struct strapsim_compare_options {
    const double *at_s;      /* report times (s from the trajectory's start), NULL: its end */
    size_t n_times;          /* of at_s, 0 .. STRAPSIM_MAX_TIMES (0: the end) */
    long mc_iterations;      /* 0: the exact linear prediction only; else 2 .. 1e9 */
    int use_seed;            /* 0: each scene's seed; 1: seed below */
    unsigned long long seed; /* the Monte Carlo's */
    int threads;             /* 0: one per CPU; else 1 .. 256 */
    double limit_m;          /* 0: none; else 3 sigma of axis at most this (m) */
    int axis;                /* of the limit: STRAPSIM_ALONG, STRAPSIM_CROSS or STRAPSIM_DOWN */
} strapsim_compare_options;

/*
 * strapsim_compare_json - the candidates scenes[0 .. n) side by side
 * (`strapsim compare`, n 1 .. 32): per candidate and time the exact linear
 * 1 sigma and 3 sigma along, cross, down and, with mc_iterations, a Monte
 * Carlo's with its 95 % interval, and whether the limit is met. labels[i]
 * names candidate i (labels or labels[i] NULL: its scene's name). Returns
 * STRAPSIM_OK and *json, a malloc'd NUL-terminated JSON text with the keys
 * of `strapsim compare --json` (doc/output.md; each candidate's kind
 * "scene", its source the scene's path), to release with
 * strapsim_json_free; or an error naming the candidate (*json untouched).
 */
strapsim_status strapsim_compare_json(const strapsim_scene *const *scenes,
                                      const char *const *labels, size_t n,
                                      const strapsim_compare_options *opt, char **json,
                                      strapsim_error *err);

/* What a trade-off asks (`strapsim tradeoff`): all fields needed but points. */
typedef struct strapsim_tradeoff_options {
    int sensor;         /* 0: gyro (ARW mdps/rtHz against BIS deg/h), 1: accel (ug/rtHz, ug) */
    int axis;           /* STRAPSIM_NORTH .. STRAPSIM_CROSS */
    double k_sigma;     /* the multiple of sigma, > 0 */
    double limit_m;     /* the limit of k_sigma sigma of axis (m), > 0 */
    const double *at_s; /* the times (s from the start, after it and within the trajectory) */
    size_t n_times;     /* 1 .. STRAPSIM_MAX_TIMES */
    long points;        /* on each frontier, 2 .. 10000; 0: 41 */
} strapsim_tradeoff_options;

/*
 * strapsim_tradeoff_json - the frontiers of white-noise and bias-instability
 * pairs of the sensor that meet the limit at each time, and the scene's own
 * IMU against each, from the exact linear prediction. Returns STRAPSIM_OK
 * and *json (the keys of `strapsim tradeoff --json`, doc/output.md; release
 * with strapsim_json_free), STRAPSIM_ERR_INPUT for an option out of range
 * or a time beyond the trajectory, STRAPSIM_ERR_NUMERIC when the limit
 * cannot be met even by a noise-free sensor.
 */
strapsim_status strapsim_tradeoff_json(const strapsim_scene *scene,
                                       const strapsim_tradeoff_options *opt, char **json,
                                       strapsim_error *err);

/* strapsim_json_free - release a JSON text of this library; NULL does nothing. */
void strapsim_json_free(char *json);

/* ---- since API version 4: the safety answers of a run (doc/departure.md) ---- */

/* The departure answers: leaving on the left, on the right, overrunning the stopping point. */
enum { STRAPSIM_LEFT = 0, STRAPSIM_RIGHT, STRAPSIM_OVERRUN };
#define STRAPSIM_N_DEPARTURES 3

/* One departure answer: P(the error passes the margin at some sample of the stop). */
typedef struct strapsim_departure {
    double margin_m;     /* the lane's margin of this answer (m); 0: not asked, all else NaN */
    long mc_count;       /* iterations whose path crossed */
    double p_mc;         /* mc_count / iterations */
    double p_mc_ci95_lo; /* its 95 % Clopper–Pearson interval */
    double p_mc_ci95_hi;
    double p_exact;      /* the exact linear Gaussian answer (Genz), NaN where there is none */
    double p_exact_err3; /* Genz's stated error (3 standard errors) */
} strapsim_departure;

/* What a run says beyond the end values, as `strapsim run --json` and summary.csv do. */
typedef struct strapsim_safety {
    double worst_3sigma_m[STRAPSIM_N_AXES];              /* max of 3 sigma (m) over every sample of
                                                            the stop (ekf_gnss: from the outage) */
    double worst_3sigma_t_s[STRAPSIM_N_AXES];            /* its time since the first sample (s), the
                                                            earliest on a tie */
    int lane;                                            /* 1: the scene has a lane: section */
    strapsim_departure departure[STRAPSIM_N_DEPARTURES]; /* [STRAPSIM_LEFT ..] */
    size_t exact_n_times;   /* grid samples of the exact answer, 0: none */
    double exact_grid_dt_s; /* their spacing (s), NaN: none */
    char exact_note[256];   /* "" or why there is no exact answer (a mode without the
                               free-inertial linear model, a term without statistics) */
} strapsim_safety;

/*
 * strapsim_run_safety - strapsim_run_series (series NULL: strapsim_run) that
 * also fills *safety: the worst point of 3 sigma per axis over the stop and,
 * for a scene with a lane, the probabilities of leaving it on either side
 * and of overrunning the stopping point, by the Monte Carlo (its iterations'
 * extremes) and exactly where the mode has the linear model: the values of
 * `strapsim run --json` and summary.csv for the same scene, iterations and
 * seed. Returns as strapsim_run; *out, *series and *safety are untouched on
 * failure. Since API version 4.
 */
strapsim_status strapsim_run_safety(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    strapsim_run_result *out, strapsim_series *series,
                                    strapsim_safety *safety, strapsim_error *err);

/* ---- since API version 5: each percentile's worst point over the stop ---- */

/* The percentile levels of |error|: 50, 95, 99 and 99.73 % (the index of worst_m's rows). */
enum { STRAPSIM_P50 = 0, STRAPSIM_P95, STRAPSIM_P99, STRAPSIM_P99_73 };
#define STRAPSIM_N_PCT 4

/* The radial (horizontal) error, the row after the five axes of strapsim_worst_stop. */
#define STRAPSIM_RADIAL 5
#define STRAPSIM_N_PCT_AXES 6

/* summary.csv's worst_stop_* columns (and run --json's keys) of a run. */
typedef struct strapsim_worst_stop {
    int kept;                     /* 1: the run kept the grid of the stop; 0: every value NaN
                                     (a run of more than 10^6 iterations times grid samples) */
    double level[STRAPSIM_N_PCT]; /* 0.50, 0.95, 0.99, 0.9973 */
    double worst_m[STRAPSIM_N_PCT_AXES][STRAPSIM_N_PCT];   /* [axis][level]: the largest
                                      percentile of |error| of that axis (STRAPSIM_ALONG,
                                      _CROSS, _DOWN; STRAPSIM_RADIAL: sqrt(north^2 + east^2))
                                      over the grid of the stop (at most 100 samples, every
                                      ceil((n-1)/100)-th counted back from the last) and the
                                      last sample (m); NaN for north and east */
    double worst_t_s[STRAPSIM_N_PCT_AXES][STRAPSIM_N_PCT]; /* its time since the first sample
                                      (s), the earliest on a tie */
} strapsim_worst_stop;

/*
 * strapsim_run_worst_stop - strapsim_run_safety (safety and series may be NULL) that also
 * fills *worst with each percentile's worst point over the stop: the values of summary.csv's
 * worst_stop_p50_m ... worst_stop_p99.73_t_s columns and of `strapsim run --json` for the
 * same scene, iterations and seed (the percentiles are order statistics of the iterations'
 * |error|, doc/statistics.md; their worst over the stop: doc/departure.md). Every run of the
 * library keeps the iterations' |error| at the last sample and on the grid (32 bytes per
 * iteration and sample); one too large for the machine's memory with them runs without
 * (kept 0). Returns as strapsim_run; nothing is touched on failure. Since API version 5.
 */
strapsim_status strapsim_run_worst_stop(const strapsim_scene *scene,
                                        const strapsim_run_options *opt, strapsim_run_result *out,
                                        strapsim_series *series, strapsim_safety *safety,
                                        strapsim_worst_stop *worst, strapsim_error *err);

/* ---- since API version 6: the navigation modes of a scene, as `strapsim modes --json` ---- */

/* strapsim_modes_json's ekf_budget_iterations for the command's default. */
#define STRAPSIM_EKF_BUDGET_DEFAULT (-1L)

/*
 * strapsim_modes_json - `strapsim modes`: the scene free inertial, dead
 * reckoned and EKF-aided (its odometry: and ekf: sections; its own mode does
 * not matter), each a Monte Carlo of opt's iterations, seed and threads,
 * with the exact budget of the first two and the EKF's per-source Monte-Carlo
 * budget (ekf_budget_iterations per source, as --ekf-budget-iterations:
 * STRAPSIM_EKF_BUDGET_DEFAULT for the command's default, 200 or the
 * iterations if fewer; 0 for none; else 1 .. 1e9) and NEES. A scene in
 * navigation mode ekf_gnss (a gnss: receiver and outage_s; doc/gnss.md) runs
 * those three over its stop alone, cut from the drive at outage_s, and adds
 * the row ekf_gnss: the fused filter over the drive, then the stop from its
 * own hand-over, its error absolute and since the outage. With
 * opt->output_dir, the files of `strapsim modes -o DIR` there (modes.csv,
 * modes_budget.csv, run.json). Returns STRAPSIM_OK and *json, the object
 * `strapsim modes --json` prints for the same scene, iterations, seed and
 * ekf_budget_iterations, byte for byte (doc/output.md; its output_dir
 * opt's, null without one; release with strapsim_json_free), or
 * STRAPSIM_ERR_INPUT for an option out of range (iterations 1, as the
 * command's -n 1: a 1 sigma needs two), or an error of a run (*json
 * untouched). Since API version 6.
 */
strapsim_status strapsim_modes_json(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    long ekf_budget_iterations, char **json, strapsim_error *err);

#ifdef __cplusplus
}
#endif

#endif
