#!/bin/sh
# tests/test_run_exact_shared.sh STRAPSIM SOURCE_ROOT - end to end: `strapsim run` with the
# control variate takes its exact column from the control variate's prediction (one
# prediction for both, mc_stats_opts.h lin_sigma_m), without it from a prediction of its own
# beside the Monte Carlo (mc_predict_async.h). Both are mc_predict_run_at of the same scene,
# trajectory and report steps, so the columns must hold the same bits: summary.csv's
# lin_sigma_m and error_vs_time.csv's <axis>_lin_sigma_m compared byte for byte (cut, cmp; no
# tolerance), for an EKF scene (the covariance analysis at the report times) and a
# dead-reckoning one (every sample), 50 iterations, report times 5 and 10 s.
. "$(dirname "$0")/lib.sh"
t_setup run_exact_shared "$@"
cd "$tmp" || exit 1
# col FILE NAME...: the columns NAME... of the CSV FILE, in the order of its header
col() {
    col_f=$1
    shift
    awk -F, -v names="$*" 'NR == 1 { n = split(names, w, " "); for (i = 1; i <= NF; i++)
        for (j = 1; j <= n; j++) if ($i == w[j]) keep[i] = 1 }
        { out = ""; for (i = 1; i <= NF; i++) if (keep[i]) out = out $i ","; print out }' "$col_f"
}
for s in conservative_shoulder_stop_ekf aggressive_in_lane_stop_dr; do
    for cv in cv no_cv; do
        opt=""
        [ $cv = no_cv ] && opt=--no-cv
        # shellcheck disable=SC2086 # opt is one option or nothing
        "$S" run "$root/scenarios/$s.yaml" -o "${s}_$cv" -n 50 --report-times 5,10 -q $opt \
            >"${s}_$cv.out" 2>"${s}_$cv.err" </dev/null
        check "$s ($cv): exit 0 ($(head -c 200 "${s}_$cv.err"))" [ $? -eq 0 ]
        col "${s}_$cv/summary.csv" lin_sigma_m >"${s}_$cv.sum"
        col "${s}_$cv/error_vs_time.csv" north_lin_sigma_m east_lin_sigma_m down_lin_sigma_m \
            along_lin_sigma_m cross_lin_sigma_m >"${s}_$cv.evt"
    done
    check "$s: the control variate on" grep -q "control variate at" "${s}_cv.out"
    check "$s: an exact column (a number at the last report time)" \
        grep -Eq '^[0-9.]+(e[-+]?[0-9]+)?,$' "${s}_cv.sum"
    check "$s: summary.csv's lin_sigma_m the same bits with and without it" \
        cmp -s "${s}_cv.sum" "${s}_no_cv.sum"
    check "$s: error_vs_time.csv's exact columns the same bits" cmp -s "${s}_cv.evt" "${s}_no_cv.evt"
done
t_done
