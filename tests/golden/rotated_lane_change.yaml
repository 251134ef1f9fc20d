# Golden trajectory (tests/test_golden.sh): a lane change to the right
# while braking to a standstill, on a road heading 37 deg east of north, so
# that heading is neither north nor constant.
name: golden rotated lane change and stop
fs_hz: 100
duration_s: 7
origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}
road: {heading_deg: 37}
speed:
  v0_kmh: 90
  stop: {start_s: 1, onset_s: 0.5, release_s: 0.5, at_s: 7}
lateral:
  path:
    - {start_m: 2, length_m: 70, offset_m: 3.5}
