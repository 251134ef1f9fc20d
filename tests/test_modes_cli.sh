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
#
# A scene with a gnss: receiver (navigation mode ekf_gnss: a drive of 10 s,
# then a 4 s stop, doc/gnss.md) adds the row ekf_gnss. Its 1 sigma along and
# cross at the end, absolute and since the outage, are those of strapsim run
# of the same scene, iterations and seed (summary.csv, %.10g; its
# gnss_handover.csv, %.9g): relative 1e-8, as above. The other rows run the
# stop alone: the free-inertial row is strapsim run of the same scene without
# gnss: in mode free_inertial (the loader cuts its trajectory at outage_s),
# its pre-period 0 s as the ekf_gnss scene's: the same streams, 1e-8. With
# gnss.stop: dead_reckoning the row has no exact budget, and says so; a scene
# without gnss: has no such row, and a line (and --json's ekf_gnss_omitted)
# says why. With gnuplot, --plot draws the row's two curves.
set -u
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/lib_gnss.sh"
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
check "no ekf_gnss row without gnss:, and why" \
  grep -q '^ekf_gnss: no row: the scene has no gnss: section' "$tmp/m.out"
check "no ekf_gnss row in the table" sh -c "! grep -q '^  ekf_gnss ' '$tmp/m.out'"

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

# the fused filter's row: a GNSS-aided drive of 10 s, then a 4 s stop at 100 Hz (lib_gnss.sh;
# its origin only names where the drive is: the samples are those of the drive without it)
cd "$tmp" || exit 1
short_drive
cat >"$tmp/fi.yaml" <<'EOF2'
trajectory: drive.csv
imu:
  gyro: {arw_mdps_rthz: 5, bis_dph: 5}
  accel: {vrw_ug_rthz: 200, bis_ug: 50}
outage_s: 10
outputs: [error_vs_time, summary]
EOF2
cp "$tmp/fi.yaml" "$tmp/g.yaml"
printf 'navigation: {mode: ekf_gnss}\ngnss: {preset: dgnss, lever_arm_m: [1.0, 0.0, -1.2]}\n' \
  >>"$tmp/g.yaml"
printf 'noise: {pre_period_s: 0}\n' >>"$tmp/fi.yaml"
"$exe" modes "$tmp/g.yaml" -n 8 -s 3 -q -t 2 --ekf-budget-iterations 0 -o "$tmp/mg" \
  >"$tmp/mg.out" 2>"$tmp/mg.err"
check "modes of an ekf_gnss scene exit 0" [ $? -eq 0 ]
check "the ekf_gnss row printed" grep -q '^  ekf_gnss ' "$tmp/mg.out"
check "what the ekf_gnss row is" grep -q '^ekf_gnss: the filter GNSS-aided over the drive (10.000 s' \
  "$tmp/mg.out"
check "the table at the stop's end (4 s after the outage)" \
  grep -q 'position error at t = 4.000 s' "$tmp/mg.out"
check "thirteen columns" awk -F, 'NR == 1 && NF != 13 { exit 1 }' "$tmp/mg/modes.csv"
check "rows = the stop's samples + header" [ "$(wc -l <"$tmp/mg/modes.csv")" -eq 402 ]
check "ekf_gnss's exact budget" grep -q '^ekf_gnss,gnss_pos_GM,' "$tmp/mg/modes_budget.csv"
"$exe" run "$tmp/g.yaml" -n 8 -s 3 -q -t 2 --no-cv --no-percentiles -o "$tmp/rg" >/dev/null 2>&1
check "run of the ekf_gnss scene exit 0" [ $? -eq 0 ]
"$exe" run "$tmp/fi.yaml" -n 8 -s 3 -q -t 2 --no-cv --no-percentiles -o "$tmp/rf" >/dev/null 2>&1
check "run of its free-inertial stop exit 0" [ $? -eq 0 ]
mcol() { head -1 "$tmp/mg/modes.csv" | tr ',' '\n' | grep -n -x "$1" | cut -d: -f1; }
mlast() { tail -1 "$tmp/mg/modes.csv" | cut -d, -f"$(mcol "$1")"; }
srow() { awk -F, -v a="$2" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i } $1 == a { print $c["sigma_m"] }' "$1/summary.csv"; }
hcol() { head -1 "$tmp/rg/gnss_handover.csv" | tr ',' '\n' | grep -n -x "$1" | cut -d: -f1; }
hlast() { tail -1 "$tmp/rg/gnss_handover.csv" | cut -d, -f"$(hcol "$1")"; }
for ax in along cross; do
  a=$(mlast "ekf_gnss_${ax}_sigma_m")
  b=$(srow "$tmp/rg" "$ax")
  check "ekf_gnss $ax = run's ($a, $b)" rel_close "$a" "$b" 1e-8
  a=$(mlast "ekf_gnss_since_outage_${ax}_sigma_m")
  b=$(hlast "since_outage_${ax}_sigma_m")
  check "ekf_gnss since the outage $ax = run's gnss_handover.csv ($a, $b)" rel_close "$a" "$b" 1e-8
  a=$(mlast "free_inertial_${ax}_sigma_m")
  b=$(srow "$tmp/rf" "$ax")
  check "free inertial $ax = run's of the stop alone ($a, $b)" rel_close "$a" "$b" 1e-8
done
"$exe" modes "$tmp/g.yaml" -n 4 -s 3 -q -t 2 --ekf-budget-iterations 0 -o "$tmp/mj" --json \
  >"$tmp/mj.json" 2>/dev/null
check "--json: four modes, ekf_gnss_omitted null" python3 -c "
import json, sys
o = json.load(open(sys.argv[1]))
m = [x['mode'] for x in o['modes']]
g = o['modes'][3]['channels']['cross']
sys.exit(not (m == ['free_inertial', 'dead_reckoning', 'ekf', 'ekf_gnss']
              and o['ekf_gnss_omitted'] is None and g['since_outage_sigma_m'] > 0
              and o['modes'][3]['budget'] == 'exact'))" "$tmp/mj.json"
"$exe" modes "$tmp/g.yaml" -n 4 -s 3 -q -t 2 --ekf-budget-iterations 0 -o "$tmp/md" \
  --set gnss.stop=dead_reckoning >"$tmp/md.out" 2>&1
check "gnss.stop: dead_reckoning exit 0" [ $? -eq 0 ]
check "gnss.stop: dead_reckoning: no exact budget, and why" \
  grep -q '^ekf_gnss: no exact budget: gnss.stop: dead_reckoning' "$tmp/md.out"
check "gnss.stop: dead_reckoning: the row's dominant is (no budget)" \
  grep -q '^  ekf_gnss .*(no budget)' "$tmp/md.out"
if command -v gnuplot >/dev/null 2>&1; then
  "$exe" modes "$tmp/g.yaml" -n 4 -s 3 -q -t 2 --ekf-budget-iterations 0 -o "$tmp/mp" --plot \
    >/dev/null 2>&1
  check "--plot draws ekf_gnss, absolute and since the outage" sh -c "
    grep -q 'ekf_gnss_cross_sigma_m' '$tmp/mp/modes.gp' &&
    grep -q 'ekf_gnss_since_outage_cross_sigma_m' '$tmp/mp/modes.gp' && [ -s '$tmp/mp/modes.svg' ]"
fi
"$exe" modes "$root/scenarios/aggressive_in_lane_stop_ekf.yaml" -n 4 -q -t 2 \
  --ekf-budget-iterations 0 -o "$tmp/mn" --json >"$tmp/mn.json" 2>/dev/null
check "--json without gnss: the reason" python3 -c "
import json, sys
o = json.load(open(sys.argv[1]))
sys.exit(not (len(o['modes']) == 3 and 'no gnss: section' in o['ekf_gnss_omitted']))" \
  "$tmp/mn.json"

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
