# Stress: a 1/f band of eight decades through the fast filter-bank generator
# (issue 6; noise: {pink: filter}, ins/PINK.md). The stationary level vehicle
# at 200 Hz with the seed's bias instability only (gyro 5 °/h, accelerometer
# 50 µg, all axes) and a 10^6 s noise record: the band 1/T_rec = 10^-6 Hz ..
# fs/2 = 100 Hz spans 8 decades (the bank's 0.1/T_rec .. fs/2: 9 sections,
# τ from 5 ms = τ0 to 5·10^5 s). The stiff case for a filter-based generator:
# the bottom section has 1 − a ≈ 10^-8 and the top a = exp(−τ0/τ) ≈ 0.37,
# where forward Euler (a = 1 − τ0/τ ≈ 0) would be wrong by tens of per cent;
# the exact AR(1) discretisation loses nothing. The FFT generator would need
# a 2·10^8-sample record (4 GB per thread); the bank holds none.
# Expected (tests/test_stress.sh, 400 iterations):
#   run: exit 0, every output value finite, within a few seconds.
#   1σ at 20 s: the exact linear 1σ (`strapsim predict`) of the same scene
#     with `pink: fft` and a 5400 s record, north = east = 0.558 m, down
#     0.161 m, within 13 % (3 standard errors of a 400-iteration σ, 10.6 %,
#     plus 2 % for bank against FFT). That reference has converged in the
#     record length (5400 s: 0.5580/0.1612 m, 54000 and 200000 s: 0.5581/
#     0.1612 m): the pre-period mean removes what lies below 1/T_rec, so the
#     8-decade bank must give the same σ. Measured with 8000 iterations:
#     0.561/0.567/0.163 m (+0.5/+1.6/+1.1 %, standard error 0.8 %).
name: 1/f band of eight decades (filter bank)
trajectory: ../../trajectories/stationary_20s.csv
iterations: 400
seed: 1
gravity: on
mechanism: euler
imu:
  gyro:
    bis_dph: [5, 5, 5]
  accel:
    bis_ug: [50, 50, 50]
noise:
  record_s: 1000000
  pre_period_s: 180
  pink: filter
outputs: [error_vs_time, summary]
