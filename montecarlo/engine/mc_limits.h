/*
 * mc_limits.h - limits a run is checked against before its first iteration
 * (bad input found by hostile tests): sample rates no IMU has, and sizes
 * that would exhaust memory.
 */
#ifndef MC_LIMITS_H
#define MC_LIMITS_H

#include "ins_status.h"
#include "mc_run.h"

/* Range of trajectory sample rates accepted (Hz): automotive and tactical
 * IMUs output 50 Hz .. a few kHz; below 1 Hz the strap-down integration of a
 * vehicle's motion and the 1/f band 1/T_rec .. fs/2 lose their meaning. */
#define MC_MIN_SAMPLE_RATE_HZ 1.0
#define MC_MAX_SAMPLE_RATE_HZ 1e5

/*
 * mc_limits_check - refuse a run whose trajectory's sample rate is outside
 * MC_MIN_SAMPLE_RATE_HZ .. MC_MAX_SAMPLE_RATE_HZ, or whose memory estimate
 * exceeds the machine's physical memory, or (with 8 MiB of stack per
 * thread) what the process limits RLIMIT_AS / RLIMIT_DATA (ulimit -v, -d)
 * leave beyond the address space already in use. Call after mc_run_check. Returns
 * INS_OK or INS_ERR_INPUT naming the file, the size and what is expected.
 * The memory estimate (bytes) counts, per worker thread, the noisy IMU
 * arrays, the errors and the block statistics (22 doubles per sample) and,
 * when the scene has 1/f noise,
 * what its generator allocates: for `pink: fft` the FFT record (m doubles,
 * m/2+1 complex bins and their σ: about 20·m bytes for a record of m
 * samples), for `pink: filter` the bank's innovations table and scratch
 * (about n·(K + 2) doubles for K sections, ins_pink_filter.h); once, the
 * trajectory (19 doubles per sample), the true specific force and the
 * total statistics (13 per sample).
 */
ins_status mc_limits_check(const mc_run_cfg *cfg, ins_err *err);

/*
 * mc_limits_check_rows - before a trajectory file is read: refuse
 * one of about rows data rows (traj_csv_estimate_rows, from its size_bytes)
 * whose run with one worker would need more than the process may still
 * allocate (RLIMIT_AS, RLIMIT_DATA) or more than the physical memory: the
 * per-sample arrays of mc_limits_check with threads = 1 and no 1/f noise,
 * the least any command that loads a scene needs (every one runs the
 * noise-free mechanism or the tangent-linear model, about 400 doubles per
 * sample, over the trajectory). A 10 % allowance covers the estimate's
 * error. Returns INS_OK or INS_ERR_INPUT naming path, the rows and the limit.
 */
ins_status mc_limits_check_rows(const char *path, double rows, double size_bytes, ins_err *err);

/*
 * mc_limits_check_stats - refuse a run whose statistics (doc/statistics.md)
 * need more memory than the machine has, beside mc_limits_check's estimate:
 * the percentiles keep iterations × report times × 4 channels × 8 bytes;
 * the control variate the tangent-linear model once (about 400 doubles per
 * sample, ins_linear.h) and per worker thread 15 more accumulator channels
 * (30 doubles per sample), the row (20) and the linear input (6, and 6 per
 * lane of the batched mechanism: 48). Returns INS_OK or INS_ERR_INPUT.
 */
ins_status mc_limits_check_stats(const mc_run_cfg *cfg, const mc_run_stats *st, ins_err *err);

#endif
