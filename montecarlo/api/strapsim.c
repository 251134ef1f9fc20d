/*
 * strapsim.c - the public API (strapsim.h) over the loader (mc_load.h), the
 * engine (mc_run.h), the report (mc_report.h), the analyses (mc_predict.h,
 * mc_budget.h) and the modes (mc_modes_run.h): what the commands run, without their printing.
 */
#include "strapsim.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mc_budget.h"
#include "mc_budget_report.h"
#include "mc_compare.h"
#include "mc_compare_report.h"
#include "mc_departure.h"
#include "mc_departure_report.h"
#include "mc_export.h"
#include "mc_limits.h"
#include "mc_load.h"
#include "mc_mode.h"
#include "mc_modes_run.h"
#include "mc_outdir.h"
#include "mc_outnames.h"
#include "mc_predict.h"
#include "mc_run_gnss.h"
#include "mc_closed_form.h"
#include "mc_report.h"
#include "mc_run.h"
#include "mc_samples.h"
#include "mc_tradeoff.h"
#include "mc_tradeoff_report.h"

#ifndef STRAPSIM_VERSION
#define STRAPSIM_VERSION "unknown"
#endif

_Static_assert(STRAPSIM_N_AXES == MC_N_CHAN, "one result per channel");
_Static_assert((int)STRAPSIM_CROSS == (int)MC_CHAN_CROSS &&
                   (int)STRAPSIM_NORTH == (int)MC_CHAN_NORTH,
               "the axes are the engine's channels");
_Static_assert(STRAPSIM_ERR_NUMERIC == (int)INS_ERR_NUMERIC && STRAPSIM_ERR_IO == (int)INS_ERR_IO,
               "strapsim_status holds the ins_status values");
_Static_assert(STRAPSIM_MESSAGE_BYTES == INS_ERR_MSG_BYTES, "a message fits");

/* The limits of `strapsim run`'s --iterations and --threads (montecarlo/cli/mc_cli.c). */
#define MAX_ITERATIONS 1000000000L
#define MAX_THREADS 256

struct strapsim_scene {
    mc_scene scene;
    traj *tr;
    traj_nav_input nav;
};

/* Fail with st and message msg (an ins_err's text). */
static strapsim_status fail(strapsim_error *err, ins_status st, const ins_err *e)
{
    if (err != NULL) {
        err->status = (int)st;
        memcpy(err->message, e->msg, sizeof err->message);
        err->message[sizeof err->message - 1] = '\0';
    }
    return (strapsim_status)st;
}

/* STRAPSIM_OK when all_given, else STRAPSIM_ERR_INPUT naming the arguments (names) of call:
 * the API's promise never to end the process holds for a NULL too. */
static strapsim_status need(strapsim_error *err, const char *call, const char *names, int all_given)
{
    if (all_given) {
        return STRAPSIM_OK;
    }
    ins_err e;
    ins_err_set(&e, "%s: %s must not be NULL", call, names);
    return fail(err, INS_ERR_INPUT, &e);
}

const char *strapsim_version(void)
{
    return STRAPSIM_VERSION;
}

int strapsim_api_version(void)
{
    return STRAPSIM_API_VERSION;
}

const char *strapsim_axis_name(int axis)
{
    return axis >= 0 && axis < MC_N_CHAN ? mc_chan_names[axis] : NULL;
}

/* The path in buf's length, -1 when it was cut. */
static int path_length(const char *buf, size_t size)
{
    const size_t n = strlen(buf);
    return n + 1 >= size ? -1 : (int)n;
}

int strapsim_data_dir(char *buf, size_t size)
{
    if (buf == NULL || size == 0) {
        return -1;
    }
    return path_length(mc_data_dir(buf, size), size);
}

int strapsim_default_scene(char *buf, size_t size)
{
    if (buf == NULL || size == 0) {
        return -1;
    }
    return path_length(mc_default_scene(buf, size), size);
}

/* The overrides sets[0 .. n_sets) as the scene reader takes them, checked. */
static ins_status sets_of(const char *const *sets, size_t n_sets, mc_scene_sets *out, ins_err *e)
{
    if (n_sets > MC_SCENE_SETS_MAX) {
        ins_err_set(e, "strapsim_scene_open_set: %zu overrides (expected at most %d)", n_sets,
                    MC_SCENE_SETS_MAX);
        return INS_ERR_INPUT;
    }
    out->n = n_sets;
    for (size_t i = 0; i < n_sets; ++i) {
        if (sets == NULL || sets[i] == NULL) {
            ins_err_set(e, "strapsim_scene_open_set: override %zu must not be NULL", i);
            return INS_ERR_INPUT;
        }
        out->kv[i] = sets[i];
    }
    return INS_OK;
}

/* strapsim_scene_open_set, its NULLs named as the arguments of call. */
static strapsim_status open_set(const char *call, const char *path, const char *const *sets,
                                size_t n_sets, strapsim_scene **out, strapsim_error *err)
{
    const strapsim_status given = need(err, call, "the path and out", path != NULL && out != NULL);
    if (given != STRAPSIM_OK) {
        return given;
    }
    _Static_assert(STRAPSIM_SETS_MAX == MC_SCENE_SETS_MAX, "the reader's limit");
    ins_err e;
    mc_scene_sets ms = {0};
    ins_status st = sets_of(sets, n_sets, &ms, &e);
    if (st != INS_OK) {
        return fail(err, st, &e);
    }
    strapsim_scene *s = calloc(1, sizeof *s);
    if (s == NULL) {
        ins_err_set(&e, "scene %s: out of memory", path);
        return fail(err, INS_ERR_NOMEM, &e);
    }
    st = mc_load_inputs(path, n_sets > 0 ? &ms : NULL, &s->scene, &s->tr, &s->nav, &e);
    if (st != INS_OK) {
        free(s);
        return fail(err, st, &e);
    }
    *out = s;
    return STRAPSIM_OK;
}

strapsim_status strapsim_scene_open_set(const char *path, const char *const *sets, size_t n_sets,
                                        strapsim_scene **out, strapsim_error *err)
{
    return open_set("strapsim_scene_open_set", path, sets, n_sets, out, err);
}

strapsim_status strapsim_scene_open_mode(const char *path, const char *const *sets, size_t n_sets,
                                         const char *mode, strapsim_scene **out,
                                         strapsim_error *err)
{
    const mc_mode *row = NULL;
    for (size_t i = 0; mode != NULL && i < mc_n_modes; ++i) {
        row = strcmp(mc_modes[i]->name, mode) == 0 ? mc_modes[i] : row;
    }
    if (mode != NULL && row == NULL) {
        ins_err e;
        ins_err_set(&e,
                    "strapsim_scene_open_mode: mode '%.64s' (expected free_inertial, "
                    "dead_reckoning, ekf or ekf_gnss)",
                    mode);
        return fail(err, INS_ERR_INPUT, &e);
    }
    /* out NULL is refused there, before anything is read; *out is set on success only */
    strapsim_scene *s = NULL;
    const strapsim_status st =
        open_set("strapsim_scene_open_mode", path, sets, n_sets, out != NULL ? &s : NULL, err);
    if (st != STRAPSIM_OK) {
        return st;
    }
    /* The loader keeps the drive before outage_s for mode ekf_gnss only, and that mode needs
     * the scene's gnss: section: no other mode runs an ekf_gnss scene, nor it another's. */
    const int fused = s->scene.nav_mode == MC_NAV_EKF_GNSS;
    if (row != NULL && fused != (row->id == MC_NAV_EKF_GNSS)) {
        ins_err e;
        ins_err_set(&e,
                    fused ? "strapsim_scene_open_mode: mode '%s': scene %s is in navigation mode "
                            "ekf_gnss, its drive before outage_s for the GNSS-aided filter "
                            "(expected mode ekf_gnss or none)"
                          : "strapsim_scene_open_mode: mode '%s': scene %s has no gnss: section "
                            "(expected a scene in navigation mode ekf_gnss, with gnss: and "
                            "outage_s)",
                    row->name, path);
        strapsim_scene_free(s);
        return fail(err, INS_ERR_INPUT, &e);
    }
    if (row != NULL) {
        s->scene.nav_mode = row->id; /* as `strapsim modes`: the sections kept, the mode not */
    }
    *out = s;
    return st;
}

strapsim_status strapsim_scene_open(const char *path, strapsim_scene **out, strapsim_error *err)
{
    return open_set("strapsim_scene_open", path, NULL, 0, out, err);
}

void strapsim_scene_free(strapsim_scene *scene)
{
    if (scene != NULL) {
        traj_nav_input_free(&scene->nav);
        traj_free(scene->tr);
        free(scene);
    }
}

const char *strapsim_scene_name(const strapsim_scene *scene)
{
    return scene != NULL ? scene->scene.name : NULL;
}

const char *strapsim_scene_path(const strapsim_scene *scene)
{
    return scene != NULL ? scene->scene.path : NULL;
}

size_t strapsim_scene_samples(const strapsim_scene *scene)
{
    return scene != NULL ? scene->tr->n : 0;
}

double strapsim_scene_duration_s(const strapsim_scene *scene)
{
    return scene != NULL ? scene->tr->t_s[scene->tr->n - 1] - scene->tr->t_s[0] : NAN;
}

long strapsim_scene_iterations(const strapsim_scene *scene)
{
    return scene != NULL ? scene->scene.iterations : 0;
}

unsigned long long strapsim_scene_seed(const strapsim_scene *scene)
{
    return scene != NULL ? scene->scene.seed : 0;
}

/* INS_OK when opt's output_dir (if any) holds no file strapsim writes that is the scene's file,
 * its trajectory or a file it includes: the check of every writer, before the work
 * (mc_outnames.h). */
static ins_status outputs_not_inputs(const strapsim_scene *s, const strapsim_run_options *opt,
                                     ins_err *e)
{
    const char *inputs[MC_SCENE_MAX_INPUTS];
    const size_t n = mc_scene_inputs(&s->scene, inputs);
    return opt == NULL || opt->output_dir == NULL
               ? INS_OK
               : mc_outnames_dir_not_input(opt->output_dir, inputs, n, e);
}

/* The run configuration of opt (NULL: defaults), checked; INS_ERR_INPUT names the option. */
static ins_status run_cfg_of(const strapsim_scene *s, const strapsim_run_options *opt,
                             mc_run_cfg *cfg, ins_err *e)
{
    const strapsim_run_options none = {0};
    if (opt == NULL) {
        opt = &none;
    }
    if (opt->iterations < 0 || opt->iterations > MAX_ITERATIONS) {
        ins_err_set(e, "iterations: %ld (expected 0 for the scene's, or 1 to %ld)", opt->iterations,
                    MAX_ITERATIONS);
        return INS_ERR_INPUT;
    }
    if (opt->threads < 0 || opt->threads > MAX_THREADS) {
        ins_err_set(e, "threads: %d (expected 0 for one per CPU, or 1 to %d)", opt->threads,
                    MAX_THREADS);
        return INS_ERR_INPUT;
    }
    const long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    *cfg = (mc_run_cfg){
        .scene = &s->scene,
        .tr = s->tr,
        .iterations = opt->iterations ? opt->iterations : s->scene.iterations,
        .seed = opt->use_seed ? (uint64_t)opt->seed : s->scene.seed,
        .threads = opt->threads         ? opt->threads
                   : ncpu < 1           ? 1
                   : ncpu > MAX_THREADS ? MAX_THREADS
                                        : (int)ncpu,
        .progress = 0,
        .nav = &s->nav,
        .mode = mc_mode_of(s->scene.nav_mode), /* an aided scene runs aided, as strapsim run */
    };
    ins_status st = mc_run_check(cfg, e);
    st = st == INS_OK ? outputs_not_inputs(s, opt, e) : st;
    return st == INS_OK ? mc_limits_check(cfg, e) : st;
}

/* The exact linear 1σ of all terms at every sample, NULL when there is none (as cmd_run.c). */
static double *lin_sigma_series(const mc_scene *scene, const traj *tr)
{
    mc_predict p;
    ins_err e;
    double *sigma = NULL;
    if (mc_predict_run(scene, tr, &p, &e) != INS_OK) {
        return NULL;
    }
    sigma = malloc(tr->n * MC_N_CHAN * sizeof *sigma);
    if (sigma != NULL) {
        mc_predict_sigma_series(&p, sigma);
    }
    mc_predict_free(&p);
    return sigma;
}

/* The files of `strapsim run -o dir` (cmd_run.c's finished_outputs without its printing and
 * its checkpoint): the mode's own first (mc_run_gnss.h), then the report. */
static ins_status write_outputs(const mc_run_cfg *cfg, const mc_result *res, const double *lin,
                                const mc_departure_in *dep, const char *dir, ins_err *e)
{
    const mc_scene *scene = cfg->scene;
    mc_samples samples = {0};
    mc_run_gnss_out g = {0};
    const int want_samples = (scene->outputs & MC_OUT_SAMPLES) != 0;
    ins_status st = mc_run_mode_outputs(cfg, res, dir, &g, e);
    if (st == INS_OK && want_samples) {
        st = mc_samples_compute(cfg, &samples, e);
    }
    if (st == INS_OK) {
        const int lin_cols = (scene->outputs & MC_OUT_ERROR_VS_TIME) != 0;
        mc_report_in in = {scene,
                           cfg->tr,
                           res,
                           cfg->seed,
                           STRAPSIM_VERSION,
                           want_samples ? &samples : NULL,
                           lin_cols ? lin : NULL,
                           g.files,
                           dep,
                           g.on ? g.json : NULL};
        st = mc_report_write(dir, &in, e);
        if (st == INS_OK && (scene->outputs & MC_OUT_EXPORT)) {
            st = mc_export_tracks(dir, cfg, res, e);
        }
    }
    mc_samples_free(&samples);
    mc_run_gnss_free(&g);
    return st;
}

/* opt's output_dir checked, locked and (flags) staged before the work, as the command line's
 * (mc_outdir.h); without one an od that writes nowhere. */
static ins_status open_out(const strapsim_run_options *opt, unsigned flags, mc_outdir *od,
                           ins_err *e)
{
    mc_outdir_none(od, ".");
    return opt != NULL && opt->output_dir != NULL ? mc_outdir_open(od, opt->output_dir, flags, e)
                                                  : INS_OK;
}

/* *out from the run's statistics at the last sample. */
static void run_result_of(const mc_run_cfg *cfg, const mc_result *res, const double *lin,
                          strapsim_run_result *out)
{
    const size_t k = cfg->tr->n - 1;
    double cf[MC_N_CHAN];
    mc_closed_form_mode(cfg->scene, cfg->tr, k, cf); /* the mode's, as run's column */
    out->iterations = res->iterations;
    out->seed = cfg->seed;
    out->threads = res->threads;
    out->wall_s = res->wall_s;
    out->t_s = cfg->tr->t_s[k] - cfg->tr->t_s[0];
    for (int c = 0; c < MC_N_CHAN; ++c) {
        out->mean_m[c] = mc_acc_mean(res->acc, k, (size_t)c);
        out->sigma_m[c] = mc_acc_sigma(res->acc, k, (size_t)c);
        mc_sigma_ci(out->sigma_m[c], res->iterations, 0.95, &out->sigma_ci95_lo_m[c],
                    &out->sigma_ci95_hi_m[c]);
        out->cf_sigma_m[c] = cf[c];
        out->lin_sigma_m[c] = lin != NULL ? lin[k * MC_N_CHAN + (size_t)c] : NAN;
    }
}

/* *series from the run's statistics at every sample (lin NULL: NaN), or INS_ERR_NOMEM. */
static ins_status series_of(const traj *tr, const mc_result *res, const double *lin,
                            strapsim_series *series, ins_err *e)
{
    const size_t n = tr->n, cells = n * MC_N_CHAN;
    strapsim_series r = {.n = n,
                         .t_s = malloc(n * sizeof *r.t_s),
                         .mean_m = malloc(cells * sizeof *r.mean_m),
                         .sigma_m = malloc(cells * sizeof *r.sigma_m),
                         .lin_sigma_m = malloc(cells * sizeof *r.lin_sigma_m)};
    if (r.t_s == NULL || r.mean_m == NULL || r.sigma_m == NULL || r.lin_sigma_m == NULL) {
        strapsim_series_free(&r);
        ins_err_set(e, "run: out of memory for the series of %zu samples", n);
        return INS_ERR_NOMEM;
    }
    for (size_t k = 0; k < n; ++k) {
        r.t_s[k] = tr->t_s[k] - tr->t_s[0];
        for (size_t c = 0; c < MC_N_CHAN; ++c) {
            r.mean_m[k * MC_N_CHAN + c] = mc_acc_mean(res->acc, k, c);
            r.sigma_m[k * MC_N_CHAN + c] = mc_acc_sigma(res->acc, k, c);
            r.lin_sigma_m[k * MC_N_CHAN + c] = lin != NULL ? lin[k * MC_N_CHAN + c] : NAN;
        }
    }
    *series = r;
    return INS_OK;
}

/* The departure answers of a run (as `strapsim run`'s, cmd_run.c): the Monte Carlo's from its
 * extremes, the exact ones where the mode has them (else why in note); nothing without a lane. */
typedef struct run_departure {
    mc_departure_mc mc;
    mc_departure_exact exact;
    mc_departure_in in;
    char note[256];
} run_departure;

static void departure_of(const strapsim_scene *s, const mc_result *res, run_departure *d)
{
    int ext_kept;
    ins_err why;
    d->in = mc_departure_of_run(&s->scene, s->tr, res, &d->mc, &d->exact, &ext_kept, &why);
    snprintf(d->note, sizeof d->note, "%.255s", why.msg);
}

/* *out from the run's worst points and departure answers d. */
static void safety_of(const traj *tr, const mc_result *res, const run_departure *d,
                      strapsim_safety *out)
{
    memset(out, 0, sizeof *out);
    for (size_t c = 0; c < MC_N_CHAN; ++c) {
        out->worst_3sigma_m[c] = out->worst_3sigma_t_s[c] = NAN;
        /* as summary.csv's worst_3sigma_m (mc_report.c): over the stop, from the outage in
           mode ekf_gnss (mc_result.stop_first) */
        for (size_t k = res->stop_first; k < tr->n; ++k) {
            const double v = 3.0 * mc_acc_sigma(res->acc, k, c);
            if (!(v <= out->worst_3sigma_m[c])) {
                out->worst_3sigma_m[c] = v;
                out->worst_3sigma_t_s[c] = tr->t_s[k] - tr->t_s[0];
            }
        }
    }
    out->lane = d->in.lane->on;
    out->exact_n_times = d->in.exact != NULL ? d->in.exact->n_times : 0;
    out->exact_grid_dt_s = d->in.exact != NULL ? d->in.exact->grid_dt_s : NAN;
    snprintf(out->exact_note, sizeof out->exact_note, "%s", d->note);
    for (int i = 0; i < MC_DEP_N; ++i) {
        strapsim_departure *a = &out->departure[i];
        const int asked = mc_departure_asked(&d->in, i);
        a->margin_m = asked ? mc_dep_margin_m(d->in.lane, i) : 0.0;
        a->mc_count = asked && d->in.mc != NULL ? d->in.mc->count[i] : 0;
        a->p_mc = asked && d->in.mc != NULL ? d->in.mc->p[i] : NAN;
        a->p_mc_ci95_lo = asked && d->in.mc != NULL ? d->in.mc->lo[i] : NAN;
        a->p_mc_ci95_hi = asked && d->in.mc != NULL ? d->in.mc->hi[i] : NAN;
        a->p_exact = asked && d->in.exact != NULL ? d->in.exact->p[i] : NAN;
        a->p_exact_err3 = asked && d->in.exact != NULL ? d->in.exact->err3[i] : NAN;
    }
}

/* *out from the run's percentiles over the stop (mc_report_worst_stop). */
static void worst_stop_of(const strapsim_scene *s, const mc_result *res, strapsim_worst_stop *out)
{
    _Static_assert(STRAPSIM_N_PCT == MC_REPORT_N_PCT, "summary.csv's levels");
    static const double levels[STRAPSIM_N_PCT] = {0.50, 0.95, 0.99, 0.9973};
    static const int axis_of[MC_PCT_N_CHAN] = {[MC_PCT_ALONG] = STRAPSIM_ALONG,
                                               [MC_PCT_CROSS] = STRAPSIM_CROSS,
                                               [MC_PCT_DOWN] = STRAPSIM_DOWN,
                                               [MC_PCT_RADIAL] = STRAPSIM_RADIAL};
    const mc_report_in in = {.scene = &s->scene, .tr = s->tr, .res = res};
    double v_m[MC_PCT_N_CHAN][MC_REPORT_N_PCT], t_s[MC_PCT_N_CHAN][MC_REPORT_N_PCT];
    memset(out, 0, sizeof *out);
    out->kept = mc_report_worst_stop(&in, v_m, t_s);
    for (int j = 0; j < STRAPSIM_N_PCT; ++j) {
        out->level[j] = levels[j];
        for (int a = 0; a < STRAPSIM_N_PCT_AXES; ++a) {
            out->worst_m[a][j] = out->worst_t_s[a][j] = NAN;
        }
        for (int c = 0; c < MC_PCT_N_CHAN; ++c) {
            out->worst_m[axis_of[c]][j] = v_m[c][j];
            out->worst_t_s[axis_of[c]][j] = t_s[c][j];
        }
    }
}

/* The Monte Carlo of cfg: keeping each iteration's |error| at the last sample and on the grid
 * of the stop (the percentiles, as `strapsim run`; without them when the run would not fit
 * the memory with them) and with a lane its extremes (the departure's). */
static ins_status run_mc(const mc_run_cfg *cfg, mc_result *res, ins_err *e)
{
    mc_run_stats stats = {.extremes = cfg->scene->lane.on, .percentiles = 1};
    ins_status st = mc_limits_check_stats(cfg, &stats, e);
    if (st == INS_ERR_INPUT) { /* too large with the percentiles: the moments (and extremes) */
        stats.percentiles = 0;
        st = mc_limits_check_stats(cfg, &stats, e);
    }
    const mc_run_resume rs = {.stats = &stats};
    return st == INS_OK ? mc_run_resumable(cfg, &rs, res, e) : st;
}

/* What a caller of run_with asks for beside *out (NULL: not asked). */
typedef struct run_asked {
    strapsim_series *series;
    strapsim_safety *safety;
    strapsim_worst_stop *worst;
} run_asked;

/* The outputs of a finished run: its files in od (with opt's output_dir), then what ask asks
 * for and *out; none of them touched on failure. */
static ins_status run_answers(const strapsim_scene *scene, const strapsim_run_options *opt,
                              const mc_run_cfg *cfg, const mc_result *res, mc_outdir *od,
                              strapsim_run_result *out, const run_asked *ask, ins_err *e)
{
    ins_status st = INS_OK;
    double *lin = lin_sigma_series(&scene->scene, scene->tr);
    run_departure *dep = malloc(sizeof *dep);
    if (dep == NULL) {
        ins_err_set(e, "run: out of memory");
        st = INS_ERR_NOMEM;
    } else {
        departure_of(scene, res, dep);
    }
    if (st == INS_OK && opt != NULL && opt->output_dir != NULL) {
        st = write_outputs(cfg, res, lin, &dep->in, od->write_dir, e);
        st = st == INS_OK ? mc_outdir_commit(od, e) : st;
    }
    mc_outdir_close(od, st == INS_OK);
    strapsim_series r = {0};
    if (st == INS_OK && ask->series != NULL) {
        st = series_of(scene->tr, res, lin, &r, e);
    }
    if (st == INS_OK) {
        run_result_of(cfg, res, lin, out);
        if (ask->series != NULL) {
            *ask->series = r;
        }
        if (ask->safety != NULL) {
            safety_of(scene->tr, res, dep, ask->safety);
        }
        if (ask->worst != NULL) {
            worst_stop_of(scene, res, ask->worst);
        }
    }
    free(dep);
    free(lin);
    return st;
}

/* strapsim_run_worst_stop (what ask leaves NULL: not asked), its NULLs named as the arguments
 * of call. */
static strapsim_status run_with(const char *call, const strapsim_scene *scene,
                                const strapsim_run_options *opt, strapsim_run_result *out,
                                const run_asked *ask, strapsim_error *err)
{
    const strapsim_status given =
        need(err, call, "the scene and out", scene != NULL && out != NULL);
    if (given != STRAPSIM_OK) {
        return given;
    }
    ins_err e;
    mc_run_cfg cfg;
    ins_status st = run_cfg_of(scene, opt, &cfg, &e);
    if (st != INS_OK) {
        return fail(err, st, &e);
    }
    mc_outdir od; /* a run over an earlier one's files replaces them as one unit */
    mc_result res = {0};
    if ((st = open_out(opt, MC_OUTDIR_STAGE, &od, &e)) != INS_OK ||
        (st = run_mc(&cfg, &res, &e)) != INS_OK) {
        mc_outdir_close(&od, 0);
        return fail(err, st, &e);
    }
    st = run_answers(scene, opt, &cfg, &res, &od, out, ask, &e);
    mc_result_free(&res);
    return st == INS_OK ? STRAPSIM_OK : fail(err, st, &e);
}

strapsim_status strapsim_run_series(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    strapsim_run_result *out, strapsim_series *series,
                                    strapsim_error *err)
{
    const strapsim_status given = need(err, "strapsim_run_series", "the series", series != NULL);
    const run_asked ask = {.series = series};
    return given != STRAPSIM_OK ? given
                                : run_with("strapsim_run_series", scene, opt, out, &ask, err);
}

strapsim_status strapsim_run(const strapsim_scene *scene, const strapsim_run_options *opt,
                             strapsim_run_result *out, strapsim_error *err)
{
    const run_asked ask = {0};
    return run_with("strapsim_run", scene, opt, out, &ask, err);
}

strapsim_status strapsim_run_safety(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    strapsim_run_result *out, strapsim_series *series,
                                    strapsim_safety *safety, strapsim_error *err)
{
    const strapsim_status given = need(err, "strapsim_run_safety", "safety", safety != NULL);
    const run_asked ask = {.series = series, .safety = safety};
    return given != STRAPSIM_OK ? given
                                : run_with("strapsim_run_safety", scene, opt, out, &ask, err);
}

strapsim_status strapsim_run_worst_stop(const strapsim_scene *scene,
                                        const strapsim_run_options *opt, strapsim_run_result *out,
                                        strapsim_series *series, strapsim_safety *safety,
                                        strapsim_worst_stop *worst, strapsim_error *err)
{
    const strapsim_status given = need(err, "strapsim_run_worst_stop", "worst", worst != NULL);
    const run_asked ask = {.series = series, .safety = safety, .worst = worst};
    return given != STRAPSIM_OK ? given
                                : run_with("strapsim_run_worst_stop", scene, opt, out, &ask, err);
}

void strapsim_series_free(strapsim_series *series)
{
    if (series != NULL) {
        free(series->t_s);
        free(series->mean_m);
        free(series->sigma_m);
        free(series->lin_sigma_m);
        *series = (strapsim_series){0};
    }
}

/* Row t named name, label, its sigmas NaN until known. */
static void term_of(strapsim_term *t, const char *name, const char *label)
{
    snprintf(t->name, sizeof t->name, "%s", name);
    snprintf(t->label, sizeof t->label, "%s", label);
    for (int c = 0; c < MC_N_CHAN; ++c) {
        t->lin_sigma_m[c] = NAN;
        t->mc_sigma_m[c] = NAN;
    }
}

/* *out's rows from prediction p (and budget b's Monte Carlos when not NULL). */
static ins_status budget_of(const mc_predict *p, const mc_budget *b, const traj *tr,
                            strapsim_budget *out, ins_err *e)
{
    strapsim_budget r = {0};
    r.terms = calloc(p->n_terms + 1, sizeof *r.terms);
    if (r.terms == NULL) {
        ins_err_set(e, "budget: out of memory for %zu terms", p->n_terms + 1);
        return INS_ERR_NOMEM;
    }
    const size_t k = tr->n - 1;
    r.n_terms = p->n_terms;
    r.t_s = tr->t_s[k] - tr->t_s[0];
    for (size_t i = 0; i <= p->n_terms; ++i) {
        const int all = i == p->n_terms;
        strapsim_term *t = &r.terms[i];
        term_of(t, all ? "all" : p->terms[i].name, all ? "all" : p->terms[i].label);
        for (int c = 0; c < MC_N_CHAN; ++c) {
            if (p->var_m2 != NULL) {
                t->lin_sigma_m[c] =
                    all ? mc_predict_sigma_total(p, k, c) : sqrt(mc_predict_var(p, i, k, c));
            }
            if (b != NULL) {
                t->mc_sigma_m[c] = mc_acc_sigma(b->rows[i].res.acc, k, (size_t)c);
            }
        }
    }
    snprintf(r.note, sizeof r.note, "%s", p->note);
    *out = r;
    return INS_OK;
}

strapsim_status strapsim_predict(const strapsim_scene *scene, strapsim_budget *out,
                                 strapsim_error *err)
{
    const strapsim_status given =
        need(err, "strapsim_predict", "the scene and out", scene != NULL && out != NULL);
    if (given != STRAPSIM_OK) {
        return given;
    }
    mc_predict p;
    ins_err e;
    ins_status st = mc_predict_run(&scene->scene, scene->tr, &p, &e);
    if (st != INS_OK) {
        return fail(err, st, &e);
    }
    st = budget_of(&p, NULL, scene->tr, out, &e);
    if (st == INS_OK) {
        out->wall_s = p.wall_s;
    }
    mc_predict_free(&p);
    return st == INS_OK ? STRAPSIM_OK : fail(err, st, &e);
}

strapsim_status strapsim_budget_run(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    strapsim_budget *out, strapsim_error *err)
{
    const strapsim_status given =
        need(err, "strapsim_budget_run", "the scene and out", scene != NULL && out != NULL);
    if (given != STRAPSIM_OK) {
        return given;
    }
    ins_err e;
    mc_run_cfg cfg;
    ins_status st = run_cfg_of(scene, opt, &cfg, &e);
    mc_budget *b = st == INS_OK ? calloc(1, sizeof *b) : NULL;
    if (st == INS_OK && b == NULL) {
        ins_err_set(&e, "budget: out of memory");
        st = INS_ERR_NOMEM;
    }
    mc_outdir od; /* locked as the command line's budget */
    mc_outdir_none(&od, ".");
    if (st == INS_OK && (st = open_out(opt, 0u, &od, &e)) != INS_OK) {
        free(b);
        return fail(err, st, &e);
    }
    if (st == INS_OK && (st = mc_budget_run(&cfg, b, &e)) == INS_OK) { /* else *b freed */
        if (opt != NULL && opt->output_dir != NULL) {
            st = mc_budget_write(od.write_dir, b, &scene->scene, scene->tr, &e);
        }
        if (st == INS_OK) {
            st = budget_of(&b->pred, b, scene->tr, out, &e);
        }
        if (st == INS_OK) {
            out->iterations = cfg.iterations;
            out->wall_s = b->wall_s;
            if (b->note[0] != '\0') {
                snprintf(out->note, sizeof out->note, "%.255s", b->note);
            }
        }
        mc_budget_free(b);
    }
    mc_outdir_close(&od, st == INS_OK);
    free(b);
    return st == INS_OK ? STRAPSIM_OK : fail(err, st, &e);
}

void strapsim_budget_free(strapsim_budget *b)
{
    if (b != NULL) {
        free(b->terms);
        b->terms = NULL;
        b->n_terms = 0;
    }
}

/* ---- compare and tradeoff: their --json texts ---- */

_Static_assert(STRAPSIM_MAX_TIMES == MC_COMPARE_MAX_TIMES &&
                   STRAPSIM_MAX_TIMES == MC_TRADEOFF_MAX_TIMES,
               "the command line's limits");

/* The most candidates of one comparison (as `strapsim compare`). */
#define MAX_CANDIDATES 32

/* The JSON text that print writes of ctx into *json (malloc'd), or INS_ERR_NOMEM. */
static ins_status json_text(void (*print)(FILE *f, const void *ctx), const void *ctx, char **json,
                            ins_err *e)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (f != NULL) {
        print(f, ctx);
    }
    if (f == NULL || fclose(f) != 0 || buf == NULL) {
        free(buf);
        ins_err_set(e, "JSON text: out of memory");
        return INS_ERR_NOMEM;
    }
    *json = buf;
    return INS_OK;
}

/* What compare's printer needs. */
typedef struct compare_print {
    const mc_compare_req *q;
    const mc_compare_result *r;
    size_t n;
} compare_print;

static void print_compare(FILE *f, const void *ctx)
{
    const compare_print *c = ctx;
    mc_compare_print_json(f, c->q, c->r, c->n);
}

/* The options of a comparison, checked; INS_ERR_INPUT names the field. */
static ins_status compare_req_of(const strapsim_compare_options *opt, size_t n, mc_compare_req *q,
                                 ins_err *e)
{
    if (n < 1 || n > MAX_CANDIDATES) {
        ins_err_set(e, "strapsim_compare_json: %zu candidates (expected 1 to %d)", n,
                    MAX_CANDIDATES);
        return INS_ERR_INPUT;
    }
    if (opt->n_times > STRAPSIM_MAX_TIMES || (opt->n_times > 0 && opt->at_s == NULL)) {
        ins_err_set(e, "at_s: %zu times (expected 0 to %d, at_s not NULL)", opt->n_times,
                    STRAPSIM_MAX_TIMES);
        return INS_ERR_INPUT;
    }
    if (opt->mc_iterations != 0 &&
        (opt->mc_iterations < 2 || opt->mc_iterations > MAX_ITERATIONS)) {
        ins_err_set(e, "mc_iterations: %ld (expected 0 for none, or 2 to %ld)", opt->mc_iterations,
                    MAX_ITERATIONS);
        return INS_ERR_INPUT;
    }
    if (!(opt->limit_m >= 0.0 && opt->limit_m <= 1e9)) {
        ins_err_set(e, "limit_m: %g (expected 0 for none, or a length in m up to 1e9)",
                    opt->limit_m);
        return INS_ERR_INPUT;
    }
    if (opt->axis != MC_CHAN_ALONG && opt->axis != MC_CHAN_CROSS && opt->axis != MC_CHAN_DOWN) {
        ins_err_set(e, "axis: %d (expected STRAPSIM_ALONG, STRAPSIM_CROSS or STRAPSIM_DOWN)",
                    opt->axis);
        return INS_ERR_INPUT;
    }
    *q = (mc_compare_req){.n_times = opt->n_times > 0 ? opt->n_times : 1,
                          .mc_iterations = opt->mc_iterations,
                          .limit_m = opt->limit_m,
                          .axis = opt->axis};
    return INS_OK;
}

/* Candidate i (scene s): its prediction and, when asked, its Monte Carlo at opt's times. */
static ins_status compare_one(const strapsim_scene *s, const char *label,
                              const strapsim_compare_options *opt, const mc_compare_req *q,
                              mc_compare_result *r, ins_err *e)
{
    snprintf(r->label, sizeof r->label, "%.63s", label != NULL ? label : s->scene.name);
    snprintf(r->scene_name, sizeof r->scene_name, "%s", s->scene.name);
    r->kind = "scene";
    r->source = s->scene.path;
    size_t k[MC_COMPARE_MAX_TIMES];
    ins_status st = mc_compare_times(s->tr, opt->at_s, opt->n_times, k, r, e);
    st = st == INS_OK ? mc_compare_predict(&s->scene, s->tr, k, q->n_times, r, e) : st;
    if (st == INS_OK && q->mc_iterations > 0) {
        const strapsim_run_options ro = {.iterations = q->mc_iterations,
                                         .use_seed = opt->use_seed,
                                         .seed = opt->seed,
                                         .threads = opt->threads};
        mc_run_cfg cfg;
        st = run_cfg_of(s, &ro, &cfg, e);
        st = st == INS_OK ? mc_compare_monte_carlo(&cfg, k, q->n_times, r, e) : st;
    }
    if (st != INS_OK) {
        ins_err c = *e;
        ins_err_set(e, "%s (candidate %s)", c.msg, r->label);
    }
    return st;
}

strapsim_status strapsim_compare_json(const strapsim_scene *const *scenes,
                                      const char *const *labels, size_t n,
                                      const strapsim_compare_options *opt, char **json,
                                      strapsim_error *err)
{
    const strapsim_status given =
        need(err, "strapsim_compare_json", "scenes and json", scenes != NULL && json != NULL);
    if (given != STRAPSIM_OK) {
        return given;
    }
    for (size_t i = 0; i < n; ++i) {
        if (scenes[i] == NULL) {
            return need(err, "strapsim_compare_json", "a scene of scenes", 0);
        }
    }
    const strapsim_compare_options none = {.axis = STRAPSIM_CROSS};
    ins_err e;
    mc_compare_req q;
    ins_status st = compare_req_of(opt != NULL ? opt : &none, n, &q, &e);
    mc_compare_result *r = st == INS_OK ? calloc(n, sizeof *r) : NULL;
    if (st == INS_OK && r == NULL) {
        ins_err_set(&e, "strapsim_compare_json: out of memory");
        st = INS_ERR_NOMEM;
    }
    for (size_t i = 0; i < n && st == INS_OK; ++i) {
        st = compare_one(scenes[i], labels != NULL ? labels[i] : NULL, opt != NULL ? opt : &none,
                         &q, &r[i], &e);
    }
    if (st == INS_OK) {
        const compare_print c = {&q, r, n};
        st = json_text(print_compare, &c, json, &e);
    }
    free(r);
    return st == INS_OK ? STRAPSIM_OK : fail(err, st, &e);
}

/* What tradeoff's printer needs. */
typedef struct tradeoff_print {
    const mc_scene *scene;
    const mc_tradeoff_req *q;
    const mc_tradeoff_time *tt;
    size_t n;
} tradeoff_print;

static void print_tradeoff(FILE *f, const void *ctx)
{
    const tradeoff_print *t = ctx;
    mc_tradeoff_print_json(f, t->scene, t->q, t->tt, t->n);
}

/* The options of a trade-off, checked as the command line's; INS_ERR_INPUT names the field. */
static ins_status tradeoff_req_of(const strapsim_tradeoff_options *opt, mc_tradeoff_req *q,
                                  ins_err *e)
{
    const char *bad = opt->sensor != 0 && opt->sensor != 1 ? "sensor (expected 0 gyro, 1 accel)"
                      : opt->axis < 0 || opt->axis >= MC_N_CHAN
                          ? "axis (expected STRAPSIM_NORTH .. STRAPSIM_CROSS)"
                      : !(opt->k_sigma > 0.0 && opt->k_sigma < 1e6) ? "k_sigma (expected > 0)"
                      : !(opt->limit_m > 0.0 && opt->limit_m < 1e9) ? "limit_m (expected > 0 m)"
                      : opt->n_times < 1 || opt->n_times > STRAPSIM_MAX_TIMES || opt->at_s == NULL
                          ? "at_s (expected 1 to 8 times)"
                      : opt->points != 0 && (opt->points < 2 || opt->points > 10000)
                          ? "points (expected 0 for 41, or 2 to 10000)"
                          : NULL;
    if (bad != NULL) {
        ins_err_set(e, "strapsim_tradeoff_json: %s", bad);
        return INS_ERR_INPUT;
    }
    *q = (mc_tradeoff_req){.axis = opt->axis,
                           .k_sigma = opt->k_sigma,
                           .limit_m = opt->limit_m,
                           .sensor = opt->sensor == 0 ? INS_SENSOR_GYRO : INS_SENSOR_ACCEL,
                           .points = opt->points != 0 ? opt->points : 41};
    return INS_OK;
}

strapsim_status strapsim_tradeoff_json(const strapsim_scene *scene,
                                       const strapsim_tradeoff_options *opt, char **json,
                                       strapsim_error *err)
{
    const strapsim_status given = need(err, "strapsim_tradeoff_json", "the scene, opt and json",
                                       scene != NULL && opt != NULL && json != NULL);
    if (given != STRAPSIM_OK) {
        return given;
    }
    ins_err e;
    mc_tradeoff_req q;
    mc_tradeoff_time tt[MC_TRADEOFF_MAX_TIMES];
    ins_status st = tradeoff_req_of(opt, &q, &e);
    st = st == INS_OK
             ? mc_tradeoff_times(&scene->scene, scene->tr, &q, opt->at_s, opt->n_times, tt, &e)
             : st;
    if (st == INS_OK) {
        const tradeoff_print t = {&scene->scene, &q, tt, opt->n_times};
        st = json_text(print_tradeoff, &t, json, &e);
    }
    return st == INS_OK ? STRAPSIM_OK : fail(err, st, &e);
}

void strapsim_json_free(char *json)
{
    free(json);
}

/* ---- modes: its --json text ---- */

/* What modes' printer needs. */
typedef struct modes_print {
    const mc_run_cfg *cfg;
    const mc_modes_out *m;
    const char *dir;
} modes_print;

static void print_modes(FILE *f, const void *ctx)
{
    const modes_print *p = ctx;
    mc_modes_print_json(f, p->cfg, p->m, p->dir);
}

/* The run of modes (opt checked by run_cfg_of, then as `strapsim modes` checks its -n and
 * --ekf-budget-iterations) into *cfg and *nb; INS_ERR_INPUT names the option. */
static ins_status modes_cfg_of(const strapsim_scene *s, const strapsim_run_options *opt,
                               long ekf_budget_iterations, mc_run_cfg *cfg, long *nb, ins_err *e)
{
    if (opt != NULL && opt->iterations == 1) {
        ins_err_set(e,
                    "iterations: 1 (expected 0 for the scene's, or 2 to %ld: a 1 sigma "
                    "needs two)",
                    MAX_ITERATIONS);
        return INS_ERR_INPUT;
    }
    if (ekf_budget_iterations < STRAPSIM_EKF_BUDGET_DEFAULT ||
        ekf_budget_iterations > MAX_ITERATIONS) {
        ins_err_set(e,
                    "ekf_budget_iterations: %ld (expected -1 for the default, 0 for no EKF "
                    "budget, or 1 to %ld)",
                    ekf_budget_iterations, MAX_ITERATIONS);
        return INS_ERR_INPUT;
    }
    ins_status st = run_cfg_of(s, opt, cfg, e);
    if (st == INS_OK) {
        *nb = ekf_budget_iterations >= 0 ? ekf_budget_iterations
                                         : mc_modes_ekf_budget_iterations(cfg->iterations);
    }
    return st;
}

strapsim_status strapsim_modes_json(const strapsim_scene *scene, const strapsim_run_options *opt,
                                    long ekf_budget_iterations, char **json, strapsim_error *err)
{
    const strapsim_status given =
        need(err, "strapsim_modes_json", "the scene and json", scene != NULL && json != NULL);
    if (given != STRAPSIM_OK) {
        return given;
    }
    ins_err e;
    mc_run_cfg cfg;
    long nb = 0;
    ins_status st = modes_cfg_of(scene, opt, ekf_budget_iterations, &cfg, &nb, &e);
    mc_outdir od; /* as the command's: staged, the files replace an earlier run's as one */
    if (st != INS_OK || (st = open_out(opt, MC_OUTDIR_STAGE, &od, &e)) != INS_OK) {
        return fail(err, st, &e);
    }
    mc_modes_out *m = calloc(1, sizeof *m);
    int done = 0;
    if (m == NULL) {
        ins_err_set(&e, "strapsim_modes_json: out of memory");
        st = INS_ERR_NOMEM;
    }
    st = st == INS_OK ? mc_modes_prepare(cfg.scene, cfg.tr, m, &e) : st;
    st = st == INS_OK ? mc_modes_run(&cfg, nb, NULL, m, &done, &e) : st;
    const char *dir = opt != NULL ? opt->output_dir : NULL;
    char *text = NULL; /* rendered before the files replace an earlier run's: no error after */
    if (st == INS_OK) {
        const modes_print p = {&cfg, m, dir};
        st = json_text(print_modes, &p, &text, &e);
    }
    if (st == INS_OK && dir != NULL) {
        st = mc_modes_write(od.write_dir, &cfg, m, &e);
        st = st == INS_OK ? mc_outdir_commit(&od, &e) : st;
    }
    mc_outdir_close(&od, st == INS_OK);
    if (m != NULL) {
        mc_modes_free(m);
    }
    free(m);
    if (st != INS_OK) {
        free(text);
        return fail(err, st, &e);
    }
    *json = text;
    return STRAPSIM_OK;
}
