/*
 * bench_scale.c - how the Monte-Carlo cost scales (issue 7). Prints
 * figures; it does not pass or fail.
 *
 *   bench_scale SOURCE_ROOT [SCALE]
 *
 * For the in-lane stop and the shoulder stop, all twelve noise terms on:
 *   - time per iteration per core (1 thread) for each 1/f generator (scene
 *     `pink: fft` and `pink: filter`, set in the scene after reading), the
 *     limit (the time to draw just that iteration's Gaussian variates with
 *     the project's generator, ins_rng_gauss_fill) and the ratio of the two;
 *   - the speed-up of 2 threads over 1;
 * and, for the in-lane stop's noise with the filter generator:
 *   - peak memory (getrusage ru_maxrss, the process's high-water mark) after
 *     3000 and after 30000 iterations on 2 threads, measured first;
 *   - the cost per iteration against navigation time (10, 20, 60, 600 s; the
 *     stationary trajectory stretched in memory, record extended as needed),
 *     for both generators;
 *   - the cost per iteration against record length (the in-lane stop,
 *     record 300 .. 2160 s), for both generators.
 * SCALE (default 1) multiplies the iteration counts; the default run takes
 * about a minute and a half on two cores.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "ins_noise.h"
#include "ins_pink_filter.h"
#include "ins_rng.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Wall time of one Monte Carlo of `iterations` on `threads` (exits on failure). */
static double time_run(const mc_scene *sc, const traj *tr, long iterations, int threads)
{
    mc_run_cfg cfg = {sc, tr, iterations, sc->seed, threads, 0};
    mc_result res = {0};
    ins_err e;
    const double t0 = now_s();
    if (mc_run(&cfg, &res, &e) != INS_OK) {
        fprintf(stderr, "bench_scale: %s\n", e.msg);
        exit(1);
    }
    const double dt = now_s() - t0;
    mc_result_free(&res);
    return dt;
}

/*
 * Gaussian variates one iteration draws: per white term the window plus one
 * (the pre-period mean); per 1/f term the full record with the FFT generator,
 * K sections × (window + 2) with the filter bank (ins_pink_filter.c).
 */
static size_t variates_per_iteration(const mc_scene *sc, const traj *tr)
{
    ins_noise_cfg ncfg;
    size_t per_pink = 0;
    if (ins_noise_cfg_init(&ncfg, 1.0 / tr->dt_s, sc->record_s, sc->pre_period_s, tr->n, NULL) !=
        INS_OK) {
        return 0;
    }
    if (sc->pink == MC_PINK_FILTER) {
        ins_err e;
        ins_pink_filter *pf = ins_pink_filter_new(&ncfg, &e);
        if (pf == NULL) {
            return 0;
        }
        const size_t head = ncfg.pre_samples > 0 ? 3 : 1;
        per_pink = ins_pink_filter_sections(pf) * (head + tr->n - 1);
        ins_pink_filter_free(pf);
    } else {
        per_pink = ncfg.record_samples;
    }
    size_t n = 0;
    for (int a = 0; a < 3; ++a) {
        n += (sc->gyro_arw_rad_rts[a] > 0) * (tr->n + 1);
        n += (sc->accel_vrw_mps_rts[a] > 0) * (tr->n + 1);
        n += (sc->gyro_bis_radps[a] > 0) * per_pink;
        n += (sc->accel_bis_mps2[a] > 0) * per_pink;
    }
    return n;
}

/* Seconds to draw n Gaussian variates, averaged over reps draws. */
static double time_variates(size_t n, int reps)
{
    double *buf = malloc((n > 0 ? n : 1) * sizeof(double));
    if (buf == NULL) {
        exit(1);
    }
    double sink = 0;
    const double t0 = now_s();
    for (int r = 0; r < reps; ++r) {
        ins_rng rng;
        ins_rng_init(&rng, 1, (uint64_t)r, 0);
        ins_rng_gauss_fill(&rng, buf, n);
        sink += n > 0 ? buf[n / 2] : 0.0;
    }
    const double dt = (now_s() - t0) / reps;
    free(buf);
    if (sink == 12345.6789) {
        puts("");
    }
    return dt;
}

/* Peak resident memory of the process so far (MiB). */
static double peak_mib(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0; /* Linux: KiB */
}

static const char *const pink_names[] = {[MC_PINK_FFT] = "fft", [MC_PINK_FILTER] = "filter"};

/* Read scene file (under root/scenarios) and its trajectory; exits on failure. */
static void load(const char *root, const char *file, mc_scene *sc, traj **tr)
{
    char path[4096];
    ins_err e;
    snprintf(path, sizeof path, "%s/scenarios/%s", root, file);
    if (mc_scene_read(path, sc, &e) != INS_OK || traj_read_csv(sc->trajectory_path, tr, &e)) {
        fprintf(stderr, "bench_scale: %s\n", e.msg);
        exit(1);
    }
}

/* Per-iteration cost, limit, ratio and 2-thread speed-up of one scene, both generators. */
static void bench_scene(const char *root, const char *file, long scale)
{
    mc_scene sc;
    traj *tr = NULL;
    load(root, file, &sc, &tr);
    printf("\n%s: %zu samples at %.0f Hz (%.0f s), record %.0f s, pre-period %.0f s\n", sc.name,
           tr->n, 1.0 / tr->dt_s, tr->t_s[tr->n - 1] - tr->t_s[0], sc.record_s, sc.pre_period_s);
    printf("  %-6s %10s %10s %10s %7s %9s %9s\n", "pink", "ms/it/core", "limit ms", "variates",
           "ratio", "it/s 2thr", "speed-up");
    for (int p = MC_PINK_FFT; p <= MC_PINK_FILTER; ++p) {
        sc.pink = (mc_pink_kind)p;
        const long it = (p == MC_PINK_FFT ? 100 : 400) * scale;
        time_run(&sc, tr, 50, 1); /* warm-up (FFTW plans, caches) */
        const double t1 = time_run(&sc, tr, it, 1);
        const double t2 = time_run(&sc, tr, it, 2);
        const size_t nv = variates_per_iteration(&sc, tr);
        const double tv = time_variates(nv, 20);
        const double per_it = t1 / (double)it;
        printf("  %-6s %10.3f %10.3f %10zu %7.2f %9.1f %8.2fx\n", pink_names[p], 1e3 * per_it,
               1e3 * tv, nv, per_it / tv, (double)it / t2, t1 / t2);
    }
    traj_free(tr);
}

/* A stationary trajectory of duration_s: sample 0 of src repeated (src at rest). */
static traj *stretch_stationary(const traj *src, double duration_s)
{
    const size_t n = (size_t)(duration_s / src->dt_s + 0.5) + 1;
    traj *tr = traj_alloc(n);
    if (tr == NULL) {
        exit(1);
    }
    tr->dt_s = src->dt_s;
    tr->gravity_mps2 = src->gravity_mps2;
    for (size_t k = 0; k < n; ++k) {
        tr->t_s[k] = src->t_s[0] + (double)k * src->dt_s;
        memcpy(tr->p_n_m + 3 * k, src->p_n_m, 3 * sizeof(double));
        memcpy(tr->v_n_mps + 3 * k, src->v_n_mps, 3 * sizeof(double));
        memcpy(tr->att_rad + 3 * k, src->att_rad, 3 * sizeof(double));
        memcpy(tr->gyro_radps + 3 * k, src->gyro_radps, 3 * sizeof(double));
        memcpy(tr->acc_mps2 + 3 * k, src->acc_mps2, 3 * sizeof(double));
        memcpy(tr->grav_mps2 + 3 * k, src->grav_mps2, 3 * sizeof(double));
    }
    return tr;
}

int main(int argc, char **argv)
{
    const char *root = argc > 1 ? argv[1] : ".";
    const long scale = argc > 2 && atol(argv[2]) > 0 ? atol(argv[2]) : 1;
    printf("bench_scale: all twelve terms on; 1 thread unless said; ratio = time per iteration "
           "/ limit\n");

    mc_scene sc;
    traj *tr = NULL;
    load(root, "aggressive_in_lane_stop.yaml", &sc, &tr);
    sc.pink = MC_PINK_FILTER;
    printf("\npeak memory (ru_maxrss; measured first, so no earlier run sets it), in-lane stop, "
           "pink: filter, 2 threads:\n");
    printf("  before the runs       : %8.1f MiB\n", peak_mib());
    const long mem_its[] = {3000, 30000};
    for (size_t i = 0; i < sizeof mem_its / sizeof mem_its[0]; ++i) {
        const double t = time_run(&sc, tr, mem_its[i], 2);
        printf("  after %6ld iterations: %8.1f MiB (%.1f s)\n", mem_its[i], peak_mib(), t);
    }
    printf("  300000 iterations not run by default (about 10x the 30000 run's time); the\n"
           "  accumulators are fixed at creation (mc_stats.h), so the peak does not grow.\n");

    bench_scene(root, "aggressive_in_lane_stop.yaml", scale);
    bench_scene(root, "conservative_shoulder_stop.yaml", scale);
    printf("\ncost vs navigation time (stationary trajectory stretched in memory, record "
           "max(540 s, pre-period + T + 1 s)):\n");
    printf("  %8s %8s %12s %12s\n", "T (s)", "samples", "fft ms/it", "filter ms/it");
    mc_scene st_sc;
    traj *st_src = NULL;
    load(root, "stationary.yaml", &st_sc, &st_src);
    const double nav_s[] = {10, 20, 60, 600};
    for (size_t i = 0; i < sizeof nav_s / sizeof nav_s[0]; ++i) {
        traj *st = stretch_stationary(st_src, nav_s[i]);
        mc_scene s = sc; /* the in-lane stop's noise, all twelve terms */
        const double need = s.pre_period_s + nav_s[i] + 1.0;
        s.record_s = need > 540.0 ? need : 540.0;
        const long it = nav_s[i] > 100 ? 10 : 50;
        double ms[2];
        for (int p = MC_PINK_FFT; p <= MC_PINK_FILTER; ++p) {
            s.pink = (mc_pink_kind)p;
            ms[p] = 1e3 * time_run(&s, st, it * scale, 1) / (double)(it * scale);
        }
        printf("  %8.0f %8zu %12.3f %12.3f\n", nav_s[i], st->n, ms[MC_PINK_FFT],
               ms[MC_PINK_FILTER]);
        traj_free(st);
    }
    traj_free(st_src);

    printf("\ncost vs record length (in-lane stop, 10 s):\n");
    printf("  %10s %12s %12s\n", "record (s)", "fft ms/it", "filter ms/it");
    const double rec_s[] = {300, 540, 1080, 2160};
    for (size_t i = 0; i < sizeof rec_s / sizeof rec_s[0]; ++i) {
        mc_scene s = sc;
        s.record_s = rec_s[i];
        double ms[2];
        for (int p = MC_PINK_FFT; p <= MC_PINK_FILTER; ++p) {
            s.pink = (mc_pink_kind)p;
            ms[p] = 1e3 * time_run(&s, tr, 50 * scale, 1) / (double)(50 * scale);
        }
        printf("  %10.0f %12.3f %12.3f\n", rec_s[i], ms[MC_PINK_FFT], ms[MC_PINK_FILTER]);
    }
    traj_free(tr);
    return 0;
}
