/* mc_run.c - the Monte-Carlo iteration driver (see mc_run.h). */
#include "mc_run.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ins_noise.h"
#include "ins_rng.h"
#include "ins_strapdown.h"
#include "ins_units.h"

const char *const mc_chan_names[MC_N_CHAN] = {"north", "east", "down", "along", "cross"};

/* ---- noise terms: one row per (sensor, axis, source) the scene has ---- */

typedef ins_status (*mc_noise_add_fn)(ins_noise_gen *gen, ins_rng *rng, double level, double *out);

static ins_status add_white(ins_noise_gen *gen, ins_rng *rng, double q, double *out)
{
    ins_noise_add_white(gen, rng, q, out);
    return INS_OK;
}

static ins_status add_pink(ins_noise_gen *gen, ins_rng *rng, double b, double *out)
{
    return ins_noise_add_pink(gen, rng, b, out);
}

/* A noise source kind: how its level is given and how it is drawn. */
typedef struct mc_source_kind {
    ins_source source;
    mc_noise_add_fn add;
} mc_source_kind;

static const mc_source_kind source_white = {INS_SOURCE_WHITE, add_white};
static const mc_source_kind source_pink = {INS_SOURCE_BIS, add_pink};

/* One active noise term. level: white density (unit/√Hz) or 1/f coefficient B. */
typedef struct mc_term {
    ins_sensor sensor;
    unsigned axis;
    const mc_source_kind *kind;
    double level;
} mc_term;

#define MC_MAX_TERMS 12

/* Read-only data shared by all workers. */
typedef struct mc_shared {
    const mc_run_cfg *cfg;
    size_t n;                /* samples */
    double *fsp_true;        /* [3n] true specific force used by the mechanism */
    ins_nav_state x0;        /* true initial state */
    ins_noise_cfg noise_cfg; /* record geometry */
    ins_strapdown_cfg sd_cfg;
    mc_term terms[MC_MAX_TERMS];
    size_t n_terms;
    int need_pink;
} mc_shared;

/* Per-thread scratch; no allocation happens inside the iteration loop. */
typedef struct mc_worker {
    ins_noise_gen *gen;
    double *gyro; /* [3n] noisy ω_b */
    double *fsp;  /* [3n] noisy f_b */
    double *tmp;  /* [n] one axis's noise */
    double *err;  /* [n·MC_N_CHAN] this iteration's errors */
    mc_acc *acc;  /* this block's statistics */
} mc_worker;

void mc_imu_spec_from_scene(const mc_scene *scene, ins_imu_spec *spec)
{
    for (int a = 0; a < 3; ++a) {
        spec->gyro_arw_rad_rts[a] = scene->gyro_arw_rad_rts[a];
        spec->gyro_bis_radps[a] = scene->gyro_bis_radps[a];
        spec->accel_vrw_mps_rts[a] = scene->accel_vrw_mps_rts[a];
        spec->accel_bis_mps2[a] = scene->accel_bis_mps2[a];
    }
}

/* Append the term when its level is non-zero (absent terms cost nothing). */
static void add_term(mc_shared *sh, ins_sensor sensor, unsigned axis, const mc_source_kind *kind,
                     double level)
{
    if (level > 0.0) {
        sh->terms[sh->n_terms++] = (mc_term){sensor, axis, kind, level};
    }
}

static void build_terms(mc_shared *sh, const mc_scene *sc)
{
    sh->n_terms = 0;
    for (unsigned a = 0; a < 3; ++a) {
        add_term(sh, INS_SENSOR_GYRO, a, &source_white, sc->gyro_arw_rad_rts[a]);
        add_term(sh, INS_SENSOR_GYRO, a, &source_pink, sc->gyro_bis_radps[a] / INS_BIS_FLOOR_PER_B);
        add_term(sh, INS_SENSOR_ACCEL, a, &source_white, sc->accel_vrw_mps_rts[a]);
        add_term(sh, INS_SENSOR_ACCEL, a, &source_pink,
                 sc->accel_bis_mps2[a] / INS_BIS_FLOOR_PER_B);
    }
    sh->need_pink = 0;
    for (size_t i = 0; i < sh->n_terms; ++i) {
        sh->need_pink |= sh->terms[i].kind == &source_pink;
    }
}

ins_status mc_run_check(const mc_run_cfg *cfg, ins_err *err)
{
    const traj *tr = cfg->tr;
    const mc_scene *sc = cfg->scene;
    ins_noise_cfg ncfg;
    ins_err e;
    if (cfg->iterations < 1) {
        ins_err_set(err, "iterations must be at least 1 (got %ld)", cfg->iterations);
        return INS_ERR_INPUT;
    }
    if (cfg->threads < 1) {
        ins_err_set(err, "threads must be at least 1 (got %d)", cfg->threads);
        return INS_ERR_INPUT;
    }
    if (ins_noise_cfg_init(&ncfg, 1.0 / tr->dt_s, sc->record_s, sc->pre_period_s, tr->n, &e) !=
        INS_OK) {
        ins_err_set(err, "%s: noise: %s (trajectory %s: %zu samples at %.6g Hz)", sc->path, e.msg,
                    sc->trajectory_path, tr->n, 1.0 / tr->dt_s);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

static void shared_free(mc_shared *sh)
{
    free(sh->fsp_true);
    sh->fsp_true = NULL;
}

static ins_status shared_init(mc_shared *sh, const mc_run_cfg *cfg, ins_err *err)
{
    const traj *tr = cfg->tr;
    memset(sh, 0, sizeof *sh);
    sh->cfg = cfg;
    sh->n = tr->n;
    ins_status st = mc_run_check(cfg, err);
    if (st != INS_OK) {
        return st;
    }
    (void)ins_noise_cfg_init(&sh->noise_cfg, 1.0 / tr->dt_s, cfg->scene->record_s,
                             cfg->scene->pre_period_s, tr->n, NULL);
    const double g = cfg->scene->gravity_on ? tr->gravity_mps2 : 0.0;
    ins_strapdown_cfg_init(&sh->sd_cfg, tr->dt_s, g);
    sh->sd_cfg.t0_s = tr->t_s[0];
    sh->fsp_true = malloc(3 * tr->n * sizeof(double));
    if (sh->fsp_true == NULL) {
        ins_err_set(err, "out of memory for %zu trajectory samples", tr->n);
        return INS_ERR_NOMEM;
    }
    for (size_t k = 0; k < tr->n; ++k) {
        for (int i = 0; i < 3; ++i) {
            const double grav = cfg->scene->gravity_on ? tr->grav_mps2[3 * k + i] : 0.0;
            sh->fsp_true[3 * k + i] = tr->acc_mps2[3 * k + i] - grav;
        }
    }
    memcpy(sh->x0.p_n_m, tr->p_n_m, sizeof sh->x0.p_n_m);
    memcpy(sh->x0.v_n_mps, tr->v_n_mps, sizeof sh->x0.v_n_mps);
    memcpy(sh->x0.att_rad, tr->att_rad, sizeof sh->x0.att_rad);
    build_terms(sh, cfg->scene);
    return INS_OK;
}

static void worker_free(mc_worker *w)
{
    ins_noise_gen_free(w->gen);
    free(w->gyro);
    free(w->fsp);
    free(w->tmp);
    free(w->err);
    mc_acc_free(w->acc);
    memset(w, 0, sizeof *w);
}

/* Allocate a worker's scratch. Not thread-safe (FFTW planner): call from one thread. */
static ins_status worker_init(mc_worker *w, const mc_shared *sh, ins_err *err)
{
    const size_t n = sh->n;
    memset(w, 0, sizeof *w);
    w->gen = ins_noise_gen_new(&sh->noise_cfg, sh->need_pink, err);
    w->gyro = malloc(3 * n * sizeof(double));
    w->fsp = malloc(3 * n * sizeof(double));
    w->tmp = malloc(n * sizeof(double));
    w->err = malloc(MC_N_CHAN * n * sizeof(double));
    w->acc = mc_acc_new(n, MC_N_CHAN);
    if (w->gen == NULL || w->gyro == NULL || w->fsp == NULL || w->tmp == NULL || w->err == NULL ||
        w->acc == NULL) {
        if (w->gen != NULL) {
            ins_err_set(err, "out of memory for the workers of %zu samples", n);
        }
        worker_free(w);
        return INS_ERR_NOMEM;
    }
    return INS_OK;
}

/* Context of the per-step error callback. */
typedef struct step_ctx {
    const traj *tr;
    double *err;
} step_ctx;

static void record_error(void *vctx, size_t k, const ins_nav_state *x)
{
    const step_ctx *c = vctx;
    const double *p = c->tr->p_n_m + 3 * k;
    const double dn = x->p_n_m[0] - p[0], de = x->p_n_m[1] - p[1], dd = x->p_n_m[2] - p[2];
    const double yaw = c->tr->att_rad[3 * k + 2];
    const double cy = cos(yaw), sy = sin(yaw);
    double *e = c->err + MC_N_CHAN * k;
    e[MC_CHAN_NORTH] = dn;
    e[MC_CHAN_EAST] = de;
    e[MC_CHAN_DOWN] = dd;
    e[MC_CHAN_ALONG] = dn * cy + de * sy;
    e[MC_CHAN_CROSS] = -dn * sy + de * cy;
}

/* Draw term t of iteration k into the noisy IMU arrays. */
static ins_status apply_term(const mc_shared *sh, mc_worker *w, const mc_term *t, long k)
{
    ins_rng rng;
    ins_rng_init(&rng, sh->cfg->seed, (uint64_t)k,
                 ins_rng_stream_id(t->sensor, t->axis, t->kind->source));
    memset(w->tmp, 0, sh->n * sizeof(double));
    ins_status st = t->kind->add(w->gen, &rng, t->level, w->tmp);
    if (st != INS_OK) {
        return st;
    }
    double *dst = (t->sensor == INS_SENSOR_GYRO ? w->gyro : w->fsp) + t->axis;
    for (size_t i = 0; i < sh->n; ++i) {
        dst[3 * i] += w->tmp[i];
    }
    return INS_OK;
}

/* One iteration: noise, strapdown, errors into w->err. */
static ins_status run_iteration(const mc_shared *sh, mc_worker *w, long k, ins_err *err)
{
    const size_t n = sh->n;
    memcpy(w->gyro, sh->cfg->tr->gyro_radps, 3 * n * sizeof(double));
    memcpy(w->fsp, sh->fsp_true, 3 * n * sizeof(double));
    for (size_t i = 0; i < sh->n_terms; ++i) {
        ins_status st = apply_term(sh, w, &sh->terms[i], k);
        if (st != INS_OK) {
            ins_err_set(err, "iteration %ld: noise generation failed", k);
            return st;
        }
    }
    step_ctx ctx = {sh->cfg->tr, w->err};
    ins_err e;
    ins_status st = ins_strapdown_euler_run(&sh->sd_cfg, &sh->x0, n, w->gyro, w->fsp, NULL, NULL,
                                            record_error, &ctx, &e);
    if (st != INS_OK) {
        ins_err_set(err, "iteration %ld: %s", k, e.msg);
    }
    return st;
}

/* ---- threads ---- */

typedef struct mc_ctrl {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    long next_block, merged_blocks, n_blocks;
    int failed;
    ins_status fail_status;
    ins_err fail_err;
    mc_acc *total;
    double t_start_s, t_last_print_s;
} mc_ctrl;

typedef struct mc_thread_arg {
    const mc_shared *sh;
    mc_worker *w;
    mc_ctrl *ctrl;
} mc_thread_arg;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Under the lock: print progress at most 5 times a second, and at the end. */
static void progress_locked(const mc_shared *sh, mc_ctrl *c)
{
    if (!sh->cfg->progress) {
        return;
    }
    const double t = now_s();
    const int done = c->merged_blocks == c->n_blocks;
    if (!done && t - c->t_last_print_s < 0.2) {
        return;
    }
    c->t_last_print_s = t;
    const long it = mc_acc_count(c->total);
    fprintf(stderr, "\r  %ld/%ld iterations (%3.0f %%), %.1f s%s", it, sh->cfg->iterations,
            100.0 * (double)it / (double)sh->cfg->iterations, t - c->t_start_s, done ? "\n" : "");
    fflush(stderr);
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

static void *worker_main(void *varg)
{
    mc_thread_arg *a = varg;
    const mc_shared *sh = a->sh;
    mc_ctrl *c = a->ctrl;
    ins_err e;
    for (;;) {
        pthread_mutex_lock(&c->mu);
        const long b = c->failed ? c->n_blocks : c->next_block++;
        pthread_mutex_unlock(&c->mu);
        if (b >= c->n_blocks) {
            break;
        }
        mc_acc_reset(a->w->acc);
        const long k0 = b * MC_BLOCK_ITERATIONS;
        long k1 = k0 + MC_BLOCK_ITERATIONS;
        if (k1 > sh->cfg->iterations) {
            k1 = sh->cfg->iterations;
        }
        ins_status st = INS_OK;
        for (long k = k0; k < k1 && st == INS_OK; ++k) {
            st = run_iteration(sh, a->w, k, &e);
            if (st == INS_OK) {
                mc_acc_add(a->w->acc, a->w->err);
            }
        }
        pthread_mutex_lock(&c->mu);
        if (st != INS_OK) {
            fail_locked(c, st, &e);
        }
        while (!c->failed && c->merged_blocks != b) {
            pthread_cond_wait(&c->cv, &c->mu);
        }
        if (!c->failed) {
            mc_acc_merge(c->total, a->w->acc);
            c->merged_blocks++;
            progress_locked(sh, c);
            pthread_cond_broadcast(&c->cv);
        }
        const int stop = c->failed;
        pthread_mutex_unlock(&c->mu);
        if (stop) {
            break;
        }
    }
    return NULL;
}

static ins_status run_threads(const mc_shared *sh, mc_worker *w, int n_threads, mc_ctrl *c,
                              ins_err *err)
{
    pthread_t tid[n_threads];
    mc_thread_arg args[n_threads];
    int started = 0;
    for (int i = 0; i < n_threads; ++i) {
        args[i] = (mc_thread_arg){sh, &w[i], c};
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

ins_status mc_run(const mc_run_cfg *cfg, mc_result *res, ins_err *err)
{
    mc_shared sh;
    ins_status st = shared_init(&sh, cfg, err);
    if (st != INS_OK) {
        shared_free(&sh);
        return st;
    }
    const long n_blocks = (cfg->iterations + MC_BLOCK_ITERATIONS - 1) / MC_BLOCK_ITERATIONS;
    int n_threads = cfg->threads;
    if (n_threads > n_blocks) {
        n_threads = (int)n_blocks;
    }
    mc_worker *w = calloc((size_t)n_threads, sizeof *w);
    mc_ctrl c = {.n_blocks = n_blocks, .total = mc_acc_new(sh.n, MC_N_CHAN)};
    int n_ready = 0;
    st = (w == NULL || c.total == NULL) ? INS_ERR_NOMEM : INS_OK;
    if (st != INS_OK) {
        ins_err_set(err, "out of memory for %d workers", n_threads);
    }
    for (; st == INS_OK && n_ready < n_threads; ++n_ready) {
        st = worker_init(&w[n_ready], &sh, err);
    }
    if (st == INS_OK) {
        pthread_mutex_init(&c.mu, NULL);
        pthread_cond_init(&c.cv, NULL);
        c.t_start_s = now_s();
        st = run_threads(&sh, w, n_threads, &c, err);
        pthread_mutex_destroy(&c.mu);
        pthread_cond_destroy(&c.cv);
    }
    for (int i = 0; i < n_ready; ++i) {
        worker_free(&w[i]);
    }
    free(w);
    shared_free(&sh);
    if (st != INS_OK) {
        mc_acc_free(c.total);
        return st;
    }
    res->acc = c.total;
    res->iterations = mc_acc_count(c.total);
    res->threads = n_threads;
    res->wall_s = now_s() - c.t_start_s;
    return INS_OK;
}

void mc_result_free(mc_result *res)
{
    if (res == NULL) {
        return;
    }
    mc_acc_free(res->acc);
    res->acc = NULL;
}

ins_status mc_iteration_errors(const mc_run_cfg *cfg, long k, double *err_out, ins_err *err)
{
    mc_shared sh;
    mc_worker w;
    ins_status st = shared_init(&sh, cfg, err);
    if (st == INS_OK) {
        st = worker_init(&w, &sh, err);
        if (st == INS_OK) {
            st = run_iteration(&sh, &w, k, err);
            if (st == INS_OK) {
                memcpy(err_out, w.err, MC_N_CHAN * sh.n * sizeof(double));
            }
            worker_free(&w);
        }
    }
    shared_free(&sh);
    return st;
}
