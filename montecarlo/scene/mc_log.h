/*
 * mc_log.h - recorded IMU logs (CSV), as `strapsim allan --log` reads them
 * and `strapsim imu` writes them.
 *
 * Format (scenarios/README.md, "IMU logs"): optional '#' comment lines, one
 * header row, then one row per sample; UTF-8 BOM, LF, CRLF or CR-only line
 * ends. Columns are found by their header names, in any order:
 *
 *   time        t_U or time_U, U = s, ms, us, ns (optional: without it,
 *               the rate comes from mc_log_opts.rate_hz)
 *   gyro        gyro_A_U or gyr_A_U, A = x, y, z, U = radps, dps, mdps, dph
 *   accel       acc_A_U, accel_A_U or f_A_U (specific force, as `strapsim imu`
 *               writes it), U = mps2, g, mg, ug
 *   temperature temp_c, temperature_c (°C) or temp_k, temperature_k (K)
 *
 * the units those of ins/ins_unit_table, each column its own. Any sensor
 * axis may be missing (a gyro-only or accelerometer-only log); at least one
 * must be there. Other columns (true_* of `strapsim imu`, counters, flags)
 * are ignored. Time must increase; a step within [0.5, 1.5] of the median
 * step is jitter, a longer one a gap, which splits the log into segments
 * (each at least MC_LOG_MIN_SEGMENT samples).
 */
#ifndef MC_LOG_H
#define MC_LOG_H

#include <stddef.h>

#include "ins_status.h"

/* Fewest samples of a segment between gaps. */
#define MC_LOG_MIN_SEGMENT 32
/* Most segments (gaps + 1). */
#define MC_LOG_MAX_SEGMENTS 64

/* A log, in SI. */
typedef struct mc_log {
    size_t n;         /* samples, >= 2 */
    double fs_hz;     /* sample rate: 1/(mean of the steps that are not gaps), or the given rate */
    double *t_s;      /* [n] (i/fs without a time column) */
    double *gyro[3];  /* [n] each: ω x, y, z (rad/s); NULL for a missing axis */
    double *accel[3]; /* [n] each: f x, y, z (m/s²); NULL for a missing axis */
    double *temp_k;   /* [n] temperature (K; °C + 273.15), or NULL */
    size_t n_seg;     /* segments (1 without gaps) */
    size_t seg_start[MC_LOG_MAX_SEGMENTS + 1]; /* segment s is [seg_start[s], seg_start[s+1]) */
    unsigned long
        gap_line[MC_LOG_MAX_SEGMENTS]; /* file line of the row after gap s (s < n_seg−1) */
    double gap_s[MC_LOG_MAX_SEGMENTS]; /* its length (s) */
} mc_log;

/* Options of mc_log_read_opts; {0}: time from the log. */
typedef struct mc_log_opts {
    double rate_hz; /* > 0: the log has no time column; its rate */
} mc_log_opts;

/* Header of the log format with SI units (what `strapsim imu` writes). */
#define MC_LOG_HEADER_SI                                                                           \
    "t_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2"

/*
 * mc_log_read_opts - read and check a log. Errors, as "path:line: what
 * (expected ...)": a NUL byte, an unknown unit or a repeated column, no
 * sensor column, no time column without a rate (or both), a row with
 * missing or non-numeric fields (NaN and Inf included), a value out of
 * range (|ω| <= 1e4 °/s, |f| <= 1e4 m/s², −100 … 200 °C), time not
 * increasing or a step below half the median, a segment shorter than
 * MC_LOG_MIN_SEGMENT, more than MC_LOG_MAX_SEGMENTS segments. Returns
 * INS_OK and *log (free with mc_log_free), or INS_ERR_INPUT / INS_ERR_IO /
 * INS_ERR_NOMEM with *log untouched.
 */
ins_status mc_log_read_opts(const char *path, const mc_log_opts *opts, mc_log *log, ins_err *err);

/* mc_log_read - mc_log_read_opts with time from the log. */
ins_status mc_log_read(const char *path, mc_log *log, ins_err *err);

/* mc_log_free - release the arrays of log (not log itself); NULL is fine. */
void mc_log_free(mc_log *log);

#endif
