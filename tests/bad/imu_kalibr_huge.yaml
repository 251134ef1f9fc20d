# A Kalibr imu.yaml whose gyroscope noise density is far above the white noise's bound,
# included by scene_kalibr_above_bound.yaml.
accelerometer_noise_density: 1.86e-03
accelerometer_random_walk: 4.33e-04
gyroscope_noise_density: 1.0e+09
gyroscope_random_walk: 2.66e-05
rostopic: /sensors/imu0
update_rate: 200.0
