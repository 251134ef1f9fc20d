/* mc_aided.c - the Monte-Carlo driver of the aided navigation modes (see mc_aided.h). */
#include "mc_aided.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ins_dr.h"
#include "mc_aided_ekf.h"
#include "mc_mpi.h"
#include "mc_odo_truth.h"
#include "ins_strapdown_quat.h"

/* ---- the modes ---- */

/* free_inertial: the scene's strap-down mechanism on the noisy IMU (as mc_run). */
static void store_position(void *ctx, size_t k, const ins_nav_state *x)
{
    memcpy((double *)ctx + 3 * k, x->p_n_m, 3 * sizeof(double));
}

static ins_status free_inertial_run(void *state, const mc_aided_setup *s, const mc_aided_iter *it,
                                    double *pos_n_m, double *extra, ins_err *err)
{
    (void)state;
    (void)extra;
    ins_strapdown_cfg sd;
    traj_nav_strapdown_cfg(s->nav, 1, &sd);
    ins_mech_info info;
    return mc_mechanism_of(s->scene)->run(&sd, it->x0, s->nav->n, it->gyro_radps, it->fsp_mps2,
                                          store_position, pos_n_m, NULL, &info, err);
}

/* dead_reckoning: ins_dr_run, the height held at the truth's. */
static ins_status dr_init(const mc_aided_setup *s, void **state, ins_err *err)
{
    *state = malloc(2 * s->nav->n * sizeof(double));
    if (*state == NULL) {
        ins_err_set(err, "out of memory for dead reckoning of %zu samples", s->nav->n);
        return INS_ERR_NOMEM;
    }
    return INS_OK;
}

static ins_status dr_run(void *state, const mc_aided_setup *s, const mc_aided_iter *it,
                         double *pos_n_m, double *extra, ins_err *err)
{
    (void)extra;
    (void)err;
    double *ne = state;
    const size_t n = s->nav->n;
    ins_dr_run(&s->scene->odo, n, s->nav->dt_s, it->gyro_radps, it->odo, it->x0->p_n_m,
               it->x0->att_rad[2], ne, NULL);
    for (size_t k = 0; k < n; ++k) {
        pos_n_m[3 * k] = ne[2 * k];
        pos_n_m[3 * k + 1] = ne[2 * k + 1];
        pos_n_m[3 * k + 2] = s->tr->p_n_m[3 * k + 2];
    }
    return INS_OK;
}

static void free_state(void *state)
{
    free(state);
}

const mc_aided_mode mc_aided_modes[] = {
    {.name = "free_inertial",
     .id = MC_NAV_FREE_INERTIAL,
     .needs = MC_AIDED_NEEDS_IMU,
     .run = free_inertial_run},
    {.name = "dead_reckoning",
     .id = MC_NAV_DEAD_RECKONING,
     .needs = MC_AIDED_NEEDS_IMU | MC_AIDED_NEEDS_ODO,
     .imu_axes = MC_AIDED_AXIS(INS_SENSOR_GYRO, 2), /* the yaw gyro only */
     .init = dr_init,
     .run = dr_run,
     .fini = free_state},
    {.name = "ekf",
     .id = MC_NAV_EKF,
     .needs = MC_AIDED_NEEDS_IMU | MC_AIDED_NEEDS_ODO,
     .n_extra = MC_EKF_N_EXTRA,
     .init = mc_aided_ekf_init,
     .run = mc_aided_ekf_run,
     .fini = mc_aided_ekf_fini},
};
const size_t mc_aided_n_modes = sizeof mc_aided_modes / sizeof mc_aided_modes[0];

const mc_aided_mode *mc_aided_mode_of(mc_nav_mode id)
{
    for (size_t i = 0; i < mc_aided_n_modes; ++i) {
        if (mc_aided_modes[i].id == id) {
            return &mc_aided_modes[i];
        }
    }
    return NULL;
}

/* ---- the driver ---- */

typedef struct aided_shared {
    const mc_run_cfg *cfg;
    const mc_aided_mode *mode;
    size_t n, n_chan;
    traj_nav_input own_nav;
    ins_odo_truth odo_truth;
    mc_aided_setup setup;
    double *yaw_cs;  /* [2n] cos ψ, sin ψ of the true yaw */
    mc_run_stats st; /* the statistics options (zero: the moments only) */
    size_t n_rep;    /* report times (mc_run_n_report) */
    double *pct; /* st.percentiles: [k·n_rep + r]·MC_PCT_N_CHAN + c (mc_result.pct), or NULL */
} aided_shared;

typedef struct aided_worker {
    mc_imu_gen *gen;
    void *state;
    int state_made;
    double *gyro, *fsp, *pos, *row;
    double *extra;    /* [n·n_extra] the mode's extra channels, NULL without */
    double *meas_buf; /* [3n]: the odometry measurements' arrays */
    ins_odo_meas meas;
    mc_acc *acc;
} aided_worker;

static void shared_fini(aided_shared *sh)
{
    traj_nav_input_free(&sh->own_nav);
    ins_odo_truth_free(&sh->odo_truth);
    free(sh->yaw_cs);
    memset(sh, 0, sizeof *sh);
}

static ins_status shared_make(aided_shared *sh, const mc_run_cfg *cfg, const mc_aided_mode *mode,
                              ins_err *err)
{
    memset(sh, 0, sizeof *sh);
    sh->cfg = cfg;
    sh->mode = mode != NULL ? mode : mc_aided_mode_of(cfg->scene->nav_mode);
    if (sh->mode == NULL) {
        ins_err_set(err, "%s: navigation mode %d has no driver", cfg->scene->path,
                    (int)cfg->scene->nav_mode);
        return INS_ERR_INPUT;
    }
    const traj *tr = cfg->tr;
    sh->n = tr->n;
    sh->n_chan = MC_N_CHAN + sh->mode->n_extra;
    const traj_nav_input *nav = cfg->nav;
    if (nav == NULL) {
        ins_status st =
            traj_nav_input_make(tr, (traj_gravity)cfg->scene->gravity_on, &sh->own_nav, err);
        if (st != INS_OK) {
            return st;
        }
        nav = &sh->own_nav;
    }
    sh->yaw_cs = malloc(2 * sh->n * sizeof(double));
    if (sh->yaw_cs == NULL) {
        ins_err_set(err, "out of memory for %zu trajectory samples", sh->n);
        return INS_ERR_NOMEM;
    }
    for (size_t k = 0; k < sh->n; ++k) {
        sh->yaw_cs[2 * k] = cos(tr->att_rad[3 * k + 2]);
        sh->yaw_cs[2 * k + 1] = sin(tr->att_rad[3 * k + 2]);
    }
    const mc_scene *navigator = cfg->navigator_scene != NULL ? cfg->navigator_scene : cfg->scene;
    sh->setup = (mc_aided_setup){navigator, tr, nav, NULL};
    if (sh->mode->needs & MC_AIDED_NEEDS_ODO) {
        ins_status st = mc_odo_truth_of(sh->mode->id, &cfg->scene->odo, tr, sh->n, &sh->odo_truth,
                                        err); /* the columns (mc_odo_truth.h) */
        if (st != INS_OK) {
            return st;
        }
        sh->setup.odo_truth = &sh->odo_truth;
    }
    return INS_OK;
}

static void worker_fini(const aided_shared *sh, aided_worker *w)
{
    mc_imu_gen_free(w->gen);
    if (w->state_made && sh->mode->fini != NULL) {
        sh->mode->fini(w->state);
    }
    free(w->gyro);
    free(w->fsp);
    free(w->pos);
    free(w->row);
    free(w->extra);
    free(w->meas_buf);
    mc_acc_free(w->acc);
    memset(w, 0, sizeof *w);
}

/* Not thread-safe (FFTW planner of the IMU generator): call from one thread. */
static ins_status worker_make(const aided_shared *sh, aided_worker *w, ins_err *err)
{
    const size_t n = sh->n;
    memset(w, 0, sizeof *w);
    ins_status st = mc_imu_gen_new(sh->cfg, sh->mode->imu_axes, &w->gen, err);
    if (st != INS_OK) {
        return st;
    }
    w->gyro = malloc(3 * n * sizeof(double));
    w->fsp = malloc(3 * n * sizeof(double));
    w->pos = malloc(3 * n * sizeof(double));
    w->row = malloc(sh->n_chan * n * sizeof(double));
    w->meas_buf = malloc(3 * n * sizeof(double));
    w->acc = mc_acc_new(n, sh->n_chan);
    if (sh->mode->n_extra > 0) {
        w->extra = malloc(sh->mode->n_extra * n * sizeof(double));
    }
    if ((sh->mode->n_extra > 0 && w->extra == NULL) || w->gyro == NULL || w->fsp == NULL ||
        w->pos == NULL || w->row == NULL || w->meas_buf == NULL || w->acc == NULL) {
        worker_fini(sh, w);
        ins_err_set(err, "out of memory for the workers of %zu samples", n);
        return INS_ERR_NOMEM;
    }
    w->meas.interval_mps[INS_ODO_REAR] = w->meas_buf;
    w->meas.interval_mps[INS_ODO_FRONT] = w->meas_buf + n;
    w->meas.steer_wheel_rad = w->meas_buf + 2 * n;
    if (sh->mode->init != NULL) {
        st = sh->mode->init(&sh->setup, &w->state, err);
        if (st != INS_OK) {
            worker_fini(sh, w);
            return st;
        }
    }
    w->state_made = 1;
    return INS_OK;
}

/* Iteration k's |along|, |cross|, |down| and radial error at the report steps into sh->pct
 * (as mc_run's). */
static void store_pct(const aided_shared *sh, long k, const double *row)
{
    for (size_t r = 0; r < sh->n_rep; ++r) {
        const double *e = row + sh->n_chan * mc_run_report_step(&sh->st, sh->n, r);
        double *p = sh->pct + ((size_t)k * sh->n_rep + r) * MC_PCT_N_CHAN;
        p[MC_PCT_ALONG] = fabs(e[MC_CHAN_ALONG]);
        p[MC_PCT_CROSS] = fabs(e[MC_CHAN_CROSS]);
        p[MC_PCT_DOWN] = fabs(e[MC_CHAN_DOWN]);
        p[MC_PCT_RADIAL] =
            sqrt(e[MC_CHAN_NORTH] * e[MC_CHAN_NORTH] + e[MC_CHAN_EAST] * e[MC_CHAN_EAST]);
    }
}

/* Iteration k's errors into w->row (n × n_chan; the extra channels filled by the mode). */
static ins_status run_iteration(const aided_shared *sh, aided_worker *w, long k, ins_err *err)
{
    const size_t n = sh->n, nc = sh->n_chan;
    ins_nav_state x0k;
    ins_status st = mc_imu_gen_make(w->gen, k, w->gyro, w->fsp, &x0k, err);
    if (st != INS_OK) {
        return st;
    }
    if (sh->mode->needs & MC_AIDED_NEEDS_ODO) {
        ins_odo_measure(&sh->cfg->scene->odo, &sh->odo_truth, sh->setup.nav->g_mps2, sh->cfg->seed,
                        (uint64_t)k, &w->meas);
    }
    const mc_aided_iter it = {k, &x0k, w->gyro, w->fsp, &w->meas};
    const size_t ne = sh->mode->n_extra;
    ins_err e;
    st = sh->mode->run(w->state, &sh->setup, &it, w->pos, w->extra, &e);
    if (st != INS_OK) {
        ins_err_set(err, "iteration %ld: %s: %s", k, sh->mode->name, e.msg);
        return st;
    }
    const double *tp = sh->cfg->tr->p_n_m;
    for (size_t i = 0; i < n; ++i) {
        const double dn = w->pos[3 * i] - tp[3 * i], de = w->pos[3 * i + 1] - tp[3 * i + 1];
        const double dd = w->pos[3 * i + 2] - tp[3 * i + 2];
        const double cy = sh->yaw_cs[2 * i], sy = sh->yaw_cs[2 * i + 1];
        double *r = w->row + nc * i;
        r[MC_CHAN_NORTH] = dn;
        r[MC_CHAN_EAST] = de;
        r[MC_CHAN_DOWN] = dd;
        r[MC_CHAN_ALONG] = dn * cy + de * sy;
        r[MC_CHAN_CROSS] = -dn * sy + de * cy;
        for (size_t j = 0; j < ne; ++j) {
            r[MC_N_CHAN + j] = w->extra[ne * i + j];
        }
    }
    if (sh->pct != NULL) {
        store_pct(sh, k, w->row);
    }
    return INS_OK;
}

/* The shared state of the threads: the next block to claim, the first failure. */
typedef struct aided_ctrl {
    pthread_mutex_t lock;
    long next_block, end_block;
    ins_status status;
    ins_err err;
} aided_ctrl;

typedef struct aided_job {
    const aided_shared *sh;
    aided_worker *w;
    aided_ctrl *c;
    long block; /* the block this worker ran in the round, -1: none */
} aided_job;

static ins_status run_block(const aided_shared *sh, aided_worker *w, long b, ins_err *err)
{
    mc_acc_reset(w->acc);
    const long k0 = b * MC_BLOCK_ITERATIONS;
    long k1 = k0 + MC_BLOCK_ITERATIONS;
    k1 = k1 < sh->cfg->iterations ? k1 : sh->cfg->iterations;
    for (long k = k0; k < k1; ++k) {
        ins_status st = run_iteration(sh, w, k, err);
        if (st != INS_OK) {
            return st;
        }
        mc_acc_add(w->acc, w->row);
    }
    return INS_OK;
}

static void *job_main(void *varg)
{
    aided_job *j = varg;
    pthread_mutex_lock(&j->c->lock);
    j->block =
        j->c->status == INS_OK && j->c->next_block < j->c->end_block ? j->c->next_block++ : -1;
    pthread_mutex_unlock(&j->c->lock);
    if (j->block < 0) {
        return NULL;
    }
    ins_err e;
    ins_status st = run_block(j->sh, j->w, j->block, &e);
    if (st != INS_OK) {
        pthread_mutex_lock(&j->c->lock);
        if (j->c->status == INS_OK) {
            j->c->status = st;
            j->c->err = e;
        }
        pthread_mutex_unlock(&j->c->lock);
    }
    return NULL;
}

/* The merge side of a run: the total, the stop, the checkpoints and the precision rule. */
typedef struct aided_merge {
    const aided_shared *sh;
    const mc_run_resume *rs; /* NULL: none of them */
    mc_acc *total;
    long merged_blocks, n_blocks; /* a precision stop cuts n_blocks to the blocks merged */
    double t_last_ckpt_s;
    int precision_met;
    ins_status status; /* a checkpoint's failure (INS_OK: none) */
    ins_err err;
    mc_progress prog;
} aided_merge;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int stop_requested(const mc_run_resume *rs)
{
    return rs != NULL && rs->should_stop != NULL && rs->should_stop(rs->stop_ctx);
}

/* The checkpoint of the merged whole blocks when forced or when the interval has passed (not
 * while a stop is pending: the run takes that one at its end), as mc_run's. */
static void merge_checkpoint(aided_merge *m, int force)
{
    const mc_run_resume *rs = m->rs;
    if (rs == NULL || rs->checkpoint == NULL || m->status != INS_OK) {
        return;
    }
    if (!force && (stop_requested(rs) || now_s() - m->t_last_ckpt_s < rs->checkpoint_interval_s)) {
        return;
    }
    ins_err e;
    const ins_status st = rs->checkpoint(rs->checkpoint_ctx, m->total, m->merged_blocks, &e);
    m->t_last_ckpt_s = now_s();
    if (st != INS_OK) {
        m->status = st;
        m->err = e;
    }
}

/* Least iterations before the precision rule is tested (mc_run's: the intervals need a few
 * hundred). */
#define AIDED_PRECISION_MIN_ITERATIONS (4 * MC_BLOCK_ITERATIONS)

/* 1 when every 95 % half-width of 1σ along, cross and down at the report steps (the χ²
 * interval, mc_sigma_ci) is at most st.precision·σ: mc_run's rule without a control variate. */
static int precision_reached(const aided_merge *m)
{
    static const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    const aided_shared *sh = m->sh;
    const long n = mc_acc_count(m->total);
    if (n < AIDED_PRECISION_MIN_ITERATIONS) {
        return 0;
    }
    for (size_t r = 0; r < sh->n_rep; ++r) {
        const size_t k = mc_run_report_step(&sh->st, sh->n, r);
        for (int j = 0; j < 3; ++j) {
            double lo, hi;
            const double sigma = mc_acc_sigma(m->total, k, (size_t)chans[j]);
            mc_sigma_ci(sigma, n, 0.95, &lo, &hi);
            if (!(0.5 * (hi - lo) <= sh->st.precision * sigma)) {
                return 0;
            }
        }
    }
    return 1;
}

/* Merge the next block (of n_iter iterations) into the total, as mc_run's merge: the
 * checkpoint of whole blocks before a partial last one, the precision rule, progress. */
static void merge_block(aided_merge *m, const mc_acc *block, long n_iter)
{
    const int partial = n_iter < MC_BLOCK_ITERATIONS;
    if (m->precision_met) {
        return;
    }
    if (partial) {
        merge_checkpoint(m, 1);
    }
    mc_acc_merge(m->total, block);
    m->merged_blocks++;
    if (!partial && m->sh->st.precision > 0.0 && m->merged_blocks < m->n_blocks &&
        precision_reached(m)) {
        m->precision_met = 1;
        m->n_blocks = m->merged_blocks;
    }
    if (!partial) {
        merge_checkpoint(m, m->merged_blocks == m->n_blocks);
    }
    mc_progress_print(m->sh->cfg, &m->prog, mc_acc_count(m->total),
                      m->merged_blocks == m->n_blocks);
}

/* Rounds of one block per worker from m->merged_blocks on, merged in block order after each
 * round; no round starts after a stop request, a failure or the precision stop. */
static ins_status run_rounds(const aided_shared *sh, aided_worker *w, int n_w, aided_merge *m,
                             ins_err *err)
{
    aided_ctrl c = {.next_block = m->merged_blocks, .end_block = m->n_blocks, .status = INS_OK};
    pthread_mutex_init(&c.lock, NULL);
    aided_job jobs[64];
    pthread_t tid[64];
    while (c.next_block < m->n_blocks && c.status == INS_OK && m->status == INS_OK &&
           !stop_requested(m->rs)) {
        const long first = c.next_block;
        int started[64] = {0};
        for (int t = 0; t < n_w; ++t) {
            jobs[t] = (aided_job){sh, &w[t], &c, -1};
            started[t] = t > 0 && pthread_create(&tid[t], NULL, job_main, &jobs[t]) == 0;
        }
        job_main(&jobs[0]);
        for (int t = 1; t < n_w; ++t) {
            if (started[t]) {
                pthread_join(tid[t], NULL);
            } else {
                job_main(&jobs[t]); /* no thread: run its block here */
            }
        }
        /* jobs took consecutive blocks in claim order; merge them by block index */
        for (long b = first; b < c.next_block && c.status == INS_OK; ++b) {
            for (int t = 0; t < n_w; ++t) {
                if (jobs[t].block == b) {
                    const long k0 = b * MC_BLOCK_ITERATIONS;
                    const long k1 = k0 + MC_BLOCK_ITERATIONS < sh->cfg->iterations
                                        ? k0 + MC_BLOCK_ITERATIONS
                                        : sh->cfg->iterations;
                    merge_block(m, w[t].acc, k1 - k0);
                }
            }
        }
    }
    pthread_mutex_destroy(&c.lock);
    if (c.status != INS_OK) {
        *err = c.err;
    }
    return c.status;
}

/* ---- MPI (mc_mpi.h): blocks spread over ranks, merged on rank 0 in block order ---- */

/* Context of the MPI block callbacks: one worker per rank. */
typedef struct aided_mpi_ctx {
    const aided_shared *sh;
    aided_worker *w;
    aided_merge *m;
} aided_mpi_ctx;

/* Block b's iterations into acc (empty on entry): the worker's block accumulator, copied. */
static ins_status mpi_compute_block(void *vctx, long b, mc_acc *acc, ins_err *err)
{
    const aided_mpi_ctx *x = vctx;
    const ins_status st = run_block(x->sh, x->w, b, err);
    if (st == INS_OK) {
        const double *mean, *m2;
        mc_acc_moments(x->w->acc, &mean, &m2);
        (void)mc_acc_restore(acc, mc_acc_count(x->w->acc), mean, m2);
    }
    return st;
}

static void mpi_merge_block(void *vctx, const mc_acc *block, long n_iter)
{
    aided_mpi_ctx *x = vctx;
    merge_block(x->m, block, n_iter);
}

/*
 * The blocks of the run over the MPI ranks on worker w (one per rank), as mc_run's: a stop
 * request is not honoured (the ranks could not agree on where to stop); the ranks compute to
 * the maximum, rank 0 merges up to a precision stop.
 */
static ins_status run_mpi(const aided_shared *sh, aided_worker *w, aided_merge *m, ins_err *err)
{
    aided_mpi_ctx x = {sh, w, m};
    const mc_mpi_blocks job = {.start_block = m->merged_blocks,
                               .n_blocks = m->n_blocks,
                               .n_steps = sh->n,
                               .n_chan = sh->n_chan,
                               .extra = sh->pct,
                               .extra_per_iteration = sh->n_rep * MC_PCT_N_CHAN,
                               .iterations = sh->cfg->iterations,
                               .block_iterations = MC_BLOCK_ITERATIONS,
                               .compute = mpi_compute_block,
                               .merge = mpi_merge_block,
                               .ctx = &x};
    const ins_status st = mc_mpi_run_blocks(&job, err);
    if (st == INS_OK && mc_mpi_rank() != 0) {
        m->merged_blocks = m->n_blocks; /* merged on rank 0; this rank writes nothing */
    }
    return st;
}

/* The statistics options of the run into sh (after shared_make): the report steps, the
 * percentile rows (*pct_owned: the driver's own array). */
static ins_status shared_stats(aided_shared *sh, const mc_run_stats *stats, int *pct_owned,
                               ins_err *err)
{
    *pct_owned = 0;
    if (stats == NULL) {
        sh->n_rep = 1;
        return INS_OK;
    }
    if (stats->cv) {
        ins_err_set(err,
                    "%s: navigation mode %s: the aided driver has no control variate (expected a "
                    "free_inertial scene for it)",
                    sh->cfg->scene->path, sh->mode->name);
        return INS_ERR_INPUT;
    }
    sh->st = *stats;
    sh->n_rep = mc_run_n_report(stats);
    if (!stats->percentiles) {
        return INS_OK;
    }
    sh->pct = stats->pct_buf;
    if (sh->pct == NULL) {
        sh->pct = calloc((size_t)sh->cfg->iterations * sh->n_rep * MC_PCT_N_CHAN, sizeof(double));
        if (sh->pct == NULL) {
            ins_err_set(err, "out of memory for the percentiles of %ld iterations",
                        sh->cfg->iterations);
            return INS_ERR_NOMEM;
        }
        *pct_owned = 1;
    }
    return INS_OK;
}

/* Check that rs's starting statistics fit the run: shape and whole blocks (as mc_run's). */
static ins_status check_resume(const aided_shared *sh, const mc_run_resume *rs, ins_err *err)
{
    if (rs == NULL || (rs->start_acc == NULL && rs->start_block == 0)) {
        return INS_OK;
    }
    size_t n_steps = 0, n_chan = 0;
    if (rs->start_acc != NULL) {
        mc_acc_shape(rs->start_acc, &n_steps, &n_chan);
    }
    const long want = rs->start_block * MC_BLOCK_ITERATIONS;
    if (rs->start_acc == NULL || rs->start_block < 0 || n_steps != sh->n || n_chan != sh->n_chan ||
        mc_acc_count(rs->start_acc) != want || want > sh->cfg->iterations) {
        ins_err_set(err,
                    "resume: statistics of %zu samples x %zu channels, %ld iterations do not "
                    "fit the %s run (expected %zu x %zu, %ld iterations = %ld blocks, at most "
                    "%ld)",
                    n_steps, n_chan, rs->start_acc ? mc_acc_count(rs->start_acc) : 0,
                    sh->mode->name, sh->n, sh->n_chan, want, rs->start_block, sh->cfg->iterations);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

ins_status mc_aided_run(const mc_run_cfg *cfg, const mc_aided_mode *mode, mc_result *res,
                        ins_err *err)
{
    return mc_aided_run_resumable(cfg, mode, NULL, res, err);
}

ins_status mc_aided_run_stats(const mc_run_cfg *cfg, const mc_aided_mode *mode,
                              const mc_run_stats *stats, mc_result *res, ins_err *err)
{
    const mc_run_resume rs = {.stats = stats};
    return mc_aided_run_resumable(cfg, mode, &rs, res, err);
}

/* The workers for the blocks left (at most 64, one with MPI, at most one per block left). */
static int workers_for(const mc_run_cfg *cfg, long blocks_left, int use_mpi)
{
    int n_w = cfg->threads < 1 || use_mpi ? 1 : (cfg->threads > 64 ? 64 : cfg->threads);
    return (long)n_w > blocks_left ? (int)blocks_left : n_w;
}

ins_status mc_aided_run_resumable(const mc_run_cfg *cfg, const mc_aided_mode *mode,
                                  const mc_run_resume *rs, mc_result *res, ins_err *err)
{
    const double t0 = now_s();
    aided_shared sh;
    int pct_owned = 0;
    ins_status st = mc_run_check(cfg, err);
    if (st == INS_OK) {
        st = shared_make(&sh, cfg, mode, err);
    } else {
        memset(&sh, 0, sizeof sh);
    }
    if (st == INS_OK) {
        st = shared_stats(&sh, rs != NULL ? rs->stats : NULL, &pct_owned, err);
    }
    if (st == INS_OK) {
        st = check_resume(&sh, rs, err);
    }
    const long blocks = (cfg->iterations + MC_BLOCK_ITERATIONS - 1) / MC_BLOCK_ITERATIONS;
    const long start = rs != NULL && rs->start_acc != NULL ? rs->start_block : 0;
    const int use_mpi = mc_mpi_size() > 1; /* mpirun -np N, N > 1: one worker per rank */
    const int n_w = workers_for(cfg, blocks - start, use_mpi);
    aided_worker w[64];
    int made = 0;
    for (; st == INS_OK && made < n_w; ++made) {
        st = worker_make(&sh, &w[made], err);
        if (st != INS_OK) {
            break;
        }
    }
    aided_merge m = {.sh = &sh,
                     .rs = rs,
                     .total = st == INS_OK ? mc_acc_new(sh.n, sh.n_chan) : NULL,
                     .merged_blocks = start,
                     .n_blocks = blocks,
                     .t_last_ckpt_s = -INFINITY, /* the first whole block checkpoints at once */
                     .status = INS_OK,
                     .prog = {t0, 0.0, start * MC_BLOCK_ITERATIONS, 0}};
    if (st == INS_OK && m.total == NULL) {
        ins_err_set(err, "out of memory for the statistics of %zu samples", sh.n);
        st = INS_ERR_NOMEM;
    }
    if (st == INS_OK && start > 0) {
        const double *mean, *m2;
        mc_acc_moments(rs->start_acc, &mean, &m2);
        (void)mc_acc_restore(m.total, mc_acc_count(rs->start_acc), mean, m2);
    }
    if (st == INS_OK && n_w > 0) {
        st = use_mpi ? run_mpi(&sh, w, &m, err) : run_rounds(&sh, w, n_w, &m, err);
    }
    if (st == INS_OK && (m.merged_blocks < m.n_blocks || n_w == 0) && mc_mpi_is_root()) {
        merge_checkpoint(&m, 1); /* interrupted, or nothing left to run */
    }
    if (st == INS_OK && m.status != INS_OK) {
        *err = m.err;
        st = m.status;
    }
    for (int t = 0; t < made; ++t) {
        worker_fini(&sh, &w[t]);
    }
    double *pct = sh.pct;
    const mc_run_stats run_stats = sh.st;
    shared_fini(&sh);
    if (st != INS_OK) {
        mc_acc_free(m.total);
        if (pct_owned) {
            free(pct);
        }
        return st;
    }
    memset(res, 0, sizeof *res);
    res->acc = m.total;
    res->stats = run_stats;
    res->pct = pct;
    res->pct_owned = pct_owned;
    res->iterations = mc_acc_count(m.total);
    res->threads = n_w;
    res->wall_s = now_s() - t0;
    res->interrupted = m.merged_blocks < m.n_blocks;
    res->precision_met = m.precision_met;
    return INS_OK;
}

ins_status mc_aided_iterations_errors(const mc_run_cfg *cfg, const mc_aided_mode *mode, long k0,
                                      long count, mc_errors_fn on_errors, void *ctx, ins_err *err)
{
    aided_shared sh;
    aided_worker w;
    ins_status st = shared_make(&sh, cfg, mode, err);
    double *err_m = st == INS_OK ? malloc(sh.n * MC_N_CHAN * sizeof(double)) : NULL;
    if (st == INS_OK && err_m == NULL) {
        ins_err_set(err, "out of memory for the errors of %zu samples", sh.n);
        st = INS_ERR_NOMEM;
    }
    int made = 0;
    if (st == INS_OK) {
        st = worker_make(&sh, &w, err);
        made = st == INS_OK;
    }
    for (long k = k0; k < k0 + count && st == INS_OK; ++k) {
        st = run_iteration(&sh, &w, k, err);
        for (size_t i = 0; i < sh.n && st == INS_OK; ++i) {
            memcpy(err_m + MC_N_CHAN * i, w.row + sh.n_chan * i, MC_N_CHAN * sizeof(double));
        }
        if (st == INS_OK) {
            on_errors(ctx, k, err_m);
        }
    }
    if (made) {
        worker_fini(&sh, &w);
    }
    free(err_m);
    shared_fini(&sh);
    return st;
}

/* Context of mc_aided_iteration_errors: where the one iteration's errors go. */
typedef struct copy_ctx {
    double *out;
    size_t n_values;
} copy_ctx;

static void copy_errors(void *vctx, long k, const double *err_m)
{
    const copy_ctx *c = vctx;
    (void)k;
    memcpy(c->out, err_m, c->n_values * sizeof(double));
}

ins_status mc_aided_iteration_errors(const mc_run_cfg *cfg, const mc_aided_mode *mode, long k,
                                     double *err_out, ins_err *err)
{
    copy_ctx c = {err_out, cfg->tr->n * MC_N_CHAN};
    return mc_aided_iterations_errors(cfg, mode, k, 1, copy_errors, &c, err);
}
