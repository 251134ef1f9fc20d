/*
 * mc_driver.c - the one Monte-Carlo driver of every navigation mode (mc_run.h, mc_mode.h):
 * threads taking blocks, their merge in block order, the precision stop, checkpoints, stop and
 * resume, MPI ranks and progress. What an iteration does is the mode row's.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mc_mode.h"
#include "mc_mpi.h"

const char *const mc_chan_names[MC_N_CHAN] = {"north", "east", "down", "along", "cross"};

void mc_drive_errors(const mc_drive *d, size_t i, const double p_n_m[3], double *e)
{
    const double *p = d->cfg->tr->p_n_m + 3 * i;
    const double dn = p_n_m[0] - p[0], de = p_n_m[1] - p[1], dd = p_n_m[2] - p[2];
    const double cy = d->yaw_cs[2 * i], sy = d->yaw_cs[2 * i + 1];
    e[MC_CHAN_NORTH] = dn;
    e[MC_CHAN_EAST] = de;
    e[MC_CHAN_DOWN] = dd;
    e[MC_CHAN_ALONG] = dn * cy + de * sy;
    e[MC_CHAN_CROSS] = -dn * sy + de * cy;
}

/* Iteration k's extremes of cross- and along-track error over the stop's samples into d->ext. */
static void store_ext(const mc_drive *d, long k, const double *err_m, size_t stride)
{
    double *x = d->ext + (size_t)k * MC_EXT_N;
    x[MC_EXT_CROSS_MAX] = x[MC_EXT_ALONG_MAX] = -INFINITY;
    x[MC_EXT_CROSS_MIN] = x[MC_EXT_ALONG_MIN] = INFINITY;
    for (size_t i = d->stop_first; i < d->n; ++i) {
        const double c = err_m[stride * i + MC_CHAN_CROSS], a = err_m[stride * i + MC_CHAN_ALONG];
        x[MC_EXT_CROSS_MAX] = fmax(x[MC_EXT_CROSS_MAX], c);
        x[MC_EXT_CROSS_MIN] = fmin(x[MC_EXT_CROSS_MIN], c);
        x[MC_EXT_ALONG_MAX] = fmax(x[MC_EXT_ALONG_MAX], a);
        x[MC_EXT_ALONG_MIN] = fmin(x[MC_EXT_ALONG_MIN], a);
    }
}

/* The percentile channels of one sample's errors e into p[MC_PCT_N_CHAN]. */
static void pct_row(const double *e, double *p)
{
    p[MC_PCT_ALONG] = fabs(e[MC_CHAN_ALONG]);
    p[MC_PCT_CROSS] = fabs(e[MC_CHAN_CROSS]);
    p[MC_PCT_DOWN] = fabs(e[MC_CHAN_DOWN]);
    p[MC_PCT_RADIAL] =
        sqrt(e[MC_CHAN_NORTH] * e[MC_CHAN_NORTH] + e[MC_CHAN_EAST] * e[MC_CHAN_EAST]);
}

void mc_drive_store_pct(const mc_drive *d, long k, const double *err_m, size_t stride)
{
    if (d->ext != NULL) {
        store_ext(d, k, err_m, stride);
    }
    for (size_t r = 0; r < d->n_rep && d->pct != NULL; ++r) {
        pct_row(err_m + stride * mc_run_report_step(&d->st, d->n, r),
                d->pct + ((size_t)k * d->n_rep + r) * MC_PCT_N_CHAN);
    }
    for (size_t g = 0; g < d->n_grid && d->grid != NULL; ++g) {
        pct_row(err_m + stride * (d->stop_first + mc_run_grid_step(d->n - d->stop_first, g)),
                d->grid + ((size_t)k * d->n_grid + g) * MC_PCT_N_CHAN);
    }
}

/* ---- threads ---- */

/* One worker: the mode's scratch and the accumulator of its block. */
typedef struct drv_worker {
    void *w;
    mc_acc *acc;
} drv_worker;

typedef struct mc_ctrl {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    long next_block, merged_blocks, n_blocks;
    int failed;
    ins_status fail_status;
    ins_err fail_err;
    mc_acc *total;
    double t_start_s, t_last_print_s;
    long count_start;        /* iterations in total before this call (a resumed run's) */
    int printed;             /* a progress line has been printed */
    const mc_run_resume *rs; /* NULL: no cancel, no checkpoints */
    double t_last_ckpt_s;
    int precision_met; /* st.precision reached: n_blocks cut to the blocks merged */
} mc_ctrl;

typedef struct mc_thread_arg {
    const mc_drive *d;
    drv_worker *w;
    mc_ctrl *ctrl;
} mc_thread_arg;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void mc_progress_print(const mc_run_cfg *cfg, mc_progress *p, long it, int done)
{
    if (!cfg->progress) {
        return;
    }
    const double t = now_s();
    const int lines = cfg->progress_line_s > 0.0;
    const double gap_s = lines ? cfg->progress_line_s : 0.2;
    const double since_s = t - (p->printed || !lines ? p->t_last_print_s : p->t_start_s);
    if ((!done && since_s < gap_s) || (done && lines && !p->printed)) {
        return;
    }
    p->t_last_print_s = t;
    p->printed = 1;
    const long ran = it - p->count_start;
    const double elapsed_s = t - p->t_start_s;
    char eta[48] = "";
    if (!done && ran > 0) {
        snprintf(eta, sizeof eta, ", about %.0f s left",
                 elapsed_s * (double)(cfg->iterations - it) / (double)ran);
    }
    fprintf(stderr, "%s  %s%s%ld/%ld iterations (%3.0f %%), %.1f s%-*s%s", lines ? "" : "\r",
            cfg->progress_label != NULL ? cfg->progress_label : "",
            cfg->progress_label != NULL ? ": " : "", it, cfg->iterations,
            100.0 * (double)it / (double)cfg->iterations, elapsed_s, lines ? 0 : 24, eta,
            done || lines ? "\n" : ""); /* padded in place: a shorter ETA leaves no tail */
    fflush(stderr);
}

double mc_progress_now_s(void)
{
    return now_s();
}

/* Under the lock: the progress (mc_progress_print) after a merge. */
static void progress_locked(const mc_drive *d, mc_ctrl *c)
{
    mc_progress p = {c->t_start_s, c->t_last_print_s, c->count_start, c->printed};
    mc_progress_print(d->cfg, &p, mc_acc_count(c->total), c->merged_blocks == c->n_blocks);
    c->t_last_print_s = p.t_last_print_s;
    c->printed = p.printed;
}

static void fail_locked(mc_ctrl *c, ins_status st, const ins_err *e)
{
    if (!c->failed) {
        c->failed = 1;
        c->fail_status = st;
        c->fail_err = *e;
    }
    pthread_cond_broadcast(&c->cv);
}

static int cancel_requested(const mc_ctrl *c)
{
    return c->rs != NULL && c->rs->should_stop != NULL && c->rs->should_stop(c->rs->stop_ctx);
}

/*
 * Under the lock: checkpoint the total (whole blocks only) when forced or
 * when the interval has passed; not while a cancel is pending (mc_run_resumable
 * takes that one once the workers are done).
 */
static void checkpoint_locked(mc_ctrl *c, int force)
{
    const mc_run_resume *rs = c->rs;
    if (rs == NULL || rs->checkpoint == NULL || c->failed) {
        return;
    }
    if (!force && (cancel_requested(c) || now_s() - c->t_last_ckpt_s < rs->checkpoint_interval_s)) {
        return;
    }
    ins_err e;
    ins_status st = rs->checkpoint(rs->checkpoint_ctx, c->total, c->merged_blocks, &e);
    c->t_last_ckpt_s = now_s();
    if (st != INS_OK) {
        fail_locked(c, st, &e);
    }
}

/*
 * 1 when every 95 % half-width of 1σ along, cross and down at the report
 * steps is at most st.precision·σ: the control-variate interval with
 * st.cv (mc_cv_estimate), else the χ² one (mc_sigma_ci).
 */
static int precision_reached(const mc_drive *d, const mc_acc *total)
{
    static const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    const mc_run_stats *cfg = &d->st;
    const long n = mc_acc_count(total);
    if (n < MC_PRECISION_MIN_ITERATIONS) {
        return 0;
    }
    for (size_t r = 0; r < d->n_rep; ++r) {
        const size_t k = mc_run_report_step(cfg, d->n, r);
        for (int j = 0; j < 3; ++j) {
            const size_t ch = (size_t)chans[j], i = k * MC_N_CHAN + ch;
            double sigma, lo, hi;
            if (d->cv_nominal_m != NULL && cfg->cv_lin_var_m2 != NULL) {
                mc_cv_est e;
                mc_cv_estimate(
                    total, k, MC_CV_D + ch, MC_CV_R + ch, MC_CV_DR + ch, cfg->cv_lin_var_m2[i],
                    d->cv_nominal_m[i] + (cfg->cv_lin_mean_m != NULL ? cfg->cv_lin_mean_m[i] : 0.0),
                    0.95, &e);
                sigma = e.sigma;
                lo = e.sigma - (e.hi - e.sigma);
                hi = e.hi;
                if (sigma == 0.0 && mc_acc_sigma(total, k, ch) == 0.0) {
                    continue; /* an error identically 0 (a channel not navigated): reached */
                }
            } else {
                sigma = mc_acc_sigma(total, k, ch);
                mc_sigma_ci(sigma, n, 0.95, &lo, &hi);
            }
            if (!(0.5 * (hi - lo) <= cfg->precision * sigma)) {
                return 0;
            }
        }
    }
    return 1;
}

/* Under the lock: merge the next block (of n_iter iterations) into the total. */
static void merge_locked(const mc_drive *d, mc_ctrl *c, const mc_acc *block, long n_iter)
{
    const int partial = n_iter < MC_BLOCK_ITERATIONS;
    if (c->precision_met) {
        return; /* MPI: the ranks compute to the maximum; rank 0 merges up to the stop */
    }
    if (partial) {
        checkpoint_locked(c, 1); /* whole blocks only: before the partial last one */
    }
    mc_acc_merge(c->total, block);
    c->merged_blocks++;
    if (!partial && d->st.precision > 0.0 && c->merged_blocks < c->n_blocks &&
        precision_reached(d, c->total)) {
        c->precision_met = 1;
        c->n_blocks = c->merged_blocks; /* no block after this one is merged */
    }
    if (!partial) {
        checkpoint_locked(c, c->merged_blocks == c->n_blocks);
    }
    progress_locked(d, c);
    pthread_cond_broadcast(&c->cv);
}

/* Block b's iterations (*n_iter of them) on worker w into acc (empty on entry). */
static ins_status run_block(const mc_drive *d, drv_worker *w, long b, mc_acc *acc, long *n_iter,
                            ins_err *err)
{
    const long k0 = b * MC_BLOCK_ITERATIONS;
    long k1 = k0 + MC_BLOCK_ITERATIONS;
    if (k1 > d->cfg->iterations) {
        k1 = d->cfg->iterations;
    }
    *n_iter = k1 - k0;
    return d->mode->lanes->run_block(d, w->w, k0, k1, acc, err);
}

static void *worker_main(void *varg)
{
    mc_thread_arg *a = varg;
    const mc_drive *d = a->d;
    mc_ctrl *c = a->ctrl;
    ins_err e;
    for (;;) {
        pthread_mutex_lock(&c->mu);
        const long b = c->failed || cancel_requested(c) ? c->n_blocks : c->next_block++;
        const int none = b >= c->n_blocks;
        pthread_mutex_unlock(&c->mu);
        if (none) {
            break;
        }
        long n_iter;
        mc_acc_reset(a->w->acc);
        ins_status st = run_block(d, a->w, b, a->w->acc, &n_iter, &e);
        pthread_mutex_lock(&c->mu);
        if (st != INS_OK) {
            fail_locked(c, st, &e);
        }
        while (!c->failed && c->merged_blocks != b && b < c->n_blocks) {
            pthread_cond_wait(&c->cv, &c->mu);
        }
        if (!c->failed && b < c->n_blocks) { /* a precision stop cuts n_blocks */
            merge_locked(d, c, a->w->acc, n_iter);
        }
        const int stop = c->failed;
        pthread_mutex_unlock(&c->mu);
        if (stop) {
            break;
        }
    }
    return NULL;
}

static ins_status run_threads(const mc_drive *d, drv_worker *w, int n_threads, mc_ctrl *c,
                              ins_err *err)
{
    pthread_t tid[n_threads];
    mc_thread_arg args[n_threads];
    int started = 0;
    for (int i = 0; i < n_threads; ++i) {
        args[i] = (mc_thread_arg){d, &w[i], c};
        if (pthread_create(&tid[i], NULL, worker_main, &args[i]) != 0) {
            break;
        }
        ++started;
    }
    if (started == 0) {
        ins_err_set(err, "could not start a worker thread");
        return INS_ERR_NOMEM;
    }
    for (int i = 0; i < started; ++i) {
        pthread_join(tid[i], NULL);
    }
    if (c->failed) {
        if (err != NULL) {
            *err = c->fail_err;
        }
        return c->fail_status;
    }
    return INS_OK;
}

/* ---- MPI (mc_mpi.h): blocks spread over ranks, merged on rank 0 in block order ---- */

/* Context of the MPI block callbacks: one worker per rank. */
typedef struct mc_mpi_ctx {
    const mc_drive *d;
    drv_worker *w;
    mc_ctrl *ctrl;
} mc_mpi_ctx;

/* Block b's iterations into acc (empty on entry), as worker_main computes them. */
static ins_status mpi_compute_block(void *vctx, long b, mc_acc *acc, ins_err *err)
{
    const mc_mpi_ctx *m = vctx;
    long n_iter;
    return run_block(m->d, m->w, b, acc, &n_iter, err);
}

/* Rank 0: merge the next block, with the checkpoints and progress of merge_locked. */
static void mpi_merge_block(void *vctx, const mc_acc *block, long n_iter)
{
    mc_mpi_ctx *m = vctx;
    pthread_mutex_lock(&m->ctrl->mu);
    merge_locked(m->d, m->ctrl, block, n_iter);
    pthread_mutex_unlock(&m->ctrl->mu);
}

/*
 * The blocks of the run over the MPI ranks on worker w (one per rank); a
 * stop request is not honoured (the ranks could not agree on where to stop).
 * *exchanged: 1 when the ranks' exchange went through (the collectives after
 * it may run).
 */
static ins_status run_mpi(const mc_drive *d, drv_worker *w, mc_ctrl *c, int *exchanged,
                          ins_err *err)
{
    mc_mpi_ctx m = {d, w, c};
    const mc_mpi_blocks job = {.start_block = c->next_block,
                               .n_blocks = c->n_blocks,
                               .n_steps = d->n,
                               .n_chan = d->n_chan,
                               .extra = d->pct,
                               .extra_per_iteration = d->n_rep * MC_PCT_N_CHAN,
                               .extra2 = d->ext,
                               .extra2_per_iteration = MC_EXT_N,
                               .extra3 = d->grid,
                               .extra3_per_iteration = d->n_grid * MC_PCT_N_CHAN,
                               .iterations = d->cfg->iterations,
                               .block_iterations = MC_BLOCK_ITERATIONS,
                               .compute = mpi_compute_block,
                               .merge = mpi_merge_block,
                               .ctx = &m};
    ins_status st = mc_mpi_run_blocks(&job, err);
    if (st != INS_OK) {
        return st; /* no collective after a failed exchange (mc_mpi.h) */
    }
    *exchanged = 1;
    if (c->failed) {
        if (err != NULL) {
            *err = c->fail_err;
        }
        st = c->fail_status;
    }
    if (mc_mpi_rank() != 0) {
        c->merged_blocks = c->n_blocks; /* merged on rank 0; this rank writes nothing */
    }
    return st;
}

/* Check that rs's starting statistics fit the run: shape and whole blocks. */
static ins_status check_resume(const mc_drive *d, const mc_run_resume *rs, ins_err *err)
{
    if (rs == NULL || (rs->start_acc == NULL && rs->start_block == 0)) {
        return INS_OK;
    }
    size_t n_steps = 0, n_chan = 0;
    if (rs->start_acc != NULL) {
        mc_acc_shape(rs->start_acc, &n_steps, &n_chan);
    }
    const long want = rs->start_block * MC_BLOCK_ITERATIONS;
    if (rs->start_acc == NULL || n_steps != d->n || n_chan != d->n_chan ||
        mc_acc_count(rs->start_acc) != want) {
        ins_err_set(err,
                    "resume: statistics of %zu samples x %zu channels, %ld iterations do not "
                    "fit (expected %zu x %zu, %ld iterations = %ld blocks; %zu channels: with "
                    "the control variate, %zu: without, in navigation mode %s)",
                    n_steps, n_chan, rs->start_acc ? mc_acc_count(rs->start_acc) : 0, d->n,
                    d->n_chan, want, rs->start_block, (size_t)MC_CV_N_CHAN + d->mode->n_extra,
                    (size_t)MC_N_CHAN + d->mode->n_extra, d->mode->name);
        return INS_ERR_INPUT;
    }
    if (rs->start_block < 0 || want > d->cfg->iterations) {
        ins_err_set(err,
                    "resume: %ld iterations already done, more than the %ld asked for (expected "
                    "at least as many iterations as the checkpoint holds)",
                    want, d->cfg->iterations);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Workers for the blocks left: the configured threads, one with MPI (one per rank), at most
 * one per block left. */
static int threads_for(const mc_run_cfg *cfg, long blocks_left, int use_mpi)
{
    int n_threads = use_mpi ? 1 : cfg->threads;
    if (n_threads > blocks_left) {
        n_threads = (int)blocks_left;
    }
    return n_threads;
}

/*
 * The blocks of c on the ready workers w (threads or MPI ranks), then the
 * checkpoint of an interrupted run, or of one with nothing left to run.
 */
static ins_status drive(const mc_drive *d, drv_worker *w, int n_threads, int use_mpi, mc_ctrl *c,
                        int *exchanged, ins_err *err)
{
    ins_status st = INS_OK;
    pthread_mutex_init(&c->mu, NULL);
    pthread_cond_init(&c->cv, NULL);
    c->t_start_s = now_s();
    /* the first whole block checkpoints at once: a run killed before the
     * interval has passed keeps its work (doc/robustness.md) */
    c->t_last_ckpt_s = -INFINITY;
    c->count_start = mc_acc_count(c->total);
    if (n_threads > 0) {
        st = use_mpi ? run_mpi(d, w, c, exchanged, err) : run_threads(d, w, n_threads, c, err);
    }
    if (st == INS_OK && (c->merged_blocks < c->n_blocks || n_threads == 0) && mc_mpi_is_root()) {
        checkpoint_locked(c, 1); /* interrupted, or nothing left to run */
        if (c->failed) {
            ins_err_set(err, "%s", c->fail_err.msg);
            st = c->fail_status;
        }
    }
    pthread_mutex_destroy(&c->mu);
    pthread_cond_destroy(&c->cv);
    return st;
}

/* The driver's own part of a run: the prepared input when the caller has none. */
typedef struct drv_own {
    mc_run_cfg cfg;
    traj_nav_input nav;
    double *yaw_cs;
    int pct_owned, grid_owned;
} drv_own;

static void drive_free(mc_drive *d, drv_own *own, mc_result *res)
{
    if (d->run != NULL) {
        d->mode->lanes->run_free(d, res);
        free(d->run);
        d->run = NULL;
    }
    traj_nav_input_free(&own->nav);
    free(own->yaw_cs);
    own->yaw_cs = NULL;
}

/* The statistics options of the run into d: the channels, report steps, percentile rows. */
static ins_status drive_stats(mc_drive *d, const mc_run_stats *stats, long start, drv_own *own,
                              ins_err *err)
{
    if (stats != NULL) {
        d->st = *stats;
    }
    if (d->st.cv && !(mc_mode_flags(d->mode, d->cfg->scene) & MC_MODE_CV)) {
        ins_err_set(err,
                    "%s: navigation mode %s has no control variate (expected a free_inertial "
                    "scene for it)",
                    d->cfg->scene->path, d->mode->name);
        return INS_ERR_INPUT;
    }
    d->n_chan = mc_mode_n_chan(d->mode, &d->st);
    d->n_rep = mc_run_n_report(&d->st);
    if (d->st.percentiles && d->st.pct_buf != NULL) {
        d->pct = d->st.pct_buf;
    } else if (d->st.percentiles && start == 0) { /* resumed: the caller's rows or none */
        d->pct = calloc((size_t)d->cfg->iterations * d->n_rep * MC_PCT_N_CHAN, sizeof(double));
        own->pct_owned = 1;
        if (d->pct == NULL) {
            ins_err_set(err, "out of memory for the percentiles of %ld iterations",
                        d->cfg->iterations);
            return INS_ERR_NOMEM;
        }
    }
    d->stop_first = mc_run_stop_first(d->cfg);
    d->n_grid = mc_run_grid_n(d->n - d->stop_first);
    if (d->st.percentiles && d->st.grid_buf != NULL) {
        d->grid = d->st.grid_buf;
    } else if (d->st.percentiles && start == 0 &&
               mc_run_grid_kept(d->cfg->iterations, d->n - d->stop_first)) {
        d->grid = calloc((size_t)d->cfg->iterations * d->n_grid * MC_PCT_N_CHAN, sizeof(double));
        own->grid_owned = 1;
        if (d->grid == NULL) {
            ins_err_set(err, "out of memory for the percentiles over the stop of %ld iterations",
                        d->cfg->iterations);
            return INS_ERR_NOMEM;
        }
    }
    if (d->st.extremes && start == 0) { /* the rows of this run's iterations only */
        d->ext = calloc((size_t)d->cfg->iterations * MC_EXT_N, sizeof(double));
        if (d->ext == NULL) {
            ins_err_set(err, "out of memory for the extremes of %ld iterations",
                        d->cfg->iterations);
            return INS_ERR_NOMEM;
        }
    }
    return INS_OK;
}

/* Set up the run of cfg (its mode: mc_mode_of_cfg) with statistics stats into *d. */
static ins_status drive_new(mc_drive *d, drv_own *own, const mc_run_cfg *cfg,
                            const mc_run_stats *stats, long start, ins_err *err)
{
    memset(d, 0, sizeof *d);
    memset(own, 0, sizeof *own);
    own->cfg = *cfg;
    d->cfg = &own->cfg;
    d->mode = mc_mode_of_cfg(cfg);
    if (d->mode == NULL) {
        ins_err_set(err, "%s: navigation mode %d has no driver", cfg->scene->path,
                    (int)cfg->scene->nav_mode);
        return INS_ERR_INPUT;
    }
    const traj *tr = cfg->tr;
    d->n = tr->n;
    ins_status st = mc_run_check(cfg, err);
    if (st == INS_OK && cfg->nav == NULL) {
        st = traj_nav_input_make(tr, (traj_gravity)cfg->scene->gravity_on, &own->nav, err);
        own->cfg.nav = &own->nav;
    }
    if (st == INS_OK) {
        st = drive_stats(d, stats, start, own, err);
    }
    if (st != INS_OK) {
        return st;
    }
    own->yaw_cs = malloc(2 * tr->n * sizeof(double));
    if (own->yaw_cs == NULL) {
        ins_err_set(err, "out of memory for %zu trajectory samples", tr->n);
        return INS_ERR_NOMEM;
    }
    for (size_t k = 0; k < tr->n; ++k) {
        const double yaw_rad = tr->att_rad[3 * k + 2];
        own->yaw_cs[2 * k] = cos(yaw_rad);
        own->yaw_cs[2 * k + 1] = sin(yaw_rad);
    }
    d->yaw_cs = own->yaw_cs;
    const mc_scene *navigator = cfg->navigator_scene != NULL ? cfg->navigator_scene : cfg->scene;
    d->setup = (mc_mode_setup){navigator, tr, own->cfg.nav, NULL, cfg->scene};
    d->run = calloc(1, d->mode->lanes->run_size);
    if (d->run == NULL) {
        ins_err_set(err, "out of memory for a run of %zu samples", d->n);
        return INS_ERR_NOMEM;
    }
    return d->mode->lanes->run_new(d, err);
}

/* Free the n_ready workers of w (and w), adding their hand-overs and clipped samples to res. */
static void workers_finish(const mc_drive *d, drv_worker *w, int n_ready, mc_result *res)
{
    for (int i = 0; i < n_ready; ++i) {
        d->mode->lanes->worker_free(d, w[i].w, res);
        mc_acc_free(w[i].acc);
    }
    free(w);
}

/* n workers (w: n + 1 zeroed slots), made one after the other; *n_ready: how many were. */
static ins_status workers_make(const mc_drive *d, drv_worker *w, int n, int *n_ready, ins_err *err)
{
    ins_status st = INS_OK;
    for (*n_ready = 0; st == INS_OK && *n_ready < n; ++*n_ready) {
        w[*n_ready].acc = mc_acc_new(d->n, d->n_chan);
        st = w[*n_ready].acc == NULL ? INS_ERR_NOMEM : INS_OK;
        if (st != INS_OK) {
            ins_err_set(err, "out of memory for %d workers", n);
            break;
        }
        st = d->mode->lanes->worker_new(d, &w[*n_ready].w, err);
        if (st != INS_OK) {
            mc_acc_free(w[*n_ready].acc);
            break;
        }
    }
    return st;
}

/* The result of a run that went through: the total and what the run counted. */
static void result_of(const mc_drive *d, const mc_ctrl *c, int n_threads, const drv_own *own,
                      mc_result *out)
{
    out->acc = c->total;
    out->pct = d->pct;
    out->pct_owned = own->pct_owned;
    out->grid_owned = own->grid_owned;
    out->ext = d->ext;
    out->grid = d->grid;
    out->stop_first = d->stop_first;
    out->stats = d->st;
    out->precision_met = c->precision_met;
    out->iterations = mc_acc_count(c->total);
    out->threads = n_threads;
    out->wall_s = now_s() - c->t_start_s;
    out->interrupted = c->merged_blocks < c->n_blocks;
}

ins_status mc_run_resumable(const mc_run_cfg *cfg, const mc_run_resume *rs, mc_result *res,
                            ins_err *err)
{
    mc_drive d;
    drv_own own;
    const long start = rs != NULL ? rs->start_block : 0;
    ins_status st = drive_new(&d, &own, cfg, rs != NULL ? rs->stats : NULL, start, err);
    if (st == INS_OK) {
        st = check_resume(&d, rs, err);
    }
    const long n_blocks = (cfg->iterations + MC_BLOCK_ITERATIONS - 1) / MC_BLOCK_ITERATIONS;
    const int use_mpi = mc_mpi_size() > 1; /* mpirun -np N, N > 1: one worker per rank */
    const int n_threads = threads_for(cfg, n_blocks - start, use_mpi);
    drv_worker *w = st == INS_OK ? calloc((size_t)n_threads + 1, sizeof *w) : NULL;
    mc_ctrl c = {.n_blocks = n_blocks,
                 .next_block = start,
                 .merged_blocks = start,
                 .total = st == INS_OK ? mc_acc_new(d.n, d.n_chan) : NULL,
                 .rs = rs};
    if (st == INS_OK && (w == NULL || c.total == NULL)) {
        ins_err_set(err, "out of memory for %d workers", n_threads);
        st = INS_ERR_NOMEM;
    } else if (st == INS_OK && start > 0) {
        const double *mean, *m2;
        mc_acc_moments(rs->start_acc, &mean, &m2);
        (void)mc_acc_restore(c.total, mc_acc_count(rs->start_acc), mean, m2);
    }
    int n_ready = 0, exchanged = 0;
    if (st == INS_OK) {
        st = workers_make(&d, w, n_threads, &n_ready, err);
    }
    if (st == INS_OK) {
        st = drive(&d, w, n_threads, use_mpi, &c, &exchanged, err);
        if (st == INS_ERR_NUMERIC && d.mode->lanes->fail_context != NULL) {
            d.mode->lanes->fail_context(&d, err);
        }
    }
    mc_result out = {0};
    workers_finish(&d, w, n_ready, &out);
    if (exchanged) {
        mc_mpi_reduce_handovers(&out.handovers, &out.handover_first_t_s);
    }
    drive_free(&d, &own, st == INS_OK ? &out : NULL);
    if (st != INS_OK) {
        mc_acc_free(c.total);
        if (own.pct_owned) {
            free(d.pct);
        }
        free(d.ext);
        if (own.grid_owned) {
            free(d.grid);
        }
        return st;
    }
    result_of(&d, &c, n_threads, &own, &out);
    *res = out;
    return INS_OK;
}

ins_status mc_run(const mc_run_cfg *cfg, mc_result *res, ins_err *err)
{
    if (cfg->mode == NULL && mc_mode_of(cfg->scene->nav_mode) != &mc_mode_free_inertial) {
        /* a caller that does not name the mode never runs an aided scene free-inertially */
        ins_err_set(err,
                    "%s: navigation: mode is not free_inertial: the aided modes run through "
                    "strapsim run, predict and budget (mc_mode.h), not this strap-down Monte "
                    "Carlo (expected a free_inertial scene here)",
                    cfg->scene->path);
        return INS_ERR_INPUT;
    }
    return mc_run_resumable(cfg, NULL, res, err);
}

void mc_result_free(mc_result *res)
{
    if (res == NULL) {
        return;
    }
    mc_acc_free(res->acc);
    res->acc = NULL;
    if (res->pct_owned) {
        free(res->pct);
    }
    res->pct = NULL;
    free(res->cv_nominal_m);
    res->cv_nominal_m = NULL;
    free(res->ext);
    res->ext = NULL;
    if (res->grid_owned) {
        free(res->grid);
    }
    res->grid = NULL;
}

size_t mc_run_n_chan(const mc_run_stats *st)
{
    return st != NULL && st->cv ? MC_CV_N_CHAN : MC_N_CHAN;
}

size_t mc_run_n_report(const mc_run_stats *st)
{
    return st != NULL && st->n_report > 0 ? st->n_report : 1;
}

size_t mc_run_report_step(const mc_run_stats *st, size_t n, size_t r)
{
    return st != NULL && st->n_report > 0 ? st->report_steps[r] : n - 1;
}

/* The grid's spacing in samples: ⌈(n−1)/MC_GRID_MAX_TIMES⌉, at least 1. */
static size_t grid_stride(size_t n)
{
    const size_t s = (n - 1 + MC_GRID_MAX_TIMES - 1) / MC_GRID_MAX_TIMES;
    return s > 0 ? s : 1;
}

size_t mc_run_stop_first(const mc_run_cfg *cfg)
{
    const mc_scene *navigator = cfg->navigator_scene != NULL ? cfg->navigator_scene : cfg->scene;
    return mc_mode_stop_first(mc_mode_of_cfg(cfg), navigator, cfg->tr);
}

size_t mc_run_grid_n(size_t n)
{
    const size_t m = n > 1 ? (n - 1) / grid_stride(n) : 1;
    return m > 0 ? m : 1;
}

int mc_run_grid_kept(long iterations, size_t n)
{
    return iterations >= 0 && (double)iterations * (double)mc_run_grid_n(n) <= MC_GRID_MAX_ROWS;
}

size_t mc_run_grid_step(size_t n, size_t g)
{
    return n - 1 - (mc_run_grid_n(n) - 1 - g) * grid_stride(n);
}

ins_status mc_iterations_errors(const mc_run_cfg *cfg, long k0, long count, mc_errors_fn on_errors,
                                void *ctx, ins_err *err)
{
    mc_drive d;
    drv_own own;
    void *w = NULL;
    ins_status st = drive_new(&d, &own, cfg, NULL, 0, err);
    if (st == INS_OK) {
        st = d.mode->lanes->worker_new(&d, &w, err);
    }
    for (long k = k0; k < k0 + count && st == INS_OK; ++k) {
        const double *err_m;
        st = d.mode->lanes->iteration(&d, w, k, &err_m, err);
        if (st == INS_OK) {
            on_errors(ctx, k, err_m);
        }
    }
    if (w != NULL) {
        d.mode->lanes->worker_free(&d, w, NULL);
    }
    drive_free(&d, &own, NULL);
    return st;
}

/* Context of mc_iteration_errors: where the one iteration's errors go. */
typedef struct copy_errors_ctx {
    double *err_out;
    size_t n_values;
} copy_errors_ctx;

static void copy_errors(void *vctx, long k, const double *err_m)
{
    const copy_errors_ctx *c = vctx;
    (void)k;
    memcpy(c->err_out, err_m, c->n_values * sizeof(double));
}

ins_status mc_iteration_errors(const mc_run_cfg *cfg, long k, double *err_out, ins_err *err)
{
    copy_errors_ctx c = {err_out, MC_N_CHAN * cfg->tr->n};
    return mc_iterations_errors(cfg, k, 1, copy_errors, &c, err);
}
