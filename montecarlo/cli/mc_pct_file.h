/*
 * mc_pct_file.h - the percentile samples of a checkpointed run
 * (doc/statistics.md), beside its checkpoint: DIR/strapsim.pct, so that a
 * resumed or extended run reports the percentiles of all its iterations.
 *
 *   strapsim percentiles 1
 *   scene_fnv1a64: 0123456789abcdef   the checkpoint's identity (mc_checkpoint.h)
 *   trajectory_fnv1a64: 0123456789abcdef
 *   seed: 1
 *   blocks: 20                        whole blocks: rows = blocks · 50 iterations
 *   steps: 2 1000 2000                report times: their count, then sample indices
 *   data: 1000 8                      rows, values per row (steps · 4 channels)
 *   0x1.2p-3 ...                      one line per iteration (C99 %a: exact)
 *   grid: 100 1000 400                the grid of the stop (mc_run_grid_n samples), rows,
 *   0x1.2p-3 ...                      values per row (samples · 4), one line per iteration;
 *                                     a stop from sample K > 0 (mc_run_stop_first, mode
 *                                     ekf_gnss): grid_from: K 100 1000 400
 *   checksum: 0123456789abcdef        FNV-1a 64 of every byte before this line
 *
 * The grid section (each percentile's worst over the stop) is absent from the
 * files of an older strapsim, whose reader stops before it: both read each other's.
 * It is written before the checkpoint, so it never holds fewer blocks than
 * the checkpoint next to it (an iteration's row is the same whenever it is
 * computed: rows beyond the checkpoint's are simply not used).
 */
#ifndef MC_PCT_FILE_H
#define MC_PCT_FILE_H

#include "mc_checkpoint.h"
#include "mc_run.h"

#define MC_PCT_FILE "strapsim.pct"

/* The context of mc_pct_checkpoint: the checkpoint sink and the run's statistics. */
typedef struct mc_pct_sink {
    mc_ckpt_sink *ckpt;
    const mc_run_stats *stats; /* percentiles with pct_buf: the rows written */
    size_t grid_m;             /* with stats->grid_buf: the grid of the stop's samples
                                  (mc_run_grid_n), whose rows follow the report times' */
    size_t grid_first;         /* the stop's first sample (mc_run_stop_first) */
} mc_pct_sink;

/*
 * mc_pct_checkpoint - an mc_checkpoint_fn (mc_run.h): DIR/strapsim.pct of
 * the first blocks·50 rows of stats->pct_buf (when the run keeps
 * percentiles) and, with stats->grid_buf, a "grid: M ROWS PER_ROW" section
 * of its first blocks·50 rows, then the checkpoint (mc_ckpt_callback). A failure is
 * recorded in the checkpoint sink as mc_ckpt_callback records its own.
 */
ins_status mc_pct_checkpoint(void *ctx, const mc_acc *total, long blocks, ins_err *err);

/*
 * mc_pct_read - the rows of DIR/strapsim.pct for a resume of the checkpoint
 * info (same identity, at least info->blocks blocks) with the report steps
 * steps[0..n_rep): rows [0, info->blocks·50) into pct (iterations rows of
 * n_rep·MC_PCT_N_CHAN); and, when grid is not NULL and the file has a grid
 * section of grid_m samples from sample grid_first (mc_run_stop_first), its rows [0, info->blocks·50) into grid (*grid_ok
 * = 1; else 0: a file of an older strapsim, the worst over the stop then not
 * available). Returns INS_OK, or INS_ERR_INPUT with why it cannot be used
 * ("path:line: ... (expected ...)"), pct then unchanged in part.
 */
ins_status mc_pct_read(const char *dir, const mc_ckpt_info *info, const size_t *steps, size_t n_rep,
                       double *pct, size_t grid_m, size_t grid_first, double *grid, int *grid_ok,
                       ins_err *err);

#endif
