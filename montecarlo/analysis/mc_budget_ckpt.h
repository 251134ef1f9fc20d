/*
 * mc_budget_ckpt.h - private to montecarlo/analysis: the checkpoint files of
 * a budget (mc_budget.h, "Checkpoints of a budget").
 */
#ifndef MC_BUDGET_CKPT_H
#define MC_BUDGET_CKPT_H

#include <stddef.h>

#include "mc_budget.h"

/* "budget_RR.ckpt" of configuration row. */
void mc_budget_ckpt_row_name(size_t row, char *name, size_t size);

/*
 * mc_budget_ckpt_save - write budget_CUR.ckpt (total, blocks) and then the
 * index of rows 0 .. cur (cur with tenths_cur recorded tenths). The result
 * is in ck->status and ck->err.
 */
void mc_budget_ckpt_save(mc_budget_ckpt *ck, const mc_budget *b, size_t cur, int tenths_cur,
                         long iterations, const mc_acc *total, long blocks);

/*
 * mc_budget_ckpt_load_row - read budget_ROW.ckpt into *acc, checked against
 * ck->info and ck->saved's index. INS_OK or INS_ERR_INPUT / INS_ERR_NOMEM.
 */
ins_status mc_budget_ckpt_load_row(const mc_budget_ckpt *ck, size_t row, mc_acc **acc,
                                   ins_err *err);

#endif
