# the trajectory is a scene file, not a CSV
trajectory: run_trajectory_dir.yaml
iterations: 2
