/*
 * traj_import.h - your own trajectory: a geodetic reference log (the form a
 * post-processed GNSS/INS reference takes) → a strapsim trajectory in the
 * local NED frame of an origin.
 *
 * Log format (CSV):
 *
 *   # origin_lat_deg: 48.7          optional metadata before the header
 *   # origin_lon_deg: 9.1           (all three or none)
 *   # origin_h_m: 300
 *   t_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,yaw_deg
 *   0,48.7,9.1,300,0,0,0
 *   ...
 *
 * Columns are found by name in any order, the unit in the name (as the
 * IMU-log reader, scene/mc_log.c; units of ins_unit_table.h): t_s, h_m;
 * lat, lon, roll, pitch, yaw in _deg or _rad; optionally v_n, v_e, v_d in
 * _mps, _kmh or _mmps (all three: the local NED velocity, checked against
 * the smooth model, traj_import_report), and the six gyro_x .. gyro_z in
 * _radps, _dps, _mdps, _dph and acc_x .. acc_z in _mps2, _g, _mg, _ug (body
 * rate and non-gravitational acceleration in body axes, as in a trajectory
 * file), which are then kept. Other columns are ignored; a known stem with
 * another unit is refused naming the accepted ones. Heights are above the WGS84 ellipsoid; roll,
 * pitch, yaw are ZYX Euler angles of the body against the local NED frame at each point; time
 * strictly increasing and uniform, at TRAJ_IMPORT_MIN_RATE_HZ .. TRAJ_IMPORT_MAX_RATE_HZ.
 *
 * Method: positions by GeographicLib's LocalCartesian (ins_geo_to_ned), the
 * attitude carried into the origin's NED frame (C_b^n0 = C_n^n0·C_b^n).
 * Smooth differentiation: at every sample a local least-squares polynomial
 * of degree TRAJ_IMPORT_DEGREE over the samples within ±smooth_s
 * (Savitzky–Golay; the window is shifted inwards at the ends) gives the
 * smoothed value and its first and second derivative of each position axis
 * and Euler angle (yaw unwrapped); between samples a quintic Hermite of
 * these is the continuous-time motion, which the generator's core
 * (traj_gen_core.c) samples: velocity and acceleration are the exact
 * derivatives of the position, body rates those of the attitude, so the
 * result is kinematically consistent. Error on an analytic trajectory:
 * tests/test_import.c and trajectories/README.md "Import".
 */
#ifndef TRAJ_IMPORT_H
#define TRAJ_IMPORT_H

#include "ins_status.h"
#include "traj.h"
#include "traj_odo.h"

/* Degree of the local polynomial fits. */
#define TRAJ_IMPORT_DEGREE 4
/* Default half-width of the fit window (s). */
#define TRAJ_IMPORT_SMOOTH_S 0.05
/* Sample rates of a log that an import takes (Hz): those a run takes
 * (MC_MIN_SAMPLE_RATE_HZ .. MC_MAX_SAMPLE_RATE_HZ, mc_limits.h), so that an
 * import never writes a trajectory that every run refuses. */
#define TRAJ_IMPORT_MIN_RATE_HZ 1.0
#define TRAJ_IMPORT_MAX_RATE_HZ 1e5

/* Import options. */
typedef struct traj_import_opts {
    int has_origin; /* 1: origin below overrides the file's metadata */
    double origin_lat_deg, origin_lon_deg, origin_h_m;
    double smooth_s; /* half-width of the fit window (s), > 0 */
    double g_mps2;   /* gravity magnitude written into the trajectory (m/s²) */
    double rate_hz;  /* > 0: sample the smooth model at this rate (--rate-hz), from the
                        log's first time for as long as the log; 0: the log's own rate */
    /* --odometry-vehicle A,B,IS: 1 to add the odometry columns of odo_vehicle (traj_odo.h) */
    int has_odo_vehicle;
    traj_odo_geometry odo_vehicle;
} traj_import_opts;

/* traj_import_opts_init - no origin override, TRAJ_IMPORT_SMOOTH_S, g 9.81,
 * the log's own rate. */
void traj_import_opts_init(traj_import_opts *o);

/*
 * traj_import_geodetic - read and convert the log at path.
 * Origin: o->has_origin, else the file's metadata, else the first sample.
 * Returned: INS_OK and *out (metadata: origin, gravity, the method and
 * window in notes); INS_ERR_INPUT with "path:line: what (expected ...)" for
 * a bad log (fewer samples than the fit needs: 2·(degree+1)), INS_ERR_IO,
 * INS_ERR_NOMEM; *out untouched on failure.
 */
ins_status traj_import_geodetic(const char *path, const traj_import_opts *o, traj **out,
                                ins_err *err);

/*
 * What an import found beside the trajectory: with the log's velocity
 * columns, the smooth model's velocity (the fits' first derivative of the
 * positions, in the origin's NED frame) against the log's (rotated from its
 * local NED at each point into the origin's, C_n^n0·v_n) at the log's
 * samples: the RMS and the largest norm of the difference. The velocity is
 * checked, not used: the trajectory stays the derivative of its positions
 * (kinematically consistent); a log whose velocity disagrees with its
 * positions (another antenna, a lever arm, a lag) is reported.
 */
typedef struct traj_import_report {
    int has_velocity;   /* 1: the log has v_n, v_e, v_d and the values below are set */
    double vel_rms_mps; /* RMS over the samples of |v_model − v_log| (m/s) */
    double vel_max_mps; /* its largest (m/s) */
    double vel_max_t_s; /* time of the largest from the log's start (s) */
} traj_import_report;

/* traj_import_geodetic_ex - traj_import_geodetic, and *report (may be NULL) filled. */
ins_status traj_import_geodetic_ex(const char *path, const traj_import_opts *o, traj **out,
                                   traj_import_report *report, ins_err *err);

#endif
