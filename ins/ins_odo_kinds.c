/*
 * ins_odo_kinds.c - the odometry error kinds (ins_odo_kinds.h). The bounds
 * are physical: a key outside them describes no car (doc/odometry.md).
 */
#include "ins_odo_kinds.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ins_units.h"

/* The radius error's 1σ: the relative scale of the wheel speed. */
static double term_radius(const ins_odo_model *m)
{
    return m->radius_sigma;
}

static double term_speed_noise(const ins_odo_model *m)
{
    return m->speed_noise_mps;
}

/* Quantization: the 1σ of a uniform error of one tick (one LSB), sqrt(1/12) of it (m). */
static double term_ticks(const ins_odo_model *m)
{
    const double tick_m =
        m->ticks_per_rev > 0 ? 2.0 * INS_PI * m->wheel_radius_m / m->ticks_per_rev : 0.0;
    return tick_m / sqrt(12.0);
}

static double term_steer_offset(const ins_odo_model *m)
{
    return m->steer_offset_rad;
}

static double term_steer_ratio(const ins_odo_model *m)
{
    return m->steer_ratio_sigma;
}

/* The resolution as a uniform rounding error: LSB/sqrt(12) (rad). */
static double term_steer_res(const ins_odo_model *m)
{
    return m->steer_resolution_rad / sqrt(12.0);
}

/* The noise-free run's error (slip and the kinematic model's own): a fixed row, value 1 a flag. */
static double term_slip(const ins_odo_model *m)
{
    (void)m;
    return 1.0;
}

#define FIELD(member) offsetof(ins_odo_model, member)

const ins_odo_kind_row ins_odo_kinds[INS_N_ODO_KINDS] = {
    /* below 100 %: a radius error of 100 % is a wheel of no size */
    [INS_ODO_KIND_RADIUS] = {.id = INS_ODO_KIND_RADIUS,
                             .name = "wheel radius",
                             .key = "radius_error_pct",
                             .unit = INS_UNIT_PCT,
                             .lo = 0.0,
                             .hi = 100.0,
                             .hi_open = 1,
                             .offset = FIELD(radius_sigma),
                             .expected = "a 1-sigma effective-radius error in %, 0 <= x < 100 (per "
                                         "axle per iteration)",
                             .draw = INS_ODO_DRAW_PER_AXLE,
                             .term = term_radius},
    /* 10 m/s: a noise of the size of the speed itself */
    [INS_ODO_KIND_SPEED_NOISE] = {.id = INS_ODO_KIND_SPEED_NOISE,
                                  .name = "wheel speed noise",
                                  .key = "speed_noise_mps",
                                  .unit = INS_UNIT_MPS,
                                  .lo = 0.0,
                                  .hi = 10.0,
                                  .offset = FIELD(speed_noise_mps),
                                  .expected = "a white speed-noise 1-sigma per sample interval in "
                                              "m/s, 0 to 10",
                                  .draw = INS_ODO_DRAW_WHITE,
                                  .term = term_speed_noise},
    /* 1 .. 100000 ticks per revolution: a tone wheel of 48 to ABS-grade encoders, with room */
    [INS_ODO_KIND_TICKS] = {.id = INS_ODO_KIND_TICKS,
                            .name = "wheel ticks",
                            .key = "ticks_per_rev",
                            .lo = 1.0,
                            .hi = 100000.0,
                            .offset = FIELD(ticks_per_rev),
                            .count = 1,
                            .expected = "a whole number of ticks per wheel revolution, 1 to 100000",
                            .draw = INS_ODO_DRAW_TICK_PHASE,
                            .term = term_ticks},
    /* 90°: the road wheels across the road */
    [INS_ODO_KIND_STEER_OFFSET] = {.id = INS_ODO_KIND_STEER_OFFSET,
                                   .name = "steer offset",
                                   .key = "steer_offset_deg",
                                   .unit = INS_UNIT_DEG,
                                   .lo = 0.0,
                                   .hi = 90.0,
                                   .offset = FIELD(steer_offset_rad),
                                   .expected = "a 1-sigma steering-angle offset in degrees, 0 to "
                                               "90 (per iteration)",
                                   .draw = INS_ODO_DRAW_PER_ITERATION,
                                   .steering = 1,
                                   .term = term_steer_offset},
    /* below 100 %: a ratio error of 100 % nulls the angle */
    [INS_ODO_KIND_STEER_RATIO] = {.id = INS_ODO_KIND_STEER_RATIO,
                                  .name = "steer ratio",
                                  .key = "steer_ratio_error_pct",
                                  .unit = INS_UNIT_PCT,
                                  .lo = 0.0,
                                  .hi = 100.0,
                                  .hi_open = 1,
                                  .offset = FIELD(steer_ratio_sigma),
                                  .expected = "a 1-sigma steering-ratio error in %, 0 <= x < 100 "
                                              "(per iteration)",
                                  .draw = INS_ODO_DRAW_PER_ITERATION,
                                  .steering = 1,
                                  .term = term_steer_ratio},
    /* 10°: an LSB coarser than any steering-angle sensor's (0.1° typical) by 100 */
    [INS_ODO_KIND_STEER_RES] = {.id = INS_ODO_KIND_STEER_RES,
                                .name = "steer resolution",
                                .key = "steer_resolution_deg",
                                .unit = INS_UNIT_DEG,
                                .lo = 0.0,
                                .hi = 10.0,
                                .offset = FIELD(steer_resolution_rad),
                                .expected =
                                    "a steering-angle resolution in degrees, 0 (none) to 10",
                                .draw = INS_ODO_DRAW_ROUNDING,
                                .steering = 1,
                                .term = term_steer_res},
    /* C_kappa/F_z up to 1000: 50 times a passenger-car tyre's 20 (the default) */
    [INS_ODO_KIND_SLIP] = {.id = INS_ODO_KIND_SLIP,
                           .name = "slip and model",
                           .key = "slip_stiffness",
                           .lo = 0.0,
                           .hi = 1000.0,
                           .default_value = 20.0,
                           .offset = FIELD(slip_stiffness),
                           .expected = "the tyre's longitudinal slip stiffness per unit load "
                                       "C_kappa/F_z, 0 (no slip) to 1000",
                           .draw = INS_ODO_DRAW_NONE,
                           .fixed = 1,
                           .term = term_slip},
    /* a utilisation |F_x|/(mu F_z) of 0 .. 1; its cycle (abs_cycle_hz, abs_amplitude) is the
     * tyre's, read beside it; part of the noise-free run, so of the slip's row */
    [INS_ODO_KIND_ABS] = {.id = INS_ODO_KIND_ABS,
                          .name = "ABS",
                          .key = "abs_threshold",
                          .lo = 0.0,
                          .hi = 1.0,
                          .offset = FIELD(abs_threshold),
                          .expected = "the braking utilisation |F_x|/(mu F_z) at which ABS "
                                      "engages, 0 (no ABS) to 1",
                          .draw = INS_ODO_DRAW_NONE},
};

double ins_odo_kind_si_per_unit(const ins_odo_kind_row *k)
{
    return k->unit != INS_UNIT_NONE ? ins_unit_table[k->unit].si_per_unit : 1.0;
}

double ins_odo_kind_get(const ins_odo_kind_row *k, const ins_odo_model *m)
{
    const char *p = (const char *)m + k->offset;
    if (k->count) {
        unsigned u;
        memcpy(&u, p, sizeof u);
        return (double)u;
    }
    double v;
    memcpy(&v, p, sizeof v);
    return v;
}

void ins_odo_kind_set(const ins_odo_kind_row *k, ins_odo_model *m, double v)
{
    char *p = (char *)m + k->offset;
    if (k->count) {
        const unsigned u = (unsigned)v;
        memcpy(p, &u, sizeof u);
    } else {
        memcpy(p, &v, sizeof v);
    }
}
