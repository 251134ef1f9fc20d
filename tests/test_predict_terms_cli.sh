#!/bin/sh
# tests/test_predict_terms_cli.sh STRAPSIM ROOT - `predict`, `compare` and
# `tradeoff` with a Kalibr IMU file (white noise and rate random walk) and
# with a data sheet that states a scale-factor nonlinearity, both of which
# have an exact prediction (ins_lin_cov_rrw, ins_lin_cov_nonlin).
#
# Known answers:
#  - predict --json has a finite total; the Kalibr file's terms equal those
#    of the same densities given as SI keys of an IMU file (the reader maps
#    Kalibr's keys onto those: 10 printed digits);
#  - compare's prediction columns are predict --json of the same candidate
#    (10 digits); its Monte Carlo (N = 400, fixed seed) lies within 4
#    standard errors (1/sqrt(2N) relative) of the prediction;
#  - tradeoff: each end of the frontier, put back into the scene with
#    `--set` (the same white or bias-instability value on the three gyro
#    axes), gives 3 sigma cross = the limit by predict --json (to the 8
#    digits the frontier prints); the scene's own line is predict's total;
#  - a term without a 1 sigma prediction (a temperature ramp) makes tradeoff
#    refuse, naming the IMU file, not the scene; compare prints that
#    candidate's '-' with a note naming the IMU file and the term.
. "$(dirname "$0")/lib.sh"
t_setup predict-terms "$@"
cd "$tmp" || exit 1
lane=$root/scenarios/aggressive_in_lane_stop.yaml
cat >imu0.yaml <<'EOF'
gyroscope_noise_density: 1.0e-4
gyroscope_random_walk: 2.0e-5
accelerometer_noise_density: 2.0e-3
accelerometer_random_walk: 3.0e-4
update_rate: 200.0
EOF
printf 'kalibr: imu0.yaml\n' >kalibr_imu.yaml
cat >si_imu.yaml <<'EOF'
gyro: {arw_rad_rts: 1.0e-4, rrw_radps2_rthz: 2.0e-5}
accel: {vrw_mps2_rthz: 2.0e-3, rrw_mps3_rthz: 3.0e-4}
EOF
cat >si_imu_no_arw.yaml <<'EOF'
gyro: {rrw_radps2_rthz: 2.0e-5}
accel: {vrw_mps2_rthz: 2.0e-3, rrw_mps3_rthz: 3.0e-4}
EOF
cat >nonlin_imu.yaml <<'EOF'
gyro: {arw_mdps_rthz: 5, range_dps: 500, sf_nonlin_ppm: 1000}
accel: {vrw_ug_rthz: 200, range_g: 2, sf_nonlin_ppm: 3000, sf_nonlin_fixed_ppm: [2000, 0, 0]}
EOF

# --- predict: a total, and Kalibr = the same densities as SI keys ---
for i in kalibr_imu si_imu nonlin_imu; do
    "$S" predict "$lane" --json --set "imu=$tmp/$i.yaml" >"pred_$i.json" 2>>pred.err
done
if python3 - pred_kalibr_imu.json pred_si_imu.json pred_nonlin_imu.json <<'PY'; then
import json, math, sys
k, s, n = (json.load(open(f)) for f in sys.argv[1:])
for d in (k, n):
    for ch in ("along", "cross", "down"):
        v = d["all"]["channels"][ch]["lin_sigma_m"]
        assert v is not None and math.isfinite(v) and v > 0, (ch, v)
assert any("RRW" in t["name"] for t in k["terms"])
assert len(k["terms"]) == len(s["terms"])
for a, b in zip(k["terms"], s["terms"]):
    assert a["name"] == b["name"], (a["name"], b["name"])
    for ch in ("along", "cross", "down"):
        x, y = a["channels"][ch]["lin_sigma_m"], b["channels"][ch]["lin_sigma_m"]
        assert abs(x - y) <= 1e-9 * max(abs(y), 1e-12), (a["name"], ch, x, y)
names = [t["name"] for t in n["terms"]]
assert "accel x SF-nonlin" in names and "accel x SF-nonlin-fixed" in names, names
fixed = [t for t in n["terms"] if t["name"] == "accel x SF-nonlin-fixed"][0]
assert fixed["channels"]["along"]["lin_sigma_m"] == 0 and fixed["channels"]["along"]["lin_mean_m"] > 0, fixed["channels"]["along"]
PY
    ok "predict: a total with a Kalibr IMU and with a nonlinearity"
else
    not_ok "predict: a total with a Kalibr IMU and with a nonlinearity" "$(cat pred.err)"
fi

# --- compare: the prediction of each candidate, and a Monte Carlo beside it ---
n=400
"$S" compare "$lane" --imu "$tmp/kalibr_imu.yaml" --imu "$tmp/nonlin_imu.yaml" --mc $n -t 2 \
    -o cmp >cmp.txt 2>cmp.err
rc=$?
if [ $rc -eq 0 ] && python3 - cmp/compare.csv $n <<'PY'; then
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
n = int(sys.argv[2])
assert [r["candidate"] for r in rows] == ["kalibr_imu", "nonlin_imu"], rows
se = 1 / math.sqrt(2 * n)
for r in rows:
    d = json.load(open("pred_%s.json" % r["candidate"]))
    for ch in ("along", "cross", "down"):
        lin, want = float(r[ch + "_lin_sigma_m"]), d["all"]["channels"][ch]["lin_sigma_m"]
        assert abs(lin - want) <= 1e-9 * want, (r["candidate"], ch, lin, want)
        mc = float(r[ch + "_mc_sigma_m"])
        print("%s %s: exact %.6g m, MC %.6g m, MC/exact %.4f" % (r["candidate"], ch, lin, mc,
                                                                 mc / lin))
        assert abs(mc / lin - 1) < 4 * se, (r["candidate"], ch, mc, lin)
PY
    ok "compare: Kalibr and nonlinearity candidates have numbers, MC within 4 SE"
else
    not_ok "compare: Kalibr and nonlinearity candidates" "exit $rc $(cat cmp.err)"
fi
# --- the same through the EKF: compare runs each candidate in the scene's own mode, and the
# covariance analysis carries the rate random walk (its rows were 0 before, MC/exact 3.5 cross)
ekf=$root/scenarios/aggressive_in_lane_stop_ekf.yaml
"$S" compare "$ekf" --imu "$tmp/kalibr_imu.yaml" --imu "$tmp/nonlin_imu.yaml" --mc $n -t 2 \
    -o cmp_ekf >cmp_ekf.txt 2>cmp_ekf.err
rc=$?
if [ $rc -eq 0 ] && python3 - cmp_ekf/compare.csv $n <<'PY'; then
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
n = int(sys.argv[2])
assert [r["candidate"] for r in rows] == ["kalibr_imu", "nonlin_imu"], rows
se = 1 / math.sqrt(2 * n)
for r in rows:
    for ch in ("along", "cross"):
        lin, mc = float(r[ch + "_lin_sigma_m"]), float(r[ch + "_mc_sigma_m"])
        print("ekf %s %s: exact %.6g m, MC %.6g m, MC/exact %.4f" % (r["candidate"], ch, lin, mc,
                                                                     mc / lin))
        assert abs(mc / lin - 1) < 4 * se, (r["candidate"], ch, mc, lin)
PY
    ok "compare, EKF scene: Kalibr and nonlinearity candidates, MC within 4 SE of the exact"
else
    not_ok "compare, EKF scene: Kalibr and nonlinearity candidates" "exit $rc $(cat cmp_ekf.err)"
fi
if grep -q '^  kalibr_imu ' cmp.txt && ! grep '^  kalibr_imu ' cmp.txt | grep -q ' - '; then
    ok "compare: the Kalibr row prints numbers, not '-'"
else
    not_ok "compare: the Kalibr row prints numbers" "$(cat cmp.txt)"
fi

# --- tradeoff: both ends of the frontier meet the limit exactly ---
# scene_3s SCENE_IMU SET... : 3 sigma cross at 10 s of predict --json
scene_3s() {
    imu=$1
    shift
    "$S" predict "$lane" --json --set "imu=$tmp/$imu" "$@" 2>>trade.err |
        python3 -c 'import json, sys; print("%.10g" % (3 * json.load(sys.stdin)["all"]["channels"]["cross"]["lin_sigma_m"]))'
}
# trade_ends NAME IMU_FILE IMU_FILE_WITHOUT_GYRO_WHITE LIMIT
trade_ends() {
    "$S" tradeoff "$lane" --set "imu=$tmp/$2" --axis cross --sigma 3 --limit-m "$4" --at-s 10 \
        --points 3 >"trade_$1.csv" 2>"trade_$1.err"
    rc=$?
    w_end=$(sed -n 2p "trade_$1.csv" | cut -d, -f1)
    b_end=$(sed -n 4p "trade_$1.csv" | cut -d, -f2)
    at_w=$(scene_3s "$3" --set "imu.gyro.arw_mdps_rthz=$w_end")
    at_b=$(scene_3s "$3" --set "imu.gyro.bis_dph=$b_end")
    own=$(scene_3s "$2")
    echo "$1: frontier ends ARW $w_end mdps/rtHz -> $at_w m, BIS $b_end deg/h -> $at_b m; own $own m"
    if [ $rc -eq 0 ] && rel_close "$at_w" "$4" 1e-6 && rel_close "$at_b" "$4" 1e-6 &&
        grep -q "3 sigma cross = $(printf '%.4g' "$own") m" "trade_$1.err"; then
        ok "tradeoff with $1: both frontier ends give the limit, the scene line is predict's"
    else
        not_ok "tradeoff with $1" "exit $rc $(cat "trade_$1.err" trade.err)"
    fi
}
cat >nonlin_imu_no_arw.yaml <<'EOF'
gyro: {range_dps: 500, sf_nonlin_ppm: 1000}
accel: {vrw_ug_rthz: 200, range_g: 2, sf_nonlin_ppm: 3000, sf_nonlin_fixed_ppm: [2000, 0, 0]}
EOF
trade_ends kalibr kalibr_imu.yaml si_imu_no_arw.yaml 1.5
trade_ends nonlinearity nonlin_imu.yaml nonlin_imu_no_arw.yaml 0.5

# --- a term without a prediction: the message names the IMU file ---
cat >tco_imu.yaml <<'EOF'
gyro: {arw_mdps_rthz: 5, tco_dps_per_k: 0.001}
delta_temp_k: 5
EOF
"$S" tradeoff "$lane" --set "imu=$tmp/tco_imu.yaml" --axis cross --sigma 3 --limit-m 0.5 \
    --at-s 10 >tco.out 2>tco.err
rc=$?
if [ $rc -eq 2 ] && grep -qF "$tmp/tco_imu.yaml: no exact prediction for gyro x temp" tco.err &&
    ! grep -qF "$lane" tco.err; then
    ok "tradeoff: a term without a prediction names the IMU file"
else
    not_ok "tradeoff: a term without a prediction names the IMU file" "exit $rc $(cat tco.err)"
fi
# compare prints that candidate's '-' with a note naming the IMU file and the term
"$S" compare "$lane" --imu "$tmp/tco_imu.yaml" --imu "$tmp/kalibr_imu.yaml" >cmp_tco.txt \
    2>cmp_tco.err
rc=$?
if [ $rc -eq 0 ] &&
    grep -qF "candidate tco_imu: $tmp/tco_imu.yaml: no exact prediction for gyro x temp" cmp_tco.err &&
    ! grep -q "candidate kalibr_imu" cmp_tco.err; then
    ok "compare: a candidate without a total says why, naming its IMU file"
else
    not_ok "compare: a candidate without a total says why" "exit $rc $(cat cmp_tco.err)"
fi
t_done
