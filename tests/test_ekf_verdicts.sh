#!/bin/sh
# test_ekf_verdicts.sh - end-to-end: the EKF's consistency verdict and its
# tuning keys' refusals (doc/ekf.md). Each case failed before (the
# behaviour then in brackets).
#
#   sh tests/test_ekf_verdicts.sh STRAPSIM_EXE SOURCE_ROOT
#
# Cases, on scenarios/aggressive_in_lane_stop_ekf.yaml (10 s at 200 Hz), 20
# iterations:
#   - run and modes with the default tuning: "consistent: inside the 95 %
#     band 1.222 .. 2.967 for 20 iterations" (the χ²(40) table's 2.5 % and
#     97.5 % points over 20; test_nees_verdict.c) [run: the band and no
#     verdict; modes: "(consistent: about 2)" after any value];
#   - ekf.speed_sigma_mps = nhc_sigma_mps = 1e-4 m/s and a scale factor of
#     1e-5 frozen (1e-5/√s), a filter far too sure of its updates and of its
#     wheel (the tick rounding is a state: small σ alone leave the end
#     inside): "INCONSISTENT: above the 95 % band" [the same words as
#     a consistent one], in run and modes also at the worst point of the
#     stop (its highest and lowest NEES), beside the end [the end only];
#   - ekf.p0_pos_m = 1e-300: exit 2 naming ekf.p0_pos_m and its --set, and
#     in a scene file the key's line ["ekf tuning: p0_full is not positive
#     definite", an internal name, no key, no line];
#   - ekf.propagate_hz = 400, above the IMU rate: exit 2 naming it, nothing
#     written [no such key]; 50 runs;
#   - ekf.update_rate_hz = 1e-300 and 0.1 (one update every 10 s: none in
#     the 10 s trajectory): exit 2 naming update_rate_hz [ran with no update,
#     exit 0]; 0.16 (the first update at 6.25 + 3.125 s) runs.
# Prints "ok NAME" / "FAIL NAME: why" per case, then "N passed, M failed".
set -u
. "$(dirname "$0")/lib.sh"
t_setup ekfverdict "$@"
scene=$root/scenarios/aggressive_in_lane_stop_ekf.yaml
band='the 95 % band 1.222 .. 2.967 for 20 iterations (d = 2)'

# run_ekf NAME SET...: run -n 20 with the --set overrides; exit status in $rc
run_ekf() {
    name=$1
    shift
    "$exe" run "$scene" -n 20 -q -o "$tmp/$name" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err" </dev/null
    rc=$?
}
run_ekf default
check "run, default tuning: exit 0 (got $rc)" [ $rc -eq 0 ]
check "run, default tuning: consistent, with the band" grep -q "consistent: inside $band" \
    "$tmp/default.out"
sure="--set ekf.speed_sigma_mps=0.0001 --set ekf.nhc_sigma_mps=0.0001 --set ekf.scale_sigma_pct=0.001 \
--set ekf.scale_rw_pct_rts=0.001"
# shellcheck disable=SC2086 # the --set words are split on purpose
run_ekf sure $sure
check "run, overconfident tuning: INCONSISTENT above the band" \
    grep -q "INCONSISTENT: above $band: the filter's covariance is too small" "$tmp/sure.out"
# shellcheck disable=SC2086
"$exe" modes "$scene" -n 20 -o "$tmp/modes" $sure >"$tmp/modes.out" 2>"$tmp/modes.err" </dev/null
rc=$?
check "modes, overconfident tuning: exit 0 (got $rc)" [ $rc -eq 0 ]
check "modes, overconfident tuning: INCONSISTENT above the band" \
    grep -q "^ekf: horizontal-position NEES at the end [0-9.]*, INCONSISTENT: above $band" \
    "$tmp/modes.out"
# the worst point of the stop beside the end (here the highest), a time inside the 10 s window, with its verdict
worst="^ekf: horizontal-position NEES at its highest, t = [0-9]*\.[0-9]\{3\} s: [0-9.]*, \
INCONSISTENT: above $band: the filter's covariance is too small"
check "modes, overconfident tuning: the highest point, INCONSISTENT above" \
    grep -q "$worst" "$tmp/modes.out"
check "run, overconfident tuning: the highest point, INCONSISTENT above" grep -q "$worst" \
    "$tmp/sure.out"
check "run, default tuning: the highest and lowest points printed with a verdict" \
    sh -c 'grep -q "^ekf: horizontal-position NEES at its highest, t = [0-9.]* s: [0-9.]*, [A-Za-z]*: " "$1" &&
        grep -q "^ekf: horizontal-position NEES at its lowest, t = [0-9.]* s: [0-9.]*, [A-Za-z]*: " "$1"' - \
    "$tmp/default.out"
check "modes: no 'consistent: about 2'" sh -c '! grep -q "about 2" "$1"' - "$tmp/modes.out"
run_ekf p0 --set ekf.p0_pos_m=1e-300
check "ekf.p0_pos_m=1e-300: exit 2 (got $rc)" [ $rc -eq 2 ]
check "ekf.p0_pos_m=1e-300: the key and its --set named" \
    grep -q -- '--set ekf.p0_pos_m: ekf.p0_pos_m = 1e-300: its variance underflows to 0' "$tmp/p0.err"
check "ekf.p0_pos_m=1e-300: nothing written" [ ! -e "$tmp/p0" ]
# the same value in a scene file is named at its line (the scene reader checks it)
sed -e "s#^trajectory: \([^/]\)#trajectory: $root/scenarios/\1#" "$scene" >"$tmp/tiny.yaml"
printf 'ekf:\n  p0_vel_mps: 1e-200\n' >>"$tmp/tiny.yaml"
tiny_line=$(grep -n 'p0_vel_mps: 1e-200' "$tmp/tiny.yaml" | cut -d: -f1)
"$exe" run "$tmp/tiny.yaml" -n 20 -q -o "$tmp/tiny" >"$tmp/tiny.out" 2>"$tmp/tiny.err" </dev/null
rc=$?
check "ekf.p0_vel_mps: 1e-200 in the file: exit 2 (got $rc)" [ $rc -eq 2 ]
check "ekf.p0_vel_mps: 1e-200 in the file: named at its line $tiny_line" \
    grep -q "tiny.yaml:$tiny_line: ekf.p0_vel_mps = 1e-200: its variance underflows to 0" "$tmp/tiny.err"
run_ekf never --set ekf.update_rate_hz=1e-300
check "ekf.update_rate_hz=1e-300: exit 2 (got $rc)" [ $rc -eq 2 ]
check "ekf.update_rate_hz=1e-300: the key named" \
    grep -q 'ekf.update_rate_hz = 1e-300: one update every 1e+300 s' "$tmp/never.err"
run_ekf slow --set ekf.update_rate_hz=0.1
check "ekf.update_rate_hz=0.1: exit 2 (got $rc)" [ $rc -eq 2 ]
check "ekf.update_rate_hz=0.1: no update in the 10 s" \
    grep -q "ekf.update_rate_hz = 0.1: one update every 10 s, the filter would not update once" \
    "$tmp/slow.err"
run_ekf enough --set ekf.update_rate_hz=0.16
check "ekf.update_rate_hz=0.16: runs (exit $rc)" [ $rc -eq 0 ]
run_ekf fastp --set ekf.propagate_hz=400
check "ekf.propagate_hz=400: exit 2 (got $rc)" [ $rc -eq 2 ]
check "ekf.propagate_hz=400: above the IMU rate named" \
    grep -q "ekf.propagate_hz = 400 is above the trajectory's rate 200 Hz" "$tmp/fastp.err"
check "ekf.propagate_hz=400: nothing written" [ ! -e "$tmp/fastp" ]
run_ekf subp --set ekf.propagate_hz=50
check "ekf.propagate_hz=50: runs (exit $rc)" [ $rc -eq 0 ]
t_done
