# A stationary, level vehicle for 20 s: the pure noise check (every error
# comes from the sensors; the closed forms hold exactly in their regime).
# Keys and units: trajectories/README.md, "Maneuver files".
name: stationary vehicle
fs_hz: 200
duration_s: 20
origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}
speed:
  v0_kmh: 0
