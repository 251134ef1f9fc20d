/*
 * traj_import.h - your own trajectory: a geodetic reference log (the form a
 * post-processed GNSS/INS reference takes) → a strapsim trajectory in the
 * local NED frame of an origin.
 *
 * Log format (CSV, SI but for the angles):
 *
 *   # origin_lat_deg: 48.7          optional metadata before the header
 *   # origin_lon_deg: 9.1           (all three or none)
 *   # origin_h_m: 300
 *   t_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,yaw_deg
 *   0,48.7,9.1,300,0,0,0
 *   ...
 *
 * optionally followed by the six columns gyro_x_radps, gyro_y_radps,
 * gyro_z_radps, acc_x_mps2, acc_y_mps2, acc_z_mps2 (body rate and
 * non-gravitational acceleration in body axes, as in a trajectory file),
 * which are then kept. Heights are above the WGS84 ellipsoid; roll, pitch,
 * yaw are ZYX Euler angles of the body against the local NED frame at each
 * point; time strictly increasing and uniform.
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

/* Degree of the local polynomial fits. */
#define TRAJ_IMPORT_DEGREE 4
/* Default half-width of the fit window (s). */
#define TRAJ_IMPORT_SMOOTH_S 0.05

/* Import options. */
typedef struct traj_import_opts {
    int has_origin; /* 1: origin below overrides the file's metadata */
    double origin_lat_deg, origin_lon_deg, origin_h_m;
    double smooth_s; /* half-width of the fit window (s), > 0 */
    double g_mps2;   /* gravity magnitude written into the trajectory (m/s²) */
    double rate_hz;  /* > 0: sample the smooth model at this rate (--rate-hz), from the
                        log's first time for as long as the log; 0: the log's own rate */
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

#endif
