# Straight cruise at a constant 100 km/h for 20 s, level road, heading
# north: a noise check with motion but no dynamics.
# Keys and units: trajectories/README.md, "Maneuver files".
name: straight cruise at 100 km/h
fs_hz: 200
duration_s: 20
origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}
speed:
  v0_kmh: 100
