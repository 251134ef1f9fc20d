name: x
duration_s: 10
speed:
  v0_kmh: 100
  stop: {onset_s: 6, release_s: 6, at_s: 10}
