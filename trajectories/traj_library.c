/* traj_library.c - the shipped maneuver library (traj_maneuver.h). */
#include "traj_maneuver.h"

const traj_library_entry traj_library[TRAJ_LIBRARY_COUNT] = {
    {"conservative_shoulder_stop.yaml", "conservative_shoulder_stop_20s.csv",
     "conservative_shoulder_stop.yaml"},
    {"aggressive_in_lane_stop.yaml", "aggressive_in_lane_stop_10s.csv",
     "aggressive_in_lane_stop.yaml"},
    {"iso3888_double_lane_change.yaml", "iso3888_double_lane_change_80kmh.csv",
     "iso3888_double_lane_change.yaml"},
    {"steering_ramp.yaml", "steering_ramp_80kmh.csv", "steering_ramp.yaml"},
    {"straight_cruise.yaml", "straight_cruise_100kmh_20s.csv", "straight_cruise.yaml"},
    {"stationary.yaml", "stationary_20s.csv", "stationary.yaml"},
};
