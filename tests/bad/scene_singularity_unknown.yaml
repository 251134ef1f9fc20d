trajectory: t.csv
euler_singularity: ignore
