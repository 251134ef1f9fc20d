/*
 * ekf_gnss.c - navigation mode ekf_gnss (doc/gnss.md "The fused filter"): its row
 * mc_mode_ekf_gnss. The ekf's filter (mc_ekf.h, tuned as mode ekf) runs over the whole
 * trajectory, the drive and the stop, on one noise record; over the drive, up to the sample
 * of outage_s, the fixes of the scene's gnss: receiver (ins_gnss.h, its own random streams)
 * aid it next to the wheel speed and the non-holonomic constraints; from the outage on it
 * goes on without them, from its own state and bias estimates: the hand-over is the
 * filter's, not an assumption.
 *
 * Extra channels per sample: MC_GNSS_X_* (mc_ekf.h).
 */
#include "mc_ekf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_dr.h"
#include "ins_gnss.h"
#include "ins_noise_kinds.h"
#include "ins_outfile.h"
#include "ins_units.h"

#define GNSS_FILE "gnss_handover.csv"
#define CORR_FILE "gnss_handover_corr.csv"

/* The row (at the end of this file): its outage sample is the stop's first (mc_mode.h). */
extern const mc_mode mc_mode_ekf_gnss;

typedef struct gnss_state {
    mc_ekf_core c;
    ins_gnss_fix *fix;  /* room for ins_gnss_max_fixes */
    ins_gnss_fix *fix0; /* the same room: the fixes without their errors (the point the
                           covariance analysis and the control variate linearise about) */
    size_t n_fix0;
    double *dg; /* [6·max fixes] an iteration's receiver errors (the control variate's) */
    ins_ekf_gnss g;
    size_t k_out;   /* the outage sample */
    double *dr_buf; /* stop dead_reckoning: gyro [3m], N, E [2m], heading [m], m = n − k_out */
} gnss_state;

static void gnss_fini(void *state)
{
    gnss_state *e = state;
    if (e != NULL) {
        free(e->c.speed);
        free(e->fix);
        free(e->dr_buf);
        free(e->fix0);
        free(e->dg);
        free(e);
    }
}

/* The truth the receiver samples. */
static ins_gnss_truth gnss_truth(const mc_mode_setup *s)
{
    const traj *tr = s->tr;
    return (ins_gnss_truth){.n = s->nav->n,
                            .dt_s = tr->dt_s,
                            .t0_s = tr->t_s[0],
                            .p_n_m = tr->p_n_m,
                            .v_n_mps = tr->v_n_mps,
                            .att_rad = tr->att_rad,
                            .gyro_radps = tr->gyro_radps};
}

/* The fixes of the scene's receiver without its errors (white and Gauss–Markov position,
 * velocity) into e->fix0. */
static ins_status noise_free_fixes(const mc_mode_setup *s, gnss_state *e, ins_err *err)
{
    ins_gnss_model m = s->scene->gnss.model;
    memset(m.pos_white_m, 0, sizeof m.pos_white_m);
    memset(m.pos_gm_m, 0, sizeof m.pos_gm_m);
    memset(m.vel_white_mps, 0, sizeof m.vel_white_mps);
    const ins_gnss_truth truth = gnss_truth(s);
    return ins_gnss_fixes(&m, &truth, s->scene->seed, 0, e->k_out, e->fix0, &e->n_fix0, err);
}

/*
 * The bias model of the drive. The scene's turn-on biases are random constants the filter
 * estimates: their variance joins the bias block of P0 (mode ekf's P0 has the bias instability
 * only). The 1/f bias instability changes over a drive of drive_s seconds, which a constant
 * bias cannot follow: a random walk of density q = σ_BIS·√(3/drive_s) per axis, whose Allan
 * deviation q·√(τ/3) meets the flicker floor σ_BIS at τ = drive_s (IEEE Std 952 Allan
 * slopes; measured: with a constant bias the filter's tilt 1σ is 0.7 of the actual spread at
 * the outage of the shipped drive, seed MEMS).
 */
static void drive_bias_model(const mc_scene *sc, double drive_s, gnss_state *e)
{
    for (int s = 0; s < 2; ++s) {
        for (int a = 0; a < 3; ++a) {
            const double b = sc->imu.value[s][INS_KIND_TURN_ON][a];
            const int i = (s == INS_SENSOR_GYRO ? INS_EKF_BG : INS_EKF_BA) + a;
            e->c.p0[INS_EKF_NX * i + i] += b * b;
            e->c.tuning.p0_sigma[i] = sqrt(e->c.p0[INS_EKF_NX * i + i]);
            const double q = sc->imu.value[s][INS_KIND_BIS][a] * sqrt(3.0 / drive_s);
            if (s == INS_SENSOR_GYRO) {
                e->c.tuning.gyro_bias_rw_radps_rts[a] = q;
            } else {
                e->c.tuning.accel_bias_rw_mps2_rts[a] = q;
            }
        }
    }
}

/* The receiver's timing at the IMU rate, the filter's measurement σ (the white part: the
 * Gauss–Markov part is three states of the filter, with the receiver's σ and τ) and the outage
 * sample. */
static ins_status gnss_setup(const mc_mode_setup *s, gnss_state *e, ins_err *err)
{
    const mc_gnss *gn = &s->scene->gnss;
    size_t stride = 0;
    ins_err why;
    if (ins_gnss_timing(&gn->model, s->nav->dt_s, &stride, &e->g.latency_samples, &why) != INS_OK) {
        ins_err_set(err, "%s: %s", gn->rate_at, why.msg);
        return INS_ERR_INPUT;
    }
    for (int a = 0; a < 3; ++a) {
        e->g.lever_b_m[a] = gn->model.lever_b_m[a];
        e->g.pos_sigma_m[a] = gn->model.pos_white_m[a];
        e->g.gm_sigma_m[a] = gn->model.pos_gm_m[a];
        e->g.vel_sigma_mps[a] = gn->model.vel_white_mps[a];
    }
    e->g.gm_tau_s = gn->model.gm_tau_s;
    e->k_out = mc_mode_stop_first(&mc_mode_ekf_gnss, s->scene, s->tr);
    /* free inertial and dead reckoning hand over the state the mechanism predicted at the
       outage: the same hand-over for both */
    e->g.odo_end = gn->stop != MC_GNSS_STOP_EKF ? e->k_out : 0;
    const size_t max_fix = ins_gnss_max_fixes(s->nav->n, stride);
    e->fix = malloc(max_fix * sizeof *e->fix);
    e->fix0 = malloc(max_fix * sizeof *e->fix0);
    e->dg = malloc(6 * max_fix * sizeof *e->dg);
    if (gn->stop == MC_GNSS_STOP_DEAD_RECKONING) {
        if (e->k_out < 1) {
            ins_err_set(err, "%s: gnss: stop: dead_reckoning needs a drive before outage_s",
                        gn->rate_at);
            return INS_ERR_INPUT;
        }
        /* the filter stops at the outage: its input-error span stays the whole run's, so that
           the drive is that of the other stops to the bit */
        if (!(e->c.tuning.input_err_span_s > 0.0)) {
            e->c.tuning.input_err_span_s = (double)(s->nav->n - 1) * s->nav->dt_s;
        }
        e->dr_buf = malloc(6 * (s->nav->n - e->k_out) * sizeof *e->dr_buf);
    }
    if (e->fix == NULL || e->fix0 == NULL || e->dg == NULL ||
        (gn->stop == MC_GNSS_STOP_DEAD_RECKONING && e->dr_buf == NULL)) {
        ins_err_set(err, "out of memory for the GNSS fixes of %zu samples", s->nav->n);
        return INS_ERR_NOMEM;
    }
    return noise_free_fixes(s, e, err);
}

static ins_status gnss_init(const mc_mode_setup *s, void **state, ins_err *err)
{
    gnss_state *e = calloc(1, sizeof *e);
    ins_status st = mc_ekf_core_init(s, e != NULL ? &e->c : NULL, "ekf_gnss", err);
    if (st == INS_OK) {
        st = gnss_setup(s, e, err);
    }
    if (st == INS_OK) {
        drive_bias_model(s->scene, fmax((double)e->k_out * s->nav->dt_s, 1.0), e);
    }
    if (st != INS_OK) {
        gnss_fini(e);
        return st;
    }
    *state = e;
    return INS_OK;
}

typedef struct sample_ctx {
    const mc_mode_setup *s;
    const gnss_state *e;
    double *pos_n_m;
    double *extra;
    double e_out_m[2]; /* the horizontal error N, E at the outage sample */
    double xprod[MC_GNSS_N_NAV * (MC_GNSS_N_NAV - 1) / 2];      /* at the outage: δx_i·δx_j */
    double pcov[MC_GNSS_N_STATES * (MC_GNSS_N_STATES - 1) / 2]; /* and the filter's P_ij */
    ins_nav_state x_out;    /* the filter's state at the outage sample */
    double bg_out[3];       /* and its gyro bias estimate there (rad/s) */
    ins_ekf_nees_memo nees; /* the 9-state block's factor, kept while P is held */
} sample_ctx;

/* The hand-over's cross moments at the outage sample (MC_GNSS_X_XPROD, MC_GNSS_X_PCOV). */
static void keep_cross_moments(sample_ctx *c, const double *err, const double *p)
{
    for (size_t i = 0; i < MC_GNSS_N_STATES; ++i) {
        for (size_t j = i + 1; j < MC_GNSS_N_STATES; ++j) {
            c->pcov[mc_gnss_pair(i, j, MC_GNSS_N_STATES)] = p[INS_EKF_NX * i + j];
            if (j < MC_GNSS_N_NAV) {
                c->xprod[mc_gnss_pair(i, j, MC_GNSS_N_NAV)] = err[i] * err[j];
            }
        }
    }
}

/* The cross moments into their slots: the first samples of their channels (mc_ekf.h). */
static void write_cross_moments(const sample_ctx *c, size_t n, double *extra)
{
    for (size_t s = 0; s < sizeof c->pcov / sizeof c->pcov[0] && s < n; ++s) {
        extra[MC_GNSS_N_EXTRA * s + MC_GNSS_X_PCOV] = c->pcov[s];
    }
    for (size_t s = 0; s < sizeof c->xprod / sizeof c->xprod[0] && s < n; ++s) {
        extra[MC_GNSS_N_EXTRA * s + MC_GNSS_X_XPROD] = c->xprod[s];
    }
}

/* The horizontal error since the outage at k, along and cross the true heading, into rel[2]. */
static void since_outage(sample_ctx *c, size_t k, const double *err_ne, double rel[2])
{
    if (k == c->e->k_out) {
        memcpy(c->e_out_m, err_ne, sizeof c->e_out_m);
    }
    if (k < c->e->k_out) {
        rel[0] = rel[1] = 0.0;
        return;
    }
    /* the estimate's error estimate − truth, as the driver's channels (mc_run.h) */
    const double dn = -(err_ne[0] - c->e_out_m[0]), de = -(err_ne[1] - c->e_out_m[1]);
    const double psi = c->s->tr->att_rad[3 * k + 2], cy = cos(psi), sy = sin(psi);
    rel[0] = cy * dn + sy * de;
    rel[1] = -sy * dn + cy * de;
}

static void on_sample(void *ctx, size_t k, const ins_ekf_sample *smp)
{
    sample_ctx *c = ctx;
    const traj *tr = c->s->tr;
    double *x = c->extra + MC_GNSS_N_EXTRA * k;
    memcpy(c->pos_n_m + 3 * k, smp->x.p_n_m, 3 * sizeof(double));
    if (k == c->e->k_out) {
        c->x_out = smp->x;
        memcpy(c->bg_out, smp->bg_radps, sizeof c->bg_out);
    }
    for (int i = 0; i < 3; ++i) {
        x[MC_GNSS_X_ERR + i] = tr->p_n_m[3 * k + i] - smp->x.p_n_m[i];
        x[MC_GNSS_X_ERR + 3 + i] = tr->v_n_mps[3 * k + i] - smp->x.v_n_mps[i];
        x[MC_GNSS_X_ERR + 6 + i] =
            remainder(tr->att_rad[3 * k + i] - smp->x.att_rad[i], 2.0 * INS_PI);
        x[MC_GNSS_X_BHAT + i] = smp->bg_radps[i];
        x[MC_GNSS_X_BHAT + 3 + i] = smp->ba_mps2[i];
    }
    for (int i = 0; i < 15; ++i) {
        x[MC_GNSS_X_VAR + i] = smp->p[INS_EKF_NX * i + i];
    }
    static const unsigned idx[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    x[MC_GNSS_X_NEES9] =
        ins_ekf_nees_memo_eval(&c->nees, smp->p, INS_EKF_NX, idx, 9, x + MC_GNSS_X_ERR);
    x[MC_GNSS_X_AIDED] = k < c->e->k_out ? 1.0 : 0.0;
    since_outage(c, k, x + MC_GNSS_X_ERR, x + MC_GNSS_X_REL);
    mc_ekf_sample_extra(tr, k, smp, x + MC_GNSS_X_EKF);
    x[MC_GNSS_X_XPROD] = x[MC_GNSS_X_PCOV] = 0.0;
    if (k == c->e->k_out) {
        keep_cross_moments(c, x + MC_GNSS_X_ERR, smp->p);
    }
}

/*
 * Stop dead_reckoning (doc/gnss.md): from the filter's position and heading at the outage
 * sample k0 and its yaw-gyro bias estimate there, the dead reckoning of ins_dr_run (mode
 * dead_reckoning's) over samples k0 .. n−1 of the same noise record: the gyro less that
 * estimate, the odometry from k0 on. Down is not dead reckoned: its error is held at the
 * hand-over's. After k0 the filter no longer runs: its channels are NaN but the position and
 * heading errors (the dead reckoning's), the bias estimates (held) and the error since the
 * outage.
 */
static void dr_stop(sample_ctx *c, const mc_mode_iter *it)
{
    const traj *tr = c->s->tr;
    const size_t k0 = c->e->k_out, m = c->s->nav->n - k0;
    double *gyro = c->e->dr_buf, *ne = gyro + 3 * m, *yaw = ne + 2 * m;
    for (size_t j = 0; j < m; ++j) {
        for (int a = 0; a < 3; ++a) {
            gyro[3 * j + a] = it->gyro_radps[3 * (k0 + j) + a] - c->bg_out[a];
        }
    }
    const ins_odo_meas meas = {.interval_mps = {it->odo->interval_mps[INS_ODO_REAR] + k0,
                                                it->odo->interval_mps[INS_ODO_FRONT] + k0},
                               .steer_wheel_rad = it->odo->steer_wheel_rad + k0};
    ins_dr_run(&c->s->scene->odo, m, c->s->nav->dt_s, gyro, &meas, c->x_out.p_n_m,
               c->x_out.att_rad[2], ne, yaw);
    const double *x0 = c->extra + MC_GNSS_N_EXTRA * k0;
    for (size_t j = 1; j < m; ++j) {
        const size_t k = k0 + j;
        double *p = c->pos_n_m + 3 * k, *x = c->extra + MC_GNSS_N_EXTRA * k;
        p[0] = ne[2 * j];
        p[1] = ne[2 * j + 1];
        p[2] = c->x_out.p_n_m[2] + (tr->p_n_m[3 * k + 2] - tr->p_n_m[3 * k0 + 2]);
        for (size_t i = 0; i < MC_GNSS_N_EXTRA; ++i) {
            x[i] = NAN;
        }
        for (int i = 0; i < 3; ++i) {
            x[MC_GNSS_X_ERR + i] = tr->p_n_m[3 * k + i] - p[i];
        }
        x[MC_GNSS_X_ERR + 8] = remainder(tr->att_rad[3 * k + 2] - yaw[j], 2.0 * INS_PI);
        memcpy(x + MC_GNSS_X_BHAT, x0 + MC_GNSS_X_BHAT, 6 * sizeof *x);
        x[MC_GNSS_X_AIDED] = 0.0;
        since_outage(c, k, x + MC_GNSS_X_ERR, x + MC_GNSS_X_REL);
    }
}

static ins_status gnss_run(void *state, const mc_mode_setup *s, const mc_mode_iter *it,
                           double *pos_n_m, double *extra, ins_err *err)
{
    gnss_state *e = state;
    const size_t n = s->nav->n;
    const ins_gnss_truth truth = gnss_truth(s);
    /* the receiver's errors are the sources' (a budget row's: its own only), its timing and the
       filter's tuning the navigator's */
    const mc_scene *src = s->sources != NULL ? s->sources : s->scene;
    ins_status st = ins_gnss_fixes(&src->gnss.model, &truth, s->scene->seed, (uint64_t)it->k,
                                   e->k_out, e->fix, &e->g.n_fix, err);
    if (st != INS_OK) {
        return st;
    }
    e->g.fix = e->fix;
    mc_ekf_update_speeds(it->odo, n, e->c.tuning.update_stride, e->c.speed);
    ins_strapdown_cfg cfg;
    traj_nav_strapdown_cfg(s->nav, 1, &cfg);
    sample_ctx c = {.s = s, .e = e, .pos_n_m = pos_n_m, .extra = extra, .nees = {.d = 0}};
    const ins_ekf_out out = {.on_sample = on_sample, .ctx = &c};
    const int dr = s->scene->gnss.stop == MC_GNSS_STOP_DEAD_RECKONING;
    st = ins_ekf_run_gnss(&e->c.tuning, &cfg, it->x0, dr ? e->k_out + 1 : n, it->gyro_radps,
                          it->fsp_mps2, e->c.speed, NULL, &e->g, &out, err);
    if (st == INS_OK && dr) {
        dr_stop(&c, it);
    }
    if (st == INS_OK) {
        write_cross_moments(&c, n, extra);
    }
    return st;
}

ins_status mc_ekf_gnss_nominal(const mc_scene *scene, const traj_nav_input *nav,
                               const ins_odo_truth *truth, ins_ekf_tangent **tan, double *speed,
                               double *pos_m, size_t *stride, ins_err *err)
{
    const mc_mode_setup s = {.scene = scene, .tr = nav->tr, .nav = nav, .odo_truth = truth};
    void *vs = NULL;
    ins_status st = gnss_init(&s, &vs, err);
    if (st != INS_OK) {
        return st;
    }
    gnss_state *e = vs;
    st = mc_ekf_nominal_speeds(scene, nav, truth, e->c.tuning.update_stride, speed, err);
    if (st == INS_OK) {
        ins_strapdown_cfg cfg;
        traj_nav_strapdown_cfg(nav, 1, &cfg);
        e->g.fix = e->fix0;
        e->g.n_fix = e->n_fix0;
        *tan = ins_ekf_tangent_new_gnss(&e->c.tuning, &cfg, &nav->x0, nav->n, nav->tr->gyro_radps,
                                        nav->f_b_mps2, speed, &e->g, pos_m, err);
        *stride = e->c.tuning.update_stride;
        st = *tan != NULL ? INS_OK : INS_ERR_NUMERIC;
    }
    gnss_fini(e);
    return st;
}

/* The control variate (mc_mode.cv_run): the tangent forward on the iteration's IMU noise, its
 * speeds, its initial error and its receiver errors (its fixes, of the run just made in state,
 * less the noise-free ones). */
static ins_status gnss_cv_run(const void *cv, void *state, const mc_mode_setup *s,
                              const mc_mode_iter *it, const double *du, double *l_m, ins_err *err)
{
    gnss_state *e = state;
    if (e->g.n_fix != e->n_fix0) {
        ins_err_set(err, "ekf_gnss control variate: %zu fixes against %zu without errors",
                    e->g.n_fix, e->n_fix0);
        return INS_ERR_NUMERIC;
    }
    for (size_t f = 0; f < e->n_fix0; ++f) {
        for (int a = 0; a < 3; ++a) {
            e->dg[6 * f + (size_t)a] = e->fix[f].p_n_m[a] - e->fix0[f].p_n_m[a];
            e->dg[6 * f + 3 + (size_t)a] = e->fix[f].v_n_mps[a] - e->fix0[f].v_n_mps[a];
        }
    }
    return mc_ekf_cv_run_gnss(cv, s, it, du, e->dg, l_m, err);
}

/* The outage sample of a run's accumulator: the first whose aided channel is 0 (n: none). */
size_t mc_gnss_outage_sample(const mc_acc *acc, size_t x0)
{
    size_t n = 0, nc = 0;
    mc_acc_shape(acc, &n, &nc);
    for (size_t k = 0; k < n; ++k) {
        if (mc_acc_mean(acc, k, x0 + MC_GNSS_X_AIDED) < 0.5) {
            return k;
        }
    }
    return n;
}

/* The actual covariance of the navigation states i, j at k (NaN for a bias state). */
static double cov_actual(const mc_acc *acc, size_t x0, size_t k, size_t i, size_t j)
{
    if (i >= MC_GNSS_N_NAV || j >= MC_GNSS_N_NAV) {
        return NAN;
    }
    if (i == j) {
        const double s = mc_acc_sigma(acc, k, x0 + MC_GNSS_X_ERR + i);
        return s * s;
    }
    const size_t lo = i < j ? i : j, hi = i < j ? j : i;
    const double n = (double)mc_acc_count(acc);
    const double exy = mc_acc_mean(acc, mc_gnss_pair(lo, hi, MC_GNSS_N_NAV), x0 + MC_GNSS_X_XPROD);
    const double mx = mc_acc_mean(acc, k, x0 + MC_GNSS_X_ERR + lo);
    const double my = mc_acc_mean(acc, k, x0 + MC_GNSS_X_ERR + hi);
    return (exy - mx * my) * n / (n - 1.0);
}

/* The filter's covariance of error states i, j at k: the mean of its P over the iterations. */
static double cov_filter(const mc_acc *acc, size_t x0, size_t k, size_t i, size_t j)
{
    if (i == j) {
        return mc_acc_mean(acc, k, x0 + MC_GNSS_X_VAR + i);
    }
    const size_t lo = i < j ? i : j, hi = i < j ? j : i;
    return mc_acc_mean(acc, mc_gnss_pair(lo, hi, MC_GNSS_N_STATES), x0 + MC_GNSS_X_PCOV);
}

void mc_gnss_handover_corr(const mc_acc *acc, size_t x0, size_t k, double *cov_mc, double *rho_mc,
                           double *cov_f, double *rho_f)
{
    enum { NS = MC_GNSS_N_STATES };
    size_t n = 0, nc = 0;
    mc_acc_shape(acc, &n, &nc);
    const int ok = k < n && n >= NS * (NS - 1) / 2 && mc_acc_count(acc) >= 2;
    for (size_t i = 0; i < NS; ++i) {
        for (size_t j = 0; j < NS; ++j) {
            cov_mc[NS * i + j] = ok ? cov_actual(acc, x0, k, i, j) : NAN;
            cov_f[NS * i + j] = ok ? cov_filter(acc, x0, k, i, j) : NAN;
        }
    }
    for (size_t i = 0; i < NS; ++i) {
        for (size_t j = 0; j < NS; ++j) {
            rho_mc[NS * i + j] = cov_mc[NS * i + j] / sqrt(cov_mc[NS * i + i] * cov_mc[NS * j + j]);
            rho_f[NS * i + j] = cov_f[NS * i + j] / sqrt(cov_f[NS * i + i] * cov_f[NS * j + j]);
        }
    }
}

static const char *const state_names[15] = {"pos_n", "pos_e", "pos_d", "vel_n", "vel_e",
                                            "vel_d", "roll",  "pitch", "yaw",   "bg_x",
                                            "bg_y",  "bg_z",  "ba_x",  "ba_y",  "ba_z"};

/* A value NaN (what a dead-reckoned stop no longer estimates) is an empty field. */
static void write_row(ins_outfile *o, const mc_acc *acc, size_t x0, size_t k, double t_s)
{
    ins_outfile_printf(o, "%.6f,%.0f", t_s, mc_acc_mean(acc, k, x0 + MC_GNSS_X_AIDED));
    ins_outfile_optional(o, ",", "%.9g", mc_acc_mean(acc, k, x0 + MC_GNSS_X_NEES9));
    for (int i = 0; i < 15; ++i) {
        /* the spread of the error for the navigation states; of the estimate for the biases */
        const size_t ch = x0 + (i < 9 ? MC_GNSS_X_ERR + (size_t)i : MC_GNSS_X_BHAT + (size_t)i - 9);
        ins_outfile_optional(o, ",", "%.9g", mc_acc_sigma(acc, k, ch));
        ins_outfile_optional(o, ",", "%.9g",
                             sqrt(mc_acc_mean(acc, k, x0 + MC_GNSS_X_VAR + (size_t)i)));
    }
    ins_outfile_optional(o, ",", "%.9g", mc_acc_sigma(acc, k, x0 + MC_GNSS_X_REL));
    ins_outfile_optional(o, ",", "%.9g", mc_acc_sigma(acc, k, x0 + MC_GNSS_X_REL + 1));
    ins_outfile_printf(o, "\n");
}

/* gnss_handover_corr.csv: every pair of error states at the outage, actual and filter. */
static ins_status corr_write(const mc_acc *acc, size_t x0, double t0_s, double dt_s,
                             const char *dir, ins_err *err)
{
    enum { NS = MC_GNSS_N_STATES };
    const size_t k = mc_gnss_outage_sample(acc, x0);
    double cov_mc[NS * NS], rho_mc[NS * NS], cov_f[NS * NS], rho_f[NS * NS];
    mc_gnss_handover_corr(acc, x0, k, cov_mc, rho_mc, cov_f, rho_f);
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, CORR_FILE, err);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "t_s,state_i,state_j,rho_mc,rho_filter,cov_mc,cov_filter\n");
    for (size_t i = 0; i < NS; ++i) {
        for (size_t j = i + 1; j < NS; ++j) {
            ins_outfile_printf(&o, "%.6f,%s,%s", t0_s + (double)k * dt_s, state_names[i],
                               state_names[j]);
            ins_outfile_optional(&o, ",", "%.9g", rho_mc[NS * i + j]);
            ins_outfile_optional(&o, ",", "%.9g", rho_f[NS * i + j]);
            ins_outfile_optional(&o, ",", "%.9g", cov_mc[NS * i + j]);
            ins_outfile_optional(&o, ",", "%.9g", cov_f[NS * i + j]);
            ins_outfile_printf(&o, "\n");
        }
    }
    st = ins_outfile_close(&o, err);
    if (st == INS_OK) {
        st = ins_outfile_commit(&o, err);
    }
    ins_outfile_discard(&o);
    return st;
}

static ins_status gnss_write(const mc_acc *acc, double t0_s, double dt_s, const char *dir,
                             ins_err *err)
{
    size_t n = 0, nc = 0;
    mc_acc_shape(acc, &n, &nc);
    if (nc < MC_N_CHAN + MC_GNSS_N_EXTRA) {
        ins_err_set(err, GNSS_FILE ": the accumulator has no ekf_gnss channels");
        return INS_ERR_INPUT;
    }
    const size_t x0 = nc - MC_GNSS_N_EXTRA;
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, GNSS_FILE, err);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "t_s,gnss_aided,nees9_mean");
    for (int i = 0; i < 15; ++i) {
        ins_outfile_printf(&o, ",%s_sigma_mc,%s_sigma_filter", state_names[i], state_names[i]);
    }
    ins_outfile_printf(&o, ",since_outage_along_sigma_m,since_outage_cross_sigma_m\n");
    for (size_t k = 0; k < n; ++k) {
        write_row(&o, acc, x0, k, t0_s + (double)k * dt_s);
    }
    st = ins_outfile_close(&o, err);
    if (st == INS_OK) {
        st = ins_outfile_commit(&o, err);
    }
    ins_outfile_discard(&o);
    return st == INS_OK ? corr_write(acc, x0, t0_s, dt_s, dir, err) : st;
}

/* "name MC/filter" of the navigation states g*3 .. g*3+2 at k, scaled (unit per SI) */
static int group_text(const mc_acc *acc, size_t x0, size_t k, int g, double scale, char *buf,
                      size_t len)
{
    int used = 0;
    for (int i = 3 * g; i < 3 * g + 3 && used >= 0 && (size_t)used < len; ++i) {
        used += snprintf(buf + used, len - (size_t)used, " %s %.3g/%.3g", state_names[i],
                         scale * mc_acc_sigma(acc, k, x0 + MC_GNSS_X_ERR + (size_t)i),
                         scale * sqrt(mc_acc_mean(acc, k, x0 + MC_GNSS_X_VAR + (size_t)i)));
    }
    return used;
}

/* The slot of the pair of largest |rho| among pairs (i < j, i*NS + j) not in taken[0..nt),
 * with bias (1: a pair with a bias state, 0: of two navigation states); -1 when none. */
static int largest_pair(const double *rho, int bias, const int *taken, int nt)
{
    enum { NS = MC_GNSS_N_STATES };
    int best = -1;
    for (int i = 0; i < NS; ++i) {
        for (int j = i + 1; j < NS; ++j) {
            int seen = (j >= MC_GNSS_N_NAV) != bias || isnan(rho[NS * i + j]);
            for (int t = 0; t < nt && !seen; ++t) {
                seen = taken[t] == NS * i + j;
            }
            if (!seen && (best < 0 || fabs(rho[NS * i + j]) > fabs(rho[best]))) {
                best = NS * i + j;
            }
        }
    }
    return best;
}

/* The hand-over's largest correlations at k into buf: of the navigation states actual/filter
 * (the four of largest |actual|), then with a bias state the filter's (its three largest). */
static void corr_notes(const mc_acc *acc, size_t x0, size_t k, char *buf, size_t len)
{
    enum { NS = MC_GNSS_N_STATES };
    double cov_mc[NS * NS], rho_mc[NS * NS], cov_f[NS * NS], rho_f[NS * NS];
    mc_gnss_handover_corr(acc, x0, k, cov_mc, rho_mc, cov_f, rho_f);
    int taken[4], used = snprintf(buf, len,
                                  "ekf_gnss: hand-over correlations at the outage, actual/filter "
                                  "(largest |actual|):");
    for (int t = 0; t < 4 && used >= 0 && (size_t)used < len; ++t) {
        taken[t] = largest_pair(rho_mc, 0, taken, t);
        if (taken[t] < 0) {
            break;
        }
        used += snprintf(buf + used, len - (size_t)used, " %s-%s %+.2f/%+.2f",
                         state_names[taken[t] / NS], state_names[taken[t] % NS], rho_mc[taken[t]],
                         rho_f[taken[t]]);
    }
    for (int t = 0; t < 3 && used >= 0 && (size_t)used < len; ++t) {
        taken[t] = largest_pair(rho_f, 1, taken, t);
        if (taken[t] < 0) {
            break;
        }
        used +=
            snprintf(buf + used, len - (size_t)used, "%s %s-%s %+.2f",
                     t == 0 ? "\n  with a bias state, filter only (no instantaneous truth):" : "",
                     state_names[taken[t] / NS], state_names[taken[t] % NS], rho_f[taken[t]]);
    }
    if (used >= 0 && (size_t)used < len) {
        snprintf(buf + used, len - (size_t)used, "; every pair in " CORR_FILE "\n");
    }
}

/* After the run's table: the hand-over at the outage, actual spread against the filter's σ,
 * and the 9-state NEES there against its band. */
static void gnss_notes(const mc_result *res, double t0_s, double dt_s, char *buf, size_t len)
{
    size_t n = 0, nc = 0;
    mc_acc_shape(res->acc, &n, &nc);
    const size_t x0 = nc - MC_GNSS_N_EXTRA, k = mc_gnss_outage_sample(res->acc, x0);
    if (k >= n) {
        snprintf(buf, len, "ekf_gnss: no outage sample in the run\n");
        return;
    }
    const double iters = (double)mc_acc_count(res->acc);
    const double lo = mc_chisq_quantile(0.025, 9.0 * iters) / iters;
    const double hi = mc_chisq_quantile(0.975, 9.0 * iters) / iters;
    const double nees = mc_acc_mean(res->acc, k, x0 + MC_GNSS_X_NEES9);
    char g[3][256];
    static const double scale[3] = {1.0, 1.0, 1e3};
    for (int i = 0; i < 3; ++i) {
        group_text(res->acc, x0, k, i, scale[i], g[i], sizeof g[i]);
    }
    snprintf(buf, len,
             "ekf_gnss: hand-over at the outage t = %.3f s, 1 sigma actual/filter:\n"
             "  position (m):%s\n  velocity (m/s):%s\n  attitude (mrad):%s\n"
             "ekf_gnss: 9-state NEES at the outage %.3f, %s the 95 %% band %.3f .. %.3f for "
             "%.0f iterations (d = 9); per sample in " GNSS_FILE "\n"
             "ekf_gnss: error since the outage, at t = %.3f s: 1 sigma along %.4g m "
             "cross %.4g m\n",
             t0_s + (double)k * dt_s, g[0], g[1], g[2], nees,
             nees > hi ? "INCONSISTENT: above" : (nees < lo ? "INCONSISTENT: below" : "inside"), lo,
             hi, iters, t0_s + (double)(n - 1) * dt_s,
             mc_acc_sigma(res->acc, n - 1, x0 + MC_GNSS_X_REL),
             mc_acc_sigma(res->acc, n - 1, x0 + MC_GNSS_X_REL + 1));
    const size_t used = strlen(buf);
    if (used + 1 < len) {
        corr_notes(res->acc, x0, k, buf + used, len - used);
    }
}

/* The covariance analysis follows the filter over the stop (stop: ekf) or its propagation alone
 * (free_inertial); a dead-reckoned stop is another navigator, which it does not model. */
static unsigned gnss_scene_flags(const mc_scene *scene, unsigned flags)
{
    const unsigned tangent = MC_MODE_CV | MC_MODE_COVARIANCE;
    return scene->gnss.stop == MC_GNSS_STOP_DEAD_RECKONING ? flags & ~tangent : flags;
}

const mc_mode mc_mode_ekf_gnss = {
    .name = "ekf_gnss",
    .id = MC_NAV_EKF_GNSS,
    .closed_form_note = "none for the ekf_gnss (the hand-over: " GNSS_FILE ")",
    .needs = MC_NEEDS_IMU | MC_NEEDS_ODO,
    .flags = MC_MODE_CV | MC_MODE_COVARIANCE | MC_MODE_DRIVE,
    .n_extra = MC_GNSS_N_EXTRA,
    .lanes = &mc_step_lanes,
    .init = gnss_init,
    .run = gnss_run,
    .fini = gnss_fini,
    .no_linear_note = "the stop dead reckoned from the filter's hand-over (gnss: stop: "
                      "dead_reckoning) has no covariance analysis",
    .no_linear_refusal = "the stop dead reckoned from the filter's hand-over (gnss: stop: "
                         "dead_reckoning) has no covariance analysis (expected gnss: stop: ekf "
                         "or free_inertial; the hand-over's spread and the filter's own "
                         "covariance are " GNSS_FILE " of strapsim run)",
    .extra_file = GNSS_FILE,
    .write_extra = gnss_write,
    .notes = gnss_notes,
    .cv_new = mc_ekf_cv_new,
    .cv_free = mc_ekf_cv_free,
    .cv_run = gnss_cv_run,
    .scene_flags = gnss_scene_flags,
};
