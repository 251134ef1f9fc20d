# Conservative shoulder stop (the seed's first scenario, dissertation
# §2.2.3): at 100 km/h every exteroceptive sensor is lost; the car brakes
# moderately to a standstill at t = 20 s and, early in the stop, changes one
# lane width to the right onto the hard shoulder. Keys and units:
# trajectories/README.md, "Maneuver files".
name: conservative shoulder stop
fs_hz: 200
duration_s: 20
origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}
road: {heading_deg: 0, grade_pct: 0, bank_deg: 0}
speed:
  v0_kmh: 100
  # raised-cosine onset and release of 1 s: plateau 27.78/19 = 1.46 m/s² (0.15 g)
  stop: {onset_s: 1.0, release_s: 1.0, at_s: 20}
lateral:
  # one lane width (3.5 m) to the right, starting 30 m (about 1.1 s) into
  # the stop, over 90 m of road (about 3.7 s: a calm lane change)
  path:
    - {start_m: 30, length_m: 90, offset_m: 3.5}
