/* mc_aided.c - the Monte-Carlo driver of the aided navigation modes (see mc_aided.h). */
#include "mc_aided.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ins_dr.h"
#include "mc_aided_ekf.h"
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
    double *yaw_cs; /* [2n] cos ψ, sin ψ of the true yaw */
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
    sh->setup = (mc_aided_setup){cfg->scene, tr, nav, NULL};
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

/* Rounds of one block per worker, merged in block order after each round. */
static ins_status run_rounds(const aided_shared *sh, aided_worker *w, int n_w, mc_acc *total,
                             ins_err *err)
{
    const long blocks = (sh->cfg->iterations + MC_BLOCK_ITERATIONS - 1) / MC_BLOCK_ITERATIONS;
    aided_ctrl c = {.next_block = 0, .end_block = blocks, .status = INS_OK};
    pthread_mutex_init(&c.lock, NULL);
    aided_job jobs[64];
    pthread_t tid[64];
    while (c.next_block < blocks && c.status == INS_OK) {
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
        for (long b = 0; b < blocks && c.status == INS_OK; ++b) {
            for (int t = 0; t < n_w; ++t) {
                if (jobs[t].block == b) {
                    mc_acc_merge(total, w[t].acc);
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

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

ins_status mc_aided_run(const mc_run_cfg *cfg, const mc_aided_mode *mode, mc_result *res,
                        ins_err *err)
{
    const double t0 = now_s();
    aided_shared sh;
    ins_status st = mc_run_check(cfg, err);
    if (st == INS_OK) {
        st = shared_make(&sh, cfg, mode, err);
    } else {
        memset(&sh, 0, sizeof sh);
    }
    const long blocks = (cfg->iterations + MC_BLOCK_ITERATIONS - 1) / MC_BLOCK_ITERATIONS;
    int n_w = cfg->threads < 1 ? 1 : (cfg->threads > 64 ? 64 : cfg->threads);
    n_w = (long)n_w > blocks ? (int)blocks : n_w;
    aided_worker w[64];
    int made = 0;
    for (; st == INS_OK && made < n_w; ++made) {
        st = worker_make(&sh, &w[made], err);
        if (st != INS_OK) {
            break;
        }
    }
    mc_acc *total = st == INS_OK ? mc_acc_new(sh.n, sh.n_chan) : NULL;
    if (st == INS_OK && total == NULL) {
        ins_err_set(err, "out of memory for the statistics of %zu samples", sh.n);
        st = INS_ERR_NOMEM;
    }
    if (st == INS_OK) {
        st = run_rounds(&sh, w, n_w, total, err);
    }
    for (int t = 0; t < made; ++t) {
        worker_fini(&sh, &w[t]);
    }
    shared_fini(&sh);
    if (st != INS_OK) {
        mc_acc_free(total);
        return st;
    }
    memset(res, 0, sizeof *res);
    res->acc = total;
    res->iterations = mc_acc_count(total);
    res->threads = n_w;
    res->wall_s = now_s() - t0;
    return INS_OK;
}

ins_status mc_aided_iteration_errors(const mc_run_cfg *cfg, const mc_aided_mode *mode, long k,
                                     double *err_out, ins_err *err)
{
    aided_shared sh;
    aided_worker w;
    ins_status st = shared_make(&sh, cfg, mode, err);
    if (st == INS_OK) {
        st = worker_make(&sh, &w, err);
        if (st == INS_OK) {
            st = run_iteration(&sh, &w, k, err);
            for (size_t i = 0; i < sh.n && st == INS_OK; ++i) {
                memcpy(err_out + MC_N_CHAN * i, w.row + sh.n_chan * i, MC_N_CHAN * sizeof(double));
            }
            worker_fini(&sh, &w);
        }
    }
    shared_fini(&sh);
    return st;
}
