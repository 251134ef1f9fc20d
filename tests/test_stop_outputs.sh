#!/bin/sh
# tests/test_stop_outputs.sh STRAPSIM SOURCE_ROOT - end to end, navigation mode ekf_gnss: the
# outputs about the stop cover it from the outage on (doc/gnss.md "What the stop's outputs
# cover"), while the per-sample file keeps the drive.
#
# The case: tests/test_stop_worst.c's (a 10 s drive with a lane change and an RTK gap from 2 to
# 8 s, then a 4 s stop, 100 Hz, outage_s 10, 40 iterations, seed 3), whose 3 sigma along and
# cross peak at the gap's end, 8.01 s, in the drive. Expected, computed here from
# error_vs_time.csv (another writer of the same statistics) restricted to t >= 10 s: its
# largest <axis>_3sigma_m and its time are summary.csv's worst_3sigma_m, worst_3sigma_t_s
# (both %.10g: the same text), the table's "worst point over the stop from the outage" line
# (4 decimals), run.json's stop_from_s (10) and the report page's worst-point table
# (data-worst, data-worst-t: the fields of error_vs_time.csv). The unrestricted maximum is
# checked to lie in the drive, so a window over the whole run fails.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/lib_gnss.sh"
t_setup stop_outputs "$@"
cd "$tmp" || exit 1
short_drive
cat >g.yaml <<'YAML'
trajectory: drive.csv
iterations: 40
seed: 3
imu:
  gyro: {arw_mdps_rthz: 5, bis_dph: 5}
  accel: {vrw_ug_rthz: 200, bis_ug: 50}
navigation: {mode: ekf_gnss}
gnss: {preset: rtk, lever_arm_m: [1.0, 0.0, -1.2], gaps_s: [2, 8]}
outage_s: 10
outputs: [error_vs_time, summary]
YAML
"$S" run g.yaml -o out -t 2 -q >run.out 2>run.err </dev/null
check "run exit 0 ($(head -c 200 run.err))" [ $? -eq 0 ]
# max_from FILE COLUMN FROM: "value t" of the largest COLUMN over the rows with t_s >= FROM
max_from() {
    awk -F, -v name="$2" -v from="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
        $1 + 0 >= from && (!seen || $c + 0 > m) { m = $c + 0; v = $c; t = $1; seen = 1 }
        END { print v, t }' "$1"
}
col() { # FILE AXIS COLUMN-NAME: the value in the first row of AXIS
    awk -F, -v ax="$2" -v name="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i }
        NR > 1 && $1 == ax { print $c; exit }' "$1"
}
check "run.json: the stop from the outage" grep -q '"stop_from_s": 10,' out/run.json
"$S" report out --no-plot >report.out 2>report.err
check "report exit 0 ($(head -c 200 report.err))" [ $? -eq 0 ]
for ax in along cross down; do
    set -- $(max_from out/error_vs_time.csv "${ax}_3sigma_m" 10)
    v=$1 t=$2
    set -- $(max_from out/error_vs_time.csv "${ax}_3sigma_m" -1)
    if [ "$ax" != down ]; then
        check "$ax: the whole run's worst is in the drive ($2 s)" awk -v t="$2" 'BEGIN { exit !(t < 10) }'
    fi
    check "$ax: summary.csv worst_3sigma_m = $v" [ "$(col out/summary.csv "$ax" worst_3sigma_m)" = "$v" ]
    check "$ax: summary.csv worst_3sigma_t_s = $t" [ "$(col out/summary.csv "$ax" worst_3sigma_t_s)" = "$t" ]
    line=$(printf '%s %.4f at %.3f' "$ax" "$v" "$t")
    check "$ax: the table says $line" sh -c "grep '^worst point over the stop from the outage t = 10.000 s' run.out | grep -qF '$line'"
    check "$ax: the report page's worst point" sh -c "grep -qF 'data-worst=\"${ax}_3sigma_m\" data-value=\"$v\"' out/report.html && grep -qF 'data-worst-t=\"${ax}_3sigma_m\" data-value=\"$t\"' out/report.html"
done
check "error_vs_time.csv keeps the drive: one row per sample" sh -c "[ \$(wc -l <out/error_vs_time.csv) -eq 1402 ]"
t_done
