/*
 * test_ekf_nees_exact.c - the expected NEES of the shipped ekf scenes from the covariance
 * analysis (test_ekf_nees_exact.h), against the Monte Carlo, and inside its band.
 *
 * Expected values and why:
 * - the analysis's NEES against the Monte Carlo's mean NEES of the same scene (fixed seed),
 *   within 3 standard errors of that mean (the sample σ of the iterations' NEES over √N);
 * - the shipped stops' NEES inside the 95 % band of a 1000-iteration Monte Carlo, d = 2,
 *   1.878 .. 2.126 (χ²(2000)/1000, Bar-Shalom et al. 2001 §5.4), where the default tuning
 *   reaches it, and what is known outside it (doc/ekf.md "Measured").
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <gsl/gsl_cdf.h>

#include "mc_ekf.h"
#include "mc_run.h"
#include "mc_stats.h"

#include "test_ekf_nees_exact.h"
#include "test_main.h"
#include "test_mc_util.h"
#include "test_tier.h"

/* The shipped scene SOURCE_ROOT/rel and its trajectory. */
static traj *shipped(const char *rel, mc_scene *sc)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", SOURCE_ROOT, rel);
    test_scene_read_ok(path, sc);
    traj *tr = NULL;
    ins_err e;
    assert_int_equal(traj_read_csv(sc->trajectory_path, &tr, &e), INS_OK);
    return tr;
}

/* The shipped ekf stops: in-lane, shoulder. */
static const char *const scenes[2] = {"scenarios/aggressive_in_lane_stop_ekf.yaml",
                                      "scenarios/conservative_shoulder_stop_ekf.yaml"};

/* The 95 % band of the mean NEES of n iterations, d = 2: χ²(2n)/n (Bar-Shalom et al. §5.4). */
static void band(long n, double *lo, double *hi)
{
    *lo = gsl_cdf_chisq_Pinv(0.025, 2.0 * (double)n) / (double)n;
    *hi = gsl_cdf_chisq_Pinv(0.975, 2.0 * (double)n) / (double)n;
}

/* The exact moments at the samples of every second after the first of the shipped scene rel,
 * printed; their count into *n. */
static void exact_seconds(const char *rel, mc_scene *sc, traj **tr, nees_exact_at *r, size_t *n)
{
    *tr = shipped(rel, sc);
    size_t steps[64];
    *n = 0;
    for (size_t i = 1; *n < 64 && (size_t)lround((double)i / (*tr)->dt_s) < (*tr)->n; ++i) {
        steps[(*n)++] = (size_t)lround((double)i / (*tr)->dt_s);
    }
    nees_exact(sc, *tr, steps, *n, r);
    print_message("# %s: t (s), exact NEES, 3 sigma along / cross (m): exact, the filter's\n", rel);
    for (size_t i = 0; i < *n; ++i) {
        print_message("#   %5.1f  %.3f   %.4f / %.4f   %.4f / %.4f\n",
                      (double)steps[i] * (*tr)->dt_s, r[i].nees, 3.0 * r[i].sigma_along_m,
                      3.0 * r[i].sigma_cross_m, 3.0 * r[i].ekf_along_m, 3.0 * r[i].ekf_cross_m);
    }
}

/* The Monte Carlo of iters iterations of scene sc on tr (seed 1, 2 threads): its mean NEES at
 * ks[nk] into mean[nk] and the standard error of that mean (the iterations' sample σ of the
 * NEES over √N) into se[nk]. */
static void mc_nees(const mc_scene *sc, const traj *tr, long iters, const size_t *ks, size_t nk,
                    double *mean, double *se)
{
    mc_run_cfg cfg = test_mc_cfg(sc, tr, iters, 1, 2);
    mc_result res;
    test_mc_result(&cfg, 1, &res);
    size_t n = 0, nc = 0;
    mc_acc_shape(res.acc, &n, &nc);
    const size_t ch = nc - MC_EKF_N_EXTRA + MC_EKF_X_NEES;
    for (size_t i = 0; i < nk; ++i) {
        mean[i] = mc_acc_mean(res.acc, ks[i], ch);
        se[i] = mc_acc_sigma(res.acc, ks[i], ch) / sqrt((double)iters);
    }
    mc_result_free(&res);
}

/*
 * The analysis's NEES against the Monte Carlo's on the shipped in-lane ekf stop: 400 iterations
 * (100 in the quick tier), seed 1, at 1, 3, 5, 8 and 10 s, within 3 standard errors of the mean
 * (the iterations' sample σ of the NEES over √N: about 0.1 at 400 iterations, so an error of
 * 15 % in the analysis's Σ or the filter's P fails). The iterations' NEES at different times
 * are correlated, so the five checks are not independent; 3 SE each keeps false alarms rare.
 */
static void test_exact_against_monte_carlo(void **state)
{
    (void)state;
    mc_scene sc;
    traj *tr = shipped(scenes[0], &sc);
    const long iters = test_tier_iterations(400, 100);
    const size_t ks[5] = {200, 600, 1000, 1600, tr->n - 1};
    nees_exact_at r[5];
    nees_exact(&sc, tr, ks, 5, r);
    double mc[5], se[5];
    mc_nees(&sc, tr, iters, ks, 5, mc, se);
    for (int i = 0; i < 5; ++i) {
        print_message("# t = %.1f s: NEES exact %.3f, Monte Carlo %.3f +- %.3f (1 SE)\n",
                      (double)ks[i] * tr->dt_s, r[i].nees, mc[i], se[i]);
        assert_true(fabs(mc[i] - r[i].nees) < 3.0 * se[i]);
    }
    traj_free(tr);
}

/*
 * The default tuning on the shipped stops (doc/ekf.md "The braking slip"): the exact NEES inside
 * the 95 % band of a 1000-iteration Monte Carlo (1.878 .. 2.126) at every second of both, from
 * 1 s, the shoulder's lane change (5 s: 1.91) and both standstills among them. The filter that
 * let its scale factor absorb the braking slip (a walk of 1 %/√s, the build before) fails: its
 * first seconds conservative (in-lane 1.52 and 1.87 at 1 and 2 s, the P0 velocity floor its
 * along error needed) and the shoulder's 17 .. 19 s (1.59 .. 1.78).
 */
static void test_default_tuning_band(void **state)
{
    (void)state;
    double lo = 0.0, hi = 0.0;
    band(1000, &lo, &hi);
    nees_exact_at r[2][64];
    size_t n[2] = {0, 0};
    for (int s = 0; s < 2; ++s) { /* both printed before a check fails */
        mc_scene sc;
        traj *tr = NULL;
        exact_seconds(scenes[s], &sc, &tr, r[s], &n[s]);
        traj_free(tr);
    }
    int outside = 0;
    for (int s = 0; s < 2; ++s) {
        for (size_t i = 0; i < n[s]; ++i) {
            outside += !(r[s][i].nees > lo && r[s][i].nees < hi);
        }
    }
    assert_int_equal(n[0], 10);
    assert_int_equal(n[1], 20);
    assert_int_equal(outside, 0);
}

/*
 * The report times (doc/ekf.md "Measured"): in-lane 10 s, shoulder 10 s and 20 s.
 * The exact NEES of the default tuning inside the 95 % band of a 1000-iteration Monte Carlo
 * (1.878 .. 2.126), and the Monte Carlo's mean NEES there (seed 1; 1000 iterations, 200 in the
 * quick tier) inside the band of its own iterations and within 3 of its standard errors (the
 * iterations' sample σ over √N, about 0.06 at 1000) of the exact. (The Monte Carlo of seed 1
 * lies below the exact at these times: by 0.11 .. 0.17 at 1000 iterations, 2 .. 2.9 standard
 * errors, and by 0.05 .. 0.07 at 3000, 1.2 .. 1.9: this seed's first thousand and a bias of
 * about 0.05 from the gains the analysis holds fixed; doc/ekf.md "The braking slip".) The
 * filter whose scale factor absorbed the slip fails: in-lane 10 s Monte Carlo 1.81, below the
 * band. The tuning of two builds before
 * (NHC 0.02 m/s, bias 1.6·σ_BIS constant) fails: exact 1.64 at the in-lane 10 s and 2.33 at the
 * shoulder's 20 s, with the tick state (Monte Carlo 1.58 and 2.34).
 */
static void test_report_times(void **state)
{
    (void)state;
    double lo = 0.0, hi = 0.0, mc_lo = 0.0, mc_hi = 0.0;
    band(1000, &lo, &hi);
    static const double times_s[2][2] = {{10.0, 0.0}, {10.0, 20.0}};
    const long iters = test_tier_iterations(1000, 200);
    band(iters, &mc_lo, &mc_hi);
    int outside = 0;
    for (int s = 0; s < 2; ++s) {
        mc_scene sc;
        traj *tr = shipped(scenes[s], &sc);
        size_t ks[2];
        const size_t nk = s == 0 ? 1 : 2;
        for (size_t i = 0; i < nk; ++i) {
            ks[i] = (size_t)lround(times_s[s][i] / tr->dt_s);
        }
        nees_exact_at r[2];
        nees_exact(&sc, tr, ks, nk, r);
        double mc[2], se[2];
        mc_nees(&sc, tr, iters, ks, nk, mc, se);
        for (size_t i = 0; i < nk; ++i) {
            print_message("# %s, t = %.1f s: NEES exact %.3f (band %.3f .. %.3f), Monte Carlo "
                          "%.3f +- %.3f (1 SE, %ld iterations)\n",
                          scenes[s], times_s[s][i], r[i].nees, lo, hi, mc[i], se[i], iters);
            outside += !(r[i].nees > lo && r[i].nees < hi) ||
                       !(fabs(mc[i] - r[i].nees) < 3.0 * se[i]) ||
                       !(mc[i] > mc_lo && mc[i] < mc_hi);
        }
        traj_free(tr);
    }
    assert_int_equal(outside, 0); /* all three printed before */
}

TEST_MAIN(cmocka_unit_test(test_default_tuning_band), cmocka_unit_test(test_report_times),
          cmocka_unit_test(test_exact_against_monte_carlo))
