/*
 * cmd_run.c - `strapsim run`: the Monte Carlo of one scene.
 *
 *   strapsim run [SCENE] [-o DIR] [--iterations N] [--seed S] [--threads T]
 *   strapsim run --resume DIR [--iterations N] [--threads T]
 *
 * Every input is read and checked before the first iteration; nothing is
 * written when the input is bad. A run checkpoints its merged statistics
 * into DIR (mc_checkpoint.h) after its first block, at intervals, at the end
 * and on SIGINT/SIGTERM/SIGHUP/SIGQUIT;
 * --resume continues it, or extends a finished one to more iterations.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mc_budget.h"
#include "mc_check.h"
#include "mc_check_report.h"
#include "mc_checkpoint.h"
#include "mc_cli.h"
#include "mc_limits.h"
#include "mc_mode.h"
#include "mc_mpi.h"
#include "mc_departure.h"
#include "mc_pct_file.h"
#include "mc_predict_async.h"
#include "mc_export.h"
#include "mc_outdir.h"
#include "mc_stop.h"
#include "mc_report.h"
#include "mc_run.h"
#include "mc_run_gnss.h"
#include "mc_samples.h"
#include "mc_scene.h"
#include "mc_stats_opts.h"
#include "traj.h"
#include "traj_geo.h"
#include "traj_nav.h"

#define DEFAULT_SCENE "aggressive_in_lane_stop.yaml"
#define DEFAULT_CHECKPOINT_S 60.0
#define MAX_CHECKPOINT_S 1e6

static const char run_help[] =
    "usage: strapsim run [SCENE] [options]\n"
    "      Monte Carlo of the scene: noisy IMU samples of the scene's trajectory are\n"
    "      integrated by the scene's strap-down mechanism (euler or quaternion); prints\n"
    "      the final 1 sigma / 3 sigma position error per axis beside the closed-form\n"
    "      predictions and writes the scene's outputs into DIR. SCENE defaults to\n"
    "      " DEFAULT_SCENE "\n"
    "      (looked up in ./scenarios, then in the installed share/strapsim/scenarios/).\n"
    "\n"
    "options:\n"
    "  -o, --output DIR      output directory (default: out/<scene file stem>)\n"
    "  -n, --iterations N    iterations (overrides the scene), 2 .. 1e9\n"
    "  -s, --seed S          random seed (overrides the scene), 0 .. 2^64-1\n"
    "  -t, --threads T       worker threads (default: online cores), 1 .. 256\n"
    "  -q, --quiet           no progress on stderr (iterations, elapsed time, time left)\n"
    "      --progress-s S    when stderr is not a terminal (a log file): a progress line\n"
    "                        every S seconds (default 10; 0: none)\n"
    "      --plot            then draw the figures into DIR (see strapsim plot --help)\n"
    "      --report          then draw the figures and write DIR/report.html, one page\n"
    "                        for a reviewer (see strapsim report --help)\n"
    "  -r, --resume DIR      continue the run whose outputs are in DIR from its\n"
    "                        checkpoint (scene, seed and iterations from there;\n"
    "                        --iterations may raise the count of a finished run)\n"
    "      --checkpoint-s S  least seconds between checkpoints (default 60; 0: after\n"
    "                        every block of 50 iterations), 0 .. 1e6\n"
    "      --precision P%    stop once every 95% interval of 1 sigma along, cross and\n"
    "                        down at the report times is within +-P % (0.01 .. 50;\n"
    "                        checked after each block of 50 from 200 iterations on,\n"
    "                        the same iteration for any thread or rank count); -n is\n"
    "                        the maximum\n"
    "      --report-times T  also report at these times (s from the start, comma-\n"
    "                        separated, at most 15); the final time always\n"
    "      --no-cv           no control variate (by default each iteration also runs\n"
    "                        the tangent-linear model on its noise: doc/statistics.md)\n"
    "      --no-percentiles  no percentiles (they keep 32 bytes per iteration and time)\n"
    "      --set KEY=VALUE   override a scene key, as if the file held it (repeatable;\n"
    "                        e.g. --set imu.gyro.bis_dph=5; see scenarios/README.md)\n"
    "  -j, --json            print the result as one JSON object instead of the table\n"
    "  -h, --help            this text\n"
    "\n"
    "outputs (as the scene's `outputs:` list asks):\n"
    "  error_vs_time.csv  per sample: mean, 1 sigma, 3 sigma and closed-form 1 sigma (m)\n"
    "                     of north, east, down, along-track and cross-track error\n"
    "                     and the exact linear 1 sigma (see strapsim predict --help)\n"
    "  summary.csv        final time: 1 sigma, 3 sigma, their 95% confidence intervals,\n"
    "                     the closed form and the ratio MC / closed form; the control-\n"
    "                     variate 1 sigma with its interval; the percentiles 50, 95,\n"
    "                     99, 99.73 % of |along|, |cross|, |down| and the radial error\n"
    "                     with their intervals; the same rows per report time\n"
    "  samples.csv        the true path and the first 50 iterations' estimated paths\n"
    "                     (for the bird's-eye view of strapsim plot)\n"
    "  run.json           always: scene, seed, iterations, threads, wall time, version\n"
    "  strapsim.ckpt      always: the checkpoint, for --resume (after the first block, at\n"
    "                     intervals, at the end and on SIGINT/SIGTERM/SIGHUP/SIGQUIT, when\n"
    "                     the run stops and writes nothing else)\n"
    "  strapsim.pct       with percentiles: their samples of the checkpointed blocks\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure, 128 + signal number\n"
    "when interrupted by SIGINT, SIGTERM, SIGHUP or SIGQUIT (a checkpoint is written first)\n";

/* The options of `run` beyond the shared ones. */
typedef struct cli_args {
    const char *resume_dir; /* --resume DIR, or NULL */
    double checkpoint_s;    /* least seconds between checkpoints */
    /* statistics (doc/statistics.md) */
    int no_cv, no_pct;         /* --no-cv, --no-percentiles */
    double precision;          /* --precision P% as a fraction, 0: off */
    const char *report_times;  /* --report-times text, or NULL */
    const mc_run_stats *stats; /* what the run accumulates (run_stats_prepare) */
} cli_args;

/* Codes of the statistics options (long only, beyond any short option letter). */
enum { OPT_PREC = 0x1900, OPT_TIMES, OPT_NOCV, OPT_NOPCT };

/* --precision P% (the % optional): a fraction from 1e-4 to 0.5. */
static int parse_precision(const char *arg, double *out)
{
    char text[64];
    const size_t len = strlen(arg);
    double p = 0.0;
    if (len > 0 && len < sizeof text) {
        memcpy(text, arg, len + 1);
        text[len - 1] = text[len - 1] == '%' ? '\0' : text[len - 1];
    }
    if (len == 0 || len >= sizeof text || !mc_cli_parse_double(text, 0.01, 50.0, &p)) {
        return mc_cli_usage_error("run", "--precision expects a percentage from 0.01% to 50%");
    }
    *out = p / 100.0;
    return 0;
}

static int run_opt(void *ctx, int c, const char *arg)
{
    cli_args *a = ctx;
    switch (c) {
    case 'r':
        a->resume_dir = arg;
        return 0;
    case 'C':
        if (!mc_cli_parse_double(arg, 0.0, MAX_CHECKPOINT_S, &a->checkpoint_s)) {
            return mc_cli_usage_error("run", "--checkpoint-s expects seconds from 0 to 1e6");
        }
        return 0;
    case OPT_PREC:
        return parse_precision(arg, &a->precision);
    case OPT_TIMES:
        a->report_times = arg;
        return 0;
    case OPT_NOCV:
        a->no_cv = 1;
        return 0;
    case OPT_NOPCT:
        a->no_pct = 1;
        return 0;
    default:
        return MC_CLI_NOT_MINE;
    }
}

static const struct option run_opts[] = {MC_CLI_OPT_OUTPUT,
                                         MC_CLI_OPT_ITERATIONS,
                                         MC_CLI_OPT_SEED,
                                         MC_CLI_OPT_THREADS,
                                         MC_CLI_OPT_QUIET,
                                         MC_CLI_OPT_PLOT,
                                         MC_CLI_OPT_REPORT,
                                         {"resume", required_argument, NULL, 'r'},
                                         {"checkpoint-s", required_argument, NULL, 'C'},
                                         {"precision", required_argument, NULL, OPT_PREC},
                                         {"report-times", required_argument, NULL, OPT_TIMES},
                                         {"no-cv", no_argument, NULL, OPT_NOCV},
                                         {"no-percentiles", no_argument, NULL, OPT_NOPCT},
                                         MC_CLI_OPT_SET,
                                         MC_CLI_OPT_JSON,
                                         MC_CLI_OPT_PROGRESS,
                                         MC_CLI_OPT_HELP,
                                         MC_CLI_OPT_END};

static const mc_cli_spec run_spec =
    MC_CLI_SPEC(run, ":o:n:s:t:qr:jh", .min_iterations = 2, .positional = "scene");

/* Parse `run` arguments; returns 0 to go on, or an exit code. */
static int parse_run_args(int argc, char **argv, mc_cli_common *co, cli_args *a)
{
    a->checkpoint_s = DEFAULT_CHECKPOINT_S;
    int rc = mc_cli_parse(&run_spec, argc, argv, co, a);
    if (rc != 0) {
        return rc;
    }
    if (co->report && co->json) {
        return mc_cli_usage_error("run", "--json and --report: stdout holds the one JSON object; "
                                         "write the page with strapsim report DIR afterwards");
    }
    if (a->resume_dir != NULL && (co->scene_path != NULL || co->out != NULL)) {
        return mc_cli_usage_error("run", "--resume DIR takes the scene (and its --set overrides) "
                                         "from DIR's checkpoint and writes into DIR (expected no "
                                         "SCENE and no -o)");
    }
    return 0;
}

/* A resumed run: the checkpoint's statistics and identity (start NULL: a new run). */
typedef struct resume_state {
    mc_acc *start;
    mc_ckpt_info saved;
    char ckpt_dir[MC_OUTDIR_PATH_BYTES + 32]; /* where it is: DIR, or the staging directory of
                                                 an interrupted re-run (mc_outdir_pending) */
    char sets[MC_SCENE_SETS_BYTES];           /* saved.sets cut into the texts of co->sets */
} resume_state;

/* The checkpoint's --set overrides as the options now (pointers into rs->sets). */
static void resume_sets(mc_cli_common *co, resume_state *rs)
{
    memcpy(rs->sets, rs->saved.sets, sizeof rs->sets);
    co->sets.n = 0;
    for (char *p = rs->sets, *nl; (nl = strchr(p, '\n')) != NULL && co->sets.n < MC_SCENE_SETS_MAX;
         p = nl + 1) {
        *nl = '\0';
        co->sets.kv[co->sets.n++] = p;
    }
}

/*
 * --resume: read DIR's checkpoint; the scene, its --set overrides, the seed
 * and the iterations come from it, and the output directory is DIR. --set
 * given again must be the checkpoint's (the seed: mc_ckpt_info_match).
 */
static int resume_prepare(mc_cli_common *co, const cli_args *a, resume_state *rs)
{
    ins_err e;
    if (!mc_outdir_pending(a->resume_dir, rs->ckpt_dir, sizeof rs->ckpt_dir)) {
        snprintf(rs->ckpt_dir, sizeof rs->ckpt_dir, "%s", a->resume_dir);
    }
    ins_status st = mc_ckpt_read(rs->ckpt_dir, &rs->saved, &rs->start, &e);
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", rs->ckpt_dir, MC_CKPT_FILE);
    if (st == INS_OK) {
        st = mc_ckpt_config_match(path, &rs->saved, MC_CKPT_RUN_CONFIG, &e);
    }
    if (st == INS_OK) {
        st = mc_ckpt_sets_match(path, &rs->saved, co->sets.kv, co->sets.n, &e);
    }
    if (st != INS_OK) {
        mc_acc_free(rs->start);
        rs->start = NULL;
        return mc_cli_fail(st, &e);
    }
    co->scene_path = rs->saved.scene_path;
    co->out = a->resume_dir;
    resume_sets(co, rs);
    return 0;
}

/* Check that the run now may continue the checkpoint (same inputs and seed, enough iterations). */
static ins_status resume_check(const resume_state *rs, const mc_ckpt_info *now, const char *dir,
                               ins_err *e)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, MC_CKPT_FILE);
    ins_status st = mc_ckpt_info_match(path, &rs->saved, now, e);
    if (st == INS_OK && rs->saved.blocks * MC_BLOCK_ITERATIONS > now->iterations) {
        ins_err_set(e,
                    "%s: holds %ld iterations, more than the %ld asked for (expected --iterations "
                    "of at least %ld)",
                    path, rs->saved.blocks * MC_BLOCK_ITERATIONS, now->iterations,
                    rs->saved.blocks * MC_BLOCK_ITERATIONS);
        st = INS_ERR_INPUT;
    }
    return st;
}

/*
 * Run with checkpoints into dir, stopping on a stop signal (the caller's mc_stop guard).
 * Returns the driver's status; res->interrupted when a signal stopped it. A checkpoint that
 * could not be written fails an interrupted run (its work is lost) and only sets *ckpt_failed,
 * with a warning, for a complete one.
 */
static ins_status run_checkpointed(const mc_run_cfg *cfg, const cli_args *a, const resume_state *rs,
                                   const char *dir, mc_result *res, int *ckpt_failed, ins_err *e)
{
    mc_ckpt_sink sink = {.dir = dir};
    ins_status st =
        mc_ckpt_info_init(&sink.info, cfg->scene, cfg->tr, cfg->seed, cfg->iterations, e);
    if (st == INS_OK && rs->start != NULL) {
        st = resume_check(rs, &sink.info, dir, e);
    }
    if (st != INS_OK) {
        return st;
    }
    /* percentile rows, then the checkpoint */
    const size_t grid_first = mc_run_stop_first(cfg);
    mc_pct_sink psink = {&sink, a->stats, mc_run_grid_n(cfg->tr->n - grid_first), grid_first};
    mc_run_resume r = {
        .start_acc = rs->start,
        .start_block = rs->start != NULL ? rs->saved.blocks : 0,
        .should_stop = mc_stop_requested,
        .checkpoint = mc_pct_checkpoint,
        .checkpoint_ctx = &psink,
        .checkpoint_interval_s = a->checkpoint_s,
        .stats = a->stats,
    };
    st = mc_run_resumable(cfg, &r, res, e);
    if (st == INS_OK && sink.status != INS_OK) {
        if (res->interrupted) {
            *e = sink.err;
            return sink.status;
        }
        fprintf(stderr, "strapsim: warning: %s (the run cannot be resumed or extended)\n",
                sink.err.msg);
        *ckpt_failed = 1;
    }
    return st;
}

/* `outputs: [export]` needs the trajectory's origin (the gravity was applied by the loader). */
static ins_status export_check(const mc_scene *scene, const traj *tr, ins_err *e)
{
    if ((scene->outputs & MC_OUT_EXPORT) == 0) {
        return INS_OK;
    }
    ins_err why;
    if (traj_need_origin(tr, "outputs: export", &why) != INS_OK) {
        ins_err_set(e, "%s: %s", scene->path, why.msg);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/*
 * The exact linear 1σ of all terms at every sample (mc_budget.h), for the error_vs_time.csv
 * columns, the table's exact column and summary.csv's: started before the first iteration
 * (run_lin_sigma_start) on a thread of its own, so that it runs beside the Monte Carlo
 * (mc_predict_async.h: the same numbers), and collected after it (run_lin_sigma_finish). *job
 * stays NULL (with a note on stderr) when the scene's mode has none, or on a rank that does
 * not write. A stop signal stops it too (mc_stop_requested, polled once per term and per
 * weighted sum of a closed loop's analysis): an interrupted run writes no exact column, so it
 * does not wait for one. With the control variate on, its prediction (made before, at the
 * same report steps so->steps: the same bits) gave the column (so->lin_sigma_m): no job then.
 */
static ins_status run_lin_sigma_start(const mc_scene *scene, const traj *tr,
                                      const mc_stats_opts *so, mc_predict_async **job, ins_err *e)
{
    *job = NULL;
    if (!mc_mpi_is_root()) { /* always: the table's exact linear column, summary.csv's too */
        return INS_OK;
    }
    const mc_mode *mode = mc_mode_of(scene->nav_mode);
    /* not an input's fault: the mode's own (a filter's covariance analysis is made at the
       report times only, mc_predict_run_at) */
    if (!(mc_mode_flags(mode, scene) & (MC_MODE_LINEAR | MC_MODE_COVARIANCE))) {
        fprintf(stderr, "strapsim: note: %s: no exact linear prediction (%s)\n", mode->name,
                mode->no_linear_note);
        return INS_OK;
    }
    if (so->lin_sigma_m != NULL) { /* the control variate's prediction: made once for both */
        return INS_OK;
    }
    const mc_predict_stop stop = {mc_stop_requested, NULL};
    return mc_predict_async_start(scene, tr, so->stats.report_steps, so->stats.n_report, &stop, job,
                                  e);
}

/*
 * Wait for job and try a prediction out of memory beside the Monte Carlo again alone (steps,
 * n_steps: the job's), both stopped by a stop signal (INS_CANCELLED). Returns as
 * mc_predict_run_until.
 */
static ins_status run_lin_join(mc_predict_async *job, const mc_scene *scene, const traj *tr,
                               const size_t *steps, size_t n_steps, mc_predict *p, ins_err *why)
{
    const ins_status st = mc_predict_async_join(job, p, why);
    if (st != INS_ERR_NOMEM) {
        return st;
    }
    /* beside the Monte Carlo's workers: again, now they are gone */
    const mc_predict_stop stop = {mc_stop_requested, NULL};
    return mc_predict_run_until(scene, tr, steps, n_steps, &stop, p, why);
}

/*
 * The prediction of run_lin_sigma_start (job NULL: none) as *sigma; NULL (with a note on
 * stderr) when it has none, and the run goes on without them. Memory running out beside the
 * Monte Carlo is tried again alone (steps, n_steps: the job's); then it is a failure
 * (INS_ERR_NOMEM), not a note: the CSV's bytes never depend on the memory limit. The job is
 * joined whatever st_run, the Monte Carlo's status: when that failed, its error stays in e,
 * and when it failed or was interrupted (interrupted), the job is cancelled first, its column
 * not wanted. Called with the stop signals caught (the caller's mc_stop guard): a signal
 * while it is waited for stops it, and the run is interrupted (INS_OK, no sigma).
 */
static ins_status run_lin_sigma_finish(mc_predict_async *job, const mc_scene *scene, const traj *tr,
                                       const mc_stats_opts *so, ins_status st_run, int interrupted,
                                       double **sigma, ins_err *e)
{
    *sigma = NULL;
    if (job == NULL) {
        return st_run;
    }
    mc_predict p;
    ins_err why;
    const int wanted = st_run == INS_OK && !interrupted;
    if (!wanted) {
        mc_predict_async_cancel(job);
    }
    ins_status st =
        wanted ? run_lin_join(job, scene, tr, so->stats.report_steps, so->stats.n_report, &p, &why)
               : mc_predict_async_join(job, &p, &why);
    if (!wanted || mc_stop_requested(NULL)) { /* the run is interrupted: no exact column */
        if (st == INS_OK) {                   /* it had ended */
            mc_predict_free(&p);
        }
        return st_run;
    }
    if (st == INS_ERR_NOMEM) {
        ins_err_set(e, "%s: out of memory for the exact linear prediction: %s", scene->path,
                    why.msg);
        return st;
    }
    if (st != INS_OK) {
        fprintf(stderr, "strapsim: note: no exact linear prediction: %s\n", why.msg);
        return INS_OK;
    }
    *sigma = malloc(tr->n * MC_N_CHAN * sizeof **sigma);
    if (*sigma != NULL) {
        mc_predict_sigma_series(&p, *sigma);
    }
    mc_predict_free(&p);
    if (*sigma == NULL) {
        ins_err_set(e, "%s: out of memory for the exact linear 1 sigma of %zu samples", scene->path,
                    tr->n);
        return INS_ERR_NOMEM;
    }
    return INS_OK;
}

/* Read the inputs (mc_cli_load_inputs) and check the export's origin; 0 or an exit code. */
static int run_load(mc_cli_common *co, mc_cli_inputs *in)
{
    int rc = mc_cli_open_scene(co, in);
    if (rc != 0) {
        return rc;
    }
    ins_err e;
    ins_status st = export_check(&in->scene, in->tr, &e);
    if (st != INS_OK) {
        mc_cli_inputs_free(in);
        return mc_cli_fail(st, &e);
    }
    return 0;
}

/* What to run; a resumed run keeps the iterations and seed of its checkpoint unless told
 * otherwise. */
static mc_run_cfg run_cfg_of(const mc_cli_common *co, const resume_state *rs,
                             const mc_cli_inputs *in)
{
    const long scene_iterations = rs->start != NULL ? rs->saved.iterations : in->scene.iterations;
    const uint64_t scene_seed = rs->start != NULL ? rs->saved.seed : in->scene.seed;
    return mc_cli_run_cfg(co, in, scene_iterations, scene_seed);
}

/* A run stopped by signal sig with its checkpoint in od->write_dir: the earlier run in od->dir
 * stays as it was when that is the staging directory. A Monte Carlo that had completed (the
 * signal came while the exact column was waited for) says so: its --resume runs no iteration,
 * makes the exact column and writes the outputs. Returns the exit code 128 + sig. */
static int interrupted_exit(const mc_run_cfg *cfg, const mc_result *res, const mc_outdir *od,
                            int sig)
{
    fprintf(stderr,
            "%sstrapsim: interrupted by signal %d after %ld of %ld iterations%s; checkpoint "
            "in %s/%s%s\n  continue with: strapsim run --resume %s\n",
            cfg->progress ? "\n" : "", sig, res->iterations, cfg->iterations,
            res->interrupted ? "" : " (the Monte Carlo complete, its outputs not written)",
            od->write_dir, MC_CKPT_FILE,
            od->staging ? " (the earlier run's files stay until it completes)" : "", od->dir);
    return 128 + sig;
}

/*
 * The note on the sample rate after a free-inertial run's table, when `strapsim check` would
 * call it marginal or insufficient (mc_check_rate_of_run: the noise-free run against this
 * run's 1 sigma). The aided modes bound the error the noise-free mechanism leaves to grow,
 * so check's comparison says nothing about their rate: no note there.
 */
static ins_status print_rate_note(const mc_run_cfg *cfg, const mc_result *res, ins_err *e)
{
    if (cfg->scene->nav_mode != MC_NAV_FREE_INERTIAL || cfg->nav == NULL) {
        return INS_OK;
    }
    mc_check_report rep;
    const ins_status st = mc_check_rate_of_run(cfg->scene, cfg->nav, res, &rep, e);
    if (st == INS_OK) {
        mc_check_print_rate_note(stdout, &rep);
    }
    return st;
}

/*
 * The departure probabilities of a scene with a lane (mc_departure.h): the Monte Carlo's from
 * the run's extremes (none on a resumed run: a note), the exact ones (none for a
 * mode without the free-inertial linear model: a note). Nothing asked: lane off.
 */
static mc_departure_in run_departure(const mc_scene *scene, const traj *tr, const mc_result *res,
                                     mc_departure_mc *mc, mc_departure_exact *exact)
{
    int ext_kept;
    ins_err why;
    const mc_departure_in d = mc_departure_of_run(scene, tr, res, mc, exact, &ext_kept, &why);
    if (!ext_kept) {
        fprintf(stderr, "strapsim: note: lane: no Monte-Carlo departure probability (the "
                        "iterations' extremes are kept by a run from the start, not by a "
                        "resumed one)\n");
    }
    if (scene->lane.on && d.exact == NULL) {
        fprintf(stderr, "strapsim: note: lane: no exact departure probability: %s\n", why.msg);
    }
    return d;
}

/* The finished run's outputs into od (as the scene asks), its table (or with json its
 * JSON) and notes on stdout; mode_files: the mode's own files (NULL-terminated, at most 3),
 * extra_json: its keys of run.json (NULL: none). */
static ins_status run_outputs(const mc_run_cfg *cfg, const mc_result *res, mc_outdir *od,
                              const double *lin_sigma, int json, const char *ckpt_file,
                              const char *const *mode_files, const char *extra_json, ins_err *e)
{
    const char *dir = od->write_dir;
    const mc_scene *scene = cfg->scene;
    const traj *tr = cfg->tr;
    mc_samples samples = {0};
    const int want_samples = (scene->outputs & MC_OUT_SAMPLES) != 0;
    ins_status st = want_samples ? mc_samples_compute(cfg, &samples, e) : INS_OK;
    if (st == INS_OK) {
        /* beside the report: the checkpoint, with percentiles their samples, the mode's file */
        const char *other_files[6] = {NULL}; /* the names written, NULL-terminated */
        const char *const names[2] = {ckpt_file, res->pct != NULL ? MC_PCT_FILE : NULL};
        size_t n = 0;
        for (size_t i = 0; i < 2; ++i) {
            if (names[i] != NULL && (i != 1 || ckpt_file != NULL)) { /* .pct: with a checkpoint */
                other_files[n++] = names[i];
            }
        }
        for (size_t i = 0; i < 3 && mode_files[i] != NULL; ++i) {
            other_files[n++] = mode_files[i];
        }
        mc_departure_mc dep_mc;
        mc_departure_exact dep_exact;
        const mc_departure_in dep = run_departure(scene, tr, res, &dep_mc, &dep_exact);
        mc_report_in in = {scene,
                           tr,
                           res,
                           cfg->seed,
                           STRAPSIM_VERSION,
                           want_samples ? &samples : NULL,
                           lin_sigma,
                           other_files,
                           &dep,
                           extra_json};
        st = mc_report_write(dir, &in, e);
        if (st == INS_OK && (scene->outputs & MC_OUT_EXPORT)) {
            st = mc_export_tracks(dir, cfg, res, e);
        }
        if (st == INS_OK) {
            st = mc_outdir_commit(od, e); /* a new run over an earlier one: swap */
        }
        if (json) {
            mc_report_print_json(stdout, &in, od->dir);
        } else {
            mc_report_print(stdout, &in);
            mc_check_print_run_notes(stdout, scene, tr, res);
            if (st == INS_OK) {
                st = print_rate_note(cfg, res, e);
            }
            if (st == INS_OK) {
                printf("outputs in %s/\n", od->dir);
            }
        }
        if (st == INS_OK && (fflush(stdout) != 0 || ferror(stdout))) {
            /* e.g. stdout on a full disk: the table is lost, say so */
            ins_err_set(e, "standard output: write failed: %s", strerror(errno));
            st = INS_ERR_IO;
        }
    }
    mc_samples_free(&samples);
    return st;
}

/*
 * The files of a finished run (run_outputs) and first the mode's own (mode->write_extra, e.g.
 * the ekf's ekf_consistency.csv: before the directory's commit, listed in run.json), after
 * the table the mode's notes.
 */
static ins_status finished_outputs(const mc_run_cfg *cfg, const mc_result *res, mc_outdir *od,
                                   const double *lin_sigma, int json, ins_err *e)
{
    const mc_mode *mode = mc_mode_of_cfg(cfg);
    mc_run_gnss_out g = {0}; /* the mode's files; ekf_gnss: its bridging time and sweep */
    ins_status st = mc_run_mode_outputs(cfg, res, od->write_dir, &g, e);
    if (st == INS_OK) {
        st = run_outputs(cfg, res, od, lin_sigma, json, MC_CKPT_FILE, g.files, g.on ? g.json : NULL,
                         e);
    }
    if (st == INS_OK && !json && mode->notes != NULL) {
        char notes[4096];
        mode->notes(res, cfg->tr->t_s[0], cfg->tr->dt_s, notes, sizeof notes);
        fputs(notes, stdout);
        mc_run_gnss_print(stdout, cfg, &g);
    }
    mc_run_gnss_free(&g);
    return st;
}

/*
 * The checks of a run before anything is written (the scene against the trajectory, the
 * run limits) into *st, and the statistics options into so (a->stats points
 * to them; the control variate only for a mode that has one). Returns the exit status of a
 * bad option, else 0.
 */
static int run_prepare(cli_args *a, const resume_state *resume, const mc_run_cfg *cfg,
                       const char *dir, mc_stats_opts *so, ins_status *st, ins_err *e)
{
    const int cv_ok = (mc_mode_flags(mc_mode_of_cfg(cfg), cfg->scene) & MC_MODE_CV) != 0;
    *st = mc_run_check(cfg, e);
    if (*st == INS_OK) {
        *st = mc_limits_check(cfg, e); /* before the prediction: it may be the huge part */
    }
    size_t ckpt_steps = 0, ckpt_chan = 0;
    if (resume->start != NULL) {
        mc_acc_shape(resume->start, &ckpt_steps, &ckpt_chan);
    }
    int rc = 0;
    if (*st == INS_OK && (rc = mc_stats_opts_make(
                              so, cfg, a->no_cv || !cv_ok, a->no_pct, a->precision, a->report_times,
                              cv_ok ? ckpt_chan : 0, resume->start ? &resume->saved : NULL,
                              resume->start ? resume->ckpt_dir : dir)) != 0) {
        return rc;
    }
    so->stats.extremes = cfg->scene->lane.on; /* the departure probability's (mc_departure.h) */
    a->stats = &so->stats;
    if (*st == INS_OK && so->stats.extremes) {
        *st = mc_limits_check_stats(cfg, &so->stats, e); /* again, with the extremes' bytes */
    }
    if (*st == INS_OK && a->precision > 0.0 && cfg->iterations <= MC_PRECISION_MIN_ITERATIONS) {
        fprintf(stderr,
                "strapsim: note: --precision %.3g %%: the goal is tested after each block of %d "
                "iterations from %d on, before the last; %ld iterations never test it\n",
                100.0 * a->precision, MC_BLOCK_ITERATIONS, MC_PRECISION_MIN_ITERATIONS,
                cfg->iterations);
    }
    return 0;
}

/* --plot and --report after a run that wrote its outputs (rc 0, the checkpoint written, the
 * rank that writes), under the directory's lock; rc otherwise. */
static int run_figures(const mc_cli_common *co, const char *dir, int rc, int ckpt_failed)
{
    if (rc == 0 && !ckpt_failed && co->plot && mc_mpi_is_root()) {
        rc = mc_cli_plot(dir);
    }
    if (rc == 0 && !ckpt_failed && co->report && mc_mpi_is_root()) {
        rc = mc_cli_report(dir, !co->plot, 0.0); /* the figures once */
    }
    return rc;
}

int mc_cmd_run(int argc, char **argv)
{
    mc_cli_common co = {0};
    cli_args a = {0};
    int rc = parse_run_args(argc, argv, &co, &a);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    resume_state resume = {0};
    if (a.resume_dir != NULL && (rc = resume_prepare(&co, &a, &resume)) != 0) {
        return rc;
    }
    mc_cli_inputs in;
    if ((rc = run_load(&co, &in)) != 0) {
        mc_acc_free(resume.start);
        return rc;
    }
    const mc_run_cfg cfg = run_cfg_of(&co, &resume, &in);
    const char *dir = mc_cli_out_dir(&co, co.scene_path);
    ins_err e;
    mc_result res = {0};
    int ckpt_failed = 0;
    mc_outdir od;
    mc_outdir_none(&od, dir);
    double *lin_sigma = NULL; /* exact linear σ(t) (mc_budget.h), unless so.lin_sigma_m */
    mc_stats_opts so = {0};
    ins_status st;
    if ((rc = run_prepare(&a, &resume, &cfg, dir, &so, &st, &e)) != 0) {
        mc_acc_free(resume.start);
        mc_cli_inputs_free(&in);
        return rc;
    }
    mc_predict_async *lin_job = NULL; /* the exact column, beside the Monte Carlo */
    if (st == INS_OK) {
        st = run_lin_sigma_start(&in.scene, in.tr, &so, &lin_job, &e);
    }
    const char *inputs[MC_SCENE_MAX_INPUTS];
    const size_t n_inputs = mc_scene_inputs(&in.scene, inputs);
    if (st == INS_OK) {
        st = mc_outdir_no_input_inside(&od, inputs, n_inputs, &e); /* inputs are never outputs */
    }
    if (st == INS_OK && mc_mpi_is_root()) {
        /* checked and locked before the first iteration; a new run over an earlier one
         * is staged (mc_outdir.h) */
        st =
            mc_outdir_open(&od, dir, a.resume_dir != NULL ? MC_OUTDIR_RESUME : MC_OUTDIR_STAGE, &e);
    }
    mc_stop_guard guard; /* a stop signal in the Monte Carlo or the exact column's wait */
    mc_stop_install(&guard);
    if (st == INS_OK) {
        st = run_checkpointed(&cfg, &a, &resume, od.write_dir, &res, &ckpt_failed, &e);
    }
    st = run_lin_sigma_finish(lin_job, &in.scene, in.tr, &so, st, st == INS_OK && res.interrupted,
                              &lin_sigma, &e);
    const int interrupted_by = mc_stop_restore(&guard); /* it interrupts the run */
    mc_acc_free(resume.start);
    /* mpirun: the statistics, outputs and checkpoints are rank 0's */
    if (st == INS_OK && interrupted_by != 0 && mc_mpi_is_root()) {
        /* not committed: a staged re-run's checkpoint waits in the staging directory for
         * --resume, the earlier run stays as it was */
        rc = interrupted_exit(&cfg, &res, &od, interrupted_by);
    } else if (st == INS_OK && mc_mpi_is_root()) {
        st = finished_outputs(&cfg, &res, &od, lin_sigma != NULL ? lin_sigma : so.lin_sigma_m,
                              co.json, &e);
    }
    free(lin_sigma);
    mc_result_free(&res);
    mc_stats_opts_free(&so);
    mc_cli_inputs_free(&in);
    if (st != INS_OK) {
        mc_outdir_close(&od, 0);
        return mc_cli_fail(st, &e);
    }
    rc = run_figures(&co, dir, rc, ckpt_failed);
    mc_outdir_close(&od, 1);
    if (rc != 0 || !mc_mpi_is_root()) {
        return rc; /* interrupted, or not the rank that writes */
    }
    return ckpt_failed ? MC_EXIT_FAILURE : rc; /* the outputs complete, the checkpoint not */
}
