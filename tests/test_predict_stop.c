/*
 * test_predict_stop.c - stopping an exact linear prediction under way (mc_predict_run_until,
 * mc_predict_async_cancel): `strapsim run`'s exact column after a stop signal.
 *
 * Expected values and why (no timing: the polls are counted, and what a stop leaves is
 * checked, so each case fails on a prediction that cannot stop):
 * - a poll that asks at once (a cancel before the start): INS_CANCELLED after exactly one poll,
 *   the output struct byte for byte as it was (no rows), a message;
 * - a poll that asks at its k-th call, for k from the second to the last poll of a whole run:
 *   INS_CANCELLED after exactly k polls (it stops at the poll that asks, polls no more), the
 *   output untouched; under ASan/LSan (the sanitizer build) nothing stays allocated;
 * - a poll that never asks: the bits of mc_predict_run_at (polling reads no number), after more
 *   than one poll (a whole run polls per term, and the closed loop per weighted sum);
 * - mc_predict_async_cancel while the job runs: its join returns INS_CANCELLED and no result. The
 *   job's first poll holds the job until the test has called the cancel (no sleep, no race),
 *   so the cancel is seen at the second poll at the latest;
 * - the async job's poll from its caller (`run`'s stop signals): asking at once is INS_CANCELLED
 *   at the join; a job never asked gives the bits of mc_predict_run_at.
 * Both shapes of prediction: the strap-down linear model of a free-inertial scene (a poll per
 * term) and the covariance analysis of an EKF's closed loop (a poll per weighted sum too).
 */
#include <pthread.h>
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "mc_predict.h"
#include "mc_predict_async.h"
#include "mc_scene.h"
#include "traj.h"

#include "test_main.h"
#include "test_mc_fixture.h"

/* A poll that counts its calls and asks to stop from call stop_at on (0: never). */
typedef struct poll_count {
    long calls;
    long stop_at;
} poll_count;

static int count_poll(void *ctx)
{
    poll_count *c = ctx;
    c->calls++;
    return c->stop_at > 0 && c->calls >= c->stop_at;
}

/* A free-inertial scene with white noise on the seed's in-lane stop. */
static mc_scene fi_scene(void)
{
    mc_scene s = quiet_scene_named("predict stop, free inertial", 10, 1);
    set_white_noise(&s, 5.0, 200.0);
    return s;
}

/* An EKF scene with white noise, bias instability and odometry errors (test_ekf_cov.c's). */
static mc_scene ekf_scene(void)
{
    mc_scene s = ekf_bis_scene_named("predict stop, ekf", 10, 11);
    set_white_noise(&s, 5.0, 200.0);
    return s;
}

/* The scene of case `ekf` (0: free inertial, 1: EKF) and its trajectory (free with traj_free). */
static traj *scene_of(int ekf, mc_scene *sc)
{
    *sc = ekf ? ekf_scene() : fi_scene();
    return ekf ? ekf_short_stop() : in_lane_stop();
}

/* 1 when a and b hold the same bits: sizes, every variance and mean. */
static int same_bits(const mc_predict *a, const mc_predict *b)
{
    const size_t len = a->n_terms * a->n * MC_N_CHAN;
    if (a->n != b->n || a->n_terms != b->n_terms || (a->mean_m == NULL) != (b->mean_m == NULL)) {
        return 0;
    }
    return memcmp(a->var_m2, b->var_m2, len * sizeof(double)) == 0 &&
           (a->mean_m == NULL || memcmp(a->mean_m, b->mean_m, len * sizeof(double)) == 0);
}

/* The output of a stopped prediction is the struct as it was: a fill of 0xA5 bytes. */
static void fill(mc_predict *p)
{
    memset(p, 0xA5, sizeof *p);
}

static int untouched(const mc_predict *p)
{
    mc_predict ref;
    fill(&ref);
    return memcmp(p, &ref, sizeof *p) == 0;
}

/* The case's whole run with a counting poll that never asks: the polls it makes (*n_terms: the
 * prediction's terms), and the same bits as mc_predict_run_at. */
static long whole_run_polls(const mc_scene *sc, const traj *tr, size_t *n_terms)
{
    mc_predict ref, p;
    ins_err e;
    assert_int_equal(mc_predict_run_at(sc, tr, NULL, 0, &ref, &e), INS_OK);
    poll_count c = {0, 0};
    const mc_predict_stop stop = {count_poll, &c};
    assert_int_equal(mc_predict_run_until(sc, tr, NULL, 0, &stop, &p, &e), INS_OK);
    assert_true(same_bits(&p, &ref));
    *n_terms = p.n_terms;
    mc_predict_free(&p);
    mc_predict_free(&ref);
    assert_true(c.calls > 1);
    return c.calls;
}

/* A stop at poll k: INS_CANCELLED after exactly k polls, the output untouched, a message. */
static void check_stop_at(const mc_scene *sc, const traj *tr, long k)
{
    poll_count c = {0, k};
    const mc_predict_stop stop = {count_poll, &c};
    mc_predict p;
    fill(&p);
    ins_err e = {{0}};
    assert_int_equal(mc_predict_run_until(sc, tr, NULL, 0, &stop, &p, &e), INS_CANCELLED);
    assert_int_equal(c.calls, k);
    assert_true(untouched(&p));
    assert_non_null(strstr(e.msg, "stopped before its end"));
}

static void stop_at_each_poll(int ekf)
{
    mc_scene sc;
    traj *tr = scene_of(ekf, &sc);
    size_t n_terms = 0;
    const long n_polls = whole_run_polls(&sc, tr, &n_terms);
    /* one before the model and one per term; the closed loop one per weighted sum too (6 per
       IMU term at the last sample) */
    if (ekf) {
        assert_true(n_polls > 1 + (long)n_terms);
    } else {
        assert_int_equal(n_polls, 1 + (long)n_terms);
    }
    /* a cancel before the start, the first term (after the model), mid-way, the last term */
    const long at[] = {1, 2, 3, n_polls / 2, n_polls - 1, n_polls};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; ++i) {
        check_stop_at(&sc, tr, at[i] > 0 ? at[i] : 1);
    }
    traj_free(tr);
}

static void test_stop_fi(void **state)
{
    (void)state;
    stop_at_each_poll(0);
}

static void test_stop_ekf(void **state)
{
    (void)state;
    stop_at_each_poll(1);
}

/* The async job's caller poll: its first call waits for the test's cancel (not when the job
 * runs on the test's own thread, which could not start one: then the cancel comes too late and
 * the case fails, as it should: no stop). */
typedef struct hold {
    pthread_t test_thread;
    atomic_int cancel_sent;
    atomic_long calls;
} hold;

static int hold_poll(void *ctx)
{
    hold *h = ctx;
    if (atomic_fetch_add(&h->calls, 1) == 0 && !pthread_equal(pthread_self(), h->test_thread)) {
        while (atomic_load(&h->cancel_sent) == 0) {
            sched_yield();
        }
    }
    return 0;
}

static void async_cancel(int ekf)
{
    mc_scene sc;
    traj *tr = scene_of(ekf, &sc);
    hold h = {.test_thread = pthread_self()};
    atomic_init(&h.cancel_sent, 0);
    atomic_init(&h.calls, 0);
    const mc_predict_stop stop = {hold_poll, &h};
    mc_predict_async *job = NULL;
    ins_err e;
    assert_int_equal(mc_predict_async_start(&sc, tr, NULL, 0, &stop, &job, &e), INS_OK);
    mc_predict_async_cancel(job);
    atomic_store(&h.cancel_sent, 1);
    mc_predict p;
    fill(&p);
    assert_int_equal(mc_predict_async_join(job, &p, &e), INS_CANCELLED);
    assert_true(untouched(&p));
    /* the job's poll reads the cancel first: the caller's poll ran at most once, at the first
       poll, when the cancel had not come yet */
    assert_true(atomic_load(&h.calls) <= 1);
    traj_free(tr);
}

static void test_async_cancel_fi(void **state)
{
    (void)state;
    async_cancel(0);
}

static void test_async_cancel_ekf(void **state)
{
    (void)state;
    async_cancel(1);
}

/* The caller's poll through the async job: at once, INS_CANCELLED; never, the same bits. */
static void test_async_caller_poll(void **state)
{
    (void)state;
    mc_scene sc;
    traj *tr = scene_of(1, &sc);
    mc_predict ref, p;
    ins_err e;
    assert_int_equal(mc_predict_run_at(&sc, tr, NULL, 0, &ref, &e), INS_OK);
    for (long stop_at = 1; stop_at >= 0; --stop_at) {
        poll_count c = {0, stop_at};
        const mc_predict_stop stop = {count_poll, &c};
        mc_predict_async *job = NULL;
        assert_int_equal(mc_predict_async_start(&sc, tr, NULL, 0, &stop, &job, &e), INS_OK);
        fill(&p);
        const ins_status st = mc_predict_async_join(job, &p, &e);
        if (stop_at == 1) {
            assert_int_equal(st, INS_CANCELLED);
            assert_int_equal(c.calls, 1);
            assert_true(untouched(&p));
        } else {
            assert_int_equal(st, INS_OK);
            assert_true(c.calls > 1);
            assert_true(same_bits(&p, &ref));
            mc_predict_free(&p);
        }
    }
    mc_predict_free(&ref);
    traj_free(tr);
}

TEST_MAIN(cmocka_unit_test(test_stop_fi), cmocka_unit_test(test_stop_ekf),
          cmocka_unit_test(test_async_cancel_fi), cmocka_unit_test(test_async_cancel_ekf),
          cmocka_unit_test(test_async_caller_poll))
