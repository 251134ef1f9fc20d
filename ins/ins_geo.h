/*
 * ins_geo.h - geodetic helpers over GeographicLib (C. F. F. Karney,
 * "Algorithms for geodesics", J. Geodesy 87, 2013; GeographicLib's
 * LocalCartesian and NormalGravity classes), as a small C API.
 *
 * Frames: the local NED frame n of a trajectory is the local tangent plane
 * at its origin (lat0, lon0, h0) on the WGS84 ellipsoid: x north, y east,
 * z down (GeographicLib's LocalCartesian is east-north-up; this adapter
 * reorders and flips). Latitudes and longitudes in degrees, heights above
 * the ellipsoid in metres.
 */
#ifndef INS_GEO_H
#define INS_GEO_H

#include <stddef.h>

#include "ins_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ins_geo_version - GeographicLib's version string (its headers', at build time). */
const char *ins_geo_version(void);

/* The origin of a local NED frame. */
typedef struct ins_geo_origin {
    double lat_deg; /* geodetic latitude, [−90, 90] */
    double lon_deg; /* longitude, [−180, 180] */
    double h_m;     /* height above the WGS84 ellipsoid */
} ins_geo_origin;

/*
 * ins_geo_to_ned - geodetic points → local NED of origin o.
 * Given: n points lla[3n] = (lat_deg, lon_deg, h_m) each.
 * Returned: ned_m[3n] (north, east, down, m); when c_ned_m is not NULL,
 * c_ned_m[9n] the row-major rotation from each point's own NED frame to the
 * origin's (v_origin = C·v_point), for carrying attitude and vectors over.
 * Returns INS_OK, or INS_ERR_INPUT (a latitude outside [−90°, 90°] or a
 * non-finite value, naming the point) with the outputs untouched.
 * Notes: exact ellipsoidal transformation (geodetic → ECEF → rotated), no
 * flat-earth approximation.
 */
ins_status ins_geo_to_ned(const ins_geo_origin *o, size_t n, const double *lla, double *ned_m,
                          double *c_ned, ins_err *err);

/*
 * ins_geo_from_ned - local NED of origin o → geodetic points.
 * Given n points ned_m[3n]; returned lla[3n] (lat_deg, lon_deg, h_m).
 * Returns INS_OK or INS_ERR_INPUT (non-finite input or origin).
 */
ins_status ins_geo_from_ned(const ins_geo_origin *o, size_t n, const double *ned_m, double *lla,
                            ins_err *err);

/*
 * ins_geo_normal_gravity - magnitude of WGS84 normal gravity (gravitation
 * plus the centrifugal acceleration of the earth's rotation) at geodetic
 * latitude lat_deg and height h_m (GeographicLib NormalGravity::WGS84(),
 * the closed form of Somigliana/Moritz, Geodetic Reference System 1980).
 * Returns INS_OK and *g_mps2 (about 9.780 at the equator, 9.832 at the
 * poles, falling by about 3.1e-6 m/s² per metre of height), or INS_ERR_INPUT
 * for a latitude outside [−90°, 90°], a non-finite value or |h| > 100 km.
 */
ins_status ins_geo_normal_gravity(double lat_deg, double h_m, double *g_mps2, ins_err *err);

#ifdef __cplusplus
}
#endif

#endif
