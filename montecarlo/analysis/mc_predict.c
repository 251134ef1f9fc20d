/* mc_predict.c - the exact linear prediction of a scene's terms (see mc_predict.h). */
#include "mc_predict.h"
#include "mc_predict_odo.h"
#include "mc_predict_ekf.h"
#include "ins_outfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mc_closed_form.h"
#include "mc_imu_gen.h"
#include "mc_mode.h"
#include "traj_nav.h"

/* ---- the terms: one per (sensor, kind, axis) of ins_noise_kinds.h the scene has ---- */

/* Lower case, '-' as '_': "gyro x turn-on" -> "gyro_x_turn_on". */
static void make_label(char *p)
{
    for (; *p != '\0'; ++p) {
        *p = (*p == '-') ? '_' : (char)((*p >= 'A' && *p <= 'Z') ? *p - 'A' + 'a' : *p);
    }
}

/* Append the scene's non-zero terms of one group (ins_noise_kind.seed_group) on axis a. */
static size_t group_terms(const mc_scene *scene, int group, unsigned a, mc_predict_term *terms,
                          size_t n, size_t max)
{
    static const char axes[3] = {'x', 'y', 'z'};
    for (int s = 0; s < INS_N_SENSORS; ++s) {
        for (int k = 0; k < INS_N_KINDS; ++k) {
            const ins_noise_kind *kind = &ins_noise_kinds[k];
            const double v = scene->imu.value[s][k][a];
            if (kind->seed_group != group || v == 0.0 || kind->gen == NULL || n >= max) {
                continue; /* fixed values are signed: any non-zero one is a term */
            }
            const char *sn = ins_sensor_name((ins_sensor)s), *lb = kind->sensor[s].label;
            mc_predict_term *t = &terms[n++];
            *t = (mc_predict_term){0}; /* not an initial-error or odometry row */
            t->kind = kind;
            t->sensor = (ins_sensor)s;
            t->axis = a;
            t->value = v;
            if (kind->signal_shift != 0) { /* a misalignment: "gyro xy MIS", axis x senses y */
                const char b = axes[(a + kind->signal_shift) % 3];
                snprintf(t->name, sizeof t->name, "%s %c%c %s", sn, axes[a], b, lb);
                snprintf(t->label, sizeof t->label, "%s_%c%c_%s", sn, axes[a], b, lb);
            } else {
                snprintf(t->name, sizeof t->name, "%s %c %s", sn, axes[a], lb);
                snprintf(t->label, sizeof t->label, "%s_%c_%s", sn, axes[a], lb);
            }
            make_label(t->label);
        }
    }
    return n;
}

mc_predict_term *mc_predict_term_add(mc_predict_term *terms, size_t *n, size_t max,
                                     const char *prefix, const char *name, double value)
{
    if (*n >= max) {
        return NULL;
    }
    mc_predict_term *t = &terms[(*n)++];
    memset(t, 0, sizeof *t);
    t->value = value;
    snprintf(t->name, sizeof t->name, "%s%s", prefix, name);
    snprintf(t->label, sizeof t->label, "%s", t->name);
    for (char *c = t->label; *c != '\0'; ++c) {
        *c = *c == ' ' ? '_' : *c;
    }
    return t;
}

/* Append one initial-error term (init_row, 1σ value) named "init NAME". */
static size_t init_term(mc_predict_term *terms, size_t n, size_t max, unsigned row, double value,
                        const char *name)
{
    mc_predict_term *t = mc_predict_term_add(terms, &n, max, "init ", name, value);
    if (t != NULL) {
        t->init_row = row;
    }
    return n;
}

/* The initial-error terms of the scene after the n noise terms. */
static size_t init_terms(const mc_scene *scene, mc_predict_term *terms, size_t n, size_t max)
{
    const ins_init_model *m = &scene->initial;
    if (!m->on) {
        return n;
    }
    if (m->from_file) {
        return init_term(terms, n, max, MC_PREDICT_INIT_COV, 0.0, "covariance");
    }
    for (unsigned i = 0; i < INS_INIT_NX; ++i) {
        const double v = m->cov[INS_INIT_NX * i + i];
        if (v > 0.0) {
            n = init_term(terms, n, max, i + 1, sqrt(v), ins_init_name(m, i));
        }
    }
    for (unsigned j = 0; j < INS_INIT_NB && m->bias_on; ++j) { /* the residual biases */
        const double v = m->bias_cov[INS_INIT_NB * j + j];
        if (v > 0.0) {
            n = init_term(terms, n, max, INS_INIT_NX + j + 1, sqrt(v),
                          ins_init_name(m, INS_INIT_NX + j));
        }
    }
    return n;
}

size_t mc_predict_terms(const mc_scene *scene, mc_predict_term *terms, size_t max)
{
    size_t n = 0;
    for (unsigned a = 0; a < 3; ++a) {
        n = group_terms(scene, 1, a, terms, n, max);
        n = group_terms(scene, 0, a, terms, n, max);
    }
    n = mc_odo_terms(scene, terms, init_terms(scene, terms, n, max), max);
    return mc_ekf_gnss_terms(scene, terms, n, max);
}

void mc_predict_single_scene(const mc_scene *scene, const mc_predict_term *t, mc_scene *out)
{
    *out = *scene;
    memset(out->imu.value, 0, sizeof out->imu.value);
    mc_odo_single_odo(scene, t, out);  /* a dead-reckoning scene: t's odometry error only */
    mc_ekf_gnss_single(scene, t, out); /* an ekf_gnss scene: t's receiver error only */
    if (t->odo_row != 0 || t->gnss_row != 0) {
        memset(&out->initial, 0, sizeof out->initial);
    } else if (t->init_row == 0) {
        memset(&out->initial, 0, sizeof out->initial);
        out->imu.value[t->sensor][t->kind->id][t->axis] = t->value;
        if (t->kind->param_kind) { /* its second value (the Gauss-Markov τ) goes with it */
            const ins_kind pk = t->kind->param_kind;
            out->imu.value[t->sensor][pk][t->axis] = scene->imu.value[t->sensor][pk][t->axis];
        }
    } else if (t->init_row <= INS_INIT_NF) { /* one component: its variance alone */
        const unsigned i = t->init_row - 1;
        ins_init_model *m = &out->initial;
        memset(m->cov, 0, sizeof m->cov);
        memset(m->cross, 0, sizeof m->cross);
        memset(m->bias_cov, 0, sizeof m->bias_cov);
        m->bias_on = i >= INS_INIT_NX;
        if (i < INS_INIT_NX) {
            m->cov[INS_INIT_NX * i + i] = scene->initial.cov[INS_INIT_NX * i + i];
        } else {
            const unsigned j = i - INS_INIT_NX;
            m->bias_cov[INS_INIT_NB * j + j] = scene->initial.bias_cov[INS_INIT_NB * j + j];
        }
    }
    /* the range is the sensor's full scale (the nonlinearity needs it) and clips every run */
    memcpy(out->imu.value[INS_SENSOR_GYRO][INS_KIND_RANGE],
           scene->imu.value[INS_SENSOR_GYRO][INS_KIND_RANGE], sizeof(double[3]));
    memcpy(out->imu.value[INS_SENSOR_ACCEL][INS_KIND_RANGE],
           scene->imu.value[INS_SENSOR_ACCEL][INS_KIND_RANGE], sizeof(double[3]));
}

/* ---- exact linear prediction ---- */

void mc_predict_free(mc_predict *p)
{
    if (p == NULL) {
        return;
    }
    free(p->var_m2);
    p->var_m2 = NULL;
    free(p->mean_m);
    p->mean_m = NULL;
}

double mc_predict_mean(const mc_predict *p, size_t term, size_t k, int chan)
{
    if (p->mean_m == NULL) {
        return isfinite(mc_predict_var(p, term, k, chan)) ? 0.0 : NAN;
    }
    return p->mean_m[(term * p->n + k) * MC_N_CHAN + (size_t)chan];
}

double mc_predict_mean_total(const mc_predict *p, size_t k, int chan)
{
    double m = 0.0;
    for (size_t i = 0; i < p->n_terms; ++i) {
        m += mc_predict_mean(p, i, k, chan);
    }
    return m;
}

const char *mc_predict_term_file(const mc_scene *sc, const mc_predict_term *t)
{
    if (t->kind == NULL || t->init_row != 0 || t->odo_row != 0 || t->gnss_row != 0) {
        return sc->path;
    }
    const int kalibr = t->kind->id == INS_KIND_WHITE || t->kind->id == INS_KIND_RRW;
    if (kalibr && sc->kalibr_path[0] != '\0') {
        return sc->kalibr_path;
    }
    return sc->imu_path[0] != '\0' ? sc->imu_path : sc->path;
}

int mc_predict_term_fixed(const mc_predict_term *t)
{
    return (t->kind != NULL && t->kind->fixed) || t->odo_row == MC_ODO_TERM_SLIP;
}

int mc_predict_any_fixed(const mc_predict *p)
{
    for (size_t i = 0; i < p->n_terms; ++i) {
        if (mc_predict_term_fixed(&p->terms[i])) {
            return 1;
        }
    }
    return 0;
}

double mc_predict_var(const mc_predict *p, size_t term, size_t k, int chan)
{
    return p->var_m2[(term * p->n + k) * MC_N_CHAN + (size_t)chan];
}

double mc_predict_sigma_total(const mc_predict *p, size_t k, int chan)
{
    double v = 0.0;
    for (size_t i = 0; i < p->n_terms; ++i) {
        v += mc_predict_var(p, i, k, chan);
    }
    return sqrt(v);
}

void mc_predict_sigma_series(const mc_predict *p, double *sigma)
{
    for (size_t k = 0; k < p->n; ++k) {
        for (int c = 0; c < MC_N_CHAN; ++c) {
            sigma[k * MC_N_CHAN + (size_t)c] = mc_predict_sigma_total(p, k, c);
        }
    }
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The tangent-linear model of the scene's mechanism about the prepared input's IMU samples. */
static ins_linear *model_of(const traj_nav_input *nav, ins_err *err)
{
    ins_strapdown_cfg sd;
    traj_nav_strapdown_cfg(nav, 1, &sd);
    return ins_linear_new(&sd, &nav->x0, nav->n, nav->tr->gyro_radps, nav->f_b_mps2, err);
}

/* The variance below which a negative channel variance is round-off (m², a 1 µm σ): a term
 * the pre-period removes (a turn-on bias) has a covariance that is a difference of sums of its
 * weights, 0 in exact arithmetic, and may come out as -1e-17 m²; it is 0, as its 1σ. A
 * variance below -VAR_ROUNDOFF_M2 stays negative (its σ NaN, '-'): a defect to see. */
#define VAR_ROUNDOFF_M2 1e-12

static double var_of(double v_m2)
{
    return v_m2 < 0.0 && v_m2 >= -VAR_ROUNDOFF_M2 ? 0.0 : v_m2;
}

/* Channel variances from the 9×9 covariance p at sample k, scaled by s. */
static void channel_vars(const double *p, double yaw, double s, double *v)
{
    const double c = cos(yaw), sn = sin(yaw);
    const double pnn = p[0], pne = p[1], pee = p[10], pdd = p[20];
    v[MC_CHAN_NORTH] = var_of(s * pnn);
    v[MC_CHAN_EAST] = var_of(s * pee);
    v[MC_CHAN_DOWN] = var_of(s * pdd);
    v[MC_CHAN_ALONG] = var_of(s * (c * c * pnn + 2 * c * sn * pne + sn * sn * pee));
    v[MC_CHAN_CROSS] = var_of(s * (sn * sn * pnn - 2 * c * sn * pne + c * c * pee));
}

/* A scene on another mechanism gets the Euler mechanism's tangent (ins/LINEAR.md). */
static void mechanism_note(const mc_scene *sc, char *note, size_t size)
{
    snprintf(note, size, "%s",
             sc->mechanism != MC_MECH_EULER
                 ? "note: the exact prediction linearises the Euler mechanism; this scene runs "
                   "another one, which agrees with it to the integration error only\n"
                 : "");
}

/* Unit-level statistics per kind, made on first use. */
typedef struct cov_cache {
    int made[INS_N_KINDS];
    ins_lin_noise_cov cov[INS_N_KINDS];
} cov_cache;

/*
 * The statistics of term t at unit level: made once per kind (cc), or, for a
 * kind whose statistics follow the axis's signal, for this term into *own
 * (freed by the caller). *cov points at the one to use.
 */
static ins_status unit_cov(const ins_noise_cfg *nc, const mc_predict_term *t, mc_pink_kind pink,
                           const ins_axis_signal *sig, cov_cache *cc, ins_lin_noise_cov *own,
                           const ins_lin_noise_cov **cov, ins_err *err)
{
    const size_t ki = (size_t)t->kind->id;
    /* the 1/f statistics are those of the scene's generator (FFT record or filter bank) */
    if (t->kind->uses_signal || t->kind->param_kind) { /* per axis: its signal or parameter */
        *cov = own;
        return t->kind->cov(nc, (ins_pink_gen)pink, sig, 1.0, own, err);
    }
    if (!cc->made[ki]) {
        ins_status st = t->kind->cov(nc, (ins_pink_gen)pink, sig, 1.0, &cc->cov[ki], err);
        if (st != INS_OK) {
            return st;
        }
        cc->made[ki] = 1;
    }
    *cov = &cc->cov[ki];
    return INS_OK;
}

/* Channel values of the position part of the 9-vector x at heading yaw. */
static void channel_means(const double *x, double yaw, double s, double *m)
{
    const double c = cos(yaw), sn = sin(yaw);
    m[MC_CHAN_NORTH] = s * x[0];
    m[MC_CHAN_EAST] = s * x[1];
    m[MC_CHAN_DOWN] = s * x[2];
    m[MC_CHAN_ALONG] = s * (c * x[0] + sn * x[1]);
    m[MC_CHAN_CROSS] = s * (-sn * x[0] + c * x[1]);
}

/*
 * A fixed term: variance 0, mean = value × the response to its unit-value
 * shape (cov->shape, ins_linear_state_mean); x scratch of 9n (the 81n of p).
 */
static ins_status fixed_mean(const ins_linear *lin, const mc_ekf_model *ekf, const traj *tr,
                             unsigned u, const ins_lin_noise_cov *cov, double value, double *x,
                             double *var, double *mean, ins_err *err)
{
    ins_status st = ekf != NULL ? mc_ekf_imu_state_mean(ekf, u, cov->shape, x, err)
                                : ins_linear_state_mean(lin, u, cov->shape, x, err);
    for (size_t k = 0; k < tr->n && st == INS_OK; ++k) {
        for (int c = 0; c < MC_N_CHAN; ++c) {
            var[k * MC_N_CHAN + (size_t)c] = 0.0;
        }
        channel_means(x + 9 * k, tr->att_rad[3 * k + 2], value, mean + k * MC_N_CHAN);
    }
    return st;
}

/* The factor of a random term's unit-level variance: level²/copies (independent kinds average
 * over the redundant copies). */
static double term_var_scale(const mc_predict_term *t, double copies)
{
    /* B = σ_BIS·(1/0.664): the budget's rounding of the level, kept (golden outputs) */
    const double level = t->value * (1.0 / t->kind->value_per_level);
    const double n_avg = t->kind->shared ? 1.0 : copies;
    return level * level / n_avg;
}

static ins_status term_vars(const ins_linear *lin, const mc_ekf_model *ekf, const ins_noise_cfg *nc,
                            const traj *tr, const mc_predict_term *t, mc_pink_kind pink,
                            double copies, const ins_axis_signal *sig, cov_cache *cc, double *p,
                            double *var, double *mean, ins_err *err)
{
    const size_t n = tr->n;
    if (t->kind->cov == NULL) {
        for (size_t i = 0; i < n * MC_N_CHAN; ++i) {
            var[i] = NAN;
            if (mean != NULL) {
                mean[i] = NAN; /* no statistics (the temperature ramp): the Monte Carlo only */
            }
        }
        return INS_OK;
    }
    ins_lin_noise_cov own = {0};
    const ins_lin_noise_cov *cov = NULL;
    ins_status st = unit_cov(nc, t, pink, sig, cc, &own, &cov, err);
    const unsigned u = t->kind->sensor[t->sensor].linear_input + t->axis;
    if (st == INS_OK && t->kind->fixed) {
        st = fixed_mean(lin, ekf, tr, u, cov, t->value, p, var, mean, err);
        ins_lin_cov_free(&own);
        return st;
    }
    if (st == INS_OK) {
        st = ekf != NULL ? mc_ekf_imu_state_cov(ekf, u, cov, p, err)
                         : ins_linear_state_cov(lin, u, cov, p, err);
    }
    ins_lin_cov_free(&own);
    if (st != INS_OK) {
        return st;
    }
    const double scale = term_var_scale(t, copies);
    for (size_t k = 0; k < n; ++k) {
        channel_vars(p + 81 * k, tr->att_rad[3 * k + 2], scale, var + k * MC_N_CHAN);
    }
    return INS_OK;
}

/*
 * The exact variance of initial-error term t (P_K = Φ_K·P0·Φ_Kᵀ,
 * ins_linear_initial_cov) with P0 its single scene's covariance at the
 * true initial heading.
 */
static ins_status init_vars(const ins_linear *lin, const mc_ekf_model *ekf, const mc_scene *scene,
                            const traj *tr, const mc_predict_term *t, double *p, double *var,
                            ins_err *err)
{
    mc_scene single;
    mc_predict_single_scene(scene, t, &single);
    const int height_truth = (mc_mode_of(scene->nav_mode)->flags & MC_MODE_HEIGHT_TRUTH) != 0;
    ins_status st;
    if (single.initial.bias_on) { /* [δx0; b] mapped through [Φ_K G_K] */
        double p0[INS_INIT_NF * INS_INIT_NF];
        ins_init_cov_lin_full(&single.initial, tr->att_rad[2], p0);
        for (int i = 0; i < INS_INIT_NF && height_truth; ++i) {
            p0[INS_INIT_NF * i + 2] = p0[INS_INIT_NF * 2 + i] = 0.0;
        }
        if (ekf != NULL) { /* the filter's analysis maps the 9 states only */
            for (size_t i = 0; i < tr->n * MC_N_CHAN; ++i) {
                var[i] = NAN;
            }
            return INS_OK;
        }
        st = ins_linear_handover_cov(lin, p0, p, err);
    } else {
        double p0[81];
        ins_init_cov_lin(&single.initial, tr->att_rad[2], p0);
        for (int i = 0; i < 9 && height_truth; ++i) { /* e.g. ins_dr.h */
            p0[9 * i + 2] = p0[9 * 2 + i] = 0.0;
        }
        st = ekf != NULL ? mc_ekf_initial_cov(ekf, p0, p, err)
                         : ins_linear_initial_cov(lin, p0, p, err);
    }
    for (size_t k = 0; k < tr->n && st == INS_OK; ++k) {
        channel_vars(p + 81 * k, tr->att_rad[3 * k + 2], 1.0, var + k * MC_N_CHAN);
    }
    return st;
}

/* The result arrays of p (p->n, p->terms set): var_m2, and mean_m when a term is fixed. */
static ins_status predict_alloc(mc_predict *p, ins_err *err)
{
    const size_t len = (p->n_terms ? p->n_terms : 1) * p->n * MC_N_CHAN;
    p->var_m2 = malloc(len * sizeof *p->var_m2);
    if (mc_predict_any_fixed(p)) {
        p->mean_m = calloc(len, sizeof *p->mean_m);
        if (p->mean_m == NULL) {
            free(p->var_m2);
            p->var_m2 = NULL;
        }
    }
    if (p->var_m2 == NULL) {
        ins_err_set(err, "exact prediction of %zu samples: out of memory", p->n);
        return INS_ERR_NOMEM;
    }
    return INS_OK;
}

/* An odometry term's variances (NaN: quantization, no prediction) from the models odo. */
/* The slip and model term: variance 0, mean the noise-free run's error (mc_odo_slip_error); ne
 * scratch. */
static ins_status slip_vars(const mc_scene *scene, const mc_odo_models *odo, const traj *tr,
                            double yaw0_rad, double *ne, double *var, double *mean, ins_err *err)
{
    const ins_status st = mc_odo_slip_error(scene, odo, tr, yaw0_rad, ne, err);
    for (size_t k = 0; k < tr->n && st == INS_OK; ++k) {
        const double x[3] = {ne[2 * k], ne[2 * k + 1], 0.0}; /* down: the truth's */
        channel_means(x, tr->att_rad[3 * k + 2], 1.0, mean + k * MC_N_CHAN);
        for (int c = 0; c < MC_N_CHAN; ++c) {
            var[k * MC_N_CHAN + (size_t)c] = 0.0;
        }
    }
    return st;
}

static ins_status odo_vars(const mc_scene *scene, const mc_odo_models *odo, const mc_ekf_model *ekf,
                           const traj *tr, const mc_predict_term *t, double *p, double *var,
                           ins_err *err)
{
    ins_status st = ekf != NULL ? mc_ekf_odo_state_cov(scene, ekf, t, p, err)
                                : mc_odo_term_state_cov(scene, odo, t, p, err);
    for (size_t k = 0; k < tr->n; ++k) {
        if (st == INS_OK) {
            channel_vars(p + 81 * k, tr->att_rad[3 * k + 2], t->value * t->value,
                         var + k * MC_N_CHAN);
        } else {
            for (int c = 0; c < MC_N_CHAN; ++c) {
                var[k * MC_N_CHAN + (size_t)c] = NAN;
            }
        }
    }
    return st == INS_ERR_INPUT ? INS_OK : st;
}

/* The true signal (and parameter) a noise term's statistics follow (ins_noise_kinds.h). */
static ins_axis_signal term_signal(const mc_scene *scene, const mc_predict_term *t,
                                   const double *const truth[INS_N_SENSORS],
                                   double rest[INS_N_SENSORS][3])
{
    ins_axis_signal sig =
        ins_noise_kind_term_signal(t->kind, t->sensor, t->axis, truth, rest, &scene->imu);
    /* what the nonlinearity rectifies of the vibration, as mc_imu_gen.c */
    const int from = t->kind->signal_accel ? INS_SENSOR_ACCEL : (int)t->sensor;
    sig.mean_sq = mc_vibration_mean_square(&scene->vibration, (ins_sensor)from,
                                           (t->axis + t->kind->signal_shift) % 3u);
    return sig;
}

/* Every term's variances (and means) into p from the model lin about nav (a dead-reckoning
 * scene: odo's models, lin its IMU one; an ekf scene: the closed loop's ekf, lin NULL). */
static ins_status predict_terms(mc_predict *p, const mc_scene *scene, const traj *tr,
                                const traj_nav_input *nav, const ins_linear *lin,
                                const mc_odo_models *odo, const mc_ekf_model *ekf,
                                const ins_noise_cfg *nc, const mc_predict_stop *stop, ins_err *err)
{
    /* the true signals and what the pre-period sees at rest (signal kinds, ins_noise_kinds.h) */
    const double grav_n_mps2[3] = {0.0, 0.0, nav->g_mps2};
    double rest[INS_N_SENSORS][3];
    ins_imu_rest(nav->x0.att_rad, grav_n_mps2, rest[INS_SENSOR_GYRO], rest[INS_SENSOR_ACCEL]);
    const double *truth[INS_N_SENSORS] = {tr->gyro_radps, nav->f_b_mps2};
    const size_t n = tr->n;
    double *pc = malloc(n * 81 * sizeof *pc);
    if (pc == NULL) {
        ins_err_set(err, "exact prediction of %zu samples: out of memory", n);
        return INS_ERR_NOMEM;
    }
    cov_cache cc;
    memset(&cc, 0, sizeof cc);
    ins_status st = INS_OK;
    const double copies = scene->imu.redundancy >= 1 ? (double)scene->imu.redundancy : 1.0;
    for (size_t i = 0; i < p->n_terms && st == INS_OK; ++i) {
        const mc_predict_term *t = &p->terms[i];
        double *var = p->var_m2 + i * n * MC_N_CHAN;
        if (mc_predict_stop_asked(stop)) {
            st = INS_CANCELLED;
            break;
        }
        if (t->init_row != 0) {
            st = init_vars(lin, ekf, scene, tr, t, pc, var, err);
            continue;
        }
        if (t->odo_row == MC_ODO_TERM_SLIP) {
            st = slip_vars(scene, odo, tr, nav->x0.att_rad[2], pc, var,
                           p->mean_m + i * n * MC_N_CHAN, err);
            continue;
        }
        if (t->odo_row != 0) {
            st = odo_vars(scene, odo, ekf, tr, t, pc, var, err);
            continue;
        }
        if (t->gnss_row != 0) {
            st = ekf != NULL ? mc_ekf_gnss_state_cov(scene, ekf, t, pc, err) : INS_ERR_INPUT;
            for (size_t k = 0; k < n && st == INS_OK; ++k) {
                channel_vars(pc + 81 * k, tr->att_rad[3 * k + 2], 1.0, var + k * MC_N_CHAN);
            }
            continue;
        }
        const ins_axis_signal sig = term_signal(scene, t, truth, rest);
        st = term_vars(lin, ekf, nc, tr, t, scene->pink, copies, &sig, &cc, pc, var,
                       p->mean_m != NULL ? p->mean_m + i * n * MC_N_CHAN : NULL, err);
        if (st == INS_ERR_INPUT && err != NULL) { /* a term the IMU cannot give statistics */
            ins_err why = *err;
            ins_err_set(err, "%s: %s: %s", mc_predict_term_file(scene, t), t->name, why.msg);
        }
    }
    for (size_t i = 0; i < INS_N_KINDS; ++i) {
        if (cc.made[i]) {
            ins_lin_cov_free(&cc.cov[i]);
        }
    }
    free(pc);
    return st;
}

/*
 * With a vibration (motion of the IMU, doc/DESIGN.md "Vibration") the prediction holds only what
 * a nonlinearity rectifies of it: appended to the note (it fits beside every other one).
 */
static void vibration_note(const mc_scene *scene, char *note, size_t size)
{
    const mc_vibration *v = &scene->vibration;
    if (v->band_hz[1] > 0.0 || v->n_sines > 0) {
        const size_t used = strnlen(note, size);
        snprintf(note + used, size - used, "%s",
                 "note: vibration: only its rectified bias is predicted\n");
    }
}

/* The note under the table: the mechanism's, or that of the closed loop (cl) or dead reckoning;
 * then the vibration's. */
static void predict_note(const mc_scene *scene, int cl, int dr, char *note, size_t size)
{
    mechanism_note(scene, note, size);
    if (cl) {
        snprintf(note, size,
                 "note: ekf: the covariance analysis of the closed loop, the filter tuned for the "
                 "whole scene and its gains fixed along its noise-free run (doc/ekf.md); at the "
                 "last sample only\n");
    }
    if (dr) {
        snprintf(note, size,
                 "note: dead reckoning: the exact prediction linearises its 2-D recursion about "
                 "the noise-free run (tyre slip included, doc/odometry.md); tick and steering "
                 "quantization approximately (uniform rounding)\n");
    }
    vibration_note(scene, note, size);
}

ins_status mc_predict_run(const mc_scene *scene, const traj *tr, mc_predict *out, ins_err *err)
{
    return mc_predict_run_at(scene, tr, NULL, 0, out, err);
}

ins_status mc_predict_run_at(const mc_scene *scene, const traj *tr, const size_t *steps,
                             size_t n_steps, mc_predict *out, ins_err *err)
{
    return mc_predict_run_until(scene, tr, steps, n_steps, NULL, out, err);
}

int mc_predict_stop_asked(const mc_predict_stop *stop)
{
    return stop != NULL && stop->should_stop != NULL && stop->should_stop(stop->ctx) != 0;
}

/* The status of a prediction that ends with st (INS_CANCELLED: its message). */
static ins_status predict_end(const mc_scene *scene, ins_status st, ins_err *err)
{
    if (st == INS_CANCELLED) {
        ins_err_set(err, "%s: the exact linear prediction stopped before its end (on request)",
                    scene->path);
    }
    return st;
}

ins_status mc_predict_run_until(const mc_scene *scene, const traj *tr, const size_t *steps,
                                size_t n_steps, const mc_predict_stop *stop, mc_predict *out,
                                ins_err *err)
{
    const mc_mode *mode = mc_mode_of(scene->nav_mode);
    if (!(mc_mode_flags(mode, scene) & (MC_MODE_LINEAR | MC_MODE_COVARIANCE))) { /* not linear */
        ins_err_set(err, "%s: navigation mode %s has no exact linear prediction: %s", scene->path,
                    mode->name, mode->no_linear_refusal);
        return INS_ERR_INPUT;
    }
    if (mc_predict_stop_asked(stop)) {
        return predict_end(scene, INS_CANCELLED, err);
    }
    const double t0 = now_s();
    ins_noise_cfg nc;
    ins_err e;
    if (ins_noise_cfg_init(&nc, 1.0 / tr->dt_s, scene->record_s, scene->pre_period_s, tr->n, &e) !=
        INS_OK) {
        ins_err_set(err, "%s: noise: %s (trajectory %s)", scene->path, e.msg,
                    scene->trajectory_path);
        return INS_ERR_INPUT;
    }
    mc_predict p;
    memset(&p, 0, sizeof p);
    p.n = tr->n;
    p.n_terms = mc_predict_terms(scene, p.terms, MC_PREDICT_MAX_TERMS);
    traj_nav_input nav;
    ins_status st = traj_nav_input_make(tr, (traj_gravity)scene->gravity_on, &nav, err);
    if (st != INS_OK) {
        return st;
    }
    mc_odo_models odo;
    memset(&odo, 0, sizeof odo);
    mc_ekf_model ekf;
    memset(&ekf, 0, sizeof ekf);
    /* a filter: the covariance analysis of its closed loop (mc_predict_ekf.h); a linear mode
       that reads the odometry is dead reckoning: its own recursion linearised
       (mc_predict_odo.h); the others the strap-down mechanism */
    const int cl = (mc_mode_flags(mode, scene) & MC_MODE_COVARIANCE) != 0;
    const int dr = !cl && (mode->needs & MC_NEEDS_ODO) != 0;
    ins_linear *lin = NULL;
    if (cl) {
        st = mc_ekf_model_make(scene, &nav, steps, n_steps, &ekf, err);
    } else if (dr) {
        st = mc_odo_models_make(scene, &nav, &odo, err);
        lin = odo.imu;
    } else {
        lin = model_of(&nav, err);
    }
    if (!cl) {
        st = lin == NULL ? (st != INS_OK ? st : INS_ERR_NUMERIC) : INS_OK;
    }
    ekf.stop = stop; /* the closed loop's weighted sums poll it too */
    st = st == INS_OK ? predict_alloc(&p, err) : st;
    if (st == INS_OK) {
        st = predict_terms(&p, scene, tr, &nav, lin, cl ? &ekf.odo : &odo, cl ? &ekf : NULL, &nc,
                           stop, err);
    }
    traj_nav_input_free(&nav);
    mc_ekf_model_free(&ekf);
    if (dr) {
        mc_odo_models_free(&odo);
    } else {
        ins_linear_free(lin);
    }
    if (st != INS_OK) {
        mc_predict_free(&p);
        return predict_end(scene, st, err);
    }
    p.wall_s = now_s() - t0;
    predict_note(scene, cl, dr, p.note, sizeof p.note);
    *out = p;
    return INS_OK;
}

ins_status mc_predict_none(const mc_scene *scene, const traj *tr, mc_predict *out, ins_err *err)
{
    mc_predict p;
    memset(&p, 0, sizeof p);
    p.n = tr->n;
    p.n_terms = mc_predict_terms(scene, p.terms, MC_PREDICT_MAX_TERMS);
    const size_t len = (p.n_terms ? p.n_terms : 1) * tr->n * MC_N_CHAN;
    p.var_m2 = malloc(len * sizeof *p.var_m2);
    if (p.var_m2 == NULL) {
        ins_err_set(err, "out of memory for %zu samples", tr->n);
        return INS_ERR_NOMEM;
    }
    for (size_t i = 0; i < len; ++i) {
        p.var_m2[i] = NAN;
    }
    mechanism_note(scene, p.note, sizeof p.note);
    *out = p;
    return INS_OK;
}

/* ---- report ---- */

int mc_predict_by_key_desc(const void *a, const void *b)
{
    const mc_predict_sort_item *x = a, *y = b;
    if (x->key != y->key) {
        return (x->key < y->key) - (x->key > y->key);
    }
    return (x->row > y->row) - (x->row < y->row);
}

/* Row i (a term) or the total (all) at sample k, without its closed form. */
static void row_values(const mc_predict *p, size_t i, int all, size_t k, mc_predict_row *r)
{
    r->name = all ? "all" : p->terms[i].name;
    r->label = all ? "all" : p->terms[i].label;
    r->fixed = !all && mc_predict_term_fixed(&p->terms[i]);
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const double tot = mc_predict_sigma_total(p, k, c);
        const double mean = all ? mc_predict_mean_total(p, k, c) : mc_predict_mean(p, i, k, c);
        /* a fixed term's σ is 0 where its mean is predicted, none (NaN) where it is not */
        const double fixed_s = isfinite(mean) ? 0.0 : NAN;
        const double s = all ? tot : r->fixed ? fixed_s : sqrt(mc_predict_var(p, i, k, c));
        r->sigma_m[c] = s;
        r->mean_m[c] = mean;
        r->share[c] = !r->fixed && tot > 0.0 ? s * s / (tot * tot) : NAN;
    }
}

size_t mc_predict_rows(const mc_predict *p, const mc_scene *sc, const traj *tr, size_t k,
                       mc_predict_row *rows)
{
    mc_predict_sort_item items[MC_PREDICT_MAX_TERMS];
    for (size_t i = 0; i < p->n_terms; ++i) {
        const double v = mc_predict_var(p, i, k, MC_CHAN_CROSS);
        items[i] = (mc_predict_sort_item){i, isfinite(v) ? v : -1.0};
    }
    qsort(items, p->n_terms, sizeof items[0], mc_predict_by_key_desc);
    for (size_t j = 0; j <= p->n_terms; ++j) {
        const int all = (j == p->n_terms);
        const size_t i = all ? 0 : items[j].row;
        mc_predict_row *r = &rows[j];
        row_values(p, i, all, k, r);
        mc_scene single;
        if (!all) {
            mc_predict_single_scene(sc, &p->terms[i], &single);
        }
        mc_closed_form_mode(all ? sc : &single, tr, k, r->cf_sigma_m);
        /* a residual bias has no closed-form row (the closed forms cover the 9 states) */
        const unsigned ir = all ? 0 : p->terms[i].init_row;
        const int bias_row = ir > INS_INIT_NX && ir <= INS_INIT_NF;
        const int has_cf =
            all || (p->terms[i].kind == NULL && !bias_row) ||
            (p->terms[i].kind != NULL &&
             mc_closed_form_has(p->terms[i].kind, p->terms[i].sensor, p->terms[i].axis));
        for (int c = 0; c < MC_N_CHAN && !has_cf; ++c) {
            r->cf_sigma_m[c] = NAN;
        }
    }
    return p->n_terms + 1;
}

ins_status mc_predict_term_stats(const mc_scene *scene, const traj_nav_input *nav,
                                 const ins_noise_cfg *nc, const mc_predict_term *t,
                                 ins_lin_noise_cov *cov, unsigned *u, double *scale, ins_err *err)
{
    if (t->init_row != 0 || t->odo_row != 0 || t->kind == NULL || t->kind->cov == NULL) {
        ins_err_set(err,
                    "%s: no sequence statistics (an initial error, an odometry term, or "
                    "a term with no exact prediction)",
                    t->name);
        return INS_ERR_INPUT;
    }
    const double grav_n_mps2[3] = {0.0, 0.0, nav->g_mps2};
    double rest[INS_N_SENSORS][3];
    ins_imu_rest(nav->x0.att_rad, grav_n_mps2, rest[INS_SENSOR_GYRO], rest[INS_SENSOR_ACCEL]);
    const double *truth[INS_N_SENSORS] = {nav->tr->gyro_radps, nav->f_b_mps2};
    const ins_axis_signal sig = term_signal(scene, t, truth, rest);
    ins_status st = t->kind->cov(nc, (ins_pink_gen)scene->pink, &sig, 1.0, cov, err);
    if (st != INS_OK) {
        return st;
    }
    *u = t->kind->sensor[t->sensor].linear_input + t->axis;
    const double copies = scene->imu.redundancy >= 1 ? (double)scene->imu.redundancy : 1.0;
    *scale = t->kind->fixed ? t->value : term_var_scale(t, copies);
    return INS_OK;
}
