/*
 * bench_mc.c - benchmark of the Monte Carlo on the default scene (the
 * aggressive in-lane stop, all twelve noise terms on). Prints figures; it
 * does not pass or fail.
 *
 *   bench_mc SOURCE_ROOT [ITERATIONS]
 *
 * Figures: iterations per second with 1 and 2 threads, time per iteration
 * per core, the speed-up of 2 threads over 1, and the "limit": the time to
 * draw just one iteration's Gaussian variates with the project's generator,
 * with the ratio of the two.
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "ins_rng.h"
#include "ins_units.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Wall time of one Monte Carlo of `iterations` on `threads`. */
static double time_run(const mc_scene *sc, const traj *tr, long iterations, int threads)
{
    mc_run_cfg cfg = {sc, tr, iterations, sc->seed, threads, 0};
    mc_result res = {0};
    ins_err e;
    const double t0 = now_s();
    if (mc_run(&cfg, &res, &e) != INS_OK) {
        fprintf(stderr, "bench_mc: %s\n", e.msg);
        exit(1);
    }
    const double dt = now_s() - t0;
    mc_result_free(&res);
    return dt;
}

/* Gaussian variates one iteration draws: per white term the window plus one
 * (the pre-period mean), per 1/f term the full record (one per real degree
 * of freedom of the spectrum). */
static size_t variates_per_iteration(const mc_scene *sc, const traj *tr)
{
    const size_t record = (size_t)(sc->record_s / tr->dt_s + 0.5);
    size_t n = 0;
    for (int a = 0; a < 3; ++a) {
        n += (sc->gyro_arw_rad_rts[a] > 0) * (tr->n + 1);
        n += (sc->accel_vrw_mps_rts[a] > 0) * (tr->n + 1);
        n += (sc->gyro_bis_radps[a] > 0) * record;
        n += (sc->accel_bis_mps2[a] > 0) * record;
    }
    return n;
}

static double time_variates(size_t n, int reps)
{
    double *buf = malloc(n * sizeof(double));
    if (buf == NULL) {
        exit(1);
    }
    double sink = 0;
    const double t0 = now_s();
    for (int r = 0; r < reps; ++r) {
        ins_rng rng;
        ins_rng_init(&rng, 1, (uint64_t)r, 0);
        ins_rng_gauss_fill(&rng, buf, n);
        sink += buf[n / 2];
    }
    const double dt = (now_s() - t0) / reps;
    free(buf);
    if (sink == 12345.6789) {
        puts("");
    }
    return dt;
}

int main(int argc, char **argv)
{
    const char *root = argc > 1 ? argv[1] : ".";
    const long iterations = argc > 2 ? atol(argv[2]) : 400;
    char path[4096];
    snprintf(path, sizeof path, "%s/scenarios/aggressive_in_lane_stop.yaml", root);
    mc_scene sc;
    traj *tr = NULL;
    ins_err e;
    if (mc_scene_read(path, &sc, &e) != INS_OK || traj_read_csv(sc.trajectory_path, &tr, &e)) {
        fprintf(stderr, "bench_mc: %s\n", e.msg);
        return 1;
    }
    printf("scene: %s (%zu samples at %.0f Hz, record %.0f s)\n", sc.name, tr->n, 1.0 / tr->dt_s,
           sc.record_s);
    time_run(&sc, tr, 50, 1); /* warm-up */
    const double t1 = time_run(&sc, tr, iterations, 1);
    const double t2 = time_run(&sc, tr, iterations, 2);
    const size_t nv = variates_per_iteration(&sc, tr);
    const double tv = time_variates(nv, 50);
    const double per_it = t1 / (double)iterations;
    printf("iterations: %ld\n", iterations);
    printf("1 thread : %8.1f iterations/s, %.3f ms per iteration per core\n", iterations / t1,
           1e3 * per_it);
    printf("2 threads: %8.1f iterations/s, speed-up %.2fx over 1 thread\n", iterations / t2,
           t1 / t2);
    printf("limit    : %zu Gaussian variates per iteration take %.3f ms (%.2f ns each)\n", nv,
           1e3 * tv, 1e9 * tv / (double)nv);
    printf("ratio    : time per iteration / limit = %.2f\n", per_it / tv);
    printf("3000 iterations (the scene) on 2 threads: %.2f s estimated\n",
           3000.0 * t2 / iterations);
    traj_free(tr);
    return 0;
}
