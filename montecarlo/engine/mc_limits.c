/* mc_limits.c - limits checked before a run (see mc_limits.h). */
#include "mc_limits.h"

#include "ins_pink_filter.h"

#include <math.h>
#include <stdio.h>
#include <sys/resource.h>
#include <unistd.h>

/*
 * Doubles per sample: per worker (gyro 3, fsp 3, tmp 1, err 5, block mean+m2
 * 10, and for the batched Euler mechanism INS_SD_LANES = 8 lanes of gyro 3,
 * fsp 3 and position 3: 72; counted for every mechanism, an upper bound).
 */
#define WORKER_DOUBLES_PER_SAMPLE 94.0
/* Doubles per sample, once: trajectory 19, true specific force 3, total mean+m2 10. */
#define SHARED_DOUBLES_PER_SAMPLE 32.0
/* Bytes per 1/f record sample: record 8, complex bins 16·(1/2), their σ 8·(1/2). */
#define PINK_BYTES_PER_RECORD_SAMPLE 20.0
/*
 * Doubles per navigation sample of the filter bank beyond K (ins_pink_filter_new:
 * the innovations table n·(K + 1) plus the normals' scratch 3K + n − 1, about n·(K + 2)).
 */
#define PINK_FILTER_EXTRA_DOUBLES_PER_SAMPLE 2.0

/* Physical memory (bytes), or 0 when unknown. */
static double physical_bytes(void)
{
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? (double)pages * (double)page : 0.0;
}

/* Address space a thread stack takes (bytes): glibc's default, RLIMIT_STACK's 8 MiB. */
#define THREAD_STACK_BYTES (8.0 * 1024.0 * 1024.0)

/* Address space in use now (bytes, /proc/self/statm's size), or 0 when unknown. */
static double used_bytes(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    unsigned long pages = 0;
    const int ok = f != NULL && fscanf(f, "%lu", &pages) == 1;
    if (f != NULL) {
        fclose(f);
    }
    const long page = sysconf(_SC_PAGESIZE);
    return ok && page > 0 ? (double)pages * (double)page : 0.0;
}

/*
 * What the process may still allocate under its limits (bytes): the least
 * soft limit of RLIMIT_AS and RLIMIT_DATA (ulimit -v, -d) less the address
 * space in use now; 0 when neither is set. *which names the limit.
 */
static double limit_bytes(const char **which)
{
    static const struct {
        int resource;
        const char *name;
    } limits[] = {{RLIMIT_AS, "RLIMIT_AS, ulimit -v"}, {RLIMIT_DATA, "RLIMIT_DATA, ulimit -d"}};
    double least = 0.0;
    for (size_t i = 0; i < sizeof limits / sizeof limits[0]; ++i) {
        struct rlimit rl;
        if (getrlimit(limits[i].resource, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
            (least == 0.0 || (double)rl.rlim_cur < least)) {
            least = (double)rl.rlim_cur;
            *which = limits[i].name;
        }
    }
    return least > 0.0 ? fmax(least - used_bytes(), 1.0) : 0.0;
}

/*
 * Doubles of the `pink: filter` bank for a window of n samples at fs_hz and
 * a record of record_s seconds: n·(K + 2), K the section count of
 * ins_pink_filter_new (ins_pink_filter.h: ⌈log10(fs/2 over
 * INS_PINK_FILTER_LOW_EDGE/T_rec)·INS_PINK_FILTER_PER_DECADE⌉).
 */
static double pink_filter_doubles(double n, double fs_hz, double record_s)
{
    const double decades = log10(0.5 * fs_hz * record_s / INS_PINK_FILTER_LOW_EDGE);
    const double k = fmax(1.0, ceil(decades * INS_PINK_FILTER_PER_DECADE));
    return n * (k + PINK_FILTER_EXTRA_DOUBLES_PER_SAMPLE);
}

/*
 * The estimate in double precision (no overflow); *record_samples is the FFT
 * 1/f record a worker allocates (0 without 1/f noise and for `pink: filter`,
 * whose bank holds about n·(K + 2) doubles, whatever the record length
 * beyond K: mc_imu_gen.c's mc_imu_scratch_init, pink_filter_doubles).
 */
static double run_bytes(const mc_run_cfg *cfg, double *record_samples)
{
    const double n = (double)cfg->tr->n;
    const double fs = 1.0 / cfg->tr->dt_s;
    const int pink = mc_scene_has_pink(cfg->scene);
    const int filter = pink && cfg->scene->pink == MC_PINK_FILTER;
    *record_samples = pink && !filter ? ceil(cfg->scene->record_s * fs) : 0.0;
    const double bank_bytes = filter ? 8.0 * pink_filter_doubles(n, fs, cfg->scene->record_s) : 0.0;
    const double worker = WORKER_DOUBLES_PER_SAMPLE * 8.0 * n +
                          PINK_BYTES_PER_RECORD_SAMPLE * *record_samples + bank_bytes;
    return (double)cfg->threads * worker + SHARED_DOUBLES_PER_SAMPLE * 8.0 * n;
}

ins_status mc_limits_check(const mc_run_cfg *cfg, ins_err *err)
{
    const double fs = 1.0 / cfg->tr->dt_s;
    if (!(fs >= MC_MIN_SAMPLE_RATE_HZ && fs <= MC_MAX_SAMPLE_RATE_HZ)) {
        ins_err_set(err,
                    "%s: sample rate %.6g Hz (time step %.6g s) is out of range (expected an IMU "
                    "rate from %g Hz to %g kHz)",
                    cfg->scene->trajectory_path, fs, cfg->tr->dt_s, MC_MIN_SAMPLE_RATE_HZ,
                    MC_MAX_SAMPLE_RATE_HZ / 1e3);
        return INS_ERR_INPUT;
    }
    double m;
    const double need = run_bytes(cfg, &m);
    const double have = physical_bytes();
    const char *which = "";
    const double may = limit_bytes(&which);
    const double need_as = need + (double)cfg->threads * THREAD_STACK_BYTES;
    if (may > 0.0 && need_as > may) {
        ins_err_set(err,
                    "%s: the run needs about %.3g GB of address space (%d threads, %.0f trajectory "
                    "samples, 1/f record of %.0f samples), more than the %.3g GB the process may "
                    "still use (%s; expected a higher limit, fewer threads, a shorter "
                    "noise.record_s or a lower sample rate)",
                    cfg->scene->path, need_as / 1e9, cfg->threads, (double)cfg->tr->n, m, may / 1e9,
                    which);
        return INS_ERR_INPUT;
    }
    if (have > 0.0 && need > have) {
        ins_err_set(err,
                    "%s: the run needs about %.3g GB (%d threads, %.0f trajectory samples, 1/f "
                    "record of %.0f samples), more than the %.3g GB of memory (expected fewer "
                    "threads, a shorter noise.record_s or a lower sample rate)",
                    cfg->scene->path, need / 1e9, cfg->threads, (double)cfg->tr->n, m, have / 1e9);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* The row estimate's allowance: refuse only above 1/0.9 of the limit (mc_limits.h). */
#define ROWS_ESTIMATE_ALLOWANCE 0.9

ins_status mc_limits_check_rows(const char *path, double rows, double size_bytes, ins_err *err)
{
    const double need = ROWS_ESTIMATE_ALLOWANCE * rows * 8.0 *
                        (WORKER_DOUBLES_PER_SAMPLE + SHARED_DOUBLES_PER_SAMPLE);
    const char *which = "";
    const double may = limit_bytes(&which), have = physical_bytes();
    const int over_limit = may > 0.0 && need > may;
    if (over_limit) {
        ins_err_set(err,
                    "%s: %.0f rows (%.0f MB), whose run needs at least %.3g GB of address "
                    "space, more than the %.3g GB the process may still use (%s; expected a higher "
                    "limit, a shorter trajectory or a lower sample rate); not read",
                    path, rows, size_bytes / 1e6, need / 1e9, may / 1e9, which);
        return INS_ERR_INPUT;
    }
    if (have > 0.0 && need > have) {
        ins_err_set(err,
                    "%s: %.0f rows (%.0f MB), whose run needs at least %.3g GB, more than "
                    "the %.3g GB of memory (expected a shorter trajectory or a lower sample "
                    "rate); not read",
                    path, rows, size_bytes / 1e6, need / 1e9, have / 1e9);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Doubles per sample of the control variate: the model once, and per worker (mc_limits.h). */
#define CV_MODEL_DOUBLES_PER_SAMPLE 400.0
#define CV_WORKER_DOUBLES_PER_SAMPLE 104.0

ins_status mc_limits_check_stats(const mc_run_cfg *cfg, const mc_run_stats *st, ins_err *err)
{
    const double n = (double)cfg->tr->n;
    const double pct = st->percentiles ? (double)cfg->iterations * (double)mc_run_n_report(st) *
                                             MC_PCT_N_CHAN * 8.0
                                       : 0.0;
    const double cv = st->cv ? 8.0 * n *
                                   (CV_MODEL_DOUBLES_PER_SAMPLE +
                                    (double)cfg->threads * CV_WORKER_DOUBLES_PER_SAMPLE)
                             : 0.0;
    /* a lane's extremes (mc_run_stats.extremes): MC_EXT_N doubles per iteration; the
       percentiles' samples on the grid of the stop (mc_result.grid) */
    const size_t n_stop = cfg->tr->n - mc_run_stop_first(cfg);
    const double ext =
        (st->extremes ? (double)cfg->iterations * MC_EXT_N * 8.0 : 0.0) +
        (st->percentiles && mc_run_grid_kept(cfg->iterations, n_stop)
             ? (double)cfg->iterations * (double)mc_run_grid_n(n_stop) * MC_PCT_N_CHAN * 8.0
             : 0.0);
    double m;
    const double need = run_bytes(cfg, &m) + pct + cv + ext;
    const double have = physical_bytes();
    if (have > 0.0 && need > have) {
        ins_err_set(err,
                    "%s: the run needs about %.3g GB with its statistics (percentiles %.3g GB: "
                    "%ld iterations x %zu report times x %d channels x 8 bytes; control variate "
                    "%.3g GB), more than the %.3g GB of memory (expected fewer iterations, "
                    "--no-percentiles or --no-cv)",
                    cfg->scene->path, need / 1e9, pct / 1e9, cfg->iterations, mc_run_n_report(st),
                    MC_PCT_N_CHAN, cv / 1e9, have / 1e9);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}
