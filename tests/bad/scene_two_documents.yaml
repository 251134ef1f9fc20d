trajectory: t.csv
---
trajectory: u.csv
