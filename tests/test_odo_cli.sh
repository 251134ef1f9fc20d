#!/bin/sh
# tests/test_odo_cli.sh STRAPSIM SOURCE_ROOT - `strapsim run`, `predict` and `budget` on a
# dead-reckoning scene (doc/odometry.md), end to end.
#
# Known answers: the run's files are those of a free-inertial run (the checkpoint listed in
# run.json; resume and precision: tests/test_aided_resume.sh) and run.json names the mode; the progress lines
# and the report times' rows are a free-inertial run's; the same bytes for 1 and 2 threads (blocks
# merged in block order); samples and export the mode's paths (below); predict's "wheel radius" row for radius_error_pct 1 on the in-lane stop
# without slip (slip_stiffness 0: the slip shortens the wheels' distance, and the radius error
# scales the measured one) is 1 % of the distance travelled, 180.556 m (trajectories/README.md): 1.8056 m printed to
# 1e-4, checked to 2e-4 m (the dead-reckoning distance is the trapezoid sum, within 1e-3 m of
# the generator's, tests/test_generate_cli.sh).
. "$(dirname "$0")/lib.sh"
t_setup odo_cli "$@"
cd "$tmp" || exit 1
# a 40 s record with a 20 s pre-period instead of 540 / 180 s: the 1/f records are the cost
scene_copy "$root/scenarios/aggressive_in_lane_stop_dr.yaml" dr.yaml \
    -e 's/^iterations: .*/iterations: 120/' -e 's/record_s: 540/record_s: 40/' \
    -e 's/pre_period_s: 180/pre_period_s: 20/'

"$S" run dr.yaml -o a -t 1 -q >a.out 2>a.err
rc=$?
check "run exit 0" [ $rc -eq 0 ]
has_outputs() { [ -s a/error_vs_time.csv ] && [ -s a/summary.csv ]; }
ckpt() { [ -s a/strapsim.ckpt ] && grep -q '"strapsim.ckpt"' a/run.json; }
check "run: error_vs_time.csv and summary.csv" has_outputs
check "run: a checkpoint, listed in run.json" ckpt
check "run: no non-finite value" no_nonfinite a
"$S" run dr.yaml -o b -t 2 -q >b.out 2>&1
check "run: the same bytes for 1 and 2 threads" cmp -s a/error_vs_time.csv b/error_vs_time.csv
check "run.json records the navigation mode" grep -q '"navigation": "dead_reckoning",' a/run.json

# the progress lines of a free-inertial run (tests/test_progress.sh): whole blocks of 50, then
# the total, the time left before the end only
"$S" run dr.yaml -o p -t 2 --progress-s 0.001 >/dev/null 2>p.err
if awk '
    /^  [0-9]+\/120 iterations \( *[0-9]+ %\), [0-9.]+ s/ {
        split($1, a, "/"); n = a[1]
        if ((n % 50 != 0 && n != 120) || n < last) bad = 1
        if (n < 120 && $0 !~ /about [0-9]+ s left$/) bad = 1
        if (n == 120 && $0 ~ /left/) bad = 1
        last = n; lines++; next }
    { bad = 1 }
    END { exit !(lines >= 2 && last == 120 && !bad) }' p.err; then
    ok "run: progress lines as a free-inertial run's"
else
    not_ok "run: progress lines as a free-inertial run's" "$(cat p.err)"
fi

# --report-times and the percentiles: summary.csv's rows at 2 s and 5 s beside the final time,
# the percentile columns filled (|down| 0: the height is held at the truth's), the same bytes
# for 1 and 2 threads (the rows are indexed by iteration; tests/test_odo.c checks their values)
"$S" run dr.yaml -o t1 -t 1 -q --report-times 2,5 >t1.out 2>t1.err
"$S" run dr.yaml -o t2 -t 2 -q --report-times 2,5 >t2.out 2>&1
check "report times: exit 0" [ -s t1/summary.csv ]
check "report times: summary.csv the same bytes for 1 and 2 threads" cmp -s t1/summary.csv t2/summary.csv
rows() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
        $1 == "along" && $col["p50_m"] > 0 && $col["p99.73_m"] >= $col["p50_m"] { n[$2]++ }
        $1 == "down" && $col["p95_m"] == 0 && $col["p95_m"] != "" { d[$2]++ }
        $1 == "radial" && $col["p50_m"] > 0 { r[$2]++ }
        END { exit !(n[2] && n[5] && n[10] && d[2] && d[10] && r[5]) }' t1/summary.csv
}
check "report times: rows at 2, 5 and 10 s with percentiles" rows
check "report times: the table's percentiles at 2 s" grep -q 'percentiles of |error| at t = 2.000 s' t1.out
"$S" run dr.yaml -o np -t 1 -q --no-percentiles >/dev/null 2>&1
nopct() { awk -F, '$1 == "along" && $20 != "" { bad = 1 } END { exit bad }' np/summary.csv; }
check "--no-percentiles: the percentile columns empty" nopct

# the ekf: its consistency file written with the report and listed in run.json
"$S" run "$root/scenarios/aggressive_in_lane_stop_ekf.yaml" -n 4 -o e -t 1 -q >e.out 2>e.err
ekf_files() {
    grep -q '"navigation": "ekf",' e/run.json && [ -s e/ekf_consistency.csv ] &&
        python3 -c 'import json, os, sys
d = json.load(open("e/run.json"))
sys.exit(sorted(d["files"]) != sorted(f for f in os.listdir("e") if f != "run.json"))'
}
check "ekf: run.json records the mode and lists ekf_consistency.csv" ekf_files

# The closed-form column (doc/odometry.md "The closed-form column"), a scene of the three terms
# that have one: wheel radius 0.5 %, speed noise 0.2 m/s per interval, yaw-gyro white noise
# 50 mdps/rtHz with the 180 s pre-period. Known answers: along = sqrt((0.005 d)^2 +
# 0.2^2 dt T) with d = 180.556 m (trajectories/README.md), dt = 5 ms, T = 10 s, within 2e-4
# relative (d to 1e-3 m and the trapezoid sum within 1e-3 m of it, tests/test_generate_cli.sh);
# cross = the exact linear prediction's (an independent computation: the tangent model of the
# discrete recursion) within 1e-3 relative (the closed form's continuous integral against the
# trapezoid yaw rate: dt/T = 5e-4); the Monte Carlo within 3 standard errors of 1 sigma,
# 3/sqrt(2 (N - 1)) = 0.106 for 400 iterations (seed fixed); speed_from: mean halves both along
# variances (two independent axles): the prediction's within 1e-6; down 0 (not navigated).
{
    echo "name: dr closed form"
    echo "trajectory: $root/trajectories/aggressive_in_lane_stop_10s.csv"
    echo "iterations: 400"
    echo "seed: 3"
    echo "gravity: on"
    echo "imu: {gyro: {arw_mdps_rthz: [0, 0, 50]}}"
    echo "noise: {record_s: 540, pre_period_s: 180}"
    echo "outputs: [error_vs_time, summary]"
    echo "navigation: {mode: dead_reckoning}"
    echo "odometry: {radius_error_pct: 0.5, speed_noise_mps: 0.2, slip_stiffness: 0}"
} >cf.yaml
"$S" run cf.yaml -o cf -t 2 -q >cf.out 2>cf.err
"$S" run cf.yaml -o cfm -t 2 -q -n 50 --set odometry.speed_from=mean >cfm.out 2>cfm.err
# summary.csv columns: 5 sigma_m, 11 cf_sigma_m, 13 lin_sigma_m; the final time's rows first
col() { awk -F, -v a="$2" -v c="$3" '$1 == a && $2 == 10 { print $c; exit }' "$1/summary.csv"; }
want=$(awk 'BEGIN { printf "%.9g", sqrt((0.005 * 180.556)^2 + 0.04 * 0.005 * 10) }')
check "closed form: along = sqrt((sigma_s d)^2 + sigma_n^2 dt T)" \
    rel_close "$(col cf along 11)" "$want" 2e-4
check "closed form: cross = the exact linear yaw-gyro white noise" \
    rel_close "$(col cf cross 11)" "$(col cf cross 13)" 1e-3
check "closed form: along, Monte Carlo within 3 standard errors" \
    rel_close "$(col cf along 5)" "$(col cf along 11)" 0.106
check "closed form: cross, Monte Carlo within 3 standard errors" \
    rel_close "$(col cf cross 5)" "$(col cf cross 11)" 0.106
check "closed form: speed_from mean, along = the exact linear" \
    rel_close "$(col cfm along 11)" "$(col cfm along 13)" 1e-6
check "closed form: down 0 (not navigated)" [ "$(col cf down 11)" = 0 ]
check "closed form: the table says what it is" grep -q "^closed form: 1 sigma of dead reckoning" cf.out
# the ekf has none: "-" in the table, empty in the CSVs (no nan written)
ekf_cf() {
    awk '$1 == "along" && $(NF - 3) == "-" { f = 1 } END { exit !f }' e.out &&
        awk -F, 'NR == 2 && $17 == "" { f = 1 } END { exit !f }' e/error_vs_time.csv &&
        [ "$(col e along 11)" = "" ]
}
check "closed form: none for the ekf" ekf_cf

# outputs samples and export: the sample paths are the mode's (mc_iterations_errors).
# Known answer: with 2 iterations the run's mean error at the end (summary.csv, the
# accumulator) is the mean of the two sample paths' est - true (samples.csv, the iterations
# recomputed alone), within 2e-7 m (positions of up to 200 m printed to 10 digits: 5e-8 each);
# a free-inertial path would miss it by metres. The same bytes for 1 and 2 threads, and
# run.json lists exactly the files written.
"$S" run dr.yaml -n 2 -o s1 -t 1 -q --set 'outputs=[summary, samples, export]' >s1.out 2>&1
"$S" run dr.yaml -n 2 -o s2 -t 2 -q --set 'outputs=[summary, samples, export]' >s2.out 2>&1
path_mean() { # DIR COL_OFFSET (0: north, 1: east): mean over est0, est1 of est - true, last row
    awk -F, -v o="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "est0_n_m") c = i
        if ($i == "est1_n_m") d = i }; next } { l = $0 }
        END { split(l, a, ","); printf "%.10g", (a[c + o] + a[d + o]) / 2 - a[2 + o] }' "$1/samples.csv"
}
for ax in north:0 east:1; do
    mean=$(awk -F, -v a="${ax%:*}" '$1 == a && $2 == 10 { print $4; exit }' s1/summary.csv)
    d=$(awk -v x="$(path_mean s1 "${ax#*:}")" -v y="$mean" 'BEGIN { print x - y }')
    check "samples: the paths' mean ${ax%:*} error = the run's" abs_below "$d" 2e-7
done
same_out() {
    for f in samples.csv summary.csv tracks.geojson track_1sigma_left.csv; do
        cmp -s "s1/$f" "s2/$f" || return 1
    done
}
check "samples and export: the same bytes for 1 and 2 threads" same_out
files_listed() {
    python3 -c 'import json, os, sys
d = json.load(open("s1/run.json"))
sys.exit(sorted(d["files"]) != sorted(f for f in os.listdir("s1") if f != "run.json"))'
}
check "samples and export: run.json lists the files written" files_listed

scene_copy "$root/scenarios/aggressive_in_lane_stop_dr.yaml" r1.yaml \
    -e 's/^  radius_error_pct: .*/  radius_error_pct: 1.0\n  slip_stiffness: 0/'
"$S" predict r1.yaml >p.out 2>&1
v=$(awk '$1 == "wheel" && $2 == "radius" { print $6 }' p.out)
if rel_close "$v" 1.8056 1.2e-4; then
    ok "predict: wheel radius along 1 sigma = 1 % of 180.556 m"
else
    not_ok "predict: wheel radius along 1 sigma = 1 % of 180.556 m" "got '$v': $(cat p.out)"
fi
# the closed-form column of a DR prediction is dead reckoning's (doc/odometry.md "The
# closed-form column"): the yaw gyro's white noise across against its exact row within 5 %
# (the closed form takes the path straight and the slip off; measured 0.0227 against 0.0223),
# no closed form ('-') for an x gyro (DR does not read it; it was the free-inertial 0.0606)
"$S" predict "$root/scenarios/aggressive_in_lane_stop_dr.yaml" >pc.out 2>pc.err
zarw=$(awk '$1 == "gyro" && $2 == "z" && $3 == "ARW" { print $8, $11 }' pc.out)
check "predict: DR closed form of the yaw gyro's ARW within 5 % of its exact row ($zarw)" \
    sh -c "echo '$zarw' | awk '{ exit !(\$2 > 0 && \$2 / \$1 > 0.95 && \$2 / \$1 < 1.05) }'"
check "predict: no DR closed form for the x gyro" \
    sh -c "awk '\$1 == \"gyro\" && \$2 == \"x\" && \$3 == \"ARW\" { print \$11 }' pc.out | grep -qx -- -"
t_done
