/*
 * mc_budget.h - the error budget: which sensor, axis and noise source costs
 * how much position error, by Monte Carlo (one run per term and one with all
 * terms) and by the exact linear prediction (ins_linear.h), beside the
 * closed forms (doc/DESIGN.md "Exact linear prediction", issue 4).
 *
 * Terms are those of the prediction (mc_predict.h), one per row of the
 * table of noise kinds (ins_noise_kinds.h) and axis the scene has.
 */
#ifndef MC_BUDGET_H
#define MC_BUDGET_H

#include <stddef.h>
#include <stdio.h>

#include "ins_status.h"
#include "mc_predict.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

/* Convergence of one Monte Carlo: after each tenth of the iterations. */
#define MC_BUDGET_TENTHS 10
typedef struct mc_convergence {
    long iterations[MC_BUDGET_TENTHS];
    double wall_s[MC_BUDGET_TENTHS];
    double sigma_m[MC_BUDGET_TENTHS][MC_N_CHAN];   /* final-time 1σ */
    double ci_half_m[MC_BUDGET_TENTHS][MC_N_CHAN]; /* half-width of its 95 % interval */
} mc_convergence;

/* One Monte Carlo of the budget: one term alone, or all together. */
typedef struct mc_budget_row {
    int all;             /* 1: every term on */
    size_t term;         /* index into the prediction's terms (all == 0) */
    mc_result res;       /* statistics per sample */
    mc_convergence conv; /* σ after each tenth */
} mc_budget_row;

typedef struct mc_budget {
    mc_predict pred;
    size_t n_rows; /* pred.n_terms + 1, the last one all terms */
    mc_budget_row rows[MC_PREDICT_MAX_TERMS + 1];
    double wall_s;                /* wall time of all the Monte Carlos (s) */
    char note[INS_ERR_MSG_BYTES]; /* "" or why there is no exact column, for stderr:
                                     "strapsim: note: no exact linear prediction: ..." */
} mc_budget;

/*
 * mc_budget_predict - the first half of mc_budget_run: checks cfg and makes
 * the prediction into *b. When the prediction fails numerically (the Euler
 * singularity on a scene whose mechanism survives it) b->note says so and
 * the budget has no exact column (NaN). Returns INS_OK (free with
 * mc_budget_free) or the first error (*b freed).
 */
ins_status mc_budget_predict(const mc_run_cfg *cfg, mc_budget *b, ins_err *err);

/*
 * mc_budget_monte_carlo - the second half: one Monte Carlo per term and one
 * with every term, each with cfg's iterations, seed and threads (every term
 * keeps its own random numbers, so the all-terms run is the sum of the
 * single-term errors, iteration by iteration, to first order). Returns
 * INS_OK or the first error (*b freed).
 */
ins_status mc_budget_monte_carlo(const mc_run_cfg *cfg, mc_budget *b, ins_err *err);

/* mc_budget_run - mc_budget_predict, then mc_budget_monte_carlo. */
ins_status mc_budget_run(const mc_run_cfg *cfg, mc_budget *b, ins_err *err);

/* mc_budget_free - release; a zeroed struct is fine. */
void mc_budget_free(mc_budget *b);

/*
 * mc_budget_write - budget.csv, budget_vs_time.csv and convergence.csv into
 * dir (created if needed), each under a temporary name, renamed when all
 * are complete. When the scene's outputs name any of budget,
 * budget_vs_time, convergence only those are written, else all three.
 * Returns INS_OK or INS_ERR_IO (no file of this call left behind).
 */
ins_status mc_budget_write(const char *dir, const mc_budget *b, const mc_scene *scene,
                           const traj *tr, ins_err *err);

/* mc_budget_print - the final-time table, sorted by cross-track share (b->pred.note not included).
 */
void mc_budget_print(FILE *out, const mc_budget *b, const mc_scene *scene, const traj *tr);

/*
 * mc_budget_print_json - the budget as one JSON object (`budget --json`):
 * {"scene", "t_s", "rows": [{"term", "name", "iterations", and per channel
 * {"sigma_m", "sigma_ci95_lo_m", "sigma_ci95_hi_m", "3sigma_m", "lin_sigma_m",
 * "cf_sigma_m", "share"}}, ...]} in the order of budget.csv ("all" last);
 * null where there is no value.
 */
void mc_budget_print_json(FILE *out, const mc_budget *b, const mc_scene *sc, const traj *tr);

#endif
