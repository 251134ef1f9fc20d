/* mc_departure.c - the lane-departure and overrun probabilities (see mc_departure.h). */
#include "mc_departure.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ins_gsl.h"
#include "ins_ekf_cov.h"
#include "ins_linear_xcov.h"
#include "ins_mem.h"
#include "ins_mvn.h"
#include "mc_ekf.h"
#include "mc_mode.h"
#include "mc_predict.h"
#include "mc_predict_odo.h"
#include "traj_nav.h"

const char *const mc_dep_names[MC_DEP_N] = {"left", "right", "overrun"};

double mc_dep_margin_m(const mc_lane *lane, int i)
{
    if (!lane->on) {
        return 0.0;
    }
    return i == MC_DEP_LEFT ? lane->margin_left_m
                            : (i == MC_DEP_RIGHT ? lane->margin_right_m : lane->overrun_m);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The joint normal of the outputs: 2m of them, cross-track at the grid then along-track. */
typedef struct dep_normal {
    size_t n, k0, m, *k; /* samples, the stop's first, grid size, grid samples [m] */
    double *h;           /* [2m·9] output rows */
    double *w, *g;       /* weights [2m·n·6], initial-state weights [2m·9] */
    double *c, *mean;    /* [2m·2m], [2m] */
} dep_normal;

static void normal_free(dep_normal *d)
{
    INS_FREE_EACH(d->k, d->h, d->w, d->g, d->c, d->mean);
}

/* The grid of the stop (from sample k0 < n, the run's mc_result.stop_first) and output rows
 * of tr into d; INS_ERR_NOMEM. */
static ins_status normal_alloc(const traj *tr, size_t k0, dep_normal *d, ins_err *err)
{
    memset(d, 0, sizeof *d);
    d->n = tr->n;
    d->k0 = k0;
    d->m = mc_run_grid_n(tr->n - k0); /* the grid of the stop, as the run's percentiles */
    const size_t q = 2 * d->m;
    d->k = malloc(q * sizeof *d->k);
    d->h = calloc(q * 9, sizeof *d->h);
    d->w = malloc(q * d->n * 6 * sizeof *d->w);
    d->g = malloc(q * 9 * sizeof *d->g);
    d->c = calloc(q * q, sizeof *d->c);
    d->mean = calloc(q, sizeof *d->mean);
    if (!d->k || !d->h || !d->w || !d->g || !d->c || !d->mean) {
        normal_free(d);
        ins_err_set(err, "departure probability of %zu samples: out of memory", tr->n);
        return INS_ERR_NOMEM;
    }
    for (size_t r = 0; r < d->m; ++r) {
        /* the last grid sample is the trajectory's last */
        d->k[r] = d->k[d->m + r] = k0 + mc_run_grid_step(tr->n - k0, r);
        const double yaw = tr->att_rad[3 * d->k[r] + 2], c = cos(yaw), s = sin(yaw);
        double *hc = d->h + 9 * r, *ha = d->h + 9 * (d->m + r);
        hc[0] = -s, hc[1] = c; /* cross = −δN·sinψ + δE·cosψ (mc_run.h) */
        ha[0] = c, ha[1] = s;  /* along = δN·cosψ + δE·sinψ */
    }
    return INS_OK;
}

/* A fixed term's mean: value × h·(response to its shape) at the grid. */
static ins_status add_fixed_mean(const ins_linear *lin, dep_normal *d, unsigned u,
                                 const ins_lin_noise_cov *cov, double value, ins_err *err)
{
    double *x = malloc(d->n * 9 * sizeof *x);
    if (x == NULL) {
        ins_err_set(err, "departure probability: out of memory");
        return INS_ERR_NOMEM;
    }
    ins_status st = ins_linear_state_mean(lin, u, cov->shape, x, err);
    for (size_t o = 0; o < 2 * d->m && st == INS_OK; ++o) {
        const double *xk = x + 9 * d->k[o], *h = d->h + 9 * o;
        d->mean[o] += value * (h[0] * xk[0] + h[1] * xk[1]);
    }
    free(x);
    return st;
}

/*
 * The models the mode's error is linear in: free inertial the strap-down one (lin); dead
 * reckoning (odo not NULL) its IMU model (lin = odo->imu) and its odometry model odo->odo,
 * wo the outputs' weights on the odometry inputs (as d's w on the IMU's); the EKF (lin NULL,
 * odo its odometry's truth) the tangent of its closed loop, whose weights d's w, g and wo's
 * column 0 (the rear interval speeds) hold.
 */
typedef struct dep_model {
    const ins_linear *lin;
    const mc_odo_models *odo;
    double *wo; /* [2m·n·6] with odo, else NULL */
} dep_model;

/* A fixed term's mean from the outputs' weights d->w on column u (the EKF's: no state model). */
static void add_fixed_mean_w(dep_normal *d, unsigned u, const double *shape, double value)
{
    for (size_t o = 0; o < 2 * d->m; ++o) {
        const double *w = d->w + o * d->n * 6 + u;
        double sum = 0.0;
        for (size_t j = 0; j <= d->k[o]; ++j) {
            sum += w[6 * j] * shape[j];
        }
        d->mean[o] += value * sum;
    }
}

/* An initial-error term: g_rᵀ P0 g_s, P0 at the true initial heading, without the height
 * where the mode holds the truth's (dead reckoning, as mc_predict.c). */
static void add_initial(const mc_scene *scene, const traj_nav_input *nav, const mc_predict_term *t,
                        dep_normal *d)
{
    mc_scene single;
    mc_predict_single_scene(scene, t, &single);
    double p0[81];
    ins_init_cov_lin(&single.initial, nav->tr->att_rad[2], p0);
    const int height_truth = (mc_mode_of(scene->nav_mode)->flags & MC_MODE_HEIGHT_TRUTH) != 0;
    for (int i = 0; i < 9 && height_truth; ++i) {
        p0[9 * i + 2] = p0[9 * 2 + i] = 0.0;
    }
    ins_linear_output_init_cov(2 * d->m, d->g, p0, d->c);
}

/* The slip and model row of dead reckoning: the noise-free run's error (mc_odo_slip_error,
 * exact, not linearised) as the mean. */
static ins_status add_slip_mean(const mc_scene *scene, const traj_nav_input *nav,
                                const mc_odo_models *odo, dep_normal *d, ins_err *err)
{
    double *ne = malloc(2 * d->n * sizeof *ne);
    if (ne == NULL) {
        ins_err_set(err, "departure probability: out of memory");
        return INS_ERR_NOMEM;
    }
    ins_status st = mc_odo_slip_error(scene, odo, nav->tr, nav->x0.att_rad[2], ne, err);
    for (size_t o = 0; o < 2 * d->m && st == INS_OK; ++o) {
        const double *h = d->h + 9 * o;
        d->mean[o] += h[0] * ne[2 * d->k[o]] + h[1] * ne[2 * d->k[o] + 1];
    }
    free(ne);
    return st;
}

/* An odometry term of dead reckoning: its statistics on the odometry model's input (the mean
 * speed's radius: one independent draw per axle, so the two add), scaled by its value². */
static ins_status add_odo_term(const mc_scene *scene, const traj_nav_input *nav,
                               const dep_model *md, const mc_predict_term *t, dep_normal *d,
                               ins_err *err)
{
    if (t->odo_row == MC_ODO_TERM_SLIP) {
        return add_slip_mean(scene, nav, md->odo, d, err);
    }
    const int two = t->odo_row == MC_ODO_TERM_RADIUS_REAR && scene->odo.speed == INS_ODO_SPEED_MEAN;
    ins_status st = INS_OK;
    for (int axle = 0; axle < (two ? 2 : 1) && st == INS_OK; ++axle) {
        ins_lin_noise_cov cov = {0};
        unsigned u = 0;
        /* the EKF reads the rear wheel's interval speeds (column 0 of its weights wo) */
        st = md->lin == NULL ? mc_odo_term_cov_rear(scene, md->odo, t, &cov, err)
                             : mc_odo_term_cov(scene, md->odo, t, axle, &cov, &u, err);
        if (st == INS_OK) {
            st = ins_linear_output_cov(d->n, 2 * d->m, md->wo, u, &cov, t->value * t->value, d->c,
                                       err);
        }
        ins_lin_cov_free(&cov);
    }
    if (st == INS_ERR_INPUT && err != NULL) {
        ins_err why = *err;
        ins_err_set(err, "%s: %s", scene->path, why.msg);
    }
    return st;
}

/* Every term of the scene into d's covariance and mean (md about nav, nc the record). */
static ins_status add_terms(const mc_scene *scene, const traj_nav_input *nav, const dep_model *md,
                            const ins_noise_cfg *nc, dep_normal *d, ins_err *err)
{
    mc_predict_term terms[MC_PREDICT_MAX_TERMS];
    const size_t nt = mc_predict_terms(scene, terms, MC_PREDICT_MAX_TERMS);
    const size_t q = 2 * d->m;
    ins_status st = INS_OK;
    for (size_t i = 0; i < nt && st == INS_OK; ++i) {
        const mc_predict_term *t = &terms[i];
        if (t->init_row != 0) {
            add_initial(scene, nav, t, d);
            continue;
        }
        if (t->odo_row != 0) {
            st = add_odo_term(scene, nav, md, t, d, err);
            continue;
        }
        ins_lin_noise_cov cov = {0};
        unsigned u = 0;
        double scale = 0.0;
        st = mc_predict_term_stats(scene, nav, nc, t, &cov, &u, &scale, err);
        if (st == INS_ERR_INPUT && err != NULL) { /* the file of the term (scene, IMU file) */
            ins_err why = *err;
            ins_err_set(err, "%s: %s", mc_predict_term_file(scene, t), why.msg);
        }
        if (st == INS_OK && mc_predict_term_fixed(t)) {
            if (md->lin != NULL) {
                st = add_fixed_mean(md->lin, d, u, &cov, scale, err);
            } else {
                add_fixed_mean_w(d, u, cov.shape, scale);
            }
        } else if (st == INS_OK) {
            st = ins_linear_output_cov(d->n, q, d->w, u, &cov, scale, d->c, err);
        }
        ins_lin_cov_free(&cov);
    }
    return st;
}

/* P(departure i) from the normal d against margin_m: one rectangle probability. */
static ins_status answer(const dep_normal *d, int i, double margin_m, uint64_t seed, double *p,
                         double *err3, ins_err *err)
{
    const size_t m = d->m, o0 = i == MC_DEP_OVERRUN ? m : 0;
    double *c = malloc(m * m * sizeof *c), *lo = malloc(m * sizeof *lo),
           *hi = malloc(m * sizeof *hi);
    ins_status st = INS_ERR_NOMEM;
    if (c != NULL && lo != NULL && hi != NULL) {
        for (size_t r = 0; r < m; ++r) {
            for (size_t s = 0; s < m; ++s) {
                c[r * m + s] = d->c[(o0 + r) * 2 * m + o0 + s];
            }
            /* inside: the truth (path − error) within the margin, mc_departure_mc_of's test */
            lo[r] = i == MC_DEP_LEFT ? -INFINITY : -margin_m;
            hi[r] = i == MC_DEP_LEFT ? margin_m : INFINITY;
        }
        ins_mvn_result res;
        st = ins_mvn_rect(m, d->mean + o0, c, lo, hi, MC_DEP_ABS_TOL, MC_DEP_MAX_POINTS, seed, &res,
                          err);
        if (st == INS_OK) {
            *p = 1.0 - res.p; /* leaving = not staying inside at every grid sample */
            *err3 = res.err3;
        }
    } else {
        ins_err_set(err, "departure probability: out of memory");
    }
    free(c);
    free(lo);
    free(hi);
    return st;
}

/* The outputs' weights on dead reckoning's odometry inputs into *wo (malloc'd); INS_ERR_NOMEM. */
static ins_status odo_weights(const mc_odo_models *odo, const dep_normal *d, double **wo,
                              ins_err *err)
{
    const size_t q = 2 * d->m;
    *wo = malloc(q * d->n * 6 * sizeof **wo);
    double *go = malloc(q * 9 * sizeof *go); /* their initial-state weights: the IMU model's */
    if (*wo == NULL || go == NULL) {
        free(*wo);
        free(go);
        *wo = NULL;
        ins_err_set(err, "departure probability of %zu samples: out of memory", d->n);
        return INS_ERR_NOMEM;
    }
    ins_linear_output_weights(odo->odo, d->n, q, d->k, d->h, *wo, go);
    free(go);
    return INS_OK;
}

/*
 * The EKF's closed loop (mc_ekf_nominal: the filter tuned for the whole scene on the noise-free
 * inputs, its gains fixed along that run, ins_ekf_cov.h): each output's adjoint weights on the
 * IMU columns into d->w, on the initial error into d->g, on the rear interval speeds into
 * column 0 of md->wo (allocated here), and the noise-free run's own error (the filter's
 * position minus the truth's; the tangent is the estimate's perturbation) into the mean.
 */
static ins_status ekf_weights(const mc_scene *scene, const traj_nav_input *nav, dep_model *md,
                              dep_normal *d, ins_err *err)
{
    const size_t n = d->n, q = 2 * d->m;
    double *speed = malloc(n * sizeof *speed), *pos = malloc(3 * n * sizeof *pos);
    double *wz = malloc(n * sizeof *wz);
    md->wo = calloc(q * n * 6, sizeof *md->wo);
    ins_ekf_tangent *tan = NULL;
    size_t stride = 1;
    ins_status st = INS_ERR_NOMEM;
    if (speed == NULL || pos == NULL || wz == NULL || md->wo == NULL) {
        ins_err_set(err, "departure probability of %zu samples: out of memory", n);
    } else {
        st = mc_ekf_nominal(scene, nav, &md->odo->truth, &tan, speed, pos, &stride, err);
    }
    for (size_t o = 0; o < q && st == INS_OK; ++o) {
        const size_t k = d->k[o];
        double sel[INS_EKF_NX] = {0};
        sel[INS_EKF_POS] = d->h[9 * o];
        sel[INS_EKF_POS + 1] = d->h[9 * o + 1];
        double *w = d->w + o * n * 6;
        ins_ekf_tangent_adjoint(tan, k, sel, w, wz, d->g + 9 * o);
        memset(w + 6 * (k + 1), 0, 6 * (n - k - 1) * sizeof *w);  /* no weight after k */
        mc_ekf_update_speed_weights(wz, k + 1, n, stride, speed); /* speed: scratch now */
        for (size_t j = 0; j < n; ++j) {
            md->wo[(o * n + j) * 6] = speed[j];
        }
        const double *p = pos + 3 * k, *t = nav->tr->p_n_m + 3 * k;
        d->mean[o] += sel[INS_EKF_POS] * (p[0] - t[0]) + sel[INS_EKF_POS + 1] * (p[1] - t[1]);
    }
    ins_ekf_tangent_free(tan);
    free(speed);
    free(pos);
    free(wz);
    return st;
}

/* The linear model of the mode into *md (*own or *odo made here, to free), INS_ERR_NUMERIC. */
static ins_status model_of(const mc_scene *scene, const traj_nav_input *nav, dep_model *md,
                           ins_linear **own, mc_odo_models *odo, ins_err *err)
{
    memset(md, 0, sizeof *md);
    memset(odo, 0, sizeof *odo);
    *own = NULL;
    const mc_mode *mode = mc_mode_of(scene->nav_mode);
    if (mode->needs & MC_NEEDS_ODO) { /* dead reckoning or the EKF (mc_predict.c) */
        const ins_status st = mc_odo_models_make(scene, nav, odo, err);
        md->odo = st == INS_OK ? odo : NULL;
        md->lin =
            st == INS_OK && !(mc_mode_flags(mode, scene) & MC_MODE_COVARIANCE) ? odo->imu : NULL;
        return st;
    }
    ins_strapdown_cfg sd;
    traj_nav_strapdown_cfg(nav, 1, &sd);
    *own = ins_linear_new(&sd, &nav->x0, nav->n, nav->tr->gyro_radps, nav->f_b_mps2, err);
    md->lin = *own;
    return *own == NULL ? INS_ERR_NUMERIC : INS_OK;
}

/* The check of normal_of (every departure covariance): a mode whose error is linear in its inputs
 * (free inertial, dead reckoning). */
static ins_status check_mode(const mc_scene *scene, const traj *tr, size_t stop_first, ins_err *err)
{
    const mc_mode *mode = mc_mode_of(scene->nav_mode);
    if (!(mc_mode_flags(mode, scene) & (MC_MODE_LINEAR | MC_MODE_COVARIANCE))) {
        ins_err_set(err,
                    "%s: navigation mode %s: the exact departure probability needs a linear "
                    "model or a covariance analysis (expected free_inertial, dead_reckoning or "
                    "ekf)",
                    scene->path, mode->name);
        return INS_ERR_INPUT;
    }
    if (tr->n < 2) {
        ins_err_set(err, "%s: a trajectory of %zu samples (expected at least 2)", scene->path,
                    tr->n);
        return INS_ERR_INPUT;
    }
    if (stop_first >= tr->n) {
        ins_err_set(err,
                    "%s: the stop's first sample %zu is past the trajectory's last (%zu samples)",
                    scene->path, stop_first, tr->n);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* The normal of the scene's stop from sample stop_first into d: the model, the weights and
 * every term (after check_mode). */
static ins_status normal_of(const mc_scene *scene, const traj *tr, size_t stop_first, dep_normal *d,
                            ins_err *err)
{
    ins_status st = check_mode(scene, tr, stop_first, err);
    if (st != INS_OK) {
        return st;
    }
    ins_noise_cfg nc;
    ins_err e;
    if (ins_noise_cfg_init(&nc, 1.0 / tr->dt_s, scene->record_s, scene->pre_period_s, tr->n, &e) !=
        INS_OK) {
        ins_err_set(err, "%s: noise: %s", scene->path, e.msg);
        return INS_ERR_INPUT;
    }
    traj_nav_input nav;
    st = traj_nav_input_make(tr, (traj_gravity)scene->gravity_on, &nav, err);
    if (st != INS_OK) {
        return st;
    }
    dep_model md;
    ins_linear *own = NULL;
    mc_odo_models odo;
    st = model_of(scene, &nav, &md, &own, &odo, err);
    const int made = st == INS_OK && (st = normal_alloc(tr, stop_first, d, err)) == INS_OK;
    if (st == INS_OK && md.lin == NULL) {
        st = ekf_weights(scene, &nav, &md, d, err);
    } else if (st == INS_OK && md.odo != NULL) {
        st = odo_weights(md.odo, d, &md.wo, err);
    }
    if (st == INS_OK && md.lin != NULL) {
        ins_linear_output_weights(md.lin, d->n, 2 * d->m, d->k, d->h, d->w, d->g);
    }
    if (st == INS_OK) {
        st = add_terms(scene, &nav, &md, &nc, d, err);
    }
    if (st != INS_OK && made) {
        normal_free(d);
    }
    free(md.wo);
    ins_linear_free(own);
    mc_odo_models_free(&odo);
    traj_nav_input_free(&nav);
    return st;
}

ins_status mc_departure_cov(const mc_scene *scene, const traj *tr, size_t stop_first, size_t *m,
                            size_t *k, double *c, double *mean, ins_err *err)
{
    dep_normal d;
    ins_status st = normal_of(scene, tr, stop_first, &d, err);
    if (st != INS_OK) {
        return st;
    }
    *m = d.m;
    memcpy(k, d.k, d.m * sizeof *k);
    memcpy(c, d.c, 4 * d.m * d.m * sizeof *c);
    memcpy(mean, d.mean, 2 * d.m * sizeof *mean);
    normal_free(&d);
    return INS_OK;
}

ins_status mc_departure_exact_run(const mc_scene *scene, const traj *tr, size_t stop_first,
                                  mc_departure_exact *out, ins_err *err)
{
    const double t0 = now_s();
    dep_normal d;
    ins_status st = normal_of(scene, tr, stop_first, &d, err);
    if (st != INS_OK) {
        return st;
    }
    mc_departure_exact r;
    r.n_times = d.m;
    r.grid_dt_s = d.m > 1 ? tr->t_s[d.k[1]] - tr->t_s[d.k[0]] : tr->t_s[d.k[0]] - tr->t_s[d.k0];
    for (int i = 0; i < MC_DEP_N && st == INS_OK; ++i) {
        const double margin = mc_dep_margin_m(&scene->lane, i);
        r.p[i] = r.err3[i] = NAN;
        if (margin > 0.0) {
            st = answer(&d, i, margin, scene->seed + (uint64_t)i, &r.p[i], &r.err3[i], err);
        }
    }
    normal_free(&d);
    r.wall_s = now_s() - t0;
    if (st == INS_OK) {
        *out = r;
    }
    return st;
}

void mc_departure_mc_of(const mc_lane *lane, const double *ext, long iterations, double level,
                        mc_departure_mc *out)
{
    memset(out, 0, sizeof *out);
    out->n = iterations;
    ins_gsl_errors_returned();
    const double a2 = (1.0 - level) / 2.0;
    for (int i = 0; i < MC_DEP_N; ++i) {
        const double margin = mc_dep_margin_m(lane, i);
        out->p[i] = out->lo[i] = out->hi[i] = NAN;
        if (!(margin > 0.0) || ext == NULL || iterations < 1) {
            continue;
        }
        long k = 0;
        for (long it = 0; it < iterations; ++it) {
            const double *e = ext + (size_t)it * MC_EXT_N;
            /* the truth is the path minus the error: left of it when the error is right */
            k += i == MC_DEP_LEFT    ? e[MC_EXT_CROSS_MAX] > margin
                 : i == MC_DEP_RIGHT ? e[MC_EXT_CROSS_MIN] < -margin
                                     : e[MC_EXT_ALONG_MIN] < -margin;
        }
        const double n = (double)iterations, kk = (double)k;
        out->count[i] = k;
        out->p[i] = kk / n;
        out->lo[i] = k == 0 ? 0.0 : gsl_cdf_beta_Pinv(a2, kk, n - kk + 1.0);
        out->hi[i] = k == iterations ? 1.0 : gsl_cdf_beta_Pinv(1.0 - a2, kk + 1.0, n - kk);
    }
}
