/*
 * mc_budget.h - the error budget: which sensor, axis and noise source costs
 * how much position error, by Monte Carlo (one run per term and one with all
 * terms) and by the exact linear prediction (ins_linear.h), beside the
 * closed forms (doc/DESIGN.md "Exact linear prediction").
 *
 * Terms are those of the prediction (mc_predict.h), one per row of the
 * table of noise kinds (ins_noise_kinds.h) and axis the scene has.
 */
#ifndef MC_BUDGET_H
#define MC_BUDGET_H

#include <stddef.h>
#include <stdio.h>

#include "ins_status.h"
#include "mc_checkpoint.h"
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
    int interrupted;              /* 1: stopped by mc_budget_ckpt.should_stop (n_rows done) */
    int ekf; /* 1: an ekf scene (doc/ekf.md "Budget"): no exact or closed-form column, each row
                run with the whole scene's filter tuning (mc_run_cfg.navigator_scene), shares of
                the sum of the rows' Monte-Carlo variances, and the root sum of the rows
                (MC_BUDGET_ROOT_SUM) beside "all" */
} mc_budget;

/* The label of the ekf budget's root sum of the rows (budget.csv, budget_vs_time.csv). */
#define MC_BUDGET_ROOT_SUM "root_sum_rows"

/*
 * mc_budget_row_sum_var - Σ over the term rows of the Monte-Carlo variance (m²) at sample k,
 * channel c (the square of the root sum of the rows; NaN when there is no term row).
 */
double mc_budget_row_sum_var(const mc_budget *b, size_t k, int c);

/*
 * mc_budget_mc_rows - the Monte-Carlo rows at sample k into rows[0 .. n_rows + 1) as the
 * prediction's table rows (mc_predict_row): the terms by share of the cross-track variance
 * (share: of the sum of the rows' variances), then MC_BUDGET_ROOT_SUM (share NaN), then
 * "all" (share: its variance over the sum of the rows'); the exact and closed-form fields
 * NaN. For an ekf budget (strapsim modes). Returns the number of rows written.
 */
size_t mc_budget_mc_rows(const mc_budget *b, const traj *tr, size_t k, mc_predict_row *rows);

/*
 * Checkpoints of a budget (`strapsim budget`, `budget --resume DIR`): one
 * run checkpoint per configuration, DIR/budget_RR.ckpt (RR its 0-based
 * index, two digits; the format of mc_checkpoint.h, whose identity lines
 * are the whole scene's), and the index DIR/budget.ckpt, written after it:
 *
 *   strapsim budget checkpoint 1
 *   configurations: 14            terms + 1 (the budget's rows)
 *   iterations: 1000              per configuration
 *   row: 0 20 10                  index, whole blocks in budget_00.ckpt, tenths recorded
 *   tenth: 100 0x1p+0 0x... ...   per recorded tenth (mc_convergence): iterations, wall_s,
 *   ...                           1 sigma and 95 % half-width per channel (C99 %a)
 *   checksum: 0123456789abcdef    FNV-1a 64 of every byte before this line
 *
 * Rows 0 .. n-1 are listed: the first n-1 finished, the last the one under
 * way (or finished too). Each configuration's blocks merge in block order
 * (mc_run.h), so a budget resumed from its checkpoints gives the same bits
 * as one run straight through (convergence.csv aside: its wall_s, and the
 * tenths passed while an interrupted configuration stopped are recorded at
 * the checkpoint's count).
 */
#define MC_BUDGET_CKPT_FILE "budget.ckpt"

/* What budget.ckpt holds for one configuration. */
typedef struct mc_budget_saved_row {
    long blocks;         /* whole blocks in budget_RR.ckpt */
    int tenths;          /* conv entries recorded, 0 .. MC_BUDGET_TENTHS */
    mc_convergence conv; /* entries [0, tenths) */
} mc_budget_saved_row;

/* A budget's checkpoint as read back (mc_budget_ckpt_read). */
typedef struct mc_budget_saved {
    size_t configurations; /* rows of the budget */
    long iterations;       /* per configuration */
    size_t n_rows;         /* rows listed: 1 .. configurations */
    mc_budget_saved_row rows[MC_PREDICT_MAX_TERMS + 1];
    mc_ckpt_info info; /* identity, from budget_00.ckpt */
} mc_budget_saved;

/* Where and when a budget checkpoints, and whether it resumes (zero: none). */
typedef struct mc_budget_ckpt {
    const char *dir;                           /* output directory; NULL: no checkpoints */
    mc_ckpt_info info;                         /* the budget's identity (mc_ckpt_info_init) */
    double checkpoint_s;                       /* least time between two checkpoints (s) */
    int (*should_stop)(void *ctx);             /* non-NULL and non-zero: stop (a signal) */
    void *stop_ctx;                            /* its argument */
    const mc_budget_saved *saved;              /* resume from these, or NULL */
    ins_status status;                         /* of the latest checkpoint write */
    ins_err err;                               /* its message */
    long row_blocks[MC_PREDICT_MAX_TERMS + 1]; /* internal: blocks checkpointed per row */
    double t_last_s;                           /* internal: time of the last write */
} mc_budget_ckpt;

/*
 * mc_budget_monte_carlo_ckpt - mc_budget_monte_carlo with checkpoints into
 * ck->dir and, with ck->saved, resumed from them: each configuration starts
 * after its checkpointed blocks (budget_RR.ckpt, checked against ck->info).
 * A checkpoint is written after a block when checkpoint_s has passed, at the
 * last whole block of a configuration and when should_stop asks; a failed
 * write is kept in ck->status (the budget goes on). Stopped: INS_OK with
 * b->interrupted = 1 (and the rows done). Returns as mc_budget_monte_carlo,
 * plus INS_ERR_INPUT for a checkpoint that does not fit.
 */
ins_status mc_budget_monte_carlo_ckpt(const mc_run_cfg *cfg, mc_budget *b, mc_budget_ckpt *ck,
                                      ins_err *err);

/*
 * mc_budget_ckpt_read - read and check DIR/budget.ckpt (checksum, every
 * line, ranges) and the identity of DIR/budget_00.ckpt. Returns INS_OK, or
 * INS_ERR_INPUT ("path:line: what is wrong (expected ...)"), INS_ERR_NOMEM.
 */
ins_status mc_budget_ckpt_read(const char *dir, mc_budget_saved *saved, ins_err *err);

/*
 * mc_budget_predict - the first half of mc_budget_run: checks cfg and makes
 * the prediction into *b. When the prediction fails numerically (the Euler
 * singularity on a scene whose mechanism survives it) b->note says so and
 * the budget has no exact column (NaN). An ekf scene has none either (the
 * filter is not linear in its inputs' errors): its terms only, b->ekf = 1. Returns INS_OK (free
 * with mc_budget_free) or the first error (*b freed).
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

/* The final-time figures of one row and channel (the table, budget.csv and the JSON). */
typedef struct mc_budget_final {
    double sigma, lo, hi; /* Monte-Carlo 1σ (m) and its 95 % χ² interval */
    double lin, cf;       /* the exact linear and the closed-form 1σ (m; NaN: none) */
    double share;         /* share of the variance (mc_budget_share_order) */
} mc_budget_final;

/* mc_budget_row_name, mc_budget_row_label - a row's term name and label ("all" for all terms). */
const char *mc_budget_row_name(const mc_budget *b, const mc_budget_row *r);
const char *mc_budget_row_label(const mc_budget *b, const mc_budget_row *r);

/* mc_budget_row_lin_var - exact linear variance (m²) of a row at sample k (all: the sum over
 * terms). */
double mc_budget_row_lin_var(const mc_predict *p, const mc_budget_row *r, size_t k, int c);

/* mc_budget_row_final - the final-time figures of row r, channel c (the closed form of the
 * row's own scene, none for an ekf budget). */
mc_budget_final mc_budget_row_final(const mc_budget *b, const mc_budget_row *r, const mc_scene *sc,
                                    const traj *tr, int c);

/* mc_budget_share_order - order[0 .. n_rows): the rows by share of the cross-track variance,
 * largest first (ties by term order), "all" last: the order of the table, budget.csv and the
 * JSON. */
void mc_budget_share_order(const mc_budget *b, const traj *tr, size_t *order);

#endif
