/* mc_predict_ekf.c - the closed-loop prediction of an ekf scene (see mc_predict_ekf.h). */
#include "mc_predict_ekf.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mc_ekf.h"

void mc_ekf_model_free(mc_ekf_model *m)
{
    ins_ekf_tangent_free(m->tan);
    mc_odo_models_free(&m->odo);
    for (size_t s = 0; s < MC_EKF_MAX_OUT; ++s) {
        for (int c = 0; c < 3; ++c) {
            free(m->out[s].w_u[c]);
            free(m->out[s].w_iv[c]);
            free(m->out[s].w_g[c]);
        }
    }
    free(m->pos_m);
    free(m->k_fix);
    memset(m, 0, sizeof *m);
}

/* The samples predicted: steps (each < n, no repeats, at most MC_EKF_MAX_OUT − 1) and the last. */
static void output_samples(mc_ekf_model *m, const size_t *steps, size_t n_steps)
{
    m->n_out = 0;
    for (size_t i = 0; i <= n_steps && m->n_out < MC_EKF_MAX_OUT; ++i) {
        const size_t k = i < n_steps ? steps[i] : m->n - 1;
        int seen = k >= m->n;
        for (size_t j = 0; j < m->n_out && !seen; ++j) {
            seen = m->out[j].k_out == k;
        }
        if (!seen && (i == n_steps || m->n_out + 1 < MC_EKF_MAX_OUT)) {
            m->out[m->n_out++].k_out = k;
        }
    }
}

/* The fixes of the model (k_fix) and room for their weights; INS_OK or INS_ERR_NOMEM. */
static ins_status fix_weights_alloc(mc_ekf_model *m, ins_err *err)
{
    m->n_fix = ins_ekf_tangent_n_fix(m->tan);
    if (m->n_fix == 0) {
        return INS_OK;
    }
    int ok = (m->k_fix = malloc(m->n_fix * sizeof *m->k_fix)) != NULL;
    for (size_t f = 0; ok && f < m->n_fix; ++f) {
        m->k_fix[f] = ins_ekf_tangent_fix_k_meas(m->tan, f);
    }
    for (size_t s = 0; ok && s < m->n_out; ++s) {
        for (int c = 0; c < 3 && ok; ++c) {
            ok = (m->out[s].w_g[c] = malloc(6 * m->n_fix * sizeof(double))) != NULL;
        }
    }
    if (!ok) {
        ins_err_set(err, "ekf covariance analysis of %zu GNSS fixes: out of memory", m->n_fix);
        return INS_ERR_NOMEM;
    }
    return INS_OK;
}

/* The weights of δp N, E, D at each output sample (the model made), w_z scratch of n. */
static ins_status model_weights(mc_ekf_model *m, size_t stride, double *w_z, ins_err *err)
{
    ins_status st = fix_weights_alloc(m, err);
    for (size_t s = 0; s < m->n_out && st == INS_OK; ++s) {
        mc_ekf_weights *w = &m->out[s];
        for (int c = 0; c < 3 && st == INS_OK; ++c) {
            double sel[INS_EKF_NX] = {0};
            sel[INS_EKF_POS + c] = 1.0;
            st = ins_ekf_tangent_adjoint_gnss(m->tan, w->k_out, sel, w->w_u[c], w_z, w->w_g[c],
                                              w->w_x0[c], err);
            mc_ekf_update_speed_weights(w_z, w->k_out + 1, m->n, stride, w->w_iv[c]);
        }
    }
    return st;
}

ins_status mc_ekf_model_make(const mc_scene *scene, const traj_nav_input *nav, const size_t *steps,
                             size_t n_steps, mc_ekf_model *m, ins_err *err)
{
    memset(m, 0, sizeof *m);
    ins_status st = mc_odo_models_make(scene, nav, &m->odo, err);
    if (st != INS_OK) {
        return st;
    }
    m->n = nav->n;
    m->dt_s = nav->dt_s;
    output_samples(m, steps, n_steps);
    int ok = (m->pos_m = malloc(3 * m->n * sizeof(double))) != NULL;
    for (size_t s = 0; s < m->n_out; ++s) {
        for (int c = 0; c < 3; ++c) {
            const size_t len = INS_LIN_NU * (m->out[s].k_out + 1);
            ok = ok && (m->out[s].w_u[c] = malloc(len * sizeof(double))) != NULL;
            ok = ok && (m->out[s].w_iv[c] = malloc(m->n * sizeof(double))) != NULL;
        }
    }
    double *speed = ok ? malloc(m->n * sizeof(double)) : NULL;
    if (speed == NULL) {
        mc_ekf_model_free(m);
        ins_err_set(err, "ekf covariance analysis of %zu samples: out of memory", nav->n);
        return INS_ERR_NOMEM;
    }
    size_t stride = 1;
    st = mc_ekf_nominal(scene, nav, &m->odo.truth, &m->tan, speed, m->pos_m, &stride, err);
    if (st == INS_OK) {
        st = model_weights(m, stride, speed, err); /* speed: scratch now */
    }
    free(speed);
    if (st != INS_OK) {
        mc_ekf_model_free(m);
    }
    return st;
}

/* p[81n] NaN everywhere but the position block at the output samples. */
static void nan_fill(const mc_ekf_model *m, double *p, size_t len)
{
    for (size_t i = 0; i < len * m->n; ++i) {
        p[i] = NAN;
    }
}

/* The position block v[3][3] at output sample s into p (81 per sample). */
static void put_block(const mc_ekf_model *m, size_t s, double v[3][3], double *p)
{
    double *b = p + 81 * m->out[s].k_out;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            b[9 * i + j] = v[i][j];
        }
    }
}

/*
 * The position blocks (81 per output sample, NaN elsewhere) of a noise of statistics cov seen
 * through the weights of IMU column u (u >= 0: w_u, 6 columns per sample up to k_out) or,
 * u < 0, of the rear interval speeds (w_iv, one per sample of the record), into p. m->stop is
 * polled before each weighted sum (the O(n·lags) part of the analysis): INS_CANCELLED.
 */
static ins_status noise_blocks(const mc_ekf_model *m, const ins_lin_noise_cov *cov, int u,
                               double *p)
{
    nan_fill(m, p, 81);
    for (size_t s = 0; s < m->n_out; ++s) {
        const mc_ekf_weights *w = &m->out[s];
        const size_t stride = u >= 0 ? INS_LIN_NU : 1, n = u >= 0 ? w->k_out + 1 : m->n;
        double v[3][3];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j <= i; ++j) {
                if (mc_predict_stop_asked(m->stop)) {
                    return INS_CANCELLED;
                }
                const double *a = u >= 0 ? w->w_u[i] + u : w->w_iv[i];
                const double *b = u >= 0 ? w->w_u[j] + u : w->w_iv[j];
                v[i][j] = v[j][i] = ins_ekf_cov_bilinear(cov, a, b, stride, n);
            }
        }
        put_block(m, s, v, p);
    }
    return INS_OK;
}

ins_status mc_ekf_imu_state_cov(const mc_ekf_model *m, unsigned u, const ins_lin_noise_cov *cov,
                                double *p, ins_err *err)
{
    if (u >= INS_LIN_NU || cov->n != m->n) {
        ins_err_set(err,
                    "ekf covariance analysis: input column %u of a %zu-sample statistics "
                    "(expected a column < 6 and %zu samples)",
                    u, cov->n, m->n);
        return INS_ERR_INPUT;
    }
    return noise_blocks(m, cov, (int)u, p);
}

ins_status mc_ekf_imu_state_mean(const mc_ekf_model *m, unsigned u, const double *shape, double *x,
                                 ins_err *err)
{
    if (u >= INS_LIN_NU) {
        ins_err_set(err, "ekf covariance analysis: input column %u (expected < 6)", u);
        return INS_ERR_INPUT;
    }
    nan_fill(m, x, 9);
    for (size_t s = 0; s < m->n_out; ++s) {
        const mc_ekf_weights *w = &m->out[s];
        for (int c = 0; c < 3; ++c) {
            double sum = 0.0;
            for (size_t j = 0; j <= w->k_out; ++j) {
                sum += w->w_u[c][INS_LIN_NU * j + u] * shape[j];
            }
            x[9 * w->k_out + (size_t)c] = sum;
        }
    }
    return INS_OK;
}

ins_status mc_ekf_initial_cov(const mc_ekf_model *m, const double p0[81], double *p, ins_err *err)
{
    (void)err;
    nan_fill(m, p, 81);
    for (size_t s = 0; s < m->n_out; ++s) {
        const mc_ekf_weights *w = &m->out[s];
        double v[3][3];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                double sum = 0.0;
                for (int a = 0; a < 9; ++a) {
                    for (int b = 0; b < 9; ++b) {
                        sum += w->w_x0[i][a] * p0[9 * a + b] * w->w_x0[j][b];
                    }
                }
                v[i][j] = sum;
            }
        }
        put_block(m, s, v, p);
    }
    return INS_OK;
}

ins_status mc_ekf_odo_state_cov(const mc_scene *scene, const mc_ekf_model *m,
                                const mc_predict_term *t, double *p, ins_err *err)
{
    ins_lin_noise_cov cov = {0};
    ins_status st = mc_odo_term_cov_rear(scene, &m->odo, t, &cov, err);
    if (st != INS_OK) {
        return st;
    }
    st = noise_blocks(m, &cov, -1, p);
    ins_lin_cov_free(&cov);
    return st;
}

/* ---- the GNSS receiver's terms (mode ekf_gnss) ---- */

size_t mc_ekf_gnss_terms(const mc_scene *scene, mc_predict_term *terms, size_t n, size_t max)
{
    if (scene->nav_mode != MC_NAV_EKF_GNSS || !scene->gnss.on) {
        return n;
    }
    const ins_gnss_model *g = &scene->gnss.model;
    const double *sig[3] = {g->pos_white_m, g->pos_gm_m, g->vel_white_mps};
    static const char *const names[3] = {"pos white", "pos GM", "vel white"};
    static const unsigned rows[3] = {MC_GNSS_TERM_POS_WHITE, MC_GNSS_TERM_POS_GM,
                                     MC_GNSS_TERM_VEL_WHITE};
    for (int i = 0; i < 3; ++i) {
        if (sig[i][0] > 0.0 || sig[i][1] > 0.0 || sig[i][2] > 0.0) {
            mc_predict_term *t = mc_predict_term_add(terms, &n, max, "gnss ", names[i], sig[i][0]);
            if (t != NULL) {
                t->gnss_row = rows[i];
            }
        }
    }
    return n;
}

void mc_ekf_gnss_single(const mc_scene *scene, const mc_predict_term *t, mc_scene *out)
{
    if (scene->nav_mode != MC_NAV_EKF_GNSS) {
        return;
    }
    ins_gnss_model *g = &out->gnss.model;
    const ins_gnss_model *all = &scene->gnss.model;
    const unsigned r = t != NULL ? t->gnss_row : 0;
    for (int a = 0; a < 3; ++a) {
        g->pos_white_m[a] = r == MC_GNSS_TERM_POS_WHITE ? all->pos_white_m[a] : 0.0;
        g->pos_gm_m[a] = r == MC_GNSS_TERM_POS_GM ? all->pos_gm_m[a] : 0.0;
        g->vel_white_mps[a] = r == MC_GNSS_TERM_VEL_WHITE ? all->vel_white_mps[a] : 0.0;
    }
}

/* Σ_f Σ_f' x_f y_f' e^(−|t_f − t_f'|/τ) over the fixes (one axis, stride 6), in O(n_fix):
 * the sums over f' <= f of each, forward, with the diagonal counted once. */
static double gm_bilinear(const mc_ekf_model *m, const double *x, const double *y, double tau_s)
{
    double ax = 0.0, ay = 0.0, total = 0.0;
    for (size_t f = 0; f < m->n_fix; ++f) {
        const double phi =
            f > 0 ? exp(-(double)(m->k_fix[f] - m->k_fix[f - 1]) * m->dt_s / tau_s) : 0.0;
        ax = phi * ax + x[6 * f];
        ay = phi * ay + y[6 * f];
        total += x[6 * f] * ay + y[6 * f] * ax - x[6 * f] * y[6 * f];
    }
    return total;
}

/* The term's contribution of axis a to the position covariance (i, j) at output sample s. */
static double gnss_axis_cov(const mc_ekf_model *m, const ins_gnss_model *g, unsigned row,
                            const mc_ekf_weights *w, int i, int j, int a)
{
    if (row == MC_GNSS_TERM_POS_GM) {
        const double s2 = g->pos_gm_m[a] * g->pos_gm_m[a];
        return s2 > 0.0 ? s2 * gm_bilinear(m, w->w_g[i] + a, w->w_g[j] + a, g->gm_tau_s) : 0.0;
    }
    const int off = row == MC_GNSS_TERM_VEL_WHITE ? 3 + a : a;
    const double sig = row == MC_GNSS_TERM_VEL_WHITE ? g->vel_white_mps[a] : g->pos_white_m[a];
    double sum = 0.0;
    for (size_t f = 0; f < m->n_fix; ++f) {
        sum += w->w_g[i][6 * f + (size_t)off] * w->w_g[j][6 * f + (size_t)off];
    }
    return sig * sig * sum;
}

ins_status mc_ekf_gnss_state_cov(const mc_scene *scene, const mc_ekf_model *m,
                                 const mc_predict_term *t, double *p, ins_err *err)
{
    if (t->gnss_row == 0 || scene->nav_mode != MC_NAV_EKF_GNSS) {
        ins_err_set(err, "ekf covariance analysis: %s is not a GNSS receiver's term", t->name);
        return INS_ERR_INPUT;
    }
    nan_fill(m, p, 81);
    for (size_t s = 0; s < m->n_out; ++s) {
        const mc_ekf_weights *w = &m->out[s];
        double v[3][3] = {{0}};
        for (int i = 0; i < 3 && m->n_fix > 0; ++i) {
            for (int j = 0; j <= i; ++j) {
                for (int a = 0; a < 3; ++a) {
                    v[i][j] += gnss_axis_cov(m, &scene->gnss.model, t->gnss_row, w, i, j, a);
                }
                v[j][i] = v[i][j];
            }
        }
        put_block(m, s, v, p);
    }
    return INS_OK;
}
