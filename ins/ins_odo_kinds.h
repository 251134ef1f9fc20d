/*
 * ins_odo_kinds.h - the one table of odometry error kinds (doc/odometry.md).
 *
 * One const row per error of the wheel-speed and steering-angle sensors
 * (wheel radius, speed noise, ticks, steering offset, ratio and resolution)
 * and of the tyre (slip model, ABS) says what the simulator knows about it:
 * its scene key under `odometry:` with its unit, range and default, the
 * field of ins_odo_model it fills, how an iteration draws it (ins_odo.h), and
 * the value of its prediction term (the dead-reckoning budget's row). The
 * scene reader and the prediction read the rows: a new error kind is one row
 * (plus its draw in ins_odo.c and its term's shape in the prediction).
 */
#ifndef INS_ODO_KINDS_H
#define INS_ODO_KINDS_H

#include <stddef.h>

#include "ins_odo.h"
#include "ins_unit_table.h"

/* The kinds, in table order (the budget's row order). */
typedef enum ins_odo_kind {
    INS_ODO_KIND_RADIUS = 0,   /* effective-radius error per axle */
    INS_ODO_KIND_SPEED_NOISE,  /* white wheel-speed noise */
    INS_ODO_KIND_TICKS,        /* tick quantization of the wheel encoders */
    INS_ODO_KIND_STEER_OFFSET, /* steering-angle offset */
    INS_ODO_KIND_STEER_RATIO,  /* steering-ratio error */
    INS_ODO_KIND_STEER_RES,    /* steering-angle resolution */
    INS_ODO_KIND_SLIP,         /* the brush tyre's longitudinal slip */
    INS_ODO_KIND_ABS,          /* the ABS slip cycle while braking hard */
    INS_N_ODO_KINDS
} ins_odo_kind;

/* How an iteration draws a kind (ins_odo_draw_make, ins_odo_measure). */
typedef enum ins_odo_draw_kind {
    INS_ODO_DRAW_NONE = 0,      /* deterministic: the tyre model of the trajectory's forces */
    INS_ODO_DRAW_PER_AXLE,      /* one normal per axle per iteration (ins_odo_draw.scale) */
    INS_ODO_DRAW_PER_ITERATION, /* one normal per iteration (ins_odo_draw) */
    INS_ODO_DRAW_WHITE,         /* one normal per sample interval per axle, its own stream */
    INS_ODO_DRAW_TICK_PHASE,    /* the tone wheels' phase, uniform per axle per iteration */
    INS_ODO_DRAW_ROUNDING       /* nothing drawn: the measurement rounded to the LSB */
} ins_odo_draw_kind;

/* The value of a kind's prediction term from the model (SI): its 1σ, or a flag. */
typedef double (*ins_odo_term_fn)(const ins_odo_model *m);

/* One row of the table. */
typedef struct ins_odo_kind_row {
    ins_odo_kind id;
    const char *name;     /* the budget's row: "wheel radius" */
    const char *key;      /* its scene key under odometry: ("radius_error_pct") */
    ins_unit_id unit;     /* the key's unit (INS_UNIT_NONE: a plain number or a count) */
    double lo, hi;        /* the key's range in its unit */
    int lo_open, hi_open; /* 1: lo < x (x < hi); 0: lo <= x (x <= hi) */
    double default_value; /* in the key's unit (ins_odo_model_default) */
    size_t offset;        /* the field of ins_odo_model */
    int count;            /* 1: the field is a whole number (unsigned) */
    const char *expected; /* what a valid value is, for messages */
    ins_odo_draw_kind draw;
    int steering;         /* 1: an error of the steering-angle sensor, read only where dead
                             reckoning reads the angle (heading_from: steering, speed_from:
                             mean; the EKF does not) */
    int fixed;            /* 1: deterministic, the prediction's fixed "slip and model" row of
                             dead reckoning (the EKF keeps it in every row) */
    ins_odo_term_fn term; /* its prediction term's value, NULL: none of its own */
} ins_odo_kind_row;

/* The table, indexed by ins_odo_kind. */
extern const ins_odo_kind_row ins_odo_kinds[INS_N_ODO_KINDS];

/* ins_odo_kind_si_per_unit - the factor from the key's unit to the field's SI. */
double ins_odo_kind_si_per_unit(const ins_odo_kind_row *k);

/* ins_odo_kind_get - the kind's field of m (SI; a count as a double). */
double ins_odo_kind_get(const ins_odo_kind_row *k, const ins_odo_model *m);

/* ins_odo_kind_set - sets the kind's field of m to v (SI; a count rounded down). */
void ins_odo_kind_set(const ins_odo_kind_row *k, ins_odo_model *m, double v);

#endif
