/* mc_compare.c - candidates side by side: prediction, Monte Carlo, limit (see mc_compare.h). */
#include "mc_compare.h"

#include <math.h>
#include <stdio.h>

#include "mc_mode.h"
#include "mc_predict.h"

const int mc_compare_chan[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};

/*
 * The sample nearest to time t_s (from the start) of tr, or an error for a
 * time outside [0, span]: one past the end would round back onto the last
 * sample and be reported as a time it is not (as `run --report-times`).
 */
static ins_status time_index(const traj *tr, double t_s, size_t *k, ins_err *e)
{
    const double span = tr->t_s[tr->n - 1] - tr->t_s[0];
    const double kd = round(t_s / tr->dt_s);
    if (!(t_s >= 0.0 && t_s <= span)) {
        ins_err_set(e, "--at-s %.10g s is beyond the trajectory's %g s (expected 0 to %g s)", t_s,
                    span, span);
        return INS_ERR_INPUT;
    }
    *k = kd < (double)(tr->n - 1) ? (size_t)kd : tr->n - 1;
    return INS_OK;
}

ins_status mc_compare_times(const traj *tr, const double *at_s, size_t n_at, size_t *k,
                            mc_compare_result *r, ins_err *e)
{
    ins_status st = INS_OK;
    const size_t n_times = n_at > 0 ? n_at : 1;
    for (size_t j = 0; j < n_times && st == INS_OK; ++j) {
        k[j] = tr->n - 1;
        st = n_at > 0 ? time_index(tr, at_s[j], &k[j], e) : INS_OK;
        r->t_s[j] = tr->t_s[k[j]] - tr->t_s[0];
    }
    for (size_t j = 0; j < MC_COMPARE_MAX_TIMES; ++j) {
        for (int ch = 0; ch < 3; ++ch) {
            r->mc[j][ch] = r->lo[j][ch] = r->hi[j][ch] = NAN;
            r->worst_mc3_m[ch] = r->worst_mc_t_s[ch] = NAN;
        }
    }
    {
        const mc_lane none = {0};
        mc_departure_mc_of(&none, NULL, 0, 0.95, &r->dep_mc); /* NaN until a Monte Carlo */
    }
    return st;
}

/* The prediction's worst point over the stop: max of 3σ per channel and its time. */
static void worst_lin(const mc_predict *p, const traj *tr, mc_compare_result *r)
{
    for (int c = 0; c < 3; ++c) {
        r->worst_lin3_m[c] = r->worst_lin_t_s[c] = NAN;
        for (size_t i = 0; i < tr->n; ++i) {
            const double v = 3.0 * mc_predict_sigma_total(p, i, mc_compare_chan[c]);
            if (!(v <= r->worst_lin3_m[c])) {
                r->worst_lin3_m[c] = v;
                r->worst_lin_t_s[c] = tr->t_s[i] - tr->t_s[0];
            }
        }
    }
}

/* The first term without an exact prediction, and its file, into r->no_lin ("" when none). */
static void no_lin(const mc_predict *p, const mc_scene *scene, size_t k0, mc_compare_result *r)
{
    r->no_lin[0] = '\0';
    for (size_t i = 0; i < p->n_terms && r->no_lin[0] == '\0'; ++i) {
        if (!isfinite(mc_predict_var(p, i, k0, mc_compare_chan[0]))) {
            snprintf(r->no_lin, sizeof r->no_lin, "%s: no exact prediction for %s",
                     mc_predict_term_file(scene, &p->terms[i]), p->terms[i].name);
        }
    }
}

ins_status mc_compare_predict(const mc_scene *scene, const traj *tr, const size_t *k,
                              size_t n_times, mc_compare_result *r, ins_err *e)
{
    mc_predict p;
    ins_status st = mc_predict_run(scene, tr, &p, e);
    if (st != INS_OK) {
        return st;
    }
    for (size_t j = 0; j < n_times; ++j) {
        for (int c = 0; c < 3; ++c) {
            r->lin[j][c] = mc_predict_sigma_total(&p, k[j], mc_compare_chan[c]);
        }
    }
    no_lin(&p, scene, k[0], r);
    worst_lin(&p, tr, r);
    mc_predict_free(&p);
    r->lane = scene->lane.on;
    for (int i = 0; i < MC_DEP_N; ++i) {
        r->margin_m[i] = mc_dep_margin_m(&scene->lane, i);
        r->dep_exact.p[i] = r->dep_exact.err3[i] = NAN;
    }
    ins_err why;
    /* before the Monte Carlo: on the stop its run will have (each candidate in its scene's
       mode), where that run's extremes begin */
    const mc_run_cfg run = {.scene = scene, .tr = tr};
    if (scene->lane.on &&
        mc_departure_exact_run(scene, tr, mc_run_stop_first(&run), &r->dep_exact, &why) != INS_OK) {
        for (int i = 0; i < MC_DEP_N; ++i) {
            r->dep_exact.p[i] = r->dep_exact.err3[i] = NAN; /* a mode without the model */
        }
    }
    return INS_OK;
}

ins_status mc_compare_monte_carlo(const mc_run_cfg *cfg, const size_t *k, size_t n_times,
                                  mc_compare_result *r, ins_err *e)
{
    mc_result res;
    mc_run_stats stats = {.extremes = cfg->scene->lane.on};
    const mc_run_resume rs = {.stats = &stats};
    /* mc_run refuses an aided scene it is not told to run; a lane keeps the extremes */
    const int plain =
        !cfg->scene->lane.on ||
        (cfg->mode == NULL && mc_mode_of(cfg->scene->nav_mode) != &mc_mode_free_inertial);
    ins_status st = plain ? mc_run(cfg, &res, e) : mc_run_resumable(cfg, &rs, &res, e);
    if (st != INS_OK) {
        return st;
    }
    for (int c = 0; c < 3; ++c) {
        r->worst_mc3_m[c] = r->worst_mc_t_s[c] = NAN;
        for (size_t i = 0; i < cfg->tr->n; ++i) {
            const double v = 3.0 * mc_acc_sigma(res.acc, i, (size_t)mc_compare_chan[c]);
            if (!(v <= r->worst_mc3_m[c])) {
                r->worst_mc3_m[c] = v;
                r->worst_mc_t_s[c] = cfg->tr->t_s[i] - cfg->tr->t_s[0];
            }
        }
    }
    mc_departure_mc_of(&cfg->scene->lane, res.ext, res.iterations, 0.95, &r->dep_mc);
    for (size_t j = 0; j < n_times; ++j) {
        for (int c = 0; c < 3; ++c) {
            const double s = mc_acc_sigma(res.acc, k[j], (size_t)mc_compare_chan[c]);
            r->mc[j][c] = s;
            mc_sigma_ci(s, res.iterations, 0.95, &r->lo[j][c], &r->hi[j][c]);
        }
    }
    r->iterations = res.iterations;
    mc_result_free(&res);
    return INS_OK;
}

int mc_compare_meets(const mc_compare_req *q, const mc_compare_result *r, size_t j)
{
    if (!(q->limit_m > 0.0)) {
        return -1;
    }
    const int c = q->axis == MC_CHAN_ALONG ? 0 : q->axis == MC_CHAN_CROSS ? 1 : 2;
    const double s = isfinite(r->mc[j][c]) ? r->mc[j][c] : r->lin[j][c];
    return 3.0 * s <= q->limit_m ? 1 : 0;
}
