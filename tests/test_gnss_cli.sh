#!/bin/sh
# tests/test_gnss_cli.sh STRAPSIM SOURCE_ROOT - navigation mode ekf_gnss end to end
# (doc/gnss.md): a run of the GNSS-aided drive writes the hand-over file and prints the
# hand-over, and bad GNSS input is refused with file:line, exit 2 and nothing written.
#
# Known answers: gnss_handover.csv has one row per sample of the whole drive (26001: the
# loader keeps the drive for this mode) after its header of 3 + 2·15 + 2 columns; its aided
# column is 1 up to t = 119.995 s and 0 from the outage sample t = 120 s on.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/lib_gnss.sh"
gnss_drive_setup gnss_cli "preset: dgnss, lever_arm_m: [1.0, 0.0, -1.2], gaps_s: [30, 40]" "$@"
"$S" run ok.yaml -o a -t 2 >a.out 2>a.err
rc=$?
check "run exit 0" [ $rc -eq 0 ]
check "run: the hand-over printed" grep -q '^ekf_gnss: hand-over at the outage t = 120.000 s' a.out
check "run: gnss_handover.csv, a header of 35 columns" \
    sh -c "head -1 a/gnss_handover.csv | awk -F, '{ exit !(NF == 35 && \$1 == \"t_s\") }'"
check "run: one row per sample of drive and stop" \
    sh -c "[ \$(wc -l <a/gnss_handover.csv) -eq 26002 ]"
check "run: aided before the outage, not from it on" \
    sh -c "awk -F, 'NR > 1 { if ((\$1 < 119.999) != (\$2 == 1)) bad = 1 } END { exit bad }' a/gnss_handover.csv"
check "run: no non-finite value" no_nonfinite a

# bad input: refused at its line, exit 2, no output folder
bad_scene rate "rate.yaml:7: gnss: rate_hz 3 does not divide the IMU rate 200 Hz" \
    's/preset: dgnss,/preset: dgnss, rate_hz: 3,/'
bad_scene preset "preset.yaml:7: gnss.preset:" 's/preset: dgnss/preset: ppp/'
bad_scene tau "tau.yaml:7: gnss.gm_tau_s: 0 is out of range" 's/preset: dgnss,/gm_tau_s: 0,/'
bad_scene sigma "sigma.yaml:7: gnss.vel_sigma_h_mps: -0.1 is out of range" \
    's/preset: dgnss,/vel_sigma_h_mps: -0.1,/'
bad_scene gaps "gaps.yaml:7: gnss.gaps_s: gap 1 from 40 s to 30 s" 's/\[30, 40\]/[40, 30]/'
bad_scene outage "outage.yaml:8: outage_s 131 s is outside the trajectory" 's/outage_s: 120/outage_s: 131/'

# A dead-reckoned stop is another navigator than the filter the covariance analysis follows:
# run gives no exact column and no control variate (with the filter's tangent its MC/exact was
# 5.0 along), and predict refuses it naming the stop.
sed 's/preset: dgnss,/preset: dgnss, stop: dead_reckoning,/' ok.yaml >dr.yaml
"$S" run dr.yaml -o dr -n 2 >dr.out 2>dr.err
check "dr stop: run exit 0" [ $? -eq 0 ]
check "dr stop: run notes no exact prediction" grep -qF 'gnss: stop: dead_reckoning) has no covariance analysis' dr.err
check "dr stop: no control variate" sh -c "! grep -q '^control variate' dr.out"
check "dr stop: no exact column" sh -c "grep '^  along ' dr.out | grep -q ' -       -\$'"
"$S" predict dr.yaml >drp.out 2>drp.err
check "dr stop: predict exit 2" [ $? -eq 2 ]
check "dr stop: predict names the stop" grep -qF 'gnss: stop: dead_reckoning) has no covariance analysis' drp.err
# compare takes stop scenes: a fused drive's times and worst points would mix drive and stop
"$S" compare ok.yaml --mc 2 -o cmp >cmp.out 2>cmp.err
check "compare of the drive: exit 2" [ $? -eq 2 ]
check "compare of the drive: says why, names handover" grep -qF 'navigation mode ekf_gnss: compare takes a stop scene' cmp.err
check "compare of the drive: no output folder" sh -c "[ ! -e cmp ]"
t_done
