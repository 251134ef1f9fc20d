/* mc_run.c - the Monte-Carlo iteration driver (see mc_run.h). */
#include "mc_run.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ins_initial.h"
#include "ins_linear.h"
#include "ins_noise.h"
#include "ins_noise_kinds.h"
#include "ins_noise_terms.h"
#include "ins_pink_filter.h"
#include "ins_rng.h"
#include "ins_strapdown.h"
#include "ins_strapdown_batch.h"
#include "ins_strapdown_quat.h"
#include "ins_units.h"
#include "mc_aided.h"
#include "mc_mpi.h"

const char *const mc_chan_names[MC_N_CHAN] = {"north", "east", "down", "along", "cross"};

/* ---- noise terms: one per (sensor, axis, kind of ins_noise_kinds.h) the scene has ---- */

/* One active noise term. level: the generator level (ins_noise_kind_level). */
typedef struct mc_term {
    ins_sensor sensor;
    unsigned axis;
    const ins_noise_kind *kind;
    double level;
    ins_axis_signal signal; /* the axis's true ω_b or f_b and its at-rest value */
} mc_term;

#define MC_MAX_TERMS (INS_N_SENSORS * INS_N_KINDS * 3) /* every sensor x kind x axis */

/* Read-only data shared by all workers. */
typedef struct mc_shared {
    const mc_run_cfg *cfg;
    size_t n;                  /* samples */
    const traj_nav_input *nav; /* true f_b, g, x0: cfg->nav, or own_nav */
    traj_nav_input own_nav;    /* made from tr when cfg->nav is NULL */
    double *yaw_cs_true;       /* [2n] cos ψ, sin ψ of the true yaw per sample (record_error) */
    ins_noise_cfg noise_cfg;   /* record geometry */
    ins_strapdown_cfg sd_cfg;
    const ins_mechanism_type *mech; /* the scene's mechanism (mc_mechanism_of) */
    mc_term terms[MC_MAX_TERMS];
    size_t n_terms;
    int need_pink;        /* an FFT 1/f term is active */
    int need_pink_filter; /* a filter-bank 1/f term is active */
    unsigned copies;      /* redundant sensors averaged (scene redundancy, >= 1) */
    int batch;            /* 1: plain Euler mechanism, run INS_SD_LANES iterations at once */
    int init_on;          /* 1: the scene has initial state errors (scene initial:) */
    double init_f[81];    /* then δx0 = init_f·z (ins_init_factor at the true initial heading) */
    int output_stage;     /* 1: a range or a resolution is set (apply_output_stage) */
    double range[INS_N_SENSORS][3];     /* ±range per sensor axis (SI), 0: unlimited */
    double lsb[INS_N_SENSORS][3];       /* resolution per sensor axis (SI), 0: none */
    int vibration;                      /* 1: the scene's vibration is on (make_vibration) */
    const double *truth[INS_N_SENSORS]; /* true ω_b, f_b [3n] (what the signals point into) */
    mc_run_stats st;                    /* the run's statistics options (zero: plain) */
    size_t n_chan;                      /* accumulator channels (mc_run_n_chan) */
    ins_linear *lin;                    /* st.cv: the tangent-linear model (else NULL) */
    double *nominal; /* st.cv: [n·MC_N_CHAN] the errors of the noise-free run (mc_result) */
    unsigned char cv_term[MC_MAX_TERMS]; /* st.cv: 1 when the prediction covers term i */
    size_t n_rep;                        /* report times (mc_run_n_report) */
    double *pct; /* st.percentiles: [k·n_rep + r]·MC_PCT_N_CHAN + c (mc_result.pct), or NULL */
} mc_shared;

/* Per-thread scratch; no allocation happens inside the iteration loop. */
typedef struct mc_worker {
    ins_noise_ctx nb;           /* noise generators (the bank only for scene pink: filter) */
    double *gyro;               /* [3n] noisy ω_b */
    double *fsp;                /* [3n] noisy f_b */
    double *tmp;                /* [n] one axis's noise */
    double *err;                /* [n·MC_N_CHAN] this iteration's errors */
    mc_acc *acc;                /* this block's statistics */
    long handovers;             /* iterations whose Euler mechanism handed over */
    double handover_first_t_s;  /* earliest hand-over time among them (s) */
    mc_clip_count clipped;      /* clipped samples of the iterations accumulated */
    mc_clip_count iter_clipped; /* those of the last iteration made (make_imu_into) */

    /* sh->batch only (else NULL): per lane of ins_strapdown_euler_batch_run */
    double *lane_gyro[INS_SD_LANES];          /* [3n] noisy ω_b */
    double *lane_fsp[INS_SD_LANES];           /* [3n] noisy f_b */
    double *lane_pos[INS_SD_LANES];           /* [3n] position N, E, D (m) per sample */
    mc_clip_count lane_clipped[INS_SD_LANES]; /* clipped samples per lane */
    double *tv[INS_N_SENSORS]; /* sh->vibration only: truth + this iteration's vibration [3n] */
    /* sh->lin only (else NULL): the covered noise per input column, the accumulated row */
    double *du;                    /* [6n] δu of ins_linear.h */
    double *lane_du[INS_SD_LANES]; /* [6n] per lane (sh->batch) */
    double dx0[INS_SD_LANES][9];   /* the initial error δx0 per lane (lane 0: scalar) */
    double *row;                   /* [n·MC_CV_N_CHAN] e, d, r, d·r */
} mc_worker;

/* The mechanisms a scene selects: [mechanism][euler_handover]. */
static const ins_mechanism_type *const mc_mechanisms[2][2] = {
    [MC_MECH_EULER] = {&ins_mech_euler, &ins_mech_euler_handover},
    [MC_MECH_QUATERNION] = {&ins_mech_quaternion, &ins_mech_quaternion},
};

const ins_mechanism_type *mc_mechanism_of(const mc_scene *scene)
{
    return mc_mechanisms[scene->mechanism == MC_MECH_QUATERNION][scene->euler_handover != 0];
}

/* Append the term when its level is non-zero (absent terms cost nothing). */
static void add_term(mc_shared *sh, ins_sensor sensor, unsigned axis, const ins_noise_kind *kind,
                     double level, const ins_axis_signal *signal)
{
    if (level != 0.0 && kind->gen != NULL) { /* output-stage rows are not terms */
        sh->terms[sh->n_terms++] = (mc_term){sensor, axis, kind, level, *signal};
    }
}

/*
 * The scene's terms from the rows of ins_noise_kinds.h: the seed's kinds
 * first (white, 1/f), then the wider library, each group axis-major, gyro
 * before accel, in table order, so the noise sums keep their order.
 */
static void build_terms(mc_shared *sh, const mc_scene *sc)
{
    const traj *tr = sh->cfg->tr;
    const double t_end_s = tr->t_s[tr->n - 1] - tr->t_s[0];
    const double grav_n_mps2[3] = {0.0, 0.0, sh->nav->g_mps2};
    double rest[INS_N_SENSORS][3]; /* what the pre-period sees: at rest in the initial attitude */
    ins_imu_rest(sh->nav->x0.att_rad, grav_n_mps2, rest[INS_SENSOR_GYRO], rest[INS_SENSOR_ACCEL]);
    const double *truth[INS_N_SENSORS] = {tr->gyro_radps, sh->nav->f_b_mps2};
    sh->n_terms = 0;
    for (int group = 1; group >= 0; --group) {
        for (unsigned a = 0; a < 3; ++a) {
            for (int s = 0; s < INS_N_SENSORS; ++s) {
                for (int k = 0; k < INS_N_KINDS; ++k) {
                    const ins_noise_kind *kind = &ins_noise_kinds[k];
                    if (kind->seed_group != group) {
                        continue;
                    }
                    ins_axis_signal sig =
                        ins_noise_kind_signal(kind, (ins_sensor)s, a, truth, rest);
                    sig.full_scale = sc->imu.value[s][INS_KIND_RANGE][a];
                    add_term(sh, (ins_sensor)s, a, kind,
                             ins_noise_kind_level(kind, sc->imu.value[s][k][a],
                                                  sc->imu.delta_temp_k, t_end_s),
                             &sig);
                }
            }
        }
    }
    sh->copies = sc->imu.redundancy >= 1 ? (unsigned)sc->imu.redundancy : 1u;
    sh->truth[INS_SENSOR_GYRO] = truth[INS_SENSOR_GYRO];
    sh->truth[INS_SENSOR_ACCEL] = truth[INS_SENSOR_ACCEL];
    sh->vibration = sc->vibration.band_hz[1] > 0.0 || sc->vibration.n_sines > 0;
    sh->output_stage = 0;
    for (int s = 0; s < INS_N_SENSORS; ++s) {
        for (int a = 0; a < 3; ++a) {
            sh->range[s][a] = sc->imu.value[s][INS_KIND_RANGE][a];
            sh->lsb[s][a] = sc->imu.value[s][INS_KIND_RESOLUTION][a];
            sh->output_stage |= sh->range[s][a] > 0.0 || sh->lsb[s][a] > 0.0;
        }
    }
    sh->need_pink = 0;
    sh->need_pink_filter = 0;
    for (size_t i = 0; i < sh->n_terms; ++i) {
        sh->cv_term[i] = sh->terms[i].kind->cov != NULL; /* what mc_predict_run covers */
        sh->need_pink |= sh->terms[i].kind->uses_pink && sc->pink != MC_PINK_FILTER;
        sh->need_pink_filter |= sh->terms[i].kind->uses_pink && sc->pink == MC_PINK_FILTER;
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
    if (cfg->nav != NULL && cfg->nav->tr != tr) {
        ins_err_set(err, "%s: the prepared navigation input is not of the run's trajectory %s",
                    sc->path, sc->trajectory_path);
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

/*
 * A range (imu range_dps / range_g) must exceed the signal at rest the
 * sensor sees in the trajectory's initial attitude (ins_imu_rest): else
 * even the pre-period would be clipped.
 */
static ins_status check_ranges(const mc_shared *sh, const mc_scene *sc, ins_err *err)
{
    static const char axes[3] = {'x', 'y', 'z'};
    const double grav_n_mps2[3] = {0.0, 0.0, sh->nav->g_mps2};
    double rest[INS_N_SENSORS][3];
    ins_imu_rest(sh->nav->x0.att_rad, grav_n_mps2, rest[INS_SENSOR_GYRO], rest[INS_SENSOR_ACCEL]);
    for (int s = 0; s < INS_N_SENSORS; ++s) {
        const ins_kind_sensor *ks = &ins_noise_kinds[INS_KIND_RANGE].sensor[s];
        const ins_unit *u = ins_kind_sensor_unit(ks, 0); /* the canonical unit */
        char key[64];
        ins_kind_sensor_key(ks, 0, key, sizeof key);
        for (int a = 0; a < 3; ++a) {
            const double r = sc->imu.value[s][INS_KIND_RANGE][a];
            if (r > 0.0 && !(r > fabs(rest[s][a]))) {
                ins_err_set(err,
                            "%s: imu.%s.%s: %.6g %s on %c is not above the signal at rest, "
                            "%.6g %s in the initial attitude of trajectory %s (expected a range "
                            "above it)",
                            sc->path, ins_sensor_name((ins_sensor)s), key, r / u->si_per_unit,
                            u->text, axes[a], fabs(rest[s][a]) / u->si_per_unit, u->text,
                            sc->trajectory_path);
                return INS_ERR_INPUT;
            }
        }
    }
    return INS_OK;
}

/* The vibration's frequencies must lie below the Nyquist frequency of the trajectory. */
static ins_status check_vibration(const mc_scene *sc, const traj *tr, ins_err *err)
{
    const mc_vibration *v = &sc->vibration;
    const double nyq = 0.5 / tr->dt_s;
    double f_max = v->band_hz[1];
    for (int j = 0; j < v->n_sines; ++j) {
        f_max = fmax(f_max, v->sine_hz[j]);
    }
    if (f_max >= nyq) {
        ins_err_set(err,
                    "%s: vibration: %.6g Hz is not below the Nyquist frequency %.6g Hz of "
                    "trajectory %s (expected band_hz and sine_hz below half its sample rate)",
                    sc->path, f_max, nyq, sc->trajectory_path);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

static void shared_free(mc_shared *sh)
{
    ins_linear_free(sh->lin);
    sh->lin = NULL;
    free(sh->nominal);
    sh->nominal = NULL;
    traj_nav_input_free(&sh->own_nav);
    free(sh->yaw_cs_true);
    sh->yaw_cs_true = NULL;
}

static ins_status nominal_errors(mc_shared *sh, ins_err *err);

static ins_status shared_init(mc_shared *sh, const mc_run_cfg *cfg, const mc_run_stats *stats,
                              ins_err *err)
{
    const traj *tr = cfg->tr;
    memset(sh, 0, sizeof *sh);
    sh->cfg = cfg;
    if (stats != NULL) {
        sh->st = *stats;
    }
    sh->n = tr->n;
    ins_status st = mc_run_check(cfg, err);
    if (st != INS_OK) {
        return st;
    }
    (void)ins_noise_cfg_init(&sh->noise_cfg, 1.0 / tr->dt_s, cfg->scene->record_s,
                             cfg->scene->pre_period_s, tr->n, NULL);
    sh->nav = cfg->nav;
    if (sh->nav == NULL) {
        st = traj_nav_input_make(tr, (traj_gravity)cfg->scene->gravity_on, &sh->own_nav, err);
        if (st != INS_OK) {
            return st;
        }
        sh->nav = &sh->own_nav;
    }
    st = check_ranges(sh, cfg->scene, err);
    if (st == INS_OK) {
        st = check_vibration(cfg->scene, tr, err);
    }
    if (st != INS_OK) {
        return st;
    }
    traj_nav_strapdown_cfg(sh->nav, 1, &sh->sd_cfg);
    sh->mech = mc_mechanism_of(cfg->scene);
    sh->batch = sh->mech == &ins_mech_euler;
    sh->yaw_cs_true = malloc(2 * tr->n * sizeof(double));
    if (sh->yaw_cs_true == NULL) {
        ins_err_set(err, "out of memory for %zu trajectory samples", tr->n);
        return INS_ERR_NOMEM;
    }
    for (size_t k = 0; k < tr->n; ++k) {
        const double yaw_rad = tr->att_rad[3 * k + 2];
        sh->yaw_cs_true[2 * k] = cos(yaw_rad);
        sh->yaw_cs_true[2 * k + 1] = sin(yaw_rad);
    }
    build_terms(sh, cfg->scene);
    sh->n_chan = mc_run_n_chan(&sh->st);
    sh->n_rep = mc_run_n_report(&sh->st);
    if (sh->st.cv) { /* the model of mc_predict_run: the Euler mechanism about the true input */
        sh->lin = ins_linear_new(&sh->sd_cfg, &sh->nav->x0, tr->n, tr->gyro_radps,
                                 sh->nav->f_b_mps2, err);
        if (sh->lin == NULL) {
            return INS_ERR_NUMERIC;
        }
        st = nominal_errors(sh, err);
        if (st != INS_OK) {
            return st;
        }
    }
    sh->init_on = cfg->scene->initial.on;
    if (sh->init_on) {
        return ins_init_factor(&cfg->scene->initial, sh->nav->x0.att_rad[2], sh->init_f, err);
    }
    return INS_OK;
}

static void worker_free(mc_worker *w)
{
    ins_noise_gen_free(w->nb.gen);
    ins_pink_filter_free(w->nb.pink_filter);
    free(w->gyro);
    free(w->fsp);
    free(w->tmp);
    free(w->err);
    free(w->tv[0]);
    free(w->tv[1]);
    for (int l = 0; l < INS_SD_LANES; ++l) {
        free(w->lane_gyro[l]);
        free(w->lane_fsp[l]);
        free(w->lane_pos[l]);
        free(w->lane_du[l]);
    }
    free(w->du);
    free(w->row);
    mc_acc_free(w->acc);
    memset(w, 0, sizeof *w);
}

/* Allocate a worker's scratch. Not thread-safe (FFTW planner): call from one thread. */
static ins_status worker_init(mc_worker *w, const mc_shared *sh, ins_err *err)
{
    const size_t n = sh->n;
    memset(w, 0, sizeof *w);
    w->nb.gen = ins_noise_gen_new(&sh->noise_cfg, sh->need_pink, err);
    if (w->nb.gen != NULL && sh->need_pink_filter) {
        w->nb.pink_filter = ins_pink_filter_new(&sh->noise_cfg, err);
        if (w->nb.pink_filter == NULL) {
            worker_free(w);
            return INS_ERR_NOMEM;
        }
    }
    w->gyro = malloc(3 * n * sizeof(double));
    w->fsp = malloc(3 * n * sizeof(double));
    w->tmp = malloc(n * sizeof(double));
    w->err = malloc(MC_N_CHAN * n * sizeof(double));
    w->acc = mc_acc_new(n, sh->n_chan);
    int lanes_ok = 1;
    if (sh->lin != NULL) {
        w->du = malloc(6 * n * sizeof(double));
        w->row = malloc(MC_CV_N_CHAN * n * sizeof(double));
        lanes_ok &= w->du != NULL && w->row != NULL;
        for (int l = 0; l < INS_SD_LANES && sh->batch; ++l) {
            w->lane_du[l] = malloc(6 * n * sizeof(double));
            lanes_ok &= w->lane_du[l] != NULL;
        }
    }
    for (int s = 0; s < INS_N_SENSORS && sh->vibration; ++s) {
        w->tv[s] = malloc(3 * n * sizeof(double));
        lanes_ok &= w->tv[s] != NULL;
    }
    for (int l = 0; l < INS_SD_LANES && sh->batch; ++l) {
        w->lane_gyro[l] = malloc(3 * n * sizeof(double));
        w->lane_fsp[l] = malloc(3 * n * sizeof(double));
        w->lane_pos[l] = malloc(3 * n * sizeof(double));
        lanes_ok &= w->lane_gyro[l] != NULL && w->lane_fsp[l] != NULL && w->lane_pos[l] != NULL;
    }
    if (w->nb.gen == NULL || w->gyro == NULL || w->fsp == NULL || w->tmp == NULL ||
        w->err == NULL || w->acc == NULL || !lanes_ok) {
        if (w->nb.gen != NULL) {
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
    const double *yaw_cs; /* [2n] cos ψ, sin ψ of the true yaw (mc_shared) */
    double *err;
} step_ctx;

/* The errors at sample k of the navigated position p_n_m (m) into c->err. */
static void error_at(const step_ctx *c, size_t k, const double p_n_m[3])
{
    const double *p = c->tr->p_n_m + 3 * k;
    const double dn = p_n_m[0] - p[0], de = p_n_m[1] - p[1], dd = p_n_m[2] - p[2];
    const double cy = c->yaw_cs[2 * k], sy = c->yaw_cs[2 * k + 1];
    double *e = c->err + MC_N_CHAN * k;
    e[MC_CHAN_NORTH] = dn;
    e[MC_CHAN_EAST] = de;
    e[MC_CHAN_DOWN] = dd;
    e[MC_CHAN_ALONG] = dn * cy + de * sy;
    e[MC_CHAN_CROSS] = -dn * sy + de * cy;
}

static void record_error(void *vctx, size_t k, const ins_nav_state *x)
{
    error_at(vctx, k, x->p_n_m);
}

/*
 * The errors of the scene's mechanism on the noise-free input from the true
 * x0 into sh->nominal: the point the tangent-linear model is linearised
 * about, so the control variate is l = nominal + δx (its mean known
 * exactly: nominal + the prediction's mean).
 */
static ins_status nominal_errors(mc_shared *sh, ins_err *err)
{
    sh->nominal = malloc(MC_N_CHAN * sh->n * sizeof(double));
    if (sh->nominal == NULL) {
        ins_err_set(err, "out of memory for %zu trajectory samples", sh->n);
        return INS_ERR_NOMEM;
    }
    step_ctx ctx = {sh->cfg->tr, sh->yaw_cs_true, sh->nominal};
    ins_mech_info info;
    ins_err e;
    ins_status st = sh->mech->run(&sh->sd_cfg, &sh->nav->x0, sh->n, sh->cfg->tr->gyro_radps,
                                  sh->nav->f_b_mps2, record_error, &ctx, NULL, &info, &e);
    if (st != INS_OK) {
        ins_err_set(err, "control variate: the noise-free run: %s", e.msg);
    }
    return st;
}

/*
 * Term t's draw of iteration k (in w->tmp) into the tangent-linear input du
 * (column linear_input + axis, as mc_predict_run): with the noise-free
 * signal the prediction models, so a signal kind is drawn again from its
 * streams when the vibration moved the signal.
 */
static ins_status add_linear_input(const mc_shared *sh, mc_worker *w, const mc_term *t, long k,
                                   double *du)
{
    if (sh->vibration && t->signal.x != NULL) {
        memset(w->tmp, 0, sh->n * sizeof(double));
        ins_noise_ctx ctx = w->nb;
        ctx.signal = t->signal;
        ins_status st = ins_noise_kind_draw(t->kind, &ctx, sh->cfg->seed, (uint64_t)k, t->sensor,
                                            t->axis, t->level, sh->copies, w->tmp);
        if (st != INS_OK) {
            return st;
        }
    }
    const unsigned u = t->kind->sensor[t->sensor].linear_input + t->axis;
    for (size_t i = 0; i < sh->n; ++i) {
        du[INS_LIN_NU * i + u] += w->tmp[i];
    }
    return INS_OK;
}

/*
 * Draw term t of iteration k into the noisy IMU arrays (redundancy:
 * ins_noise_kind_draw) and, when du is not NULL and the prediction covers
 * the term, into du.
 */
static ins_status apply_term(const mc_shared *sh, mc_worker *w, const mc_term *t, long k,
                             double *gyro, double *fsp, double *du)
{
    memset(w->tmp, 0, sh->n * sizeof(double));
    ins_noise_ctx ctx = w->nb;
    ctx.signal = t->signal;
    if (sh->vibration && ctx.signal.x != NULL) { /* the same axis of truth + vibration */
        const int from = t->kind->signal_accel ? INS_SENSOR_ACCEL : (int)t->sensor;
        ctx.signal.x = w->tv[from] + (t->signal.x - sh->truth[from]);
    }
    ins_status st = ins_noise_kind_draw(t->kind, &ctx, sh->cfg->seed, (uint64_t)k, t->sensor,
                                        t->axis, t->level, sh->copies, w->tmp);
    if (st != INS_OK) {
        return st;
    }
    double *dst = (t->sensor == INS_SENSOR_GYRO ? gyro : fsp) + t->axis;
    for (size_t i = 0; i < sh->n; ++i) {
        dst[3 * i] += w->tmp[i];
    }
    if (du != NULL && sh->cv_term[t - sh->terms]) {
        return add_linear_input(sh, w, t, k, du);
    }
    return INS_OK;
}

/*
 * The output stage of one sensor axis x[i·3], i < n: clipped to ±range
 * (range > 0; the clipped samples counted), then rounded to the nearest
 * multiple of the LSB (lsb > 0, ties to even: nearbyint).
 */
static long output_axis(double *x, size_t n, double range, double lsb)
{
    long clipped = 0;
    for (size_t i = 0; i < n; ++i) {
        double v = x[3 * i];
        if (range > 0.0 && fabs(v) > range) {
            v = v > 0.0 ? range : -range;
            clipped++;
        }
        if (lsb > 0.0) {
            v = lsb * nearbyint(v / lsb);
        }
        x[3 * i] = v;
    }
    return clipped;
}

/* Range and resolution of every axis (sh->output_stage), clipped samples into *count. */
static void apply_output_stage(const mc_shared *sh, double *gyro, double *fsp, mc_clip_count *count)
{
    double *out[INS_N_SENSORS] = {gyro, fsp};
    for (int s = 0; s < INS_N_SENSORS; ++s) {
        for (int a = 0; a < 3; ++a) {
            count->n[s][a] = output_axis(out[s] + a, sh->n, sh->range[s][a], sh->lsb[s][a]);
        }
    }
}

static void clip_add(mc_clip_count *to, const mc_clip_count *c)
{
    for (int s = 0; s < INS_N_SENSORS; ++s) {
        for (int a = 0; a < 3; ++a) {
            to->n[s][a] += c->n[s][a];
        }
    }
}

/*
 * The true signal the sensor sees in iteration k: truth + vibration into
 * w->tv (doc/DESIGN.md "Vibration"): per sensor axis one stream
 * (INS_SOURCE_VIBRATION), the band's 64 lines first, then the sines in order.
 */
static void make_vibration(const mc_shared *sh, mc_worker *w, long k)
{
    const mc_vibration *v = &sh->cfg->scene->vibration;
    const double fs = sh->noise_cfg.fs_hz;
    for (int s = 0; s < INS_N_SENSORS; ++s) {
        memcpy(w->tv[s], sh->truth[s], 3 * sh->n * sizeof(double));
        for (unsigned a = 0; a < 3; ++a) {
            ins_rng rng;
            ins_rng_init(&rng, sh->cfg->seed, (uint64_t)k,
                         ins_rng_stream_id((ins_sensor)s, a, INS_SOURCE_VIBRATION));
            if (v->band_hz[1] > 0.0) {
                ins_vibration_add_band(&rng, v->psd[s][a], v->band_hz[0], v->band_hz[1], fs, sh->n,
                                       w->tv[s] + a, 3);
            }
            for (int j = 0; j < v->n_sines; ++j) {
                ins_vibration_add_sine(&rng, v->sine_amp[s][j][a], v->sine_hz[j], fs, sh->n,
                                       w->tv[s] + a, 3);
            }
        }
    }
}

/* The noisy IMU samples of iteration k into gyro, fsp ([3n] each); the covered noise into du
 * ([6n], NULL: none). */
static ins_status make_imu_into(const mc_shared *sh, mc_worker *w, long k, double *gyro,
                                double *fsp, double *du, ins_err *err)
{
    const size_t n = sh->n;
    if (sh->vibration) {
        make_vibration(sh, w, k);
    }
    memcpy(gyro, sh->vibration ? w->tv[0] : sh->cfg->tr->gyro_radps, 3 * n * sizeof(double));
    memcpy(fsp, sh->vibration ? w->tv[1] : sh->nav->f_b_mps2, 3 * n * sizeof(double));
    if (du != NULL) {
        memset(du, 0, INS_LIN_NU * n * sizeof(double));
    }
    for (size_t i = 0; i < sh->n_terms; ++i) {
        ins_status st = apply_term(sh, w, &sh->terms[i], k, gyro, fsp, du);
        if (st != INS_OK) {
            ins_err_set(err, "iteration %ld: noise generation failed", k);
            return st;
        }
    }
    if (sh->output_stage) {
        apply_output_stage(sh, gyro, fsp, &w->iter_clipped);
    }
    return INS_OK;
}

/* The noisy IMU samples of iteration k into w->gyro, w->fsp. */
static ins_status make_imu(const mc_shared *sh, mc_worker *w, long k, ins_err *err)
{
    return make_imu_into(sh, w, k, w->gyro, w->fsp, w->du, err);
}

/*
 * The initial state of iteration k: the true x0, or with initial errors
 * x0 + δx0 drawn into *own (ins_init_draw, the stream of INS_SOURCE_INITIAL).
 */
static const ins_nav_state *initial_state(const mc_shared *sh, long k, ins_nav_state *own)
{
    if (!sh->init_on) {
        return &sh->nav->x0;
    }
    ins_init_draw(sh->init_f, &sh->nav->x0, sh->cfg->seed, (uint64_t)k, own);
    return own;
}

/* The initial error x0k − x0 in the state order of ins_linear.h (angles wrapped to ±π). */
static void initial_error(const mc_shared *sh, const ins_nav_state *x0k, double dx0[9])
{
    const ins_nav_state *x0 = &sh->nav->x0;
    for (int i = 0; i < 3; ++i) {
        dx0[i] = x0k->p_n_m[i] - x0->p_n_m[i];
        dx0[3 + i] = x0k->v_n_mps[i] - x0->v_n_mps[i];
        dx0[6 + i] = remainder(x0k->att_rad[i] - x0->att_rad[i], 2.0 * INS_PI);
    }
}

/*
 * The tangent-linear error l of one iteration (δx_{k+1} = A_k δx_k +
 * B0_k δu_k + B1_k δu_{k+1} from δx0, ins_linear.h) beside its errors
 * w->err, into the accumulated row w->row: e, d = e² − l² (as r·(e + l)),
 * r = e − l, d·r per channel (MC_CV_*).
 */
static void cv_row(const mc_shared *sh, mc_worker *w, const double *du, const double dx0[9])
{
    double x[9], nx[9];
    memcpy(x, dx0, sizeof x);
    for (size_t k = 0; k < sh->n; ++k) {
        if (k > 0) {
            const double *a, *b0, *b1;
            ins_linear_step_view(sh->lin, k - 1, &a, &b0, &b1);
            const double *u0 = du + INS_LIN_NU * (k - 1), *u1 = du + INS_LIN_NU * k;
            for (int i = 0; i < 9; ++i) {
                double v = 0.0;
                for (int j = 0; j < 9; ++j) {
                    v += a[9 * i + j] * x[j];
                }
                for (int j = 0; j < INS_LIN_NU; ++j) {
                    v += b0[INS_LIN_NU * i + j] * u0[j] + b1[INS_LIN_NU * i + j] * u1[j];
                }
                nx[i] = v;
            }
            memcpy(x, nx, sizeof x);
        }
        const double cy = sh->yaw_cs_true[2 * k], sy = sh->yaw_cs_true[2 * k + 1];
        const double *nom = sh->nominal + MC_N_CHAN * k;
        const double l[MC_N_CHAN] = {nom[0] + x[0], nom[1] + x[1], nom[2] + x[2],
                                     nom[3] + x[0] * cy + x[1] * sy,
                                     nom[4] - x[0] * sy + x[1] * cy};
        const double *e = w->err + MC_N_CHAN * k;
        double *row = w->row + MC_CV_N_CHAN * k;
        for (int c = 0; c < MC_N_CHAN; ++c) {
            const double r = e[c] - l[c], d = r * (e[c] + l[c]);
            row[c] = e[c];
            row[MC_CV_D + c] = d;
            row[MC_CV_R + c] = r;
            row[MC_CV_DR + c] = d * r;
        }
    }
}

/* Iteration k's |along|, |cross|, |down| and radial error at the report steps into sh->pct. */
static void store_pct(const mc_shared *sh, long k, const double *err_m)
{
    for (size_t r = 0; r < sh->n_rep; ++r) {
        const double *e = err_m + MC_N_CHAN * mc_run_report_step(&sh->st, sh->n, r);
        double *p = sh->pct + ((size_t)k * sh->n_rep + r) * MC_PCT_N_CHAN;
        p[MC_PCT_ALONG] = fabs(e[MC_CHAN_ALONG]);
        p[MC_PCT_CROSS] = fabs(e[MC_CHAN_CROSS]);
        p[MC_PCT_DOWN] = fabs(e[MC_CHAN_DOWN]);
        p[MC_PCT_RADIAL] =
            sqrt(e[MC_CHAN_NORTH] * e[MC_CHAN_NORTH] + e[MC_CHAN_EAST] * e[MC_CHAN_EAST]);
    }
}

/* Iteration k's errors (w->err; with the control variate its du, dx0) into acc. */
static void accumulate(const mc_shared *sh, mc_worker *w, long k, const double *du,
                       const double dx0[9], mc_acc *acc)
{
    if (sh->pct != NULL) {
        store_pct(sh, k, w->err);
    }
    if (sh->lin == NULL) {
        mc_acc_add(acc, w->err);
        return;
    }
    cv_row(sh, w, du, dx0);
    mc_acc_add(acc, w->row);
}

/* One iteration: noise, strapdown, errors into w->err. */
static ins_status run_iteration(const mc_shared *sh, mc_worker *w, long k, ins_err *err)
{
    const size_t n = sh->n;
    ins_status st0 = make_imu(sh, w, k, err);
    if (st0 != INS_OK) {
        return st0;
    }
    step_ctx ctx = {sh->cfg->tr, sh->yaw_cs_true, w->err};
    ins_err e;
    ins_mech_info info;
    ins_nav_state x0_own;
    const ins_nav_state *x0k = initial_state(sh, k, &x0_own);
    if (sh->lin != NULL) {
        initial_error(sh, x0k, w->dx0[0]);
    }
    ins_status st =
        sh->mech->run(&sh->sd_cfg, x0k, n, w->gyro, w->fsp, record_error, &ctx, NULL, &info, &e);
    if (st == INS_OK && info.handed_over) {
        if (w->handovers == 0 || info.handover_t_s < w->handover_first_t_s) {
            w->handover_first_t_s = info.handover_t_s;
        }
        w->handovers++;
    }
    if (st != INS_OK) {
        ins_err_set(err, "iteration %ld: %s", k, e.msg);
    }
    return st;
}

/* Iterations k0..k1-1 one by one (run_iteration), each added to acc in order. */
static ins_status run_scalar(const mc_shared *sh, mc_worker *w, long k0, long k1, mc_acc *acc,
                             ins_err *err)
{
    for (long k = k0; k < k1; ++k) {
        ins_status st = run_iteration(sh, w, k, err);
        if (st != INS_OK) {
            return st;
        }
        accumulate(sh, w, k, w->du, w->dx0[0], acc);
        clip_add(&w->clipped, &w->iter_clipped);
    }
    return INS_OK;
}

/*
 * Iterations k0..k0+lanes-1 (lanes <= INS_SD_LANES) through the batched
 * Euler mechanism, with the statistics, the failures and their messages of
 * run_scalar: the positions are bit for bit the scalar mechanism's
 * (ins_strapdown_batch.h) and the errors are computed from them by
 * error_at in iteration order; an iteration whose lane failed, and the
 * whole group when the noise of one fails, are re-run by run_scalar.
 */
static ins_status run_group(const mc_shared *sh, mc_worker *w, long k0, size_t lanes, mc_acc *acc,
                            ins_err *err)
{
    ins_nav_state x0[INS_SD_LANES];
    for (size_t l = 0; l < lanes; ++l) {
        ins_err e;
        if (make_imu_into(sh, w, k0 + (long)l, w->lane_gyro[l], w->lane_fsp[l], w->lane_du[l],
                          &e) != INS_OK) {
            return run_scalar(sh, w, k0, k0 + (long)lanes, acc, err);
        }
        w->lane_clipped[l] = w->iter_clipped;
        ins_nav_state x0_own;
        x0[l] = *initial_state(sh, k0 + (long)l, &x0_own);
        if (sh->lin != NULL) {
            initial_error(sh, &x0[l], w->dx0[l]);
        }
    }
    unsigned failed = 0;
    ins_status st = ins_strapdown_euler_batch_run(
        &sh->sd_cfg, lanes, x0, sh->n, (const double *const *)w->lane_gyro,
        (const double *const *)w->lane_fsp, w->lane_pos, &failed, err);
    if (st != INS_OK) {
        return st;
    }
    const step_ctx ctx = {sh->cfg->tr, sh->yaw_cs_true, w->err};
    for (size_t l = 0; l < lanes; ++l) {
        const long k = k0 + (long)l;
        if (failed & (1u << l)) {
            st = run_scalar(sh, w, k, k + 1, acc, err);
            if (st != INS_OK) {
                return st;
            }
            continue;
        }
        for (size_t i = 0; i < sh->n; ++i) {
            error_at(&ctx, i, w->lane_pos[l] + 3 * i);
        }
        accumulate(sh, w, k, w->lane_du[l], w->dx0[l], acc);
        clip_add(&w->clipped, &w->lane_clipped[l]);
    }
    return INS_OK;
}

/* Iterations k0..k1-1 into acc in order: batched when the scene allows (sh->batch). */
static ins_status run_block(const mc_shared *sh, mc_worker *w, long k0, long k1, mc_acc *acc,
                            ins_err *err)
{
    if (!sh->batch) {
        return run_scalar(sh, w, k0, k1, acc, err);
    }
    for (long k = k0; k < k1; k += INS_SD_LANES) {
        const long left = k1 - k;
        const size_t lanes = left < INS_SD_LANES ? (size_t)left : INS_SD_LANES;
        ins_status st = run_group(sh, w, k, lanes, acc, err);
        if (st != INS_OK) {
            return st;
        }
    }
    return INS_OK;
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
    long count_start;        /* iterations in total before this call (a resumed run's) */
    int printed;             /* a progress line has been printed */
    const mc_run_resume *rs; /* NULL: no cancel, no checkpoints */
    double t_last_ckpt_s;
    int precision_met; /* st.precision reached: n_blocks cut to the blocks merged */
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
static void progress_locked(const mc_shared *sh, mc_ctrl *c)
{
    mc_progress p = {c->t_start_s, c->t_last_print_s, c->count_start, c->printed};
    mc_progress_print(sh->cfg, &p, mc_acc_count(c->total), c->merged_blocks == c->n_blocks);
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

/* Least iterations before st.precision is tested: the intervals need a few hundred. */
#define MC_PRECISION_MIN_ITERATIONS (4 * MC_BLOCK_ITERATIONS)

/*
 * 1 when every 95 % half-width of 1σ along, cross and down at the report
 * steps is at most st.precision·σ: the control-variate interval with
 * st.cv (mc_cv_estimate), else the χ² one (mc_sigma_ci).
 */
static int precision_reached(const mc_shared *sh, const mc_acc *total)
{
    static const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    const mc_run_stats *cfg = &sh->st;
    const long n = mc_acc_count(total);
    if (n < MC_PRECISION_MIN_ITERATIONS) {
        return 0;
    }
    for (size_t r = 0; r < sh->n_rep; ++r) {
        const size_t k = mc_run_report_step(cfg, sh->n, r);
        for (int j = 0; j < 3; ++j) {
            const size_t ch = (size_t)chans[j], i = k * MC_N_CHAN + ch;
            double sigma, lo, hi;
            if (sh->lin != NULL && cfg->cv_lin_var_m2 != NULL) {
                mc_cv_est e;
                mc_cv_estimate(
                    total, k, MC_CV_D + ch, MC_CV_R + ch, MC_CV_DR + ch, cfg->cv_lin_var_m2[i],
                    sh->nominal[i] + (cfg->cv_lin_mean_m != NULL ? cfg->cv_lin_mean_m[i] : 0.0),
                    0.95, &e);
                sigma = e.sigma;
                lo = e.sigma - (e.hi - e.sigma);
                hi = e.hi;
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
static void merge_locked(const mc_shared *sh, mc_ctrl *c, const mc_acc *block, long n_iter)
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
    if (!partial && sh->st.precision > 0.0 && c->merged_blocks < c->n_blocks &&
        precision_reached(sh, c->total)) {
        c->precision_met = 1;
        c->n_blocks = c->merged_blocks; /* no block after this one is merged */
    }
    if (!partial) {
        checkpoint_locked(c, c->merged_blocks == c->n_blocks);
    }
    progress_locked(sh, c);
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
        const long b = c->failed || cancel_requested(c) ? c->n_blocks : c->next_block++;
        const int none = b >= c->n_blocks;
        pthread_mutex_unlock(&c->mu);
        if (none) {
            break;
        }
        mc_acc_reset(a->w->acc);
        const long k0 = b * MC_BLOCK_ITERATIONS;
        long k1 = k0 + MC_BLOCK_ITERATIONS;
        if (k1 > sh->cfg->iterations) {
            k1 = sh->cfg->iterations;
        }
        ins_status st = run_block(sh, a->w, k0, k1, a->w->acc, &e);
        pthread_mutex_lock(&c->mu);
        if (st != INS_OK) {
            fail_locked(c, st, &e);
        }
        while (!c->failed && c->merged_blocks != b && b < c->n_blocks) {
            pthread_cond_wait(&c->cv, &c->mu);
        }
        if (!c->failed && b < c->n_blocks) { /* a precision stop cuts n_blocks */
            merge_locked(sh, c, a->w->acc, k1 - k0);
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

/* ---- MPI (mc_mpi.h): blocks spread over ranks, merged on rank 0 in block order ---- */

/* Context of the MPI block callbacks: one worker per rank. */
typedef struct mc_mpi_ctx {
    const mc_shared *sh;
    mc_worker *w;
    mc_ctrl *ctrl;
} mc_mpi_ctx;

/* Block b's iterations into acc, as worker_main computes them. */
static ins_status mpi_compute_block(void *vctx, long b, mc_acc *acc, ins_err *err)
{
    const mc_mpi_ctx *m = vctx;
    const long k0 = b * MC_BLOCK_ITERATIONS;
    long k1 = k0 + MC_BLOCK_ITERATIONS;
    if (k1 > m->sh->cfg->iterations) {
        k1 = m->sh->cfg->iterations;
    }
    return run_block(m->sh, m->w, k0, k1, acc, err);
}

/* Rank 0: merge the next block, with the checkpoints and progress of merge_locked. */
static void mpi_merge_block(void *vctx, const mc_acc *block, long n_iter)
{
    mc_mpi_ctx *m = vctx;
    pthread_mutex_lock(&m->ctrl->mu);
    merge_locked(m->sh, m->ctrl, block, n_iter);
    pthread_mutex_unlock(&m->ctrl->mu);
}

/*
 * The blocks of the run over the MPI ranks on worker w (one per rank); a
 * stop request is not honoured (the ranks could not agree on where to stop).
 */
static ins_status run_mpi(const mc_shared *sh, mc_worker *w, mc_ctrl *c, ins_err *err)
{
    mc_mpi_ctx m = {sh, w, c};
    const mc_mpi_blocks job = {.start_block = c->next_block,
                               .n_blocks = c->n_blocks,
                               .n_steps = sh->n,
                               .n_chan = sh->n_chan,
                               .extra = sh->pct,
                               .extra_per_iteration = sh->n_rep * MC_PCT_N_CHAN,
                               .iterations = sh->cfg->iterations,
                               .block_iterations = MC_BLOCK_ITERATIONS,
                               .compute = mpi_compute_block,
                               .merge = mpi_merge_block,
                               .ctx = &m};
    ins_status st = mc_mpi_run_blocks(&job, err);
    if (st != INS_OK) {
        return st; /* no collective after a failed exchange (mc_mpi.h) */
    }
    if (c->failed) {
        if (err != NULL) {
            *err = c->fail_err;
        }
        st = c->fail_status;
    }
    mc_mpi_reduce_handovers(&w->handovers, &w->handover_first_t_s);
    if (mc_mpi_rank() != 0) {
        c->merged_blocks = c->n_blocks; /* merged on rank 0; this rank writes nothing */
    }
    return st;
}

/* Check that rs's starting statistics fit the run: shape and whole blocks. */
static ins_status check_resume(const mc_run_cfg *cfg, const mc_run_resume *rs, size_t n,
                               size_t n_chan_run, ins_err *err)
{
    if (rs == NULL || (rs->start_acc == NULL && rs->start_block == 0)) {
        return INS_OK;
    }
    size_t n_steps = 0, n_chan = 0;
    if (rs->start_acc != NULL) {
        mc_acc_shape(rs->start_acc, &n_steps, &n_chan);
    }
    const long want = rs->start_block * MC_BLOCK_ITERATIONS;
    if (rs->start_acc == NULL || n_steps != n || n_chan != n_chan_run ||
        mc_acc_count(rs->start_acc) != want) {
        ins_err_set(err,
                    "resume: statistics of %zu samples x %zu channels, %ld iterations do not "
                    "fit (expected %zu x %zu, %ld iterations = %ld blocks; %d channels: with the "
                    "control variate, %d: without)",
                    n_steps, n_chan, rs->start_acc ? mc_acc_count(rs->start_acc) : 0, n, n_chan_run,
                    want, rs->start_block, MC_CV_N_CHAN, MC_N_CHAN);
        return INS_ERR_INPUT;
    }
    if (rs->start_block < 0 || want > cfg->iterations) {
        ins_err_set(err,
                    "resume: %ld iterations already done, more than the %ld asked for (expected "
                    "at least as many iterations as the checkpoint holds)",
                    want, cfg->iterations);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

ins_status mc_run(const mc_run_cfg *cfg, mc_result *res, ins_err *err)
{
    return mc_run_resumable(cfg, NULL, res, err);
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
static ins_status drive(const mc_shared *sh, mc_worker *w, int n_threads, int use_mpi, mc_ctrl *c,
                        ins_err *err)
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
        st = use_mpi ? run_mpi(sh, w, c, err) : run_threads(sh, w, n_threads, c, err);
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

/*
 * After a mechanism's failure (INS_ERR_NUMERIC: a non-finite state, the Euler
 * singularity), the inputs behind it appended to err (issue 20): the scene,
 * its trajectory, the mechanism, and the scene keys of the active terms and
 * output stages ("imu.gyro.arw_*: x y z", "imu.accel.resolution_*"), so the
 * message names the file and the key to look at.
 */
static void fail_context(const mc_shared *sh, ins_err *err)
{
    if (err == NULL) {
        return;
    }
    char keys[1024] = "";
    size_t len = 0;
    int seen[INS_N_SENSORS][INS_N_KINDS] = {{0}};
    for (size_t i = 0; i < sh->n_terms; ++i) {
        const mc_term *t = &sh->terms[i];
        seen[t->sensor][t->kind->id] = 1;
    }
    for (int sn = 0; sn < INS_N_SENSORS; ++sn) {
        for (int a = 0; a < 3; ++a) {
            seen[sn][INS_KIND_RANGE] |= sh->range[sn][a] > 0.0;
            seen[sn][INS_KIND_RESOLUTION] |= sh->lsb[sn][a] > 0.0;
        }
        for (int k = 0; k < INS_N_KINDS; ++k) {
            if (seen[sn][k] && len < sizeof keys) {
                const int w = snprintf(keys + len, sizeof keys - len, "%simu.%s.%s_*",
                                       len > 0 ? ", " : "", ins_sensor_name((ins_sensor)sn),
                                       ins_noise_kinds[k].sensor[sn].quantity);
                len += w > 0 ? (size_t)w : 0;
            }
        }
    }
    const mc_scene *sc = sh->cfg->scene;
    const size_t used = strnlen(err->msg, sizeof err->msg);
    (void)snprintf(err->msg + used, sizeof err->msg - used,
                   "\n  (scene %s, trajectory %s, mechanism %s; active: %s)", sc->path,
                   sc->trajectory_path, sh->mech->name, len > 0 ? keys : "no noise term");
}

/* Free the n_ready workers of w (and w), summing their hand-overs into res. */
static void workers_finish(mc_worker *w, int n_ready, mc_result *res)
{
    long handovers = 0;
    double handover_first_t_s = 0.0;
    memset(&res->clipped, 0, sizeof res->clipped);
    for (int i = 0; i < n_ready; ++i) {
        clip_add(&res->clipped, &w[i].clipped);
        if (w[i].handovers > 0 &&
            (handovers == 0 || w[i].handover_first_t_s < handover_first_t_s)) {
            handover_first_t_s = w[i].handover_first_t_s;
        }
        handovers += w[i].handovers;
        worker_free(&w[i]);
    }
    free(w);
    res->handovers = handovers;
    res->handover_first_t_s = handover_first_t_s;
}

ins_status mc_run_resumable(const mc_run_cfg *cfg, const mc_run_resume *rs, mc_result *res,
                            ins_err *err)
{
    if (cfg->scene->nav_mode != MC_NAV_FREE_INERTIAL) { /* never silently free-inertial */
        ins_err_set(err,
                    "%s: navigation: mode is not free_inertial: the aided modes run through "
                    "strapsim run, predict and budget (mc_aided.h), not this strap-down Monte "
                    "Carlo (expected a free_inertial scene here)",
                    cfg->scene->path);
        return INS_ERR_INPUT;
    }
    mc_shared sh;
    ins_status st = shared_init(&sh, cfg, rs != NULL ? rs->stats : NULL, err);
    if (st == INS_OK) {
        st = check_resume(cfg, rs, sh.n, sh.n_chan, err);
    }
    if (st != INS_OK) {
        shared_free(&sh);
        return st;
    }
    const long n_blocks = (cfg->iterations + MC_BLOCK_ITERATIONS - 1) / MC_BLOCK_ITERATIONS;
    const long start = rs != NULL ? rs->start_block : 0;
    const int use_mpi = mc_mpi_size() > 1; /* mpirun -np N, N > 1: one worker per rank */
    const int n_threads = threads_for(cfg, n_blocks - start, use_mpi);
    mc_worker *w = calloc((size_t)n_threads + 1, sizeof *w);
    mc_ctrl c = {.n_blocks = n_blocks,
                 .next_block = start,
                 .merged_blocks = start,
                 .total = mc_acc_new(sh.n, sh.n_chan),
                 .rs = rs};
    int n_ready = 0;
    int pct_owned = 0;
    if (sh.st.percentiles && sh.st.pct_buf != NULL) {
        sh.pct = sh.st.pct_buf;
    } else if (sh.st.percentiles && start == 0) { /* resumed: the caller's rows or none */
        sh.pct = calloc((size_t)cfg->iterations * sh.n_rep * MC_PCT_N_CHAN, sizeof(double));
        st = sh.pct == NULL ? INS_ERR_NOMEM : INS_OK;
        pct_owned = 1;
    }
    st = (w == NULL || c.total == NULL || st != INS_OK) ? INS_ERR_NOMEM : INS_OK;
    if (st != INS_OK) {
        ins_err_set(err, "out of memory for %d workers", n_threads);
    } else if (start > 0) {
        const double *mean, *m2;
        mc_acc_moments(rs->start_acc, &mean, &m2);
        (void)mc_acc_restore(c.total, mc_acc_count(rs->start_acc), mean, m2);
    }
    for (; st == INS_OK && n_ready < n_threads; ++n_ready) {
        st = worker_init(&w[n_ready], &sh, err);
    }
    if (st == INS_OK) {
        st = drive(&sh, w, n_threads, use_mpi, &c, err);
        if (st == INS_ERR_NUMERIC) {
            fail_context(&sh, err);
        }
    }
    mc_result out = {0};
    workers_finish(w, n_ready, &out);
    out.cv_nominal_m = sh.nominal;
    sh.nominal = NULL; /* the result's */
    shared_free(&sh);
    if (st != INS_OK) {
        mc_acc_free(c.total);
        if (pct_owned) {
            free(sh.pct);
        }
        free(out.cv_nominal_m);
        return st;
    }
    out.acc = c.total;
    out.pct = sh.pct;
    out.pct_owned = pct_owned;
    out.stats = sh.st;
    out.precision_met = c.precision_met;
    out.iterations = mc_acc_count(c.total);
    out.threads = n_threads;
    out.wall_s = now_s() - c.t_start_s;
    out.interrupted = c.merged_blocks < c.n_blocks;
    *res = out;
    return INS_OK;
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

ins_status mc_iterations_errors(const mc_run_cfg *cfg, long k0, long count, mc_errors_fn on_errors,
                                void *ctx, ins_err *err)
{
    if (cfg->scene->nav_mode != MC_NAV_FREE_INERTIAL) { /* the scene's mode, never silently
                                                           free-inertial */
        return mc_aided_iterations_errors(cfg, NULL, k0, count, on_errors, ctx, err);
    }
    mc_shared sh;
    mc_worker w;
    ins_status st = shared_init(&sh, cfg, NULL, err);
    if (st == INS_OK) {
        st = worker_init(&w, &sh, err);
        if (st == INS_OK) {
            for (long k = k0; k < k0 + count && st == INS_OK; ++k) {
                st = run_iteration(&sh, &w, k, err);
                if (st == INS_OK) {
                    on_errors(ctx, k, w.err);
                }
            }
            worker_free(&w);
        }
    }
    shared_free(&sh);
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

ins_status mc_iteration_imu(const mc_run_cfg *cfg, long k, double *gyro_out, double *fsp_out,
                            ins_err *err)
{
    mc_shared sh;
    mc_worker w;
    ins_status st = shared_init(&sh, cfg, NULL, err);
    if (st == INS_OK) {
        st = worker_init(&w, &sh, err);
        if (st == INS_OK) {
            st = make_imu(&sh, &w, k, err);
            if (st == INS_OK) {
                memcpy(gyro_out, w.gyro, 3 * sh.n * sizeof(double));
                memcpy(fsp_out, w.fsp, 3 * sh.n * sizeof(double));
            }
            worker_free(&w);
        }
    }
    shared_free(&sh);
    return st;
}

/* ---- the noisy IMU of any iteration, for other drivers (mc_aided.h) ---- */

struct mc_imu_gen {
    mc_shared sh;
    mc_worker w;
};

ins_status mc_imu_gen_new(const mc_run_cfg *cfg, unsigned axes, mc_imu_gen **out, ins_err *err)
{
    mc_imu_gen *g = malloc(sizeof *g);
    if (g == NULL) {
        ins_err_set(err, "out of memory for an IMU generator");
        return INS_ERR_NOMEM;
    }
    ins_status st = shared_init(&g->sh, cfg, NULL, err);
    if (st == INS_OK && axes != 0) { /* keep the terms of the axes asked for, in order */
        size_t kept = 0;
        for (size_t i = 0; i < g->sh.n_terms; ++i) {
            const mc_term *t = &g->sh.terms[i];
            if (axes & (1u << (3u * (unsigned)t->sensor + t->axis))) {
                g->sh.terms[kept++] = *t;
            }
        }
        g->sh.n_terms = kept;
    }
    if (st == INS_OK) {
        st = worker_init(&g->w, &g->sh, err);
    }
    if (st != INS_OK) {
        shared_free(&g->sh);
        free(g);
        return st;
    }
    *out = g;
    return INS_OK;
}

ins_status mc_imu_gen_make(mc_imu_gen *g, long k, double *gyro, double *fsp, ins_nav_state *x0k,
                           ins_err *err)
{
    ins_status st = make_imu_into(&g->sh, &g->w, k, gyro, fsp, NULL, err);
    if (st == INS_OK && x0k != NULL) {
        ins_nav_state own;
        *x0k = *initial_state(&g->sh, k, &own);
    }
    return st;
}

void mc_imu_gen_free(mc_imu_gen *g)
{
    if (g != NULL) {
        worker_free(&g->w);
        shared_free(&g->sh);
        free(g);
    }
}
