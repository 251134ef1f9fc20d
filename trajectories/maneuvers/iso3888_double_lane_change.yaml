# ISO 3888-1 double lane change at 80 km/h. The track: section 1 (x = 0-15 m,
# lane width 1.1·b + 0.25 = 2.23 m for b = 1.8 m), section 2 (15-45 m,
# transition), section 3 (45-70 m, width b + 1 = 2.8 m, offset 3.5 m to the
# right here), section 4 (70-95 m), section 5 (95-110 m, width 1.3·b + 0.25 =
# 2.59 m) back in the first lane. The path below stays inside the lanes with
# margin (tests/test_maneuver.c checks the car's centre against them): each
# lane change starts inside the section before its transition and ends inside
# the one after, which keeps the peak lateral acceleration near 0.55 g.
# Keys and units: trajectories/README.md, "Maneuver files".
name: ISO 3888-1 double lane change at 80 km/h
fs_hz: 200
duration_s: 8
origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}
speed:
  v0_kmh: 80
lateral:
  path:
    - {start_m: 6, length_m: 50, offset_m: 3.5}
    - {start_m: 57, length_m: 50, offset_m: -3.5}
