#!/bin/sh
# tests/test_gnss_sweep_cli.sh STRAPSIM SOURCE_ROOT - the outputs of navigation mode ekf_gnss
# beside its hand-over, end to end (doc/gnss.md): the correlations file, the bridging time
# (printed and in run.json), the outage start sweep (sweep.csv), and a bad sweep refused with
# file:line, exit 2 and nothing written.
#
# Known answers: gnss_handover_corr.csv has one row per pair of the 15 error states (105)
# after its header of 7 columns, the actual correlation empty for the 69 pairs with a bias
# state (9·6 with one navigation state, 15 of two biases) and given for the 36 pairs of two
# navigation states; sweep_s [110, 120, 10] is 2 starts, each window 10 s long
# (the stop's duration after outage_s 120 on the 130 s drive), one of them the worst.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/lib_gnss.sh"
gnss_drive_setup gnss_sweep_cli "preset: rtk, sweep_s: [110, 120, 10], bridging_margin_m: 0.3" "$@"
"$S" run ok.yaml -o a -t 2 >a.out 2>a.err
rc=$?
check "run exit 0" [ $rc -eq 0 ]
check "run: the correlations printed" grep -q '^ekf_gnss: hand-over correlations at the outage' a.out
check "run: the bridging time printed, its margin the key's" \
    grep -q '^ekf_gnss: bridging time (fixes stopped at T0 = 120.000 s, .*margin of 0.3 m (gnss.bridging_margin_m)' a.out
check "run: the worst start printed" grep -q '^  worst start (largest 3 sigma cross): 1[12]0.000 s' a.out
check "corr: a header of 7 columns and 105 pairs" \
    sh -c "head -1 a/gnss_handover_corr.csv | awk -F, '{ exit !(NF == 7 && \$4 == \"rho_mc\") }' && [ \$(wc -l <a/gnss_handover_corr.csv) -eq 106 ]"
check "corr: the actual empty exactly for the 69 pairs with a bias state" \
    sh -c "[ \$(awk -F, 'NR > 1 && (\$2 ~ /^b/ || \$3 ~ /^b/) && \$4 == \"\"' a/gnss_handover_corr.csv | wc -l) -eq 69 ] && [ \$(awk -F, 'NR > 1 && \$4 != \"\"' a/gnss_handover_corr.csv | wc -l) -eq 36 ]"
check "sweep.csv: 2 starts, windows of 10 s, one worst" \
    sh -c "awk -F, 'NR > 1 { n++; if (\$2 - \$1 < 9.999 || \$2 - \$1 > 10.001) bad = 1; w += \$7 } END { exit !(n == 2 && w == 1 && !bad) }' a/sweep.csv"
check "run.json: the bridging time and the sweep" \
    sh -c "grep -q '\"bridging\": {\"margin_source\": \"gnss.bridging_margin_m\", \"t0_s\": 120,' a/run.json && grep -q '\"sweep\": {\"starts\": 2,' a/run.json"
check "run.json: the files listed" \
    sh -c "grep '\"files\"' a/run.json | grep -q 'gnss_handover_corr.csv\", \"sweep.csv\"'"
check "run: no non-finite value" no_nonfinite a

# bad input: refused at its line, exit 2, no output folder
bad_scene late "late.yaml:7: gnss.sweep_s: the last start 130 s and its window of 10 s" \
    's/\[110, 120, 10\]/[110, 130, 10]/'
bad_scene order "order.yaml:7: gnss.sweep_s: [120, 110, 10]" 's/\[110, 120, 10\]/[120, 110, 10]/'
t_done
