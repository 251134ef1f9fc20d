/*
 * traj_maneuver.h - maneuvers and the vehicle model behind the generator.
 *
 * A maneuver (a YAML file under trajectories/maneuvers/, traj_maneuver_read) says what
 * the car does: a speed profile, a lateral input (a steering-wheel angle
 * profile or a lateral path the driver follows), the road's heading, grade
 * and bank, the sample rate and duration. traj_generate_maneuver turns it
 * into a kinematically consistent trajectory (traj.h) through the vehicle
 * model of traj_gen_vehicle.c:
 *
 *   - planar motion: linear single-track (bicycle) model with axle cornering
 *     stiffnesses, speed prescribed by the profile (Gillespie 1992 ch. 6;
 *     Mitschke & Wallentowitz, Dynamik der Kraftfahrzeuge, ch. "Einspur-
 *     modell");
 *   - body roll and pitch: one second-order suspension mode each, driven by
 *     the lateral and longitudinal acceleration, with static gradients
 *     (deg per g), natural frequencies and damping ratios;
 *   - path following (lateral path input): a driver of curvature feed-forward
 *     (steady-state steering of the bicycle model) plus lateral-offset and
 *     course-angle feedback.
 *
 * Units: SI in the structs (m, s, rad, kg); the YAML file spells units into
 * its keys (v0_kmh, heading_deg, ...).
 */
#ifndef TRAJ_MANEUVER_H
#define TRAJ_MANEUVER_H

#include <stddef.h>

#include "ins_status.h"
#include "traj.h"

#define TRAJ_MAN_MAX_SEGMENTS 16
#define TRAJ_MAN_MAX_LANE_CHANGES 8

/* Vehicle parameters (SI). traj_vehicle_mid_size gives the shipped car. */
typedef struct traj_vehicle {
    double mass_kg;
    double yaw_inertia_kgm2;            /* I_z about the centre of gravity */
    double cg_to_front_m;               /* a: centre of gravity to front axle */
    double cg_to_rear_m;                /* b: centre of gravity to rear axle */
    double cf_n_per_rad;                /* front axle cornering stiffness (both tyres) */
    double cr_n_per_rad;                /* rear axle cornering stiffness (both tyres) */
    double steering_ratio;              /* steering-wheel angle / road-wheel angle */
    double roll_gradient_rad_per_mps2;  /* static roll per lateral accel (> 0: outward) */
    double roll_freq_hz, roll_damping;  /* roll mode: natural frequency, damping ratio */
    double pitch_gradient_rad_per_mps2; /* static pitch per longitudinal accel (dive) */
    double pitch_freq_hz, pitch_damping;
    double width_m; /* track width incl. tyres, for path clearances */
} traj_vehicle;

/*
 * traj_vehicle_mid_size - a mid-size saloon (values and sources in
 * trajectories/README.md "Vehicle model"): m = 1500 kg, I_z = 2500 kg·m²,
 * a = 1.2 m, b = 1.5 m, C_f = 100 kN/rad, C_r = 120 kN/rad (understeer
 * gradient 1.56 °/g), steering ratio 16, roll 4 °/g at 1.5 Hz, ζ = 0.4,
 * pitch 1.5 °/g at 1.3 Hz, ζ = 0.5, width 1.8 m.
 */
void traj_vehicle_mid_size(traj_vehicle *v);

/*
 * traj_vehicle_understeer - understeer gradient K = m/L·(b/C_f − a/C_r)
 * (rad per m/s²), so that the steady-state road-wheel angle for a turn of
 * radius R at speed V is δ = L/R + K·V²/R (Gillespie 1992 eq. 6-15).
 */
double traj_vehicle_understeer(const traj_vehicle *v);

/* Ramp shapes of a profile segment. */
typedef enum traj_shape { TRAJ_SHAPE_RAISED_COSINE = 0, TRAJ_SHAPE_LINEAR = 1 } traj_shape;

/* One segment of a profile: the value ramps from the previous segment's end
 * value (0 before the first) to `to` over duration_s. */
typedef struct traj_segment {
    double duration_s; /* > 0 */
    double to;         /* value at the segment's end (m/s² or rad) */
    traj_shape shape;
} traj_segment;

/* A lane change of the lateral path: y = offset·(u − sin 2πu/2π),
 * u = (x − start)/length ∈ [0, 1] (x along the road, y to its right). */
typedef struct traj_lane_change {
    double start_m, length_m, offset_m;
} traj_lane_change;

typedef enum traj_lateral {
    TRAJ_LATERAL_NONE = 0,     /* straight ahead, no steering */
    TRAJ_LATERAL_STEERING = 1, /* steering-wheel angle profile (open loop) */
    TRAJ_LATERAL_PATH = 2      /* lateral path, followed by the driver model */
} traj_lateral;

/* A maneuver (SI). */
typedef struct traj_maneuver {
    char name[TRAJ_TEXT_BYTES];
    char source[TRAJ_TEXT_BYTES]; /* file it was read from, "" if made in memory */
    double fs_hz;                 /* sample rate (Hz) */
    double duration_s;            /* the file spans t = 0 … duration (inclusive) */
    double g_mps2;                /* gravity magnitude written into the file */
    int has_origin;               /* origin written as metadata */
    double origin_lat_deg, origin_lon_deg, origin_h_m;
    double heading_rad; /* road direction, 0 = north, π/2 = east */
    double grade_rad;   /* road grade, > 0 uphill along the heading */
    double bank_rad;    /* road bank, > 0 right side down */
    traj_vehicle vehicle;
    /* speed: v0, then acceleration segments (m/s²) */
    double v0_mps;
    size_t n_accel;
    traj_segment accel[TRAJ_MAN_MAX_SEGMENTS];
    traj_lateral lateral;
    size_t n_steer; /* steering-wheel angle segments (rad) */
    traj_segment steer[TRAJ_MAN_MAX_SEGMENTS];
    size_t n_lane; /* lane changes of the path */
    traj_lane_change lane[TRAJ_MAN_MAX_LANE_CHANGES];
    double driver_bandwidth_radps; /* path feedback: natural frequency of the lateral error */
    double driver_damping;         /* and its damping ratio */
    /* lines of "speed:" and "lateral:" in source, for messages (0: unknown) */
    unsigned long line_speed, line_lateral;
} traj_maneuver;

/*
 * traj_maneuver_init - defaults: 200 Hz, g 9.81, heading/grade/bank 0, the
 * mid-size car, no segments, no lateral input, driver 2 rad/s, ζ = 0.9,
 * no origin. The caller then sets name, duration and the profiles.
 */
void traj_maneuver_init(traj_maneuver *m);

/*
 * traj_maneuver_stop_segments - append to m's acceleration profile the
 * segments of a stop to standstill at stop_at_s (measured from t = 0,
 * starting with zero acceleration at speed m->v0_mps after hold_s of
 * cruising): a raised-cosine onset over onset_s to the plateau D, a hold,
 * and a raised-cosine release over release_s to zero at the stop, with
 *     D = v0 / (stop_at − hold − (onset + release)/2)
 * (v0 = ∫a, each raised-cosine ramp's mean is D/2). Returns INS_OK or
 * INS_ERR_INPUT (message in err) for durations that do not fit.
 */
ins_status traj_maneuver_stop_segments(traj_maneuver *m, double hold_s, double onset_s,
                                       double release_s, double stop_at_s, ins_err *err);

/*
 * traj_maneuver_read - read and check a maneuver file (YAML; keys in
 * trajectories/README.md "Maneuver files"). Errors: "path:line: what is
 * wrong (expected ...)" with INS_ERR_INPUT, INS_ERR_IO when the file cannot
 * be read. *m untouched on failure.
 */
ins_status traj_maneuver_read(const char *path, traj_maneuver *m, ins_err *err);

/*
 * traj_generate_maneuver - the trajectory of maneuver m at m->fs_hz from
 * t = 0 to m->duration_s inclusive, starting at p_n = 0 with the steady
 * state of the initial speed and acceleration. Returned: INS_OK and *out
 * (metadata: generator, gravity, origin, vehicle and maneuver parameters in
 * notes); INS_ERR_INPUT for parameters out of range (message in err),
 * INS_ERR_NOMEM; *out untouched on failure.
 */
ins_status traj_generate_maneuver(const traj_maneuver *m, traj **out, ins_err *err);

/* The shipped library: each maneuver file (under trajectories/maneuvers/),
 * the trajectory file traj_make writes from it (under trajectories/) and
 * its scene (under scenarios/). */
typedef struct traj_library_entry {
    const char *maneuver; /* "conservative_shoulder_stop.yaml" */
    const char *csv;      /* "conservative_shoulder_stop_20s.csv" */
    const char *scene;    /* "conservative_shoulder_stop.yaml" */
} traj_library_entry;

#define TRAJ_LIBRARY_COUNT 6
extern const traj_library_entry traj_library[TRAJ_LIBRARY_COUNT];

#endif
