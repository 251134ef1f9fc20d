#!/bin/sh
# test_stats_cli.sh - end-to-end: the statistics options of `strapsim run`
# (doc/statistics.md): --precision, --report-times, --no-cv,
# --no-percentiles, and their bad values.
#
#   sh tests/test_stats_cli.sh STRAPSIM_EXE SOURCE_ROOT
#
# The scene: white noise x300 on the 10 Hz in-lane stop
# (trajectories/stress/in_lane_stop_10hz.csv, 101 samples, cheap iterations;
# the residual of the control variate is a sizeable part of sigma there, so
# a 1 % goal takes some hundred iterations, not the 20 000 maximum).
# Expected: the stop is a multiple of 50 below the maximum, the same for 1
# and 2 threads (decided in merge order), and the summary identical; the
# CV half-width at the stop is within the goal; --report-times adds 6 rows
# per time (5 axes and radial) at the nearest sample; --no-cv leaves the CV
# columns empty, --no-percentiles the percentile columns, and neither moves
# a pre-existing column (columns 1-14 identical); bad values exit 2 and
# write nothing. Prints "ok NAME" / "FAIL NAME: why" per case.
set -u
. "$(dirname "$0")/lib.sh"
t_setup stats "$@"
scene="$tmp/x300.yaml"
cat >"$scene" <<EOS
name: white x300 at 10 Hz
trajectory: $root/trajectories/stress/in_lane_stop_10hz.csv
iterations: 400
seed: 3
gravity: on
imu:
  gyro:
    arw_mdps_rthz: 1500
  accel:
    vrw_ug_rthz: 60000
noise:
  record_s: 20
  pre_period_s: 0
outputs: [summary]
EOS
run() { "$exe" run "$@" --quiet >"$tmp/last.out" 2>"$tmp/last.err" </dev/null; }
col() { # FILE AXIS T COLUMN-NAME: the value in the row of AXIS at time T
    awk -F, -v ax="$2" -v t="$3" -v name="$4" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i }
        NR > 1 && $1 == ax && $2 == t { print $c; exit }' "$1"
}

run "$scene" -o "$tmp/p1" --precision 1% --iterations 20000 --threads 1
check "--precision 1%: exit 0" [ $? -eq 0 ]
run "$scene" -o "$tmp/p2" --precision 1 --iterations 20000 --threads 2
check "--precision 1 (no %): exit 0" [ $? -eq 0 ]
n1=$(col "$tmp/p1/summary.csv" cross 10 iterations)
check "precision stop below the maximum, whole blocks ($n1)" \
    sh -c "[ ${n1:-0} -ge 200 ] && [ ${n1:-0} -lt 20000 ] && [ $((${n1:-1} % 50)) -eq 0 ]"
check "precision stop: 1 and 2 threads the same summary" cmp -s "$tmp/p1/summary.csv" "$tmp/p2/summary.csv"
check "precision stop: the table says so" grep -q '^precision: .* within 1 % after' "$tmp/last.out"
for ax in along cross down; do
    s=$(col "$tmp/p1/summary.csv" $ax 10 cv_sigma_m)
    hi=$(col "$tmp/p1/summary.csv" $ax 10 cv_sigma_ci95_hi_m)
    check "precision: $ax CV half-width within 1 % ($s, $hi)" \
        awk -v s="$s" -v h="$hi" 'BEGIN { exit !(s > 0 && h - s <= 0.01 * s) }'
done

run "$scene" -o "$tmp/rt" --iterations 200 --report-times 2.5,5
check "--report-times: exit 0" [ $? -eq 0 ]
check "--report-times: 1 + 6 x 3 lines" [ "$(wc -l <"$tmp/rt/summary.csv")" -eq 19 ]
check "--report-times: rows at 2.5 and 5 s" sh -c "grep -q '^cross,2.5,200,' '$tmp/rt/summary.csv' && grep -q '^radial,5,200,' '$tmp/rt/summary.csv'"
p50=$(col "$tmp/rt/summary.csv" radial 2.5 p50_m)
check "--report-times: radial p50 at 2.5 s ($p50)" awk -v v="$p50" 'BEGIN { exit !(v > 0) }'

run "$scene" -o "$tmp/all" --iterations 200
run "$scene" -o "$tmp/nocv" --iterations 200 --no-cv --no-percentiles
check "--no-cv --no-percentiles: exit 0" [ $? -eq 0 ]
cut -d, -f1-14 "$tmp/nocv/summary.csv" >"$tmp/n14"
cut -d, -f1-14 "$tmp/all/summary.csv" >"$tmp/a14"
check "--no-cv --no-percentiles: columns 1-14 unchanged" cmp -s "$tmp/n14" "$tmp/a14"
check "--no-cv: CV columns empty" [ -z "$(col "$tmp/nocv/summary.csv" cross 10 cv_sigma_m)" ]
check "--no-percentiles: percentile columns empty" [ -z "$(col "$tmp/nocv/summary.csv" cross 10 p50_m)" ]
check "default: CV and percentiles there" sh -c "[ -n '$(col "$tmp/all/summary.csv" cross 10 cv_sigma_m)' ] && [ -n '$(col "$tmp/all/summary.csv" cross 10 p95_m)' ]"

bad() { # NAME WANT ARGS...: exit 2, stderr has WANT, no output directory
    name=$1 want=$2
    shift 2
    rm -rf "$tmp/bad"
    "$exe" run "$scene" -o "$tmp/bad" --quiet "$@" >"$tmp/bad.out" 2>"$tmp/bad.err" </dev/null
    rc=$?
    if [ $rc -ne 2 ]; then
        not_ok "$name" "exit $rc, want 2"
    elif ! grep -F -q -e "$want" "$tmp/bad.err"; then
        not_ok "$name" "stderr: $(head -c 300 "$tmp/bad.err")"
    elif [ -e "$tmp/bad" ]; then
        not_ok "$name" "wrote $tmp/bad"
    else
        ok "$name"
    fi
}
# --precision is tested after each block of 50 from 200 iterations on, before the last:
# -n 100 never tests it, and says so up front (stderr) and in the table (stdout)
run "$scene" -o "$tmp/pn" --precision 5 --iterations 100
check "--precision 5 -n 100: exit 0" [ $? -eq 0 ]
check "--precision 5 -n 100: a note up front" \
    grep -qF "note: --precision 5 %: the goal is tested after each block of 50 iterations from 200 on, before the last; 100 iterations never test it" "$tmp/last.err"
check "--precision 5 -n 100: the table says never checked" \
    grep -qF "precision: the 5 % goal was never checked" "$tmp/last.out"
# a goal tested and missed (no control variate: the chi-square half-width at 300 is ~8 %)
run "$scene" -o "$tmp/pm" --precision 0.01 --iterations 300 --no-cv
check "--precision 0.01 -n 300 --no-cv: exit 0" [ $? -eq 0 ]
check "--precision 0.01 -n 300 --no-cv: not reached, said" \
    grep -qF "precision: the 0.01 % goal was not reached in 300 iterations" "$tmp/last.out"

bad "-n 1 (no sample standard deviation)" "--iterations expects an integer from 2 to 1000000000" -n 1
bad "--precision 0" "--precision expects a percentage from 0.01% to 50%" --precision 0
bad "--precision 60%" "--precision expects a percentage from 0.01% to 50%" --precision 60%
bad "--precision abc" "--precision expects a percentage from 0.01% to 50%" --precision abc
bad "--precision %" "--precision expects a percentage from 0.01% to 50%" --precision %
bad "--report-times 11" "--report-times: '11' is not a time of the trajectory (expected 0 to 10 s)" --report-times 11
bad "--report-times 5," "--report-times: a time after the last comma" --report-times 5,
bad "--report-times x" "--report-times: 'x' is not a time of the trajectory" --report-times x
bad "--report-times 16 times" "--report-times expects at most 15" --report-times 1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1
t_done
