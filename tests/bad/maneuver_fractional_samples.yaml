name: x
fs_hz: 200
duration_s: 10.0001
speed: {v0_kmh: 50}
