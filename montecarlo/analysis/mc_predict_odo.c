/* mc_predict_odo.c - the exact linear prediction of dead reckoning (see mc_predict_odo.h). */
#include "mc_predict_odo.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_dr.h"
#include "mc_odo_truth.h"

/* Append one odometry term. */
static size_t odo_term(mc_predict_term *terms, size_t n, size_t max, unsigned row, double value,
                       const char *name)
{
    if (value == 0.0) {
        return n;
    }
    mc_predict_term *t = mc_predict_term_add(terms, &n, max, "", name, value);
    if (t != NULL) {
        t->odo_row = row;
    }
    return n;
}

size_t mc_odo_terms(const mc_scene *scene, mc_predict_term *terms, size_t n, size_t max)
{
    const int ekf = scene->nav_mode == MC_NAV_EKF;
    if (scene->nav_mode != MC_NAV_DEAD_RECKONING && !ekf) {
        return n;
    }
    const ins_odo_model *m = &scene->odo;
    /* the ekf reads the rear wheel speed only (doc/ekf.md): no steering rows */
    const int mean = !ekf && m->speed == INS_ODO_SPEED_MEAN;
    const int steer = !ekf && m->heading == INS_ODO_HEADING_STEERING;
    n = odo_term(terms, n, max, MC_ODO_TERM_RADIUS_REAR, m->radius_sigma, "wheel radius");
    n = odo_term(terms, n, max, MC_ODO_TERM_SPEED_NOISE, m->speed_noise_mps, "wheel speed noise");
    /* quantization: the 1σ of a uniform error of one tick (one LSB), sqrt(1/12) of it */
    const double tick_m = m->ticks_per_rev > 0
                              ? 2.0 * 3.14159265358979323846 * m->wheel_radius_m / m->ticks_per_rev
                              : 0.0;
    n = odo_term(terms, n, max, MC_ODO_TERM_TICKS, tick_m / sqrt(12.0), "wheel ticks");
    if (steer || mean) { /* the mean speed reads the steering angle too */
        n = odo_term(terms, n, max, MC_ODO_TERM_STEER_OFFSET, m->steer_offset_rad, "steer offset");
        n = odo_term(terms, n, max, MC_ODO_TERM_STEER_RATIO, m->steer_ratio_sigma, "steer ratio");
        n = odo_term(terms, n, max, MC_ODO_TERM_STEER_RES, m->steer_resolution_rad / sqrt(12.0),
                     "steer resolution");
    }
    /* the noise-free run's error (the tyre slip and the kinematic model's own error, both
       deterministic) as a fixed row of dead reckoning, always (value 1: a flag); the ekf's
       per-source budget is of σ: the slip stays in every row, as a property of the tyre */
    return ekf ? n : odo_term(terms, n, max, MC_ODO_TERM_SLIP, 1.0, "slip and model");
}

void mc_odo_single_odo(const mc_scene *scene, const mc_predict_term *t, mc_scene *out)
{
    const ins_odo_model *m = &scene->odo;
    if (scene->nav_mode == MC_NAV_FREE_INERTIAL) {
        return; /* no odometry runs */
    }
    ins_dr_nominal_model(m, &out->odo);
    switch (t != NULL ? t->odo_row : 0u) {
    case MC_ODO_TERM_RADIUS_REAR: /* one draw per axle, one key */
        out->odo.radius_sigma = m->radius_sigma;
        break;
    case MC_ODO_TERM_SPEED_NOISE:
        out->odo.speed_noise_mps = m->speed_noise_mps;
        break;
    case MC_ODO_TERM_TICKS:
        out->odo.ticks_per_rev = m->ticks_per_rev;
        break;
    case MC_ODO_TERM_STEER_OFFSET:
        out->odo.steer_offset_rad = m->steer_offset_rad;
        break;
    case MC_ODO_TERM_STEER_RATIO:
        out->odo.steer_ratio_sigma = m->steer_ratio_sigma;
        break;
    case MC_ODO_TERM_STEER_RES:
        out->odo.steer_resolution_rad = m->steer_resolution_rad;
        break;
    default:
        break;
    }
}

void mc_odo_models_free(mc_odo_models *m)
{
    ins_linear_free(m->imu);
    ins_linear_free(m->odo);
    ins_odo_truth_free(&m->truth);
    free(m->buf);
    memset(m, 0, sizeof *m);
}

ins_status mc_odo_models_make(const mc_scene *scene, const traj_nav_input *nav, mc_odo_models *m,
                              ins_err *err)
{
    memset(m, 0, sizeof *m);
    const traj *tr = nav->tr;
    const size_t n = nav->n;
    ins_odo_model nom;
    ins_dr_nominal_model(&scene->odo, &nom);
    ins_status st = mc_odo_truth_of(scene->nav_mode, &nom, tr, n, &m->truth, err);
    if (st != INS_OK) {
        return st;
    }
    m->buf = malloc(3 * n * sizeof(double));
    if (m->buf == NULL) {
        mc_odo_models_free(m);
        ins_err_set(err, "dead-reckoning prediction of %zu samples: out of memory", n);
        return INS_ERR_NOMEM;
    }
    m->nominal.interval_mps[INS_ODO_REAR] = m->buf;
    m->nominal.interval_mps[INS_ODO_FRONT] = m->buf + n;
    m->nominal.steer_wheel_rad = m->buf + 2 * n;
    ins_odo_measure(&nom, &m->truth, nav->g_mps2, scene->seed, 0, &m->nominal);
    const double yaw0 = nav->x0.att_rad[2];
    m->imu = ins_dr_linear_new(&nom, n, nav->dt_s, tr->gyro_radps, &m->nominal, yaw0, INS_DR_IN_IMU,
                               err);
    if (m->imu != NULL) {
        m->odo = ins_dr_linear_new(&nom, n, nav->dt_s, tr->gyro_radps, &m->nominal, yaw0,
                                   INS_DR_IN_ODO, err);
    }
    if (m->odo == NULL) {
        mc_odo_models_free(m);
        return INS_ERR_NUMERIC;
    }
    return INS_OK;
}

/* A rank-one statistics of unit shape f(k) into cov. */
static ins_status shape_cov(const mc_odo_models *m, int which, ins_lin_noise_cov *cov, ins_err *err)
{
    const size_t n = m->truth.n;
    double *shape = calloc(n, sizeof(double));
    if (shape == NULL) {
        ins_err_set(err, "dead-reckoning prediction of %zu samples: out of memory", n);
        return INS_ERR_NOMEM;
    }
    const ins_odo_meas *nm = &m->nominal;
    for (size_t k = 0; k < n; ++k) {
        switch (which) {
        case MC_ODO_TERM_RADIUS_REAR:
            shape[k] = nm->interval_mps[INS_ODO_REAR][k];
            break;
        case MC_ODO_TERM_STEER_OFFSET:
        case MC_ODO_TERM_STEER_RES:
            shape[k] = 1.0;
            break;
        default: /* MC_ODO_TERM_STEER_RATIO */
            shape[k] = nm->steer_wheel_rad[k];
            break;
        }
    }
    memset(cov, 0, sizeof *cov);
    cov->n = n;
    cov->shape = shape;
    return INS_OK;
}

/* The mean speed's radius terms: half of each axle's (the front's along cos δ̄). */
static ins_status mean_radius_cov(const ins_odo_model *om, const mc_odo_models *m, int axle,
                                  ins_lin_noise_cov *cov, ins_err *err)
{
    ins_status st = shape_cov(m, MC_ODO_TERM_RADIUS_REAR, cov, err);
    const ins_odo_meas *nm = &m->nominal;
    for (size_t k = 0; k < cov->n && st == INS_OK; ++k) {
        const double d =
            k > 0 ? 0.5 * (nm->steer_wheel_rad[k - 1] + nm->steer_wheel_rad[k]) / om->steering_ratio
                  : 0.0;
        cov->shape[k] = axle == INS_ODO_REAR ? 0.5 * cov->shape[k]
                                             : 0.5 * nm->interval_mps[INS_ODO_FRONT][k] * cos(d);
    }
    return st;
}

/* One statistics of term t (the mean speed's radius: axle's half) into *cov, its column *u. */
static ins_status term_cov(const mc_scene *scene, const mc_odo_models *m, const mc_predict_term *t,
                           int axle, ins_lin_noise_cov *cov, unsigned *u, ins_err *err)
{
    const int mean = scene->odo.speed == INS_ODO_SPEED_MEAN;
    *u = INS_DR_LIN_SPEED;
    switch (t->odo_row) {
    case MC_ODO_TERM_RADIUS_REAR:
        return mean ? mean_radius_cov(&scene->odo, m, axle, cov, err)
                    : shape_cov(m, MC_ODO_TERM_RADIUS_REAR, cov, err);
    case MC_ODO_TERM_SPEED_NOISE:
        memset(cov, 0, sizeof *cov);
        cov->n = m->truth.n;
        cov->n_r = 1;
        cov->r = malloc(sizeof(double));
        if (cov->r == NULL) {
            ins_err_set(err, "out of memory");
            return INS_ERR_NOMEM;
        }
        /* the mean speed: (n_r + n_f·cos δ̄)/2, taken as var/2 (cos δ̄ ≈ 1) */
        cov->r[0] = mean ? 0.5 : 1.0;
        return INS_OK;
    case MC_ODO_TERM_TICKS: {
        /* approximate: the counted distance's error e_k uniform and white, so the interval
         * speed's (e_k − e_k−1)/dt is MA(1) as ins_lin_cov_quant (conservative: e_0 is 0) */
        const double fs = 1.0 / m->truth.dt_s;
        memset(cov, 0, sizeof *cov);
        cov->n = m->truth.n;
        cov->n_r = 2;
        cov->r = malloc(2 * sizeof(double));
        if (cov->r == NULL) {
            ins_err_set(err, "out of memory");
            return INS_ERR_NOMEM;
        }
        const double half = mean ? 0.5 : 1.0; /* two axles' independent counts, averaged */
        cov->r[0] = 2.0 * fs * fs * half;
        cov->r[1] = -fs * fs * half;
        return INS_OK;
    }
    case MC_ODO_TERM_STEER_OFFSET:
    case MC_ODO_TERM_STEER_RATIO:
    case MC_ODO_TERM_STEER_RES: /* approximate: the rounding error a constant (steady steering) */
        *u = INS_DR_LIN_STEER;
        return shape_cov(m, (int)t->odo_row, cov, err);
    default:
        ins_err_set(err, "%s: no linear prediction", t->name);
        return INS_ERR_INPUT;
    }
}

ins_status mc_odo_slip_error(const mc_scene *scene, const mc_odo_models *m, const traj *tr,
                             double yaw0_rad, double *ne_m, ins_err *err)
{
    const size_t n = m->truth.n;
    ins_odo_model nom;
    ins_dr_nominal_model(&scene->odo, &nom);
    const double p0_n_m[2] = {tr->p_n_m[0], tr->p_n_m[1]};
    ins_dr_run(&nom, n, tr->dt_s, tr->gyro_radps, &m->nominal, p0_n_m, yaw0_rad, ne_m, NULL);
    (void)err;
    for (size_t k = 0; k < n; ++k) {
        ne_m[2 * k] -= tr->p_n_m[3 * k];
        ne_m[2 * k + 1] -= tr->p_n_m[3 * k + 1];
    }
    return INS_OK;
}

ins_status mc_odo_term_state_cov(const mc_scene *scene, const mc_odo_models *m,
                                 const mc_predict_term *t, double *p, ins_err *err)
{
    const size_t n = m->truth.n;
    /* the mean speed's radius term: one draw per axle, independent, so the two add */
    const int two = t->odo_row == MC_ODO_TERM_RADIUS_REAR && scene->odo.speed == INS_ODO_SPEED_MEAN;
    double *p2 = two ? malloc(81 * n * sizeof(double)) : NULL;
    if (two && p2 == NULL) {
        ins_err_set(err, "dead-reckoning prediction of %zu samples: out of memory", n);
        return INS_ERR_NOMEM;
    }
    ins_status st = INS_OK;
    for (int axle = 0; axle < (two ? 2 : 1) && st == INS_OK; ++axle) {
        ins_lin_noise_cov cov = {0};
        unsigned u = 0;
        st = term_cov(scene, m, t, axle, &cov, &u, err);
        if (st == INS_OK) {
            st = ins_linear_state_cov(m->odo, u, &cov, axle == 0 ? p : p2, err);
        }
        ins_lin_cov_free(&cov);
    }
    for (size_t i = 0; two && st == INS_OK && i < 81 * n; ++i) {
        p[i] += p2[i];
    }
    free(p2);
    return st;
}
