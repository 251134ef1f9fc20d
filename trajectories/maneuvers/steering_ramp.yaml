# Increasing steering at constant speed (steering ramp, in the manner of
# ISO 13674-2 / ISO 4138 "ramp steer"): 80 km/h straight for 1 s, then the
# steering wheel turns right at 3.7 °/s for 10 s to 37°, held for 1 s; the
# lateral acceleration reaches about 0.5 g (4.9 m/s²).
# Keys and units: trajectories/README.md, "Maneuver files".
name: steering ramp at 80 km/h
fs_hz: 200
duration_s: 12
origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}
speed:
  v0_kmh: 80
lateral:
  steering_wheel:
    - {duration_s: 1, to_deg: 0, shape: linear}
    - {duration_s: 10, to_deg: 37, shape: linear}
    - {duration_s: 1, to_deg: 37, shape: linear}
