name: x
duration_s: 10
origin: {lat_deg: 48.7, lon_deg: 9.1}
speed: {v0_kmh: 50}
