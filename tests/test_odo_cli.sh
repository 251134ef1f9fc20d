#!/bin/sh
# tests/test_odo_cli.sh STRAPSIM SOURCE_ROOT - `strapsim run`, `predict` and `budget` on a
# dead-reckoning scene (doc/odometry.md), end to end.
#
# Known answers: the run's files are those of a free-inertial run without the checkpoint
# (run.json lists no strapsim.ckpt, none exists); the same bytes for 1 and 2 threads (blocks
# merged in block order); what the aided driver does not support is refused with exit 2 and
# nothing written; predict's "wheel radius" row for radius_error_pct 1 on the in-lane stop
# without slip (slip_stiffness 0: the slip shortens the wheels' distance, and the radius error
# scales the measured one) is 1 % of the distance travelled, 180.556 m (trajectories/README.md): 1.8056 m printed to
# 1e-4, checked to 2e-4 m (the dead-reckoning distance is the trapezoid sum, within 1e-3 m of
# the generator's, tests/test_generate_cli.sh).
. "$(dirname "$0")/lib.sh"
t_args 2 "STRAPSIM SOURCE_ROOT" "$@"
S=$(t_abs "$1")
root=$(cd "$2" && pwd) || exit 1
t_tmpdir odo_cli
cd "$tmp" || exit 1
scene_copy "$root/scenarios/aggressive_in_lane_stop_dr.yaml" dr.yaml \
    -e 's/^iterations: .*/iterations: 120/'

"$S" run dr.yaml -o a -t 1 -q >a.out 2>a.err
rc=$?
check "run exit 0" [ $rc -eq 0 ]
has_outputs() { [ -s a/error_vs_time.csv ] && [ -s a/summary.csv ]; }
no_ckpt() { [ ! -e a/strapsim.ckpt ] && [ -s a/run.json ] && ! grep -q ckpt a/run.json; }
check "run: error_vs_time.csv and summary.csv" has_outputs
check "run: no checkpoint, and run.json names none" no_ckpt
check "run: no non-finite value" no_nonfinite a
"$S" run dr.yaml -o b -t 2 -q >b.out 2>&1
check "run: the same bytes for 1 and 2 threads" cmp -s a/error_vs_time.csv b/error_vs_time.csv

for opt in "--precision 5" "--report-times 5" "--resume a"; do
    # shellcheck disable=SC2086
    if [ "$opt" = "--resume a" ]; then "$S" run --resume a >r.out 2>r.err; else "$S" run dr.yaml -o c $opt >r.out 2>r.err; fi
    rc=$?
    if [ $rc -eq 2 ] && [ ! -e c ] && grep -q "strapsim: error:" r.err; then
        ok "run $opt refused, nothing written"
    else
        not_ok "run $opt refused, nothing written" "exit $rc: $(cat r.err)"
    fi
done

scene_copy "$root/scenarios/aggressive_in_lane_stop_dr.yaml" r1.yaml \
    -e 's/^  radius_error_pct: .*/  radius_error_pct: 1.0\n  slip_stiffness: 0/'
"$S" predict r1.yaml >p.out 2>&1
v=$(awk '$1 == "wheel" && $2 == "radius" { print $6 }' p.out)
if rel_close "$v" 1.8056 1.2e-4; then
    ok "predict: wheel radius along 1 sigma = 1 % of 180.556 m"
else
    not_ok "predict: wheel radius along 1 sigma = 1 % of 180.556 m" "got '$v': $(cat p.out)"
fi
t_done
