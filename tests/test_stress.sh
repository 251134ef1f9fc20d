#!/bin/sh
# The stress scenes of scenarios/stress/: each runs to the outcome documented
# in its own file (read the "Expected" block there; every number checked
# below is derived in that block or in the comment beside the check).
#   sh tests/test_stress.sh STRAPSIM_EXE TRAJ_MAKE_STRESS_EXE SOURCE_ROOT
# Prints "ok NAME" / "FAIL NAME: why" per case and "N passed, M failed".
#
# Cost: the scenes ask for 1000 iterations; here runs use 20 (σ known to
# 1/√40 = 16 %; the comparisons between scenes share seed and iterations,
# so they compare the same noise draws and their ratios do not carry that
# 16 %), `check` uses 10 for its noise 1σ (its verdict thresholds are a
# factor 10 apart and the checked verdicts sit a factor > 3 from them). The
# 10 kHz scene runs 2 iterations: enough to show that 5.4-million-sample
# records and per-sample σ = Q·√fs stay finite; the one-hour scene is at
# 1 Hz (rest is integrated exactly at any rate).
exe=$1
make_stress=$2
root=$3
. "$(dirname "$0")/lib.sh"
t_tmpdir stress
# sigma_of SUMMARY AXIS: the 1σ column of summary.csv
sigma_of() { awk -F, -v ax="$2" '$1 == ax { print $5 }' "$1"; }
mean_of() { awk -F, -v ax="$2" '$1 == ax { print $4 }' "$1"; }
# check_value FILE WHAT COLUMN: "position m 1.2e-3 ..." lines of strapsim check
check_value() { awk -v w="$2" -v c="$3" '$1 == w && $2 ~ /^m/ { print $c; exit }' "$1"; }
orders_ok() { # FILE: every defined position/velocity order in [1.7, 2.4]
  awk '$1 == "position" || $1 == "velocity" { if (NF == 3 && $2 !~ /^[a-z]/) { for (i = 2; i <= 3; i++) if ($i != "n/a" && ($i < 1.7 || $i > 2.4)) bad = 1; n++ } }
       END { exit !(n == 2 && !bad) }' "$1"
}

# ---- the trajectories: generated here; the shipped ones must be identical ----
mkdir -p "$tmp/traj"
"$make_stress" --all "$tmp/traj" >/dev/null
check "traj_make_stress --all exit 0" [ $? -eq 0 ]
for f in "$root"/trajectories/stress/*.csv; do
  check "shipped $(basename "$f") is the generator's" cmp -s "$f" "$tmp/traj/$(basename "$f")"
done
# No accumulated t += dt: the generator's t_k = k/fs, so the last rows are exact.
check "1 h file ends at t = 3600 s exactly" [ "$(tail -n 1 "$tmp/traj/rest_1h_1hz.csv" | cut -d, -f1)" = "3600" ]
check "10 kHz file ends at t = 2 s exactly" [ "$(tail -n 1 "$tmp/traj/urban_stop_2s_10khz.csv" | cut -d, -f1)" = "2" ]

# The scenes, pointing at the generated trajectories.
mkdir -p "$tmp/sc"
for f in "$root"/scenarios/stress/*.yaml; do
  scene_copy "$f" "$tmp/sc/$(basename "$f")" -e "s#\.\./\.\./trajectories/stress/#$tmp/traj/#"
done
run() { # SCENE ITERATIONS -> $tmp/out/SCENE, stdout/stderr in $tmp/SCENE.run.{out,err}, rc in $rc
  "$exe" run "$tmp/sc/$1.yaml" -o "$tmp/out/$1" --iterations "$2" --threads 2 --quiet \
    >"$tmp/$1.run.out" 2>"$tmp/$1.run.err"
  rc=$?
}
run_ok() { # LABEL SCENE ITERATIONS: run, then the cases "LABEL: run exit 0" and "LABEL: finite outputs"
  run "$2" "$3"
  check "$1: run exit 0" [ $rc -eq 0 ]
  check "$1: finite outputs" no_nonfinite "$tmp/out/$2"
}
chk() { # SCENE ITERATIONS -> $tmp/SCENE.check, rc in $rc
  "$exe" check "$tmp/sc/$1.yaml" --iterations "$2" --threads 2 >"$tmp/$1.check" 2>&1
  rc=$?
}

# ---- pitch up to 89.9 deg: Euler completes and equals quaternion ----
for m in euler quaternion; do
  run_ok "pitch 89.9 $m" pitch_up_89p9deg_$m 20
  chk pitch_up_89p9deg_$m 10
  check "pitch 89.9 $m: check exit 0" [ $rc -eq 0 ]
  check "pitch 89.9 $m: algorithmic error < 0.5 mm" abs_below "$(check_value "$tmp/pitch_up_89p9deg_$m.check" position 3)" 5e-4
  check "pitch 89.9 $m: second order" orders_ok "$tmp/pitch_up_89p9deg_$m.check"
done
for ax in north east down; do
  check "pitch 89.9: euler sigma $ax = quaternion's within 0.1 %" rel_close \
    "$(sigma_of "$tmp/out/pitch_up_89p9deg_euler/summary.csv" $ax)" \
    "$(sigma_of "$tmp/out/pitch_up_89p9deg_quaternion/summary.csv" $ax)" 1e-3
done

# ---- the loop through 90 deg ----
run loop_euler_stop 20
check "loop stop: run exit 1" [ $rc -eq 1 ]
check "loop stop: names time and angle" grep -q 'singular at t = 1.56 s: pitch 89.3' "$tmp/loop_euler_stop.run.err"
check "loop stop: names the scene, its trajectory, the mechanism and the active keys" \
  grep -q '^  (scene .*loop_euler_stop.yaml, trajectory .*loop_20mps_100hz.csv, mechanism euler; active: imu.gyro.arw_\*, imu.gyro.bis_\*, imu.accel.vrw_\*, imu.accel.bis_\*)$' "$tmp/loop_euler_stop.run.err"
check "loop stop: nothing written" [ ! -e "$tmp/out/loop_euler_stop" ]
chk loop_euler_stop 0
check "loop stop: check exit 1" [ $rc -eq 1 ]
check "loop stop: check verdict refused" grep -q '^verdict: refused: .*singular at t = 1.56 s' "$tmp/loop_euler_stop.check"
run_ok "loop hand-over" loop_euler_handover 20
check "loop hand-over: reported" grep -q '^euler mechanism handed over to quaternion in 20 of 20 iterations (first at t = 1.56 s)' "$tmp/loop_euler_handover.run.out"
run_ok "loop quaternion" loop_quaternion 20
for ax in north east down; do
  check "loop: hand-over sigma $ax = quaternion's within 1 %" rel_close \
    "$(sigma_of "$tmp/out/loop_euler_handover/summary.csv" $ax)" \
    "$(sigma_of "$tmp/out/loop_quaternion/summary.csv" $ax)" 0.01
done
chk loop_euler_handover 0
check "loop hand-over: check reports it" grep -q 'handed over to quaternion at t = 1.56 s' "$tmp/loop_euler_handover.check"
chk loop_quaternion 0
check "loop quaternion: check exit 0" [ $rc -eq 0 ]
eh=$(check_value "$tmp/loop_euler_handover.check" position 3)
eq=$(check_value "$tmp/loop_quaternion.check" position 3)
check "loop: algorithmic error < 1 mm" abs_below "$eq" 1e-3
check "loop: hand-over algorithmic error = quaternion's within 1 um" abs_below "$(awk -v a="$eh" -v b="$eq" 'BEGIN { print a - b }')" 1e-6
check "loop quaternion: second order" orders_ok "$tmp/loop_quaternion.check"

# ---- 1000 deg/s roll spin: interpolation error g cos20° (Ωh)²/12 ----
run_ok "spin" roll_spin_1000dps 20
chk roll_spin_1000dps 10
dv_cf=$(awk 'BEGIN { pi = atan2(0, -1); w = 1000 * pi / 180 * 0.005; print 9.81 * cos(20 * pi / 180) * w * w / 12 }')
check "spin: velocity error = g cos20 (Omega h)^2/12 x 1 s within 2 %" rel_close "$(check_value "$tmp/roll_spin_1000dps.check" velocity 3)" "$dv_cf" 0.02
check "spin: position error = that x t^2/2 within 2 %" rel_close "$(check_value "$tmp/roll_spin_1000dps.check" position 3)" "$(awk -v a="$dv_cf" 'BEGIN { print a / 2 }')" 0.02
check "spin: second order" orders_ok "$tmp/roll_spin_1000dps.check"
check "spin: verdict insufficient" grep -q '^verdict: sample rate insufficient' "$tmp/roll_spin_1000dps.check"

# ---- vibration at fs/4: drift (8/π − 2)·h²·A per period ----
run_ok "vibration" vibration_fs4_2g 20
chk vibration_fs4_2g 10
vib_cf=$(awk 'BEGIN { pi = atan2(0, -1); print (8 / pi - 2) * 0.005 * 0.005 * 2 * 9.80665 * 100 }')
check "vibration: drift = (8/pi - 2) h^2 A x 100 periods within 1 %" rel_close "$(check_value "$tmp/vibration_fs4_2g.check" position 3)" "$vib_cf" 0.01
check "vibration: verdict insufficient, not second order" grep -q '^verdict: sample rate insufficient.*NOT in the second-order regime' "$tmp/vibration_fs4_2g.check"

# ---- one hour free-inertial ----
run_ok "1 h" free_inertial_1h 20
check "1 h: closed forms flagged" grep -q '^closed forms out of their validity' "$tmp/free_inertial_1h.run.out"
check "1 h: error far beyond small angles (north sigma > 1 km)" awk -v s="$(sigma_of "$tmp/out/free_inertial_1h/summary.csv" north)" 'BEGIN { exit !(s > 1000) }'
chk free_inertial_1h 0
check "1 h: algorithmic error < 1 nm" abs_below "$(check_value "$tmp/free_inertial_1h.check" position 3)" 1e-9
check "1 h: check flags the closed forms" grep -q '^closed forms out of their validity' "$tmp/free_inertial_1h.check"

# ---- noise x1e-6, x1, x100: linearity over six decades ----
for s in noise_x1 noise_x1e-6 noise_x100; do
  run_ok "$s" $s 20
done
for ax in north east down; do
  s1=$(sigma_of "$tmp/out/noise_x1/summary.csv" $ax)
  check "linearity: sigma $ax(x1e-6) = 1e-6 sigma(x1) within 1 %" rel_close \
    "$(sigma_of "$tmp/out/noise_x1e-6/summary.csv" $ax)" "$(awk -v a="$s1" 'BEGIN { print a * 1e-6 }')" 0.01
  check "x100: sigma $ax = 100 sigma(x1) within 3 %" rel_close \
    "$(sigma_of "$tmp/out/noise_x100/summary.csv" $ax)" "$(awk -v a="$s1" 'BEGIN { print a * 100 }')" 0.03
done
check "x100: closed forms flagged" grep -q '^closed forms out of their validity' "$tmp/noise_x100.run.out"
check "x1: closed forms not flagged" sh -c "! grep -q 'out of their validity' '$tmp/noise_x1.run.out'"
chk noise_x1e-6 10
check "x1e-6: verdict insufficient (algorithm above noise)" grep -q '^verdict: sample rate insufficient' "$tmp/noise_x1e-6.check"

# ---- sample rates ----
run_ok "10 Hz" rate_10hz 20
chk rate_10hz 10
check "10 Hz: algorithmic error 0.168 m within 5 %" rel_close "$(check_value "$tmp/rate_10hz.check" position 3)" 0.168 0.05
check "10 Hz: verdict insufficient, not second order" grep -q '^verdict: sample rate insufficient.*NOT in the second-order regime' "$tmp/rate_10hz.check"
run rate_10khz 2
check "10 kHz: run exit 0" [ $rc -eq 0 ]
check "10 kHz: finite outputs" no_nonfinite "$tmp/out/rate_10khz"
chk rate_10khz 0
check "10 kHz: algorithmic error < 1e-7 m" abs_below "$(check_value "$tmp/rate_10khz.check" position 3)" 1e-7
check "10 kHz: second order" orders_ok "$tmp/rate_10khz.check"

# ---- zero noise: the run's mean error is check's algorithmic error ----
run zero_noise 20
check "zero noise: run exit 0" [ $rc -eq 0 ]
chk zero_noise 0
ned=$(sed -n 's/^  position error at the end N, E, D (m): //p' "$tmp/zero_noise.check")
i=1
for ax in north east down; do
  check "zero noise: sigma $ax is 0" [ "$(sigma_of "$tmp/out/zero_noise/summary.csv" $ax)" = "0" ]
  cf=$(echo "$ned" | cut -d, -f$i | tr -d ' ')
  check "zero noise: mean $ax = check's within 1e-15 m" abs_below "$(awk -v a="$(mean_of "$tmp/out/zero_noise/summary.csv" $ax)" -v b="$cf" 'BEGIN { print a - b }')" 1e-15
  i=$((i + 1))
done

# ---- a 1/f band of eight decades through the filter bank (pink: filter) ----
# The reference is the exact linear 1σ of the same scene with the FFT
# generator and a 5400 s record (converged in the record length, see the
# scene): 400 iterations give σ to 1/√800 = 3.5 %, so 3 SE = 10.6 %, plus
# 2 % for bank against FFT (ins/PINK.md: within 1 %; measured +0.5..1.6 %).
run pink_eight_decades 400
check "8 decades: run exit 0" [ $rc -eq 0 ]
check "8 decades: finite outputs" no_nonfinite "$tmp/out/pink_eight_decades"
sed -e 's/record_s: 1000000/record_s: 5400/' -e 's/pink: filter/pink: fft/' \
  "$tmp/sc/pink_eight_decades.yaml" >"$tmp/sc/pink_eight_decades_fft.yaml"
"$exe" predict "$tmp/sc/pink_eight_decades_fft.yaml" >"$tmp/pink_fft.predict" 2>&1
check "8 decades: predict of the FFT twin exit 0" [ $? -eq 0 ]
i=2
for ax in north east down; do
  ref=$(awk -v c=$i '$1 == "all" { print $c }' "$tmp/pink_fft.predict")
  check "8 decades: sigma $ax = FFT twin's exact $ref m within 13 %" rel_close \
    "$(sigma_of "$tmp/out/pink_eight_decades/summary.csv" $ax)" "$ref" 0.13
  i=$((i + 1))
done
# Limits count what the generator allocates: tests/bad/run_memory.yaml (a
# 10^11-sample FFT record, refused) with pink: filter holds no record and runs.
printf 'trajectory: %s\niterations: 2\nimu: {gyro: {bis_dph: 5}}\nnoise: {record_s: 1000000, pre_period_s: 0.01, pink: %s}\n' \
  "$root/tests/bad/run_rate_100khz.csv" filter >"$tmp/sc/mem_filter.yaml"
"$exe" run "$tmp/sc/mem_filter.yaml" -o "$tmp/out/mem_filter" --threads 2 --quiet >/dev/null 2>"$tmp/mem_filter.err"
check "limits: 1e11-sample record with pink: filter runs" [ $? -eq 0 ]
sed 's/pink: filter/pink: fft/' "$tmp/sc/mem_filter.yaml" >"$tmp/sc/mem_fft.yaml"
"$exe" run "$tmp/sc/mem_fft.yaml" -o "$tmp/out/mem_fft" --threads 2 --quiet >/dev/null 2>"$tmp/mem_fft.err"
check "limits: the same with pink: fft refused (exit 2)" [ $? -eq 2 ]
check "limits: that names the FFT record" grep -q '1/f record of 100000000000 samples' "$tmp/mem_fft.err"

# ---- strapsim check: usage and bad input exit 2 and print no report ----
"$exe" check --help >"$tmp/ch.out" 2>&1
check "check --help exit 0" [ $? -eq 0 ]
check "strapsim --help names check" sh -c "'$exe' --help | grep -q '^  check '"
"$exe" check "$tmp/sc/none.yaml" >"$tmp/cb.out" 2>"$tmp/cb.err"
check "check of a missing scene exit 2" [ $? -eq 2 ]
check "check of a missing scene: no report" [ ! -s "$tmp/cb.out" ]
"$exe" check "$tmp/sc/zero_noise.yaml" --iterations x >"$tmp/cx.out" 2>&1
check "check --iterations x exit 2" [ $? -eq 2 ]
printf 'trajectory: %s\nmechanism: quaternion\neuler_singularity: stop\n' "$tmp/traj/rest_1h_1hz.csv" >"$tmp/sc/bad.yaml"
"$exe" check "$tmp/sc/bad.yaml" >"$tmp/cq.out" 2>"$tmp/cq.err"
check "check: euler_singularity with quaternion exit 2" [ $? -eq 2 ]
check "check: that names file and line" grep -q 'bad.yaml:3: euler_singularity' "$tmp/cq.err"

t_done
