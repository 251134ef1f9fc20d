#!/bin/sh
# test_run_notes.sh - end-to-end: the notes `strapsim run` prints after its
# table say what happened and nothing else.
#
#   sh tests/test_run_notes.sh STRAPSIM_EXE SOURCE_ROOT
#
# Ranges (imu range_dps / range_g) on all six axes of the 10 Hz in-lane
# stop (trajectories/stress/in_lane_stop_10hz.csv): with ranges far above
# the signal no sample clips, and that is one line, not six lines of
# "clipped 0 samples"; with accel x at 0.3 g (the stop brakes at about
# 0.39 g, so x clips; y and z stay below, about 0.02 g and 1 g against
# 24 g) the x line names its count and one line says the other five axes
# clipped none. Prints "ok NAME" / "FAIL NAME: why" per case.
set -u
. "$(dirname "$0")/lib.sh"
t_setup run_notes "$@"
scene() { # FILE ACCEL-X-RANGE-G: the scene with gyro ranges 2000 deg/s, accel [X, 24, 24] g
    cat >"$1" <<EOS
name: ranges at 10 Hz
trajectory: $root/trajectories/stress/in_lane_stop_10hz.csv
iterations: 20
seed: 3
gravity: on
imu:
  gyro:
    arw_mdps_rthz: 5
    range_dps: 2000
  accel:
    vrw_ug_rthz: 200
    range_g: [$2, 24, 24]
noise:
  record_s: 20
  pre_period_s: 0
outputs: [summary]
EOS
}
scene "$tmp/wide.yaml" 24
"$exe" run "$tmp/wide.yaml" -o "$tmp/w" --quiet >"$tmp/w.out" 2>&1
check "wide ranges: exit 0" [ $? -eq 0 ]
check "wide ranges: one range line" [ "$(grep -c '^range:' "$tmp/w.out")" -eq 1 ]
check "wide ranges: it says none clipped on the 6 axes" \
    grep -q '^range: no sample clipped on the 6 axes with a range in 20 iterations$' "$tmp/w.out"

scene "$tmp/clip.yaml" 0.3
"$exe" run "$tmp/clip.yaml" -o "$tmp/c" --quiet >"$tmp/c.out" 2>&1
check "accel x at 0.3 g: exit 0" [ $? -eq 0 ]
check "accel x at 0.3 g: two range lines" [ "$(grep -c '^range:' "$tmp/c.out")" -eq 2 ]
check "accel x at 0.3 g: its count" grep -q '^range: accel x clipped [1-9][0-9]* samples in 20 iterations$' "$tmp/c.out"
check "accel x at 0.3 g: the others none" \
    grep -q '^range: the other 5 axes with a range clipped no sample$' "$tmp/c.out"
t_done
