#!/bin/sh
# test_output_inputs.sh - end-to-end: an output never replaces an input
# named like it in the output directory (doc/robustness.md, "Inputs are
# never outputs"); compare -o DIR now runs the check every other writer
# runs. Each case failed before (the behaviour then in brackets).
#
#   sh tests/test_output_inputs.sh STRAPSIM_EXE SOURCE_ROOT
#
# Cases:
#   - compare -o DIR of a scene whose trajectory is DIR/compare.csv: exit 2
#     before any work, the message, the trajectory byte for byte [replaced
#     by the comparison table];
#   - compare -o DIR of a scene file DIR/run.json: exit 2, the scene kept
#     [replaced by run.json];
#   - compare -o DIR where nothing is an input: exit 0 (the check refuses
#     only inputs).
# Prints "ok NAME" / "FAIL NAME: why" per case, then "N passed, M failed".
set -u
. "$(dirname "$0")/lib.sh"
t_setup outinputs "$@"
mkdir "$tmp/d"
cp "$root/trajectories/aggressive_in_lane_stop_10s.csv" "$tmp/d/compare.csv"
cp "$tmp/d/compare.csv" "$tmp/traj.orig"
scene_text() { # TRAJECTORY
    echo "name: inputs are not outputs"
    echo "trajectory: $(yaml_quote "$1")"
    echo "iterations: 2"
    echo "imu: {gyro: {arw_mdps_rthz: 5}}"
}
scene_text "$tmp/d/compare.csv" >"$tmp/scene.yaml"
"$exe" compare "$tmp/scene.yaml" -o "$tmp/d" >/dev/null 2>"$tmp/err" </dev/null
rc=$?
check "compare -o DIR, trajectory DIR/compare.csv: exit 2 (got $rc)" [ $rc -eq 2 ]
check "compare -o DIR, trajectory DIR/compare.csv: message" \
    grep -q "d/compare.csv: the output is the input file" "$tmp/err"
check "compare -o DIR, trajectory DIR/compare.csv: kept" cmp -s "$tmp/d/compare.csv" "$tmp/traj.orig"
scene_text "$tmp/traj.orig" >"$tmp/d/run.json"
cp "$tmp/d/run.json" "$tmp/scene.orig"
"$exe" compare "$tmp/d/run.json" -o "$tmp/d" >/dev/null 2>"$tmp/err" </dev/null
rc=$?
check "compare -o DIR, scene DIR/run.json: exit 2 (got $rc)" [ $rc -eq 2 ]
check "compare -o DIR, scene DIR/run.json: kept" cmp -s "$tmp/d/run.json" "$tmp/scene.orig"
scene_text "$tmp/traj.orig" >"$tmp/ok.yaml"
"$exe" compare "$tmp/ok.yaml" -o "$tmp/ok" >/dev/null 2>"$tmp/err" </dev/null
rc=$?
check "compare -o a fresh DIR: exit 0 (got $rc: $(head -c 200 "$tmp/err" | tr '\n' ' '))" [ $rc -eq 0 ]
check "compare -o a fresh DIR: compare.csv written" [ -s "$tmp/ok/compare.csv" ]
t_done
