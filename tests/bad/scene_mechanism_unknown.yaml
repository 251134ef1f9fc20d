trajectory: t.csv
mechanism: quaternion
