/*
 * mc_stats_opts.h - what `strapsim run` accumulates beyond the plain
 * moments (doc/statistics.md): the control variate's exact linear moments,
 * the report times, percentiles and --precision, made from the options and
 * the loaded inputs.
 */
#ifndef MC_STATS_OPTS_H
#define MC_STATS_OPTS_H

#include "mc_checkpoint.h"
#include "mc_run.h"

/* Report times beyond the final one (--report-times). */
#define MC_MAX_REPORT_TIMES 15

/* The run's statistics options and the arrays they point into (owned). */
typedef struct mc_stats_opts {
    mc_run_stats stats;
    size_t steps[MC_MAX_REPORT_TIMES + 1];
    double *lin_var_m2; /* [n·MC_N_CHAN] exact variance of the terms the prediction covers */
    double *lin_mean_m; /* [n·MC_N_CHAN] their mean (fixed terms) */
    double *pct;        /* percentiles: [iterations · steps · MC_PCT_N_CHAN] (stats.pct_buf) */
    double *grid;       /* percentiles: [iterations · mc_run_grid_n · MC_PCT_N_CHAN]
                           (stats.grid_buf), NULL when a resumed run's file has none */
    /* [n·MC_N_CHAN] the exact linear 1σ of all terms of the control variate's prediction
       (mc_predict_sigma_series): run's exact column, made once for both; NULL: none (no
       control variate, or no memory for it) */
    double *lin_sigma_m;
} mc_stats_opts;

/*
 * mc_stats_opts_make - from --no-cv (no_cv), --no-percentiles (no_pct),
 * --precision (fraction, 0: off) and --report-times (text or NULL): the
 * report steps (each time rounded to the nearest sample, the last sample
 * appended when absent), the exact linear moments of the covered terms
 * (mc_predict_run; without a prediction the control variate is off, with a
 * note on stderr) and its exact 1σ (lin_sigma_m), the percentile rows
 * (a resumed run: those of the checkpointed blocks from DIR/strapsim.pct, mc_pct_file.h; without
 * them no percentiles, with a note). ckpt_n_chan: the channels of a resumed checkpoint (0: a new
 * run), which decide the control variate; saved and dir: its identity and directory (NULL: a new
 * run). The memory of the statistics is checked (mc_limits_check_stats) before the samples are
 * allocated. Returns 0, or an exit status after the message (2: a usage
 * error or a run too large for the memory), *o then holding nothing.
 */
int mc_stats_opts_make(mc_stats_opts *o, const mc_run_cfg *cfg, int no_cv, int no_pct,
                       double precision, const char *report_times, size_t ckpt_n_chan,
                       const mc_ckpt_info *saved, const char *dir);

/* mc_stats_opts_free - release the arrays; a zeroed struct is fine. */
void mc_stats_opts_free(mc_stats_opts *o);

#endif
