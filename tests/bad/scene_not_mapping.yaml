# The document is a list, not key: value lines.
- trajectory: t.csv
- iterations: 10
