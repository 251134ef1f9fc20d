#!/bin/sh
# tests/test_run_stop_exact.sh STRAPSIM SOURCE_ROOT - end to end: `strapsim run` of an EKF
# scene stopped by SIGINT while it waits for its exact column (the covariance analysis of the
# closed loop, on a thread beside the Monte Carlo: montecarlo/analysis/mc_predict_async.h),
# doc/robustness.md "Signals and file-size limits".
#
# The case: the shipped GNSS drive (lib_gnss.sh: 26001 samples, mode ekf_gnss, RTK), 3
# iterations, --no-cv (with the control variate its prediction, made before the first
# iteration, is the exact column too: nothing to wait for after the Monte Carlo). Its Monte
# Carlo ends long before its exact column (the analysis' weighted sums over the whole drive,
# the part `run` waits for), and its last checkpoint (strapsim.ckpt, renamed into place whole)
# marks that end; SIGINT then. Expected, as for a run interrupted in
# its Monte Carlo (the table of doc/robustness.md): exit 130 (128 + SIGINT), the line
# "interrupted by signal 2 after 3 of 3 iterations" saying the Monte Carlo was complete, the
# checkpoint and the --resume command, no output file, no temporary, no .strapsim.lock; then
# --resume runs no iteration, makes the exact column and writes the outputs (exit 0, the
# exact column's summary.csv field a number). Before, the signal came with the default
# action restored: the process died at once, no line, .strapsim.lock left behind. No timing
# is asserted: a run that cannot stop its exact column fails on what it leaves.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/lib_gnss.sh"
gnss_drive_setup run_stop_exact "preset: rtk" "$@"
echo "outputs: [error_vs_time, summary]" >>ok.yaml

env --default-signal=INT "$S" run ok.yaml -o out -q --no-cv >run.out 2>run.err </dev/null &
pid=$!
t_wait_file $pid 600 out/strapsim.ckpt
if kill -0 $pid 2>/dev/null; then
    ok "the Monte Carlo ends before the exact column"
else
    not_ok "the Monte Carlo ends before the exact column" "run ended: $(head -c 300 run.err)"
fi
t_stop INT $pid
check "SIGINT in the exact column's wait: exit 130 (got $rc)" [ "$rc" -eq 130 ]
check "says it was interrupted after the whole Monte Carlo" grep -qF \
    "interrupted by signal 2 after 3 of 3 iterations (the Monte Carlo complete, its outputs not written); checkpoint in out/strapsim.ckpt" run.err
check "names the --resume command" grep -qF "continue with: strapsim run --resume out" run.err
check "no table on stdout" [ ! -s run.out ]
check "no lock left" [ ! -e out/.strapsim.lock ]
for f in summary.csv error_vs_time.csv run.json; do
    check "no $f" [ ! -e "out/$f" ]
done
check "no temporary left" sh -c '! ls -A out | grep -q "\.strapsim-"'
check "the checkpoint kept" [ -s out/strapsim.ckpt ]

"$S" run --resume out -q >resume.out 2>resume.err </dev/null
check "--resume: exit 0 ($(head -c 300 resume.err))" [ $? -eq 0 ]
check "--resume: summary.csv and error_vs_time.csv" [ -s out/summary.csv ] && [ -s out/error_vs_time.csv ]
# the exact column of the last sample: summary.csv's lin_sigma_m of the cross-track row
lin=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "lin_sigma_m") c = i; next }
    $1 == "cross" && c { print $c }' out/summary.csv)
check "--resume: the exact column made (cross lin_sigma_m '$lin', a positive number)" \
    awk -v a="$lin" 'BEGIN { exit !(a ~ /^[0-9.]+(e[-+]?[0-9]+)?$/ && a + 0 > 0) }'
check "--resume: no lock left" [ ! -e out/.strapsim.lock ]
t_done
