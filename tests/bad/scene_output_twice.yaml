trajectory: t.csv
outputs: [summary, error_vs_time, summary]
