/* traj_steps.c - the typical time step of a sampled series (see traj_steps.h). */
#include "traj_steps.h"

#include <math.h>
#include <stdlib.h>

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double traj_median_step(const double *t, size_t n, size_t stride, double fallback)
{
    if (n < 2) {
        return fallback;
    }
    double *steps = malloc((n - 1) * sizeof *steps);
    if (steps == NULL) {
        return fallback;
    }
    for (size_t k = 1; k < n; k++) {
        steps[k - 1] = t[k * stride] - t[(k - 1) * stride];
    }
    qsort(steps, n - 1, sizeof *steps, cmp_double);
    const double median = steps[(n - 1) / 2];
    free(steps);
    return median;
}

long traj_missing_samples(double step, double typical, double rel_tol)
{
    if (!(typical > 0.0) || !(step > 1.5 * typical) || !isfinite(step / typical)) {
        return 0;
    }
    const double whole = round(step / typical);
    if (whole > 1e9 || fabs(step - whole * typical) > rel_tol * step) {
        return 0;
    }
    return (long)whole - 1;
}
