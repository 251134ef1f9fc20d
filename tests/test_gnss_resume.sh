#!/bin/sh
# tests/test_gnss_resume.sh STRAPSIM SOURCE_ROOT - `run --resume` of a scene in navigation
# mode ekf_gnss (doc/gnss.md): a changed gnss: key between the run and its resume is
# refused, the unchanged scene resumes to the bytes of a straight run.
#
# Known answers: the driver merges blocks of 50 iterations in block order and a checkpoint
# holds the exact bits after whole blocks (montecarlo/engine/mc_run.h), so a run of 50
# resumed to 100 gives the CSVs of a straight run of 100 byte for byte (cmp, no
# tolerance), the hand-over file gnss_handover.csv included. A refused resume exits 2,
# names what changed, leaves the checkpoint as it was and writes no summary.csv. Cases:
#   - a gnss: key edited in the scene (rate_hz 5 -> 10 Hz): refused, the scene named;
#   - the same change as --set on the resume: refused (a resume takes the overrides of
#     the checkpoint);
#   - a run started with --set gnss.latency_s=0.1 and its scene edited to another gnss:
#     value: refused; resumed as it was: the straight run with that override.
# That every gnss: key (and outage_s) enters the checkpoint's model hash, and that a scene
# without gnss: keeps its hash, is tests/test_ckpt_gnss.c.
# The drive: 10 s at 100 km/h with a lane change, then a 4 s stop, at 100 Hz (1401
# samples): about 60 iterations per second on 2 threads.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/lib_gnss.sh"
t_setup gnss_resume "$@"
cd "$tmp" || exit 1
short_drive
cat >g.yaml <<'YAML'
trajectory: drive.csv
iterations: 100
seed: 3
imu:
  gyro: {arw_mdps_rthz: 5, bis_dph: 5}
  accel: {vrw_ug_rthz: 200, bis_ug: 50}
navigation: {mode: ekf_gnss}
gnss: {preset: dgnss, lever_arm_m: [1.0, 0.0, -1.2], gaps_s: [4, 5]}
outage_s: 10
outputs: [error_vs_time, summary]
YAML
cp g.yaml g.keep
run() { "$S" run "$@" -q >last.out 2>last.err </dev/null; }
same_csvs() { same_run_csvs "$1" "$2" && cmp -s "$1/gnss_handover.csv" "$2/gnss_handover.csv"; }
bad_resume() { bad_resume_of run summary.csv "$@"; }

run g.yaml -o ref -t 2
check "straight 100 runs ($(head -c 200 last.err))" [ -s ref/summary.csv ]
run g.yaml -o part -n 50 -t 2
check "a run of 50 checkpoints 1 whole block" [ "$(blocks_of part)" -eq 1 ]
rm -f part/summary.csv part/error_vs_time.csv part/gnss_handover.csv

sed 's/preset: dgnss,/preset: dgnss, rate_hz: 10,/' g.keep >g.yaml
bad_resume "gnss.rate_hz edited in the scene: refused" \
    "part/strapsim.ckpt: the scene $tmp/g.yaml has changed since the checkpoint" part -n 100
cp g.keep g.yaml
bad_resume "--set gnss.rate_hz=10 on the resume: refused" \
    "--set gnss.rate_hz=10 differs from the checkpoint's overrides (none)" part -n 100 \
    --set gnss.rate_hz=10
run --resume part -n 100 -t 1
check "the same scene: resumed ($(head -c 200 last.err))" [ -s part/summary.csv ]
check "50 resumed to 100 = straight 100 (gnss_handover.csv too)" same_csvs part ref

run g.yaml -o sref -t 2 --set gnss.latency_s=0.1
run g.yaml -o spart -n 50 -t 2 --set gnss.latency_s=0.1
check "with --set: a run of 50 checkpoints 1 whole block" [ "$(blocks_of spart)" -eq 1 ]
rm -f spart/summary.csv spart/error_vs_time.csv spart/gnss_handover.csv
sed 's/gaps_s: \[4, 5\]/gaps_s: [4, 6]/' g.keep >g.yaml
bad_resume "gnss.gaps_s edited under a --set run: refused" \
    "spart/strapsim.ckpt: the scene $tmp/g.yaml has changed since the checkpoint" spart -n 100
cp g.keep g.yaml
run --resume spart -n 100 -t 1
check "with --set: resumed ($(head -c 200 last.err))" [ -s spart/summary.csv ]
check "with --set: 50 resumed to 100 = straight 100 with the override" same_csvs spart sref
check "the override moved the numbers (the case can fail)" \
    sh -c '! cmp -s sref/summary.csv ref/summary.csv'
t_done
