trajectory: t.csv
mechanism: quaternion
euler_singularity: handover
