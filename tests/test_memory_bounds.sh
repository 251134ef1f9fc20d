#!/bin/sh
# test_memory_bounds.sh - end-to-end: sizes refused before they are
# allocated or read (doc/robustness.md, "Memory limits"). Each case failed
# before its fix (the behaviour then in brackets).
#
#   sh tests/test_memory_bounds.sh STRAPSIM_EXE SOURCE_ROOT
#
# Cases:
#   - imu --raw of a scene with noise.pre_period_s = 1e6 s (200 million
#     samples at 200 Hz) under a 4 GB address-space limit: exit 2 and a
#     message naming pre_period_s, nothing written [exit 1 "out of memory
#     for 200002001 samples" after trying; without the limit it allocated
#     17 GB]; skipped where the limit cannot be set (a sanitizer build
#     reserves more address space than that);
#   - run -n 1000000000 with 10 report times refused by the statistics'
#     memory check (percentiles: 1e9 x 10 x 4 x 8 bytes = 320 GB, beyond any
#     machine this runs on): exit 2 and the message [under ASan exit 1: the
#     exact linear moments, 2 x 5 doubles per sample, leaked];
#   - a covariance file of 2 MiB (a valid matrix after 2 MiB of blank lines):
#     refused by its size before it is read, exit 2, "has N bytes (expected
#     at most 1048576 bytes)" [read whole and accepted]; the same matrix
#     without the padding is accepted (exit 0).
# Prints "ok NAME" / "FAIL NAME: why" per case, then "N passed, M failed".
set -u
. "$(dirname "$0")/lib.sh"
t_setup membounds "$@"
traj=$(yaml_quote "$root/trajectories/aggressive_in_lane_stop_10s.csv")

# ---- imu --raw: the pre-period's samples --------------------------------------
{
    echo "name: a long pre-period"
    echo "trajectory: $traj"
    echo "iterations: 2"
    echo "imu: {gyro: {arw_mdps_rthz: 5}}"
    echo "noise: {record_s: 1000020, pre_period_s: 1000000}"
} >"$tmp/long.yaml"
if sh -c 'ulimit -v 4000000 && "$1" --version' - "$exe" >/dev/null 2>&1; then
    (ulimit -v 4000000 && exec "$exe" imu "$tmp/long.yaml" --iteration 0 --raw \
        -o "$tmp/raw.csv") >/dev/null 2>"$tmp/raw.err" </dev/null
    rc=$?
    check "imu --raw, pre_period_s 1e6: exit 2 (got $rc)" [ $rc -eq 2 ]
    check "imu --raw, pre_period_s 1e6: the message names pre_period_s" \
        grep -q 'long.yaml: --raw with noise.pre_period_s = 1e+06 s: 200002001 samples' \
        "$tmp/raw.err"
    check "imu --raw, pre_period_s 1e6: nothing written" \
        sh -c '[ ! -e "$1/raw.csv" ] && [ -z "$(ls -A "$1" | grep strapsim-)" ]' - "$tmp"
else
    echo "skipped: imu --raw under ulimit -v (the limit cannot be set for $exe)"
fi

# ---- run -n 1e9: refused, nothing leaked --------------------------------------
{
    echo "name: many iterations"
    echo "trajectory: $traj"
    echo "imu: {gyro: {arw_mdps_rthz: 5}}"
} >"$tmp/many.yaml"
"$exe" run "$tmp/many.yaml" -n 1000000000 --report-times 1,2,3,4,5,6,7,8,9,10 -o "$tmp/many" -q >/dev/null 2>"$tmp/many.err" </dev/null
rc=$?
check "run -n 1e9: exit 2 (got $rc: $(tail -n 3 "$tmp/many.err" | head -c 300 | tr '\n' ' '))" \
    [ $rc -eq 2 ]
check "run -n 1e9: refused for its memory" grep -q 'GB' "$tmp/many.err"

# ---- a covariance file larger than 1 MiB ---------------------------------------
awk 'BEGIN { for (i = 0; i < 9; i++) { s = ""; for (j = 0; j < 9; j++) s = s (j ? "," : "") (i == j ? "1e-4" : "0"); print s } }' \
    >"$tmp/cov.csv"
{
    awk 'BEGIN { for (i = 0; i < 2097152; i++) print "" }'
    cat "$tmp/cov.csv"
} >"$tmp/big_cov.csv"
for c in cov big_cov; do
    {
        echo "name: covariance $c"
        echo "trajectory: $traj"
        echo "iterations: 2"
        echo "imu: {gyro: {arw_mdps_rthz: 5}}"
        echo "initial: {covariance_file: $c.csv}"
    } >"$tmp/$c.yaml"
done
"$exe" run "$tmp/cov.yaml" -n 2 -o "$tmp/cov_out" -q >/dev/null 2>"$tmp/cov.err" </dev/null
rc=$?
check "covariance file of 9 lines: accepted (exit $rc: $(head -c 200 "$tmp/cov.err" | tr '\n' ' '))" \
    [ $rc -eq 0 ]
"$exe" run "$tmp/big_cov.yaml" -n 2 -o "$tmp/big_out" -q >/dev/null 2>"$tmp/big.err" </dev/null
rc=$?
check "covariance file of 2 MiB: exit 2 (got $rc)" [ $rc -eq 2 ]
check "covariance file of 2 MiB: refused by its size" \
    grep -q 'big_cov.csv: the covariance file has [0-9]* bytes (expected at most 1048576 bytes)' \
    "$tmp/big.err"
t_done
