trajectory: t.csv
# The default pre-period (180 s) does not fit into this record.
noise: {record_s: 100}
