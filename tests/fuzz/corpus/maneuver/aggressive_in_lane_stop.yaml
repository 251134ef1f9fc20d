# Aggressive in-lane stop (the seed's second scenario, dissertation §2.2.3):
# 130 km/h, all safety systems out, brake to a standstill in the current lane
# within 10 s. Keys and units: trajectories/README.md, "Maneuver files".
name: aggressive in-lane stop
fs_hz: 200
duration_s: 10
origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}
road: {heading_deg: 0}
speed:
  v0_kmh: 130
  # raised-cosine onset and release of 0.5 s: plateau 36.11/9.5 = 3.80 m/s²
  stop: {onset_s: 0.5, release_s: 0.5, at_s: 10}
