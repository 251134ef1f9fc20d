/*
 * fuzz_pct.c - libFuzzer target: the percentile samples of a checkpointed
 * run (mc_pct_read of DIR/strapsim.pct) on arbitrary bytes, read for a
 * fixed checkpoint (scene hash 1, trajectory hash 2, seed 3, one block) with
 * the report steps 10 and 20 and a grid of the stop of 3 samples. An input without "checksum: "
 * gets a correct checksum line appended, so the fuzzer reaches the header and data parser behind
 * it. It must return a status with a message for every input and never crash, leak or write outside
 * the rows of the checkpoint (report times' and grid's alike).
 */
#define _GNU_SOURCE /* memmem */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "mc_pct_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *d = fuzz_scratch_dir("pct");
    if (d == NULL ||
        fuzz_write(d, MC_PCT_FILE, data, size, memmem(data, size, "checksum: ", 10) == NULL)) {
        return 0;
    }
    mc_ckpt_info info = {.scene_hash = 1, .traj_hash = 2, .seed = 3, .blocks = 1};
    const size_t steps[] = {10, 20};
    enum { N_REP = 2, ROW = N_REP * MC_PCT_N_CHAN, ROWS = MC_BLOCK_ITERATIONS };
    enum { GRID_M = 3, GRID_ROW = GRID_M * MC_PCT_N_CHAN };
    /* One row more than the checkpoint's, which the reader must not touch. */
    double *pct = malloc(sizeof(double) * (ROWS + 1) * ROW);
    double *grid = malloc(sizeof(double) * (ROWS + 1) * GRID_ROW);
    if (pct == NULL || grid == NULL) {
        free(pct);
        free(grid);
        return 0;
    }
    for (size_t i = 0; i < (ROWS + 1) * ROW; ++i) {
        pct[i] = -7.0;
    }
    for (size_t i = 0; i < (ROWS + 1) * GRID_ROW; ++i) {
        grid[i] = -7.0;
    }
    ins_err e;
    int grid_ok = -1;
    if (mc_pct_read(d, &info, steps, N_REP, pct, GRID_M, 0, grid, &grid_ok, &e) != INS_OK) {
        fuzz_require_message(&e);
    }
    fuzz_require(grid_ok == 0 || grid_ok == 1, "the grid is read or not");
    for (size_t i = ROWS * ROW; i < (ROWS + 1) * ROW; ++i) {
        fuzz_require(pct[i] == -7.0, "nothing written past the checkpoint's rows");
    }
    for (size_t i = ROWS * GRID_ROW; i < (ROWS + 1) * GRID_ROW; ++i) {
        fuzz_require(grid[i] == -7.0, "nothing written past the checkpoint's grid rows");
    }
    free(pct);
    free(grid);
    return 0;
}
