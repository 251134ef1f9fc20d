/*
 * test_departure.c - the lane-departure and overrun probabilities
 * (mc_departure.h): the Monte Carlo's fraction of crossing paths against the
 * exact linear Gaussian answer on both seed stops (free inertial and dead
 * reckoning), the extremes the same
 * bits for any thread count, and the Clopper–Pearson interval against its
 * definition.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <gsl/gsl_cdf.h>

#include "mc_departure.h"
#include "mc_load.h"
#include "mc_mode.h"
#include "mc_predict.h"
#include "mc_run.h"
#include "test_main.h"
#include "test_util.h"

/* The scene at path and its trajectory; fails the test on an error. */
static traj *load_ok(const char *path, mc_scene *sc)
{
    traj *tr = NULL;
    ins_err e;
    if (mc_load_inputs(path, NULL, sc, &tr, NULL, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    return tr;
}

/* The largest sign·mean + 1.5σ (m) over the samples of the stop of channel chan by the exact
 * linear prediction (0 when none is positive): the margin whose worst-sample marginal is
 * 1 − Φ(1.5) = 0.067 on the side sign looks at. */
static double margin_of(const mc_scene *sc, const traj *tr, int chan, double sign)
{
    mc_predict p;
    ins_err e;
    assert_int_equal(mc_predict_run(sc, tr, &p, &e), INS_OK);
    double margin_m = 0.0;
    for (size_t k = 0; k < tr->n; ++k) {
        const double m = sign * mc_predict_mean_total(&p, k, chan);
        margin_m = fmax(margin_m, m + 1.5 * mc_predict_sigma_total(&p, k, chan));
    }
    mc_predict_free(&p);
    return margin_m;
}

/* The scene's Monte Carlo with the extremes kept (threads given), its answers into *mc; returns
 * the run's stop_first (where its extremes begin: the exact answers' grid starts there too). */
static size_t run_mc(const mc_scene *sc, const traj *tr, long iterations, int threads,
                     mc_departure_mc *mc, double **ext_out)
{
    mc_run_stats st = {.extremes = 1};
    mc_run_resume rs = {.stats = &st};
    mc_run_cfg cfg = {
        .scene = sc, .tr = tr, .iterations = iterations, .seed = sc->seed, .threads = threads};
    mc_result res;
    ins_err e;
    assert_int_equal(mc_run_resumable(&cfg, &rs, &res, &e), INS_OK);
    assert_non_null(res.ext);
    /* 99 %: a fixed-seed check that fails for a 10 % error in σ (P moves by ~0.04 here) */
    mc_departure_mc_of(&sc->lane, res.ext, res.iterations, 0.99, mc);
    if (ext_out != NULL) {
        *ext_out = res.ext;
        res.ext = NULL;
    }
    const size_t stop_first = res.stop_first;
    mc_result_free(&res);
    return stop_first;
}

/*
 * The margins 1.5 × the exact 1σ beyond the exact mean at the worst sample of the stop, on the
 * side each answer looks at (cross-track both sides, along-track for the overrun): that
 * sample's marginal is then 1 − Φ(1.5) = 0.067 and P, the path's passage, at least that,
 * neither ~0 nor ~1 (a lane change's mean path would make an end-time margin ~1). The
 * Monte Carlo (1000 iterations, fixed seed) must hold the exact value in its 99 %
 * Clopper–Pearson interval, widened by the exact value's own err3 (Genz's stated error). An
 * answer whose margin would not be positive is not asked.
 */
static void check_scene(const char *path)
{
    mc_scene sc;
    traj *tr = load_ok(path, &sc);
    ins_err e;
    /* left: the largest cross-track error above margin; right, overrun: the least below −it */
    sc.lane.margin_left_m = margin_of(&sc, tr, MC_CHAN_CROSS, 1.0);
    sc.lane.margin_right_m = margin_of(&sc, tr, MC_CHAN_CROSS, -1.0);
    sc.lane.overrun_m = margin_of(&sc, tr, MC_CHAN_ALONG, -1.0);
    sc.lane.on = 1;
    mc_departure_mc mc;
    const size_t stop_first = run_mc(&sc, tr, 1000, 2, &mc, NULL);
    mc_departure_exact ex;
    assert_int_equal(mc_departure_exact_run(&sc, tr, stop_first, &ex, &e), INS_OK);
    for (int i = 0; i < MC_DEP_N; ++i) {
        print_message("%s %s: margin %.4f m, exact %.4f ± %.1e (%zu samples), MC %.4f [%.4f, "
                      "%.4f]\n",
                      path, mc_dep_names[i], mc_dep_margin_m(&sc.lane, i), ex.p[i], ex.err3[i],
                      ex.n_times, mc.p[i], mc.lo[i], mc.hi[i]);
        if (!(mc_dep_margin_m(&sc.lane, i) > 0.0)) {
            assert_true(isnan(ex.p[i]) && isnan(mc.p[i]));
            continue;
        }
        assert_true(ex.p[i] > 0.05 && ex.p[i] < 0.5);
        assert_true(ex.err3[i] < 0.01);
        assert_true(ex.p[i] >= mc.lo[i] - ex.err3[i] && ex.p[i] <= mc.hi[i] + ex.err3[i]);
    }
    traj_free(tr);
}

static void test_in_lane_stop(void **state)
{
    (void)state;
    check_scene(SOURCE_ROOT "/scenarios/aggressive_in_lane_stop.yaml");
}

static void test_shoulder_stop(void **state)
{
    (void)state;
    check_scene(SOURCE_ROOT "/scenarios/conservative_shoulder_stop.yaml");
}

/* Dead reckoning: its linear model (the yaw gyro's and the odometry's, mc_predict_odo.h). */
static void test_dr_stops(void **state)
{
    (void)state;
    check_scene(SOURCE_ROOT "/scenarios/aggressive_in_lane_stop_dr.yaml");
    check_scene(SOURCE_ROOT "/scenarios/conservative_shoulder_stop_dr.yaml");
}

/* The extremes of each iteration are the same bits on 1 and 2 threads (rows by iteration). */
static void test_threads(void **state)
{
    (void)state;
    mc_scene sc;
    traj *tr = load_ok(SOURCE_ROOT "/scenarios/aggressive_in_lane_stop.yaml", &sc);
    sc.lane.on = 1;
    sc.lane.margin_left_m = sc.lane.margin_right_m = 0.1;
    mc_departure_mc a, b;
    double *x1 = NULL, *x2 = NULL;
    run_mc(&sc, tr, 120, 1, &a, &x1);
    run_mc(&sc, tr, 120, 2, &b, &x2);
    assert_memory_equal(x1, x2, 120 * MC_EXT_N * sizeof(double));
    assert_int_equal(a.count[MC_DEP_LEFT], b.count[MC_DEP_LEFT]);
    assert_true(x1[MC_EXT_CROSS_MAX] >= x1[MC_EXT_CROSS_MIN]);
    free(x1);
    free(x2);
    traj_free(tr);
}

/*
 * Clopper–Pearson from its definition: the lower end p_lo solves P(B ≥ k | p_lo) = α/2 and
 * the upper p_hi solves P(B ≤ k | p_hi) = α/2 (B ~ Binomial(n, p)), to 1e-9 (GSL's CDFs).
 */
static void test_interval(void **state)
{
    (void)state;
    const long n = 40;
    double ext[40 * MC_EXT_N];
    for (long i = 0; i < n; ++i) {
        double *x = ext + i * MC_EXT_N;
        x[MC_EXT_CROSS_MAX] = 0.0;
        x[MC_EXT_CROSS_MIN] = i < 7 ? -1.0 : 0.0; /* 7 of 40 estimates left: the cars right */
        x[MC_EXT_ALONG_MAX] = x[MC_EXT_ALONG_MIN] = 0.0;
    }
    const mc_lane lane = {.on = 1, .margin_left_m = 0.5, .margin_right_m = 0.5};
    mc_departure_mc mc;
    mc_departure_mc_of(&lane, ext, n, 0.95, &mc);
    assert_int_equal(mc.count[MC_DEP_RIGHT], 7);
    assert_int_equal(mc.count[MC_DEP_LEFT], 0);
    assert_close(mc.p[MC_DEP_RIGHT], 7.0 / 40.0, 1e-15);
    assert_close(1.0 - gsl_cdf_binomial_P(6, mc.lo[MC_DEP_RIGHT], 40), 0.025, 1e-9);
    assert_close(gsl_cdf_binomial_P(7, mc.hi[MC_DEP_RIGHT], 40), 0.025, 1e-9);
    assert_close(mc.lo[MC_DEP_LEFT], 0.0, 0.0);
    assert_close(gsl_cdf_binomial_P(0, mc.hi[MC_DEP_LEFT], 40), 0.025, 1e-9);
    assert_true(isnan(mc.p[MC_DEP_OVERRUN])); /* not asked */
}

/*
 * The joint normal's diagonal against the prediction's variance (ins_linear_state_cov: running
 * sums and FFT lag sums, another computation than the adjoint weights of the covariance across
 * times), relative 1e-9 (rounding of sums over ~2000 samples, well above it); and its cross-time
 * correlation of the cross-track error at mid-stop and at the end against the Monte Carlo's
 * sample correlation of 1000 iterations, within 4 of its standard errors (1 − ρ²)/√N.
 */
typedef struct corr_acc {
    size_t k1, k2;
    double s1, s2, s11, s22, s12;
    long n;
} corr_acc;

static void corr_add(void *ctx, long k, const double *err_m)
{
    (void)k;
    corr_acc *a = ctx;
    const double x = err_m[a->k1 * MC_N_CHAN + MC_CHAN_CROSS];
    const double y = err_m[a->k2 * MC_N_CHAN + MC_CHAN_CROSS];
    a->s1 += x, a->s2 += y, a->s11 += x * x, a->s22 += y * y, a->s12 += x * y;
    a->n++;
}

/* The joint normal of mc_departure_cov: m grid samples k, c[2m × 2m] (its own), mean[2m]. */
typedef struct joint {
    size_t m, k[MC_DEP_MAX_TIMES];
    double *c, mean[2 * MC_DEP_MAX_TIMES];
} joint;

/* mc_departure_cov of sc on tr from sample stop_first into j (free j->c); fails the test on an
 * error. */
static void joint_of(const mc_scene *sc, const traj *tr, size_t stop_first, joint *j)
{
    j->c = malloc(4 * MC_DEP_MAX_TIMES * MC_DEP_MAX_TIMES * sizeof *j->c);
    assert_non_null(j->c);
    ins_err e;
    if (mc_departure_cov(sc, tr, stop_first, &j->m, j->k, j->c, j->mean, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
}

/* The joint normal c of m grid samples k: its variances of cross and along against the
 * prediction's at every grid sample, relative 1e-9 (as test_covariance says). */
static void check_diagonal(const mc_scene *sc, const traj *tr, size_t m, const size_t *k,
                           const double *c)
{
    mc_predict p;
    ins_err e;
    assert_int_equal(mc_predict_run(sc, tr, &p, &e), INS_OK);
    for (size_t r = 0; r < m; ++r) {
        const double sc_x = mc_predict_sigma_total(&p, k[r], MC_CHAN_CROSS);
        const double sa_x = mc_predict_sigma_total(&p, k[r], MC_CHAN_ALONG);
        assert_rel_close(c[r * 2 * m + r], sc_x * sc_x, 1e-9);
        assert_rel_close(c[(m + r) * 2 * m + m + r], sa_x * sa_x, 1e-9);
    }
    mc_predict_free(&p);
}

static void test_covariance(void **state)
{
    (void)state;
    mc_scene sc;
    traj *tr = load_ok(SOURCE_ROOT "/scenarios/aggressive_in_lane_stop.yaml", &sc);
    ins_err e;
    joint j;
    joint_of(&sc, tr, 0, &j); /* a stop scene: its run's stop is the whole record */
    const size_t m = j.m, *k = j.k;
    const double *c = j.c;
    assert_int_equal(k[m - 1], tr->n - 1);
    check_diagonal(&sc, tr, m, k, c);
    const size_t r1 = m / 2 - 1, r2 = m - 1;
    const double rho = c[r1 * 2 * m + r2] / sqrt(c[r1 * 2 * m + r1] * c[r2 * 2 * m + r2]);
    corr_acc a = {.k1 = k[r1], .k2 = k[r2]};
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 1000, .seed = sc.seed, .threads = 1};
    assert_int_equal(mc_iterations_errors(&cfg, 0, 1000, corr_add, &a, &e), INS_OK);
    const double n = (double)a.n, c12 = a.s12 / n - a.s1 * a.s2 / (n * n);
    const double v1 = a.s11 / n - a.s1 * a.s1 / (n * n), v2 = a.s22 / n - a.s2 * a.s2 / (n * n);
    const double rho_mc = c12 / sqrt(v1 * v2);
    print_message("correlation of cross at %.2f s and %.2f s: exact %.4f, MC %.4f\n",
                  tr->t_s[k[r1]], tr->t_s[k[r2]], rho, rho_mc);
    assert_true(rho > 0.0 && rho < 0.999); /* a real cross-time structure, not rank one */
    assert_close(rho_mc, rho, 4.0 * (1.0 - rho * rho) / sqrt(n));
    free(j.c);
    traj_free(tr);
}

/*
 * The grid starts where the run's stop does (its mc_result.stop_first, given), not where the
 * scene's mode would put it: the in-lane stop (free inertial, whose mode puts the stop at 0)
 * from sample k0 = n/2, as a run whose stop began there would say. Expected: the grid of that
 * stop by mc_run.h's definition (m = mc_run_grid_n(n − k0) samples, sample g at
 * k0 + mc_run_grid_step(n − k0, g), k0 itself not, the last the trajectory's), which the run's
 * extremes and percentiles use; there, the variances of cross and along against the exact
 * prediction (another computation, relative 1e-9 as test_covariance); the exact answers' grid
 * of as many samples, spaced ⌈(n − 1 − k0)/MC_DEP_MAX_TIMES⌉ = 10 samples (the whole record's
 * would be 20); a first sample past the trajectory refused, naming the scene.
 */
static void test_grid_from_stop_first(void **state)
{
    (void)state;
    mc_scene sc;
    traj *tr = load_ok(SOURCE_ROOT "/scenarios/aggressive_in_lane_stop.yaml", &sc);
    ins_err e;
    const size_t n = tr->n, k0 = n / 2;
    assert_int_equal(n, 2001);
    assert_int_equal(mc_mode_stop_first(mc_mode_of(sc.nav_mode), &sc, tr), 0);
    joint j;
    joint_of(&sc, tr, k0, &j);
    const size_t m = j.m, *k = j.k;
    const double *c = j.c;
    assert_int_equal(m, mc_run_grid_n(n - k0));
    for (size_t r = 0; r < m; ++r) {
        assert_int_equal(k[r], k0 + mc_run_grid_step(n - k0, r));
    }
    assert_true(k[0] > k0);
    assert_int_equal(k[m - 1], n - 1);
    check_diagonal(&sc, tr, m, k, c);
    sc.lane = (mc_lane){.on = 1, .margin_left_m = 0.1, .margin_right_m = 0.1};
    mc_departure_exact ex;
    assert_int_equal(mc_departure_exact_run(&sc, tr, k0, &ex, &e), INS_OK);
    assert_int_equal(ex.n_times, m);
    assert_close(ex.grid_dt_s, 10.0 * tr->dt_s, 1e-12);
    assert_true(ex.p[MC_DEP_LEFT] > 0.0 && ex.p[MC_DEP_LEFT] < 1.0);
    assert_int_equal(mc_departure_exact_run(&sc, tr, n, &ex, &e), INS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "aggressive_in_lane_stop.yaml: the stop's first sample 2001"));
    free(j.c);
    traj_free(tr);
}

/*
 * The joint normal of the scene at path against its exact prediction, at every grid sample
 * (every_row) or at mid-stop and the end (where an EKF's covariance analysis is made,
 * mc_predict_run_at): the variances of cross and along within relative 1e-9 (rounding of sums
 * over ~2000 samples), and with mean_tol >= 0 the means within mean_tol (m). Returns the mean
 * of the along-track error at the end (m).
 */
static double check_against_prediction(const char *path, int every_row, double mean_tol)
{
    mc_scene sc;
    traj *tr = load_ok(path, &sc);
    ins_err e;
    joint j;
    joint_of(&sc, tr, 0, &j); /* a stop scene: its run's stop is the whole record */
    const size_t m = j.m, *k = j.k;
    const double *c = j.c, *mean = j.mean;
    mc_predict p;
    assert_int_equal(mc_predict_run_at(&sc, tr, &k[m / 2], 1, &p, &e), INS_OK);
    for (size_t r = 0; r < m; ++r) {
        const int chan[2] = {MC_CHAN_CROSS, MC_CHAN_ALONG};
        for (size_t j = 0; j < 2 && (every_row || r == m / 2 || r == m - 1); ++j) {
            const size_t o = j * m + r;
            const double sd = mc_predict_sigma_total(&p, k[r], chan[j]);
            assert_rel_close(c[o * 2 * m + o], sd * sd, 1e-9);
            if (mean_tol >= 0.0) {
                assert_close(mean[o], mc_predict_mean_total(&p, k[r], chan[j]), mean_tol);
            }
        }
    }
    const double along_mean_m = mean[2 * m - 1];
    print_message("%s at the end: along mean %.5f m, sigma %.5f m; cross sigma %.5f m\n", path,
                  along_mean_m, sqrt(c[(2 * m - 1) * 2 * m + 2 * m - 1]),
                  sqrt(c[(m - 1) * 2 * m + m - 1]));
    mc_predict_free(&p);
    free(j.c);
    traj_free(tr);
    return along_mean_m;
}

/*
 * Dead reckoning's joint normal against its prediction (mc_predict_odo.h: ins_linear_state_cov
 * of each model and term, another computation than the adjoint weights) at every grid sample,
 * the mean (the slip and model row's noise-free error, of metres) within 1e-12 m (the same
 * function's values, read at the grid); the braking slip loses metres of distance.
 */
static void test_dr_covariance(void **state)
{
    (void)state;
    const double along_mean_m = check_against_prediction(
        SOURCE_ROOT "/scenarios/aggressive_in_lane_stop_dr.yaml", 1, 1e-12);
    assert_true(along_mean_m < -1.0);
}

/*
 * Which side is which: the car steers its estimate onto the path, so the truth is the path
 * minus the error (estimate − truth). Dead reckoning's estimate lags the truth by metres in
 * braking slip (along mean about −3 m, 1σ 0.9 m at the end of the in-lane stop), so the car
 * passes its stopping point: with a 1 m allowance the overrun's end-time marginal alone is
 * Φ((3 − 1)/0.9) ≈ 0.99. Expected: the Monte Carlo's counts equal those recomputed from the
 * 200 iterations' error paths (mc_iterations_errors, the same streams: the same iterations)
 * by that definition (left: some cross > margin; right: some cross < −margin; overrun: some
 * along < −allowance), the overrun's p above 0.9, and the exact value within the 99 % interval.
 */
typedef struct side_count {
    double margin_m, overrun_m;
    size_t n_samples;
    long left, right, overrun;
} side_count;

static void side_add(void *ctx, long it, const double *err_m)
{
    (void)it;
    side_count *a = ctx;
    int l = 0, r = 0, o = 0;
    for (size_t k = 0; err_m != NULL && k < a->n_samples; ++k) {
        const double *e = err_m + k * MC_N_CHAN;
        l |= e[MC_CHAN_CROSS] > a->margin_m;
        r |= e[MC_CHAN_CROSS] < -a->margin_m;
        o |= e[MC_CHAN_ALONG] < -a->overrun_m;
    }
    a->left += l, a->right += r, a->overrun += o;
}

static void test_sides(void **state)
{
    (void)state;
    mc_scene sc;
    traj *tr = load_ok(SOURCE_ROOT "/scenarios/aggressive_in_lane_stop_dr.yaml", &sc);
    ins_err e;
    sc.lane = (mc_lane){.on = 1, .margin_left_m = 0.05, .margin_right_m = 0.05, .overrun_m = 1.0};
    side_count a = {.margin_m = 0.05, .overrun_m = 1.0, .n_samples = tr->n};
    mc_run_cfg cfg = {.scene = &sc,
                      .tr = tr,
                      .iterations = 200,
                      .seed = sc.seed,
                      .threads = 1,
                      .mode = mc_mode_of(sc.nav_mode)};
    assert_int_equal(mc_iterations_errors(&cfg, 0, 200, side_add, &a, &e), INS_OK);
    mc_departure_mc mc;
    const size_t stop_first = run_mc(&sc, tr, 200, 2, &mc, NULL);
    mc_departure_exact ex;
    assert_int_equal(mc_departure_exact_run(&sc, tr, stop_first, &ex, &e), INS_OK);
    print_message("dead reckoning, 200 iterations: left %ld, right %ld, overrun %ld (exact %.4f, "
                  "%.4f, %.4f)\n",
                  a.left, a.right, a.overrun, ex.p[0], ex.p[1], ex.p[2]);
    assert_int_equal(mc.count[MC_DEP_LEFT], a.left);
    assert_int_equal(mc.count[MC_DEP_RIGHT], a.right);
    assert_int_equal(mc.count[MC_DEP_OVERRUN], a.overrun);
    assert_true(mc.p[MC_DEP_OVERRUN] > 0.9);
    for (int i = 0; i < MC_DEP_N; ++i) {
        assert_true(ex.p[i] >= mc.lo[i] - ex.err3[i] && ex.p[i] <= mc.hi[i] + ex.err3[i]);
    }
    traj_free(tr);
}

/*
 * The EKF's joint normal (the closed loop's tangent, adjoint weights per grid output) against the
 * covariance analysis of its prediction at mid-stop and the end (the same tangent, the lag sums
 * done directly by ins_ekf_cov_bilinear where the departure's are FFT convolutions). Its mean
 * holds the noise-free run's own error, which the prediction's has not: not compared.
 */
static void test_ekf_covariance(void **state)
{
    (void)state;
    (void)check_against_prediction(SOURCE_ROOT "/scenarios/aggressive_in_lane_stop_ekf.yaml", 0,
                                   -1.0);
}

TEST_MAIN(cmocka_unit_test(test_interval), cmocka_unit_test(test_sides),
          cmocka_unit_test(test_ekf_covariance), cmocka_unit_test(test_threads),
          cmocka_unit_test(test_covariance), cmocka_unit_test(test_grid_from_stop_first),
          cmocka_unit_test(test_dr_covariance), cmocka_unit_test(test_in_lane_stop),
          cmocka_unit_test(test_shoulder_stop), cmocka_unit_test(test_dr_stops))
