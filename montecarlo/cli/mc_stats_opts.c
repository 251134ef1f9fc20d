/* mc_stats_opts.c - the statistics options of `strapsim run` (see mc_stats_opts.h). */
#include "mc_stats_opts.h"

#include <math.h>
#include <stdio.h>

#include <stdlib.h>
#include <string.h>

#include "mc_cli.h"
#include "mc_limits.h"
#include "mc_pct_file.h"
#include "mc_mode.h"
#include "mc_predict.h"

/* Parse "T[,T...]" into steps of tr (nearest sample); the last sample appended. 0 or exit 2. */
static int parse_times(const char *text, const traj *tr, size_t *steps, size_t *n_out)
{
    size_t n = 0;
    const double t_end_s = tr->t_s[tr->n - 1] - tr->t_s[0];
    char buf[32];
    for (const char *p = text; p != NULL && *p != '\0';) {
        const char *comma = strchr(p, ',');
        const size_t len = comma != NULL ? (size_t)(comma - p) : strlen(p);
        double t = 0.0;
        if (len == 0 || len >= sizeof buf || n >= MC_MAX_REPORT_TIMES) {
            return mc_cli_usage_error("run", "--report-times expects at most 15 comma-separated "
                                             "times in seconds");
        }
        memcpy(buf, p, len);
        buf[len] = '\0';
        if (!mc_cli_parse_double(buf, 0.0, t_end_s, &t)) {
            char msg[160];
            snprintf(msg, sizeof msg,
                     "--report-times: '%s' is not a time of the trajectory (expected 0 to %.6g s)",
                     buf, t_end_s);
            return mc_cli_usage_error("run", msg);
        }
        steps[n++] =
            (size_t)lround(t / tr->dt_s) < tr->n ? (size_t)lround(t / tr->dt_s) : tr->n - 1;
        p = comma != NULL ? comma + 1 : NULL;
        if (comma != NULL && *p == '\0') {
            return mc_cli_usage_error("run", "--report-times: a time after the last comma");
        }
    }
    int has_last = 0;
    for (size_t i = 0; i < n; ++i) {
        has_last |= steps[i] == tr->n - 1;
    }
    if (!has_last) {
        steps[n++] = tr->n - 1;
    }
    *n_out = n;
    return 0;
}

/*
 * The exact linear variance and mean of the terms the prediction covers
 * (a term without a prediction, NaN, is left out: it stays in the residual).
 */
static int lin_moments(mc_stats_opts *o, const mc_run_cfg *cfg, size_t n_steps)
{
    mc_predict p;
    ins_err e;
    /* a filter's covariance analysis is made at the report times (its values elsewhere NaN) */
    if (mc_predict_run_at(cfg->scene, cfg->tr, o->steps, n_steps, &p, &e) != INS_OK) {
        fprintf(stderr, "strapsim: note: no control variate (no exact linear prediction: %s)\n",
                e.msg);
        return 0;
    }
    const size_t len = cfg->tr->n * MC_N_CHAN;
    o->lin_var_m2 = calloc(len, sizeof(double));
    o->lin_mean_m = calloc(len, sizeof(double));
    for (size_t i = 0; i < p.n_terms && o->lin_var_m2 != NULL && o->lin_mean_m != NULL; ++i) {
        for (size_t k = 0; k < cfg->tr->n; ++k) {
            for (int c = 0; c < MC_N_CHAN; ++c) {
                const double v = mc_predict_var(&p, i, k, c), m = mc_predict_mean(&p, i, k, c);
                if (isfinite(v) && isfinite(m)) {
                    o->lin_var_m2[k * MC_N_CHAN + (size_t)c] += v;
                    o->lin_mean_m[k * MC_N_CHAN + (size_t)c] += m;
                }
            }
        }
    }
    /* the exact column of the same prediction, the bits run would compute again beside the
       Monte Carlo (no memory for it: run computes it so) */
    o->lin_sigma_m = malloc(len * sizeof(double));
    if (o->lin_sigma_m != NULL) {
        mc_predict_sigma_series(&p, o->lin_sigma_m);
    }
    mc_predict_free(&p);
    if (o->lin_var_m2 == NULL || o->lin_mean_m == NULL) {
        fprintf(stderr, "strapsim: note: no control variate (out of memory)\n");
        mc_stats_opts_free(o);
        return 0;
    }
    return 1;
}

/* The percentile rows of the run (a resumed run: the checkpointed ones read); 1, or 0: none. */
static int pct_rows(mc_stats_opts *o, const mc_run_cfg *cfg, const mc_ckpt_info *saved,
                    const char *dir)
{
    const size_t n_rep = mc_run_n_report(&o->stats);
    o->pct = calloc((size_t)cfg->iterations * n_rep * MC_PCT_N_CHAN, sizeof(double));
    if (o->pct == NULL) {
        fprintf(stderr, "strapsim: note: no percentiles (out of memory)\n");
        return 0;
    }
    ins_err e;
    if (saved != NULL && saved->blocks * MC_BLOCK_ITERATIONS > cfg->iterations) {
        return 1; /* more rows than this run's: resume_check refuses the run (fewer
                     iterations than the checkpoint holds); the buffer holds no more */
    }
    /* the grid of the stop's rows: each percentile's worst over the stop (mc_result.grid) */
    const size_t grid_first = mc_run_stop_first(cfg), n_stop = cfg->tr->n - grid_first;
    const size_t grid_m = mc_run_grid_n(n_stop);
    o->grid = mc_run_grid_kept(cfg->iterations, n_stop)
                  ? calloc((size_t)cfg->iterations * grid_m * MC_PCT_N_CHAN, sizeof(double))
                  : NULL;
    int grid_ok = 1;
    if (saved != NULL && saved->blocks > 0 &&
        mc_pct_read(dir, saved, o->steps, n_rep, o->pct, grid_m, grid_first, o->grid, &grid_ok,
                    &e) != INS_OK) {
        fprintf(stderr, "strapsim: note: no percentiles for this resumed run: %s\n", e.msg);
        free(o->pct);
        free(o->grid);
        o->pct = o->grid = NULL;
        return 0;
    }
    if (!grid_ok) { /* an older checkpoint: no worst over the stop (the table says so) */
        free(o->grid);
        o->grid = NULL;
    }
    return 1;
}

int mc_stats_opts_make(mc_stats_opts *o, const mc_run_cfg *cfg, int no_cv, int no_pct,
                       double precision, const char *report_times, size_t ckpt_n_chan,
                       const mc_ckpt_info *saved, const char *dir)
{
    memset(o, 0, sizeof *o);
    size_t n = 0;
    int rc = parse_times(report_times, cfg->tr, o->steps, &n);
    if (rc != 0) {
        return rc;
    }
    /* a resumed run accumulates what its checkpoint holds */
    const mc_run_stats with_cv = {.cv = 1}; /* the channels of the mode's control variate */
    const size_t cv_n_chan = mc_mode_n_chan(mc_mode_of_cfg(cfg), &with_cv);
    const int want_cv = ckpt_n_chan != 0 ? ckpt_n_chan == cv_n_chan : !no_cv;
    o->stats.cv = want_cv && lin_moments(o, cfg, n);
    if (want_cv && !o->stats.cv && ckpt_n_chan == cv_n_chan) {
        mc_stats_opts_free(o);
        return mc_cli_usage_error("run", "the checkpoint has control-variate channels but the "
                                         "exact linear prediction failed");
    }
    o->stats.cv_lin_var_m2 = o->lin_var_m2;
    o->stats.cv_lin_mean_m = o->lin_mean_m;
    o->stats.precision = precision;
    o->stats.report_steps = o->steps;
    o->stats.n_report = n;
    o->stats.percentiles = !no_pct;
    ins_err e;
    ins_status st = mc_limits_check_stats(cfg, &o->stats, &e); /* before the samples' memory */
    if (st != INS_OK) {
        /* a refused run's exact linear moments and 1σ (n x 5 doubles, three times) */
        mc_stats_opts_free(o);
        return mc_cli_fail(st, &e);
    }
    o->stats.percentiles = !no_pct && pct_rows(o, cfg, saved, dir);
    o->stats.pct_buf = o->pct;
    o->stats.grid_buf = o->stats.percentiles ? o->grid : NULL;
    return 0;
}

void mc_stats_opts_free(mc_stats_opts *o)
{
    free(o->lin_var_m2);
    free(o->lin_mean_m);
    free(o->lin_sigma_m);
    free(o->pct);
    free(o->grid);
    o->pct = o->grid = o->lin_var_m2 = o->lin_mean_m = o->lin_sigma_m = NULL;
}
