/*
 * mc_runinfo.h - what a run's output directory says of itself, for the
 * titles of its figures (mc_plot.h) and its one-page report (mc_html.h).
 *
 * Read from DIR/run.json (mc_report.h) and, for the IMU and the hand-over
 * errors, the scene file it names. run.json is read by key, defensively:
 * a key may be absent, and where its spelling has changed both are tried.
 */
#ifndef MC_RUNINFO_H
#define MC_RUNINFO_H

#include <stddef.h>

/* Capacity of one text field of mc_runinfo (bytes). */
#define MC_RUNINFO_TEXT_BYTES 600

/* A run directory described in words (UTF-8, unescaped; "" when unknown). */
typedef struct mc_runinfo {
    int has_json;                           /* 1 when DIR/run.json was read */
    char scene[256];                        /* the scene's name */
    char scene_file[MC_RUNINFO_TEXT_BYTES]; /* as run.json names it */
    char command[32];                       /* "run", "budget", ... ("run" when not said) */
    char iterations[32];                    /* digits, "" without a Monte Carlo */
    char seed[32];                          /* digits, "" without a Monte Carlo */
    char navigation[64];                    /* "free_inertial", "ekf", ... */
    /* the IMU: the stem of the file the scene includes (imu: imu/bosch_bmi088.yaml ->
       "bosch_bmi088"), else its noise terms as scene keys (arw_mdps_rthz=5, ...) */
    char imu[MC_RUNINFO_TEXT_BYTES];
    char overrides[MC_RUNINFO_TEXT_BYTES]; /* the --set list, "; "-separated */
    char handover[MC_RUNINFO_TEXT_BYTES];  /* hand-over errors: the initial: file's stem,
                                              "inline in the scene", or "none" (the true state) */
    char versions[MC_RUNINFO_TEXT_BYTES];  /* "strapsim 0.1.0, libyaml 0.2.5, ..." */
    char wall_time_s[32];                  /* as written */
    char stop_from_s[32]; /* where the stop begins when not at the start (ekf_gnss: the outage,
                             s from the trajectory's start), as written; "" otherwise */
} mc_runinfo;

/*
 * mc_runinfo_read - describe output directory dir.
 * Given: dir. Returned: *ri filled ("" for what is not known; has_json 0 and the
 * scene "" without run.json). Never fails.
 */
void mc_runinfo_read(const char *dir, mc_runinfo *ri);

/*
 * mc_runinfo_title - the first title lines of a figure, joined by "\n":
 * "scene — N iterations, seed S" (or "scene — strapsim COMMAND") and
 * "IMU: ...; hand-over: ...; --set ..." (two lines when longer than 80 bytes; a
 * list of IMU terms longer than a line cut after a whole term, with "…").
 * Without run.json: "DIR (no run.json)".
 */
void mc_runinfo_title(const mc_runinfo *ri, const char *dir, char *out, size_t size);

#endif
