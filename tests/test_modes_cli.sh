#!/bin/sh
# test_modes_cli.sh - end-to-end: strapsim modes (doc/man/strapsim-modes.md).
#
#   sh tests/test_modes_cli.sh STRAPSIM_EXE SOURCE_ROOT
#
# Expected values: the free-inertial curve of modes is the Monte Carlo of
# strapsim run on the free-inertial scene with the same IMU, seed and
# iterations (one driver runs both, the free_inertial row on the same streams:
# tests/test_odo.c), so the final along/cross sigma agree to the printed
# digits (relative 1e-8 for %.9g); the files and their shapes; bad input.
set -u
. "$(dirname "$0")/lib.sh"
t_setup modes "$@"

"$exe" modes "$root/scenarios/aggressive_in_lane_stop_ekf.yaml" -n 6 -q -t 2 -o "$tmp/m" \
  >"$tmp/m.out" 2>"$tmp/m.err"
check "modes exit 0" [ $? -eq 0 ]
check "modes.csv" [ -s "$tmp/m/modes.csv" ]
check "modes_budget.csv" [ -s "$tmp/m/modes_budget.csv" ]
check "run.json names the command and the scene" \
  sh -c "grep -q '\"command\": \"modes\"' '$tmp/m/run.json' && grep -q 'aggressive_in_lane_stop_ekf.yaml' '$tmp/m/run.json'"
check "three modes printed" grep -q '^  ekf ' "$tmp/m.out"
check "nine columns" awk -F, 'NR == 1 && NF != 9 { exit 1 }' "$tmp/m/modes.csv"
check "rows = samples + header" [ "$(wc -l <"$tmp/m/modes.csv")" -eq 2002 ]
check "budget has dead reckoning's wheel radius" grep -q '^dead_reckoning,wheel_radius,' \
  "$tmp/m/modes_budget.csv"
check "modes_budget.csv header ends with the means" [ "$(head -1 "$tmp/m/modes_budget.csv")" = \
  "mode,term,along_sigma_m,cross_sigma_m,along_share,cross_share,along_mean_m,cross_mean_m" ]
# the in-lane stop's slip and model row (the tyre slip) is a fixed term: dead reckoning's mean along error, not a sigma
slip_mean=$(awk -F, '$1 == "dead_reckoning" && $2 == "slip_and_model" { print $7 }' \
  "$tmp/m/modes_budget.csv")
check "DR slip and model along mean < -1 m ($slip_mean)" \
  awk -v m="$slip_mean" 'BEGIN { exit !(m != "" && m + 0 < -1) }'
check "a random row has no mean" awk -F, '$1 == "dead_reckoning" && $2 == "wheel_radius" \
  { found = 1; if ($7 != "" || $8 != "") exit 1 } END { exit !found }' "$tmp/m/modes_budget.csv"
check "the DR mean beyond its sigma is printed" \
  grep -q '^dead_reckoning: mean error along -[0-9.]* m (fixed terms: slip and model), larger than its 1 sigma' \
  "$tmp/m.out"
check "no non-finite" no_nonfinite "$tmp/m"

"$exe" run "$root/scenarios/aggressive_in_lane_stop.yaml" -n 6 -q -t 2 --no-cv \
  --no-percentiles -o "$tmp/r" >"$tmp/r.out" 2>"$tmp/r.err"
check "run exit 0" [ $? -eq 0 ]
a_m=$(tail -1 "$tmp/m/modes.csv" | cut -d, -f2)
c_m=$(tail -1 "$tmp/m/modes.csv" | cut -d, -f3)
hdr=$(head -1 "$tmp/r/error_vs_time.csv")
col() { echo "$hdr" | tr ',' '\n' | grep -n -x "$1" | cut -d: -f1; }
a_r=$(tail -1 "$tmp/r/error_vs_time.csv" | cut -d, -f"$(col along_sigma_m)")
c_r=$(tail -1 "$tmp/r/error_vs_time.csv" | cut -d, -f"$(col cross_sigma_m)")
check "free-inertial along = run's ($a_m, $a_r)" rel_close "$a_m" "$a_r" 1e-8
check "free-inertial cross = run's ($c_m, $c_r)" rel_close "$c_m" "$c_r" 1e-8

"$exe" modes "$root/tests/bad/scene_ekf_nhc_zero.yaml" -o "$tmp/bad" >/dev/null 2>"$tmp/b.err"
check "bad scene exit 2" [ $? -eq 2 ]
check "bad scene names the line" grep -q 'scene_ekf_nhc_zero.yaml:5:' "$tmp/b.err"
check "bad scene writes nothing" [ ! -e "$tmp/bad" ]
# one iteration has no sample standard deviation: refused before anything runs
"$exe" modes "$root/tests/bad/scene_ekf_nhc_zero.yaml" -n 1 -o "$tmp/bad" >/dev/null 2>"$tmp/b.err"
check "-n 1 exit 2" [ $? -eq 2 ]
check "-n 1 names the range" grep -qF -- "--iterations expects an integer from 2 to 1000000000" "$tmp/b.err"
check "-n 1 writes nothing" [ ! -e "$tmp/bad" ]
t_done
