/*
 * ins_strapdown_batch.h - the Euler-angle strap-down mechanism of
 * ins_strapdown.h for several independent input sets ("lanes") at once.
 *
 * The state of all lanes is held as structure of arrays (x[9][INS_SD_LANES])
 * and every RK4 stage runs one loop over the lanes, which the compiler turns
 * into SIMD instructions (AVX-512, AVX2 or SSE2, chosen at load time on
 * x86-64). Each lane performs exactly the IEEE operations of
 * ins_strapdown_euler_run in the same order (the file is compiled with
 * -ffp-contract=off: no fused multiply-add in any copy), so its positions
 * are bit for bit those of the scalar run of the same inputs.
 *
 * Failures (the Euler singularity, a non-finite state) are not reported in
 * detail: the lane is flagged, and the caller re-runs that input set through
 * ins_strapdown_euler_run for its exact outputs and message.
 */
#ifndef INS_STRAPDOWN_BATCH_H
#define INS_STRAPDOWN_BATCH_H

#include <stddef.h>

#include "ins_status.h"
#include "ins_strapdown.h"

/* Lanes per batch: one AVX-512 register of doubles. */
#define INS_SD_LANES 8

/*
 * ins_strapdown_euler_batch_run - ins_strapdown_euler_run for `lanes`
 * independent input sets.
 * Given: cfg (shared by all lanes), lanes in 1..INS_SD_LANES, x0[lanes]
 * (state at sample 0 per lane), n >= 1 samples, gyro_radps[l] and
 * fsp_mps2[l] (lane l's ω_b (rad/s) and f_b (m/s²), [3n] interleaved x,y,z
 * as ins_strapdown_euler_run takes them).
 * Returned: pos_n_m[l][3k + i] = position N, E, D (m) of lane l at sample k
 * (k = 0..n-1), bit-identical to out[k].p_n_m of ins_strapdown_euler_run;
 * *failed_mask = bit l set when lane l failed (ins_strapdown_euler_run
 * returns INS_ERR_NUMERIC for it); that lane's positions are then
 * meaningless and the caller re-runs it with ins_strapdown_euler_run.
 * Returns INS_OK (also when lanes failed), or INS_ERR_INPUT for n = 0 or
 * lanes out of range (err says which; outputs untouched).
 */
ins_status ins_strapdown_euler_batch_run(const ins_strapdown_cfg *cfg, size_t lanes,
                                         const ins_nav_state *x0, size_t n,
                                         const double *const *gyro_radps,
                                         const double *const *fsp_mps2, double *const *pos_n_m,
                                         unsigned *failed_mask, ins_err *err);

#endif
