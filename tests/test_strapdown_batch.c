/*
 * test_strapdown_batch.c - the batched Euler mechanism (ins_strapdown_batch.h).
 *
 * The reference is ins_strapdown_euler_run itself, run lane by lane on the
 * same inputs: the batch promises the same IEEE operations in the same
 * order, so the expected tolerance is zero and every position at every
 * sample is compared bit for bit (memcmp). The inputs are a manoeuvring
 * trajectory (closed-form rates and specific force, several rad/s² of
 * angular acceleration, turns through ±π in yaw) with different
 * pseudo-random noise per lane, and initial states that reach the libm
 * fallback of ins_sincos (yaw > 1e5 rad) and large roll angles. Failing
 * lanes (pitch-up through 90°, a NaN input sample) must be flagged exactly
 * when the scalar mechanism fails, without disturbing the other lanes.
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

#include "ins_strapdown.h"
#include "ins_strapdown_batch.h"
#include "ins_trig.h"
#include "ins_units.h"

#include "test_main.h"

#define N_SAMPLES 2000 /* the default scene's length: 10 s at 200 Hz */
#define DT_S 0.005
#define G_MPS2 9.81

/* Inputs and outputs of up to INS_SD_LANES lanes. */
typedef struct lanes_io {
    ins_nav_state x0[INS_SD_LANES];
    double *gyro[INS_SD_LANES];
    double *fsp[INS_SD_LANES];
    double *pos[INS_SD_LANES];
} lanes_io;

/* splitmix64: a fixed pseudo-random sequence, uniform in [-1, 1). */
static double noise_unit(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-52 - 1.0;
}

/* The manoeuvre: ω_b (rad/s) and f_b (m/s²) at t, plus lane noise. */
static void fill_lane(lanes_io *io, int l, uint64_t seed)
{
    uint64_t rng = seed;
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        const double t = (double)k * DT_S;
        const double w[3] = {0.6 * sin(1.3 * t), 0.25 * cos(0.7 * t), 0.9 * sin(0.4 * t) + 0.3};
        const double f[3] = {3.0 * cos(0.5 * t), 2.0 * sin(1.1 * t), -G_MPS2 + 0.8 * sin(2.0 * t)};
        for (int i = 0; i < 3; ++i) {
            io->gyro[l][3 * k + i] = w[i] + 2e-3 * noise_unit(&rng);
            io->fsp[l][3 * k + i] = f[i] + 3e-2 * noise_unit(&rng);
        }
    }
    io->x0[l] = (ins_nav_state){{10.0 * l, -3.0 * l, 0.5}, {30.0, 1.0 * l, 0.0}, {0.0, 0.0, 0.0}};
    io->x0[l].att_rad[0] = 0.1 * l - 0.3;
    io->x0[l].att_rad[1] = 0.05 * l - 0.2;
    io->x0[l].att_rad[2] = 0.7 * l - 2.0;
}

static lanes_io *io_new(void)
{
    lanes_io *io = calloc(1, sizeof *io);
    assert_non_null(io);
    for (int l = 0; l < INS_SD_LANES; ++l) {
        io->gyro[l] = malloc(3 * N_SAMPLES * sizeof(double));
        io->fsp[l] = malloc(3 * N_SAMPLES * sizeof(double));
        io->pos[l] = malloc(3 * N_SAMPLES * sizeof(double));
        assert_true(io->gyro[l] != NULL && io->fsp[l] != NULL && io->pos[l] != NULL);
        fill_lane(io, l, 1000u + (uint64_t)l);
    }
    /* lane 3: yaw beyond INS_TRIG_FAST_MAX, so every yaw goes through libm */
    io->x0[3].att_rad[2] = 2.5e5 + 0.3;
    /* lane 5: roll near ±π, so the roll's quadrant changes along the run */
    io->x0[5].att_rad[0] = 3.1;
    /* lane 6: yaw just inside the polynomial path, crossing 1e5 rad (ψ̇ ≈ +0.3 rad/s) */
    io->x0[6].att_rad[2] = INS_TRIG_FAST_MAX - 0.5;
    return io;
}

static void io_free(lanes_io *io)
{
    for (int l = 0; l < INS_SD_LANES; ++l) {
        free(io->gyro[l]);
        free(io->fsp[l]);
        free(io->pos[l]);
    }
    free(io);
}

/*
 * Lane l of the batch against ins_strapdown_euler_run on its inputs: the
 * same status (failed flag <=> INS_ERR_NUMERIC) and, unless failed, every
 * position at every sample bit for bit. Returns 1 when the lane failed.
 */
static int check_lane(const ins_strapdown_cfg *cfg, const lanes_io *io, int l, unsigned failed)
{
    ins_nav_state *out = malloc(N_SAMPLES * sizeof *out);
    assert_non_null(out);
    ins_err e;
    const ins_status st = ins_strapdown_euler_run(cfg, &io->x0[l], N_SAMPLES, io->gyro[l],
                                                  io->fsp[l], out, NULL, NULL, NULL, &e);
    const int lane_failed = (failed >> l) & 1u;
    if (st != INS_OK) {
        assert_int_equal(st, INS_ERR_NUMERIC);
    }
    assert_int_equal(lane_failed, st != INS_OK);
    for (size_t k = 0; k < N_SAMPLES && st == INS_OK; ++k) {
        if (memcmp(out[k].p_n_m, io->pos[l] + 3 * k, sizeof out[k].p_n_m) != 0) {
            print_error("lane %d sample %zu: scalar %.17g %.17g %.17g, batch %.17g %.17g %.17g\n",
                        l, k, out[k].p_n_m[0], out[k].p_n_m[1], out[k].p_n_m[2], io->pos[l][3 * k],
                        io->pos[l][3 * k + 1], io->pos[l][3 * k + 2]);
            fail();
        }
    }
    free(out);
    return lane_failed;
}

static void run_batch(const ins_strapdown_cfg *cfg, lanes_io *io, size_t lanes, unsigned *failed)
{
    ins_err e;
    assert_int_equal(ins_strapdown_euler_batch_run(
                         cfg, lanes, io->x0, N_SAMPLES, (const double *const *)io->gyro,
                         (const double *const *)io->fsp, io->pos, failed, &e),
                     INS_OK);
}

/* Lane counts 1..8, with and without gravity: all lanes succeed and match. */
static void test_bit_identical(void **state)
{
    (void)state;
    lanes_io *io = io_new();
    for (int grav = 0; grav < 2; ++grav) {
        ins_strapdown_cfg cfg;
        ins_strapdown_cfg_init(&cfg, DT_S, grav ? G_MPS2 : 0.0);
        for (size_t lanes = 1; lanes <= INS_SD_LANES; ++lanes) {
            unsigned failed = ~0u;
            run_batch(&cfg, io, lanes, &failed);
            assert_int_equal(failed, 0);
            for (size_t l = 0; l < lanes; ++l) {
                assert_int_equal(check_lane(&cfg, io, (int)l, failed), 0);
            }
        }
    }
    io_free(io);
}

/*
 * Lane 2 pitches up through 90° (q = 1.5 rad/s from θ = 80°, so it reaches
 * the band |cos θ| < 1e-3 after about 0.12 s), lane 4 gets a NaN gyro
 * sample at 5 s, lane 7 starts at the singularity: those three fail, as in
 * the scalar mechanism; the others stay bit-identical.
 */
static void test_failing_lanes(void **state)
{
    (void)state;
    lanes_io *io = io_new();
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, DT_S, G_MPS2);
    io->x0[2].att_rad[0] = 0.0;
    io->x0[2].att_rad[1] = 80.0 * INS_RAD_PER_DEG;
    for (size_t k = 0; k < N_SAMPLES; ++k) {
        io->gyro[2][3 * k] = 0.0;
        io->gyro[2][3 * k + 1] = 1.5;
        io->gyro[2][3 * k + 2] = 0.0;
    }
    io->gyro[4][3 * 1000 + 1] = NAN;
    io->x0[7].att_rad[1] = 0.5 * INS_PI;
    unsigned failed = 0;
    run_batch(&cfg, io, INS_SD_LANES, &failed);
    assert_int_equal(failed, (1u << 2) | (1u << 4) | (1u << 7));
    for (int l = 0; l < INS_SD_LANES; ++l) {
        (void)check_lane(&cfg, io, l, failed);
    }
    /* all lanes failing ends the batch early; still flagged */
    for (int l = 0; l < INS_SD_LANES; ++l) {
        io->x0[l].att_rad[1] = 0.5 * INS_PI;
    }
    run_batch(&cfg, io, INS_SD_LANES, &failed);
    assert_int_equal(failed, (1u << INS_SD_LANES) - 1u);
    io_free(io);
}

/* Bad arguments: INS_ERR_INPUT, outputs untouched. */
static void test_bad_arguments(void **state)
{
    (void)state;
    lanes_io *io = io_new();
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, DT_S, G_MPS2);
    ins_err e;
    unsigned failed = 12345u;
    const size_t bad_lanes[] = {0, INS_SD_LANES + 1};
    for (size_t i = 0; i < 2; ++i) {
        assert_int_equal(ins_strapdown_euler_batch_run(
                             &cfg, bad_lanes[i], io->x0, N_SAMPLES, (const double *const *)io->gyro,
                             (const double *const *)io->fsp, io->pos, &failed, &e),
                         INS_ERR_INPUT);
    }
    assert_int_equal(
        ins_strapdown_euler_batch_run(&cfg, 2, io->x0, 0, (const double *const *)io->gyro,
                                      (const double *const *)io->fsp, io->pos, &failed, &e),
        INS_ERR_INPUT);
    assert_int_equal(failed, 12345u);
    io_free(io);
}

/* ins_sincos_array against ins_sincos element by element, bit for bit,
 * on both sides of INS_TRIG_FAST_MAX and for the special values. */
static void test_sincos_array(void **state)
{
    (void)state;
    enum { COUNT = 64 };
    double x[COUNT], s[COUNT], c[COUNT];
    uint64_t rng = 7;
    const double special[] = {0.0,
                              -0.0,
                              INS_TRIG_FAST_MAX,
                              -INS_TRIG_FAST_MAX,
                              nextafter(INS_TRIG_FAST_MAX, INFINITY),
                              INFINITY,
                              -INFINITY,
                              NAN,
                              0.25 * INS_PI,
                              -1.5 * INS_PI};
    const size_t n_special = sizeof special / sizeof special[0];
    for (size_t i = 0; i < COUNT; ++i) {
        x[i] = i < n_special ? special[i] : ldexp(noise_unit(&rng), (int)(i % 24) - 4);
    }
    ins_sincos_array(x, s, c, COUNT);
    for (size_t i = 0; i < COUNT; ++i) {
        double s1, c1;
        ins_sincos(x[i], &s1, &c1);
        assert_memory_equal(&s1, &s[i], sizeof s1);
        assert_memory_equal(&c1, &c[i], sizeof c1);
    }
}

TEST_MAIN(cmocka_unit_test(test_bit_identical), cmocka_unit_test(test_failing_lanes),
          cmocka_unit_test(test_bad_arguments), cmocka_unit_test(test_sincos_array))
