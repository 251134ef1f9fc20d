// ins_geo.cpp - the C adapter over GeographicLib (ins_geo.h). The only C++
// of strapsim: no exception leaves this file, errors are ins_status values.
extern "C" {
#include "ins_status.h"
}
#include "ins_geo.h"

#include <cmath>
#include <exception>
#include <vector>

#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/NormalGravity.hpp>

namespace
{

bool origin_ok(const ins_geo_origin *o)
{
    return o != nullptr && std::isfinite(o->lat_deg) && std::isfinite(o->lon_deg) &&
           std::isfinite(o->h_m) && std::fabs(o->lat_deg) <= 90.0;
}

ins_status bad_origin(const ins_geo_origin *o, ins_err *err)
{
    if (o == nullptr) {
        ins_err_set(err, "ins_geo: no origin given");
    } else {
        ins_err_set(err,
                    "ins_geo: origin lat %.10g deg, lon %.10g deg, h %.10g m (expected finite "
                    "values, |lat| <= 90 deg)",
                    o->lat_deg, o->lon_deg, o->h_m);
    }
    return INS_ERR_INPUT;
}

// ENU (GeographicLib) → NED: swap the first two axes, negate the third.
void enu_to_ned(const double enu[3], double ned[3])
{
    ned[0] = enu[1];
    ned[1] = enu[0];
    ned[2] = -enu[2];
}

} // namespace

extern "C" const char *ins_geo_version(void)
{
    return GEOGRAPHICLIB_VERSION_STRING;
}

extern "C" ins_status ins_geo_to_ned(const ins_geo_origin *o, size_t n, const double *lla,
                                     double *ned_m, double *c_ned, ins_err *err)
{
    if (!origin_ok(o)) {
        return bad_origin(o, err);
    }
    for (size_t k = 0; k < n; ++k) { // all checked first: outputs untouched on failure
        const double lat = lla[3 * k], lon = lla[3 * k + 1], h = lla[3 * k + 2];
        if (!(std::isfinite(lat) && std::isfinite(lon) && std::isfinite(h) &&
              std::fabs(lat) <= 90.0)) {
            ins_err_set(err,
                        "point %zu: lat %.10g deg, lon %.10g deg, h %.10g m (expected finite "
                        "values, |lat| <= 90 deg)",
                        k, lat, lon, h);
            return INS_ERR_INPUT;
        }
    }
    try {
        const GeographicLib::LocalCartesian lc(o->lat_deg, o->lon_deg, o->h_m);
        std::vector<double> m(9);
        for (size_t k = 0; k < n; ++k) {
            const double lat = lla[3 * k], lon = lla[3 * k + 1], h = lla[3 * k + 2];
            double enu[3];
            lc.Forward(lat, lon, h, enu[0], enu[1], enu[2], m);
            enu_to_ned(enu, &ned_m[3 * k]);
            if (c_ned != nullptr) {
                // M maps ENU(point) → ENU(origin); P·M·P with P the ENU↔NED
                // permutation-reflection (P = P⁻¹) maps NED(point) → NED(origin)
                static const int perm[3] = {1, 0, 2};
                static const double sign[3] = {1.0, 1.0, -1.0};
                for (int i = 0; i < 3; ++i) {
                    for (int j = 0; j < 3; ++j) {
                        c_ned[9 * k + 3 * i + j] = sign[i] * sign[j] * m[3 * perm[i] + perm[j]];
                    }
                }
            }
        }
    } catch (const std::exception &e) {
        ins_err_set(err, "ins_geo_to_ned: GeographicLib: %s", e.what());
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

extern "C" ins_status ins_geo_from_ned(const ins_geo_origin *o, size_t n, const double *ned_m,
                                       double *lla, ins_err *err)
{
    if (!origin_ok(o)) {
        return bad_origin(o, err);
    }
    for (size_t k = 0; k < 3 * n; ++k) {
        if (!std::isfinite(ned_m[k])) {
            ins_err_set(err, "point %zu: NED position is not finite", k / 3);
            return INS_ERR_INPUT;
        }
    }
    try {
        const GeographicLib::LocalCartesian lc(o->lat_deg, o->lon_deg, o->h_m);
        for (size_t k = 0; k < n; ++k) {
            const double *p = &ned_m[3 * k];
            lc.Reverse(p[1], p[0], -p[2], lla[3 * k], lla[3 * k + 1], lla[3 * k + 2]);
        }
    } catch (const std::exception &e) {
        ins_err_set(err, "ins_geo_from_ned: GeographicLib: %s", e.what());
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

extern "C" ins_status ins_geo_normal_gravity(double lat_deg, double h_m, double *g_mps2,
                                             ins_err *err)
{
    if (!(std::isfinite(lat_deg) && std::isfinite(h_m) && std::fabs(lat_deg) <= 90.0 &&
          std::fabs(h_m) <= 1e5)) {
        ins_err_set(err,
                    "normal gravity at lat %.10g deg, h %.10g m (expected |lat| <= 90 deg and "
                    "|h| <= 100 km)",
                    lat_deg, h_m);
        return INS_ERR_INPUT;
    }
    try {
        double gy = 0.0, gz = 0.0;
        GeographicLib::NormalGravity::WGS84().Gravity(lat_deg, h_m, gy, gz);
        *g_mps2 = std::hypot(gy, gz);
    } catch (const std::exception &e) {
        ins_err_set(err, "ins_geo_normal_gravity: GeographicLib: %s", e.what());
        return INS_ERR_INPUT;
    }
    return INS_OK;
}
