# a dead-reckoning scene whose trajectory's odometry columns are not its kinematics
name: odometry columns that disagree
trajectory: odo_cols_disagree.csv
iterations: 2
navigation:
  mode: dead_reckoning
