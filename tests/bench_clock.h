/*
 * bench_clock.h - the clocks and the failure exit of the benchmarks (bench_scale, bench_cv,
 * bench_modes): wall time (CLOCK_MONOTONIC) and the process's CPU time
 * (CLOCK_PROCESS_CPUTIME_ID: on a loaded machine the figure that does not depend on the load).
 */
#ifndef BENCH_CLOCK_H
#define BENCH_CLOCK_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

/* Wall time (s). */
static inline double bench_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the process (s). */
static inline double bench_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* "NAME: msg" on stderr, exit 1. */
static inline void bench_die(const char *name, const char *msg)
{
    fprintf(stderr, "%s: %s\n", name, msg);
    exit(1);
}

#endif
