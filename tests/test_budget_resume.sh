#!/bin/sh
# test_budget_resume.sh - end-to-end: a budget interrupted by signals and
# resumed writes the same budget files as one run straight through.
#
#   sh tests/test_budget_resume.sh STRAPSIM_EXE SOURCE_ROOT
#
# Expected values come from an uninterrupted budget of the same scene and
# seed: each configuration's blocks of 50 iterations merge strictly in block
# order (montecarlo/engine/mc_run.h) and its checkpoint holds the exact bits
# of the total after whole blocks (montecarlo/engine/mc_checkpoint.h), so
# budget.csv and budget_vs_time.csv must be the same bytes (cmp, no
# tolerance). convergence.csv carries wall times and is not compared; its
# iterations and sigmas of the configurations finished before the first stop
# are. Cases:
#   - a budget on 2 threads stopped by SIGINT once configuration 2 of 7 has
#     checkpointed (so configuration 1 is finished), resumed on 1 thread and
#     stopped by SIGTERM once configuration 4 has, resumed on 3 threads to
#     the end, against a straight budget on 1 thread; while stopped, the
#     directory holds the checkpoints and no CSV;
#   - SIGHUP exits 129;
#   - bad resumes exit 2 with a message naming what differs and leave the
#     checkpoint as it was: a changed scene, another --iterations, another
#     --seed, a changed byte (checksum), a truncated configuration file,
#     no checkpoint, SCENE beside --resume, a --set that is not the
#     checkpoint's.
# The scene has white noise only (6 terms + all = 7 configurations of 200
# iterations, 4 blocks each) to keep it to a few seconds.
# Prints "ok NAME" / "FAIL NAME: why" per case, then "N passed, M failed".

set -u
. "$(dirname "$0")/lib.sh"
t_setup budget_resume "$@"

same_budget() { # DIR_A DIR_B: budget.csv and budget_vs_time.csv identical byte for byte
    cmp -s "$1/budget.csv" "$2/budget.csv" && cmp -s "$1/budget_vs_time.csv" "$2/budget_vs_time.csv"
}
rows_of() { # DIR: configurations listed in DIR's budget.ckpt (0: none)
    n=$(grep -c '^row: ' "$1/budget.ckpt" 2>/dev/null)
    echo "${n:-0}"
}
# wait_rows DIR N PID: wait until DIR's index lists >= N configurations (or PID ended)
wait_rows() { t_wait "$3" 120 t_at_least "$2" rows_of "$1"; }
budget() { "$exe" budget "$@" --quiet >"$tmp/last.out" 2>"$tmp/last.err" </dev/null; }

scene=$tmp/scene.yaml
traj=$root/trajectories/aggressive_in_lane_stop_10s.csv
{
    echo "name: budget resume test"
    echo "trajectory: $(yaml_quote "$traj")"
    echo "iterations: 200"
    echo "seed: 7"
    echo "imu:"
    echo "  gyro: {arw_mdps_rthz: 5}"
    echo "  accel: {vrw_ug_rthz: 200}"
} >"$scene"

budget "$scene" -o "$tmp/ref" --threads 1
check "straight budget runs" [ $? -eq 0 ]
check "straight budget: 7 configurations in its checkpoint" [ "$(rows_of "$tmp/ref")" -eq 7 ]

# ---- interrupted twice and resumed ----------------------------------------
# a background job starts with SIGINT and SIGQUIT ignored (POSIX), which strapsim keeps
env --default-signal=INT,QUIT "$exe" budget "$scene" -o "$tmp/int" --threads 2 --quiet >"$tmp/i1.out" 2>"$tmp/i1.err" </dev/null &
pid=$!
wait_rows "$tmp/int" 2 $pid
t_stop INT $pid
check "SIGINT: exit 130 (128 + SIGINT)" [ $rc -eq 130 ]
check "SIGINT: message names the checkpoint" \
    grep -q "interrupted by signal 2 after .* of 7 configurations; checkpoint in .*budget.ckpt" \
    "$tmp/i1.err"
check "SIGINT: message says how to continue" grep -q "continue with: strapsim budget --resume" \
    "$tmp/i1.err"
r1=$(rows_of "$tmp/int")
check "SIGINT: index lists 2 .. 6 configurations ($r1)" [ "$r1" -ge 2 ] && [ "$r1" -lt 7 ]
check "SIGINT: no CSV written" [ ! -e "$tmp/int/budget.csv" ] && [ ! -e "$tmp/int/budget_vs_time.csv" ]
check "SIGINT: no temporary left" [ -z "$(ls -A "$tmp/int" | grep '^\.strapsim\.\|^\.budget')" ]
# the first configuration was finished before the stop: its convergence rows are final
sed -n '/^row: 0 /,/^row: 1 /p' "$tmp/int/budget.ckpt" | grep -c '^tenth: ' >"$tmp/t0"
check "SIGINT: configuration 1 has its 10 tenths" [ "$(cat "$tmp/t0")" -eq 10 ]

"$exe" budget --resume "$tmp/int" --threads 1 --quiet >"$tmp/i2.out" 2>"$tmp/i2.err" </dev/null &
pid=$!
wait_rows "$tmp/int" $((r1 + 2 > 6 ? 6 : r1 + 2)) $pid
t_stop TERM $pid
# the resumed budget may have reached its end before the signal when r1 was 6
if [ "$r1" -lt 5 ]; then
    check "SIGTERM on the resumed budget: exit 143" [ $rc -eq 143 ]
    check "SIGTERM: the index moved on" [ "$(rows_of "$tmp/int")" -gt "$r1" ]
else
    check "resumed budget: exit 143 or 0" [ $rc -eq 143 ] || [ $rc -eq 0 ]
fi
budget --resume "$tmp/int" --threads 3
check "second resume runs to the end" [ $? -eq 0 ]
check "interrupted twice and resumed = uninterrupted (budget.csv, budget_vs_time.csv)" \
    same_budget "$tmp/int" "$tmp/ref"
# convergence.csv: all but wall_s (column 5) of configuration 1 (gyro_x_arw, the first term)
grep '^gyro_x_arw,' "$tmp/ref/convergence.csv" | cut -d, -f1-4,6- >"$tmp/c_ref"
grep '^gyro_x_arw,' "$tmp/int/convergence.csv" | cut -d, -f1-4,6- >"$tmp/c_int"
check "convergence of configuration 1: 10 rows" [ "$(wc -l <"$tmp/c_ref")" -eq 10 ]
check "convergence of configuration 1 as uninterrupted" cmp -s "$tmp/c_ref" "$tmp/c_int"
budget --resume "$tmp/int" --threads 2
check "resuming a finished budget writes it again, the same" same_budget "$tmp/int" "$tmp/ref"

env --default-signal=HUP "$exe" budget "$scene" -o "$tmp/hup" --threads 1 --quiet >/dev/null 2>"$tmp/h.err" </dev/null &
pid=$!
wait_rows "$tmp/hup" 1 $pid
kill -HUP $pid 2>/dev/null
wait $pid
check "SIGHUP: exit 129" [ $? -eq 129 ]

# ---- bad resumes: exit 2, checkpoint untouched -----------------------------
bad_resume() { bad_resume_of budget budget.csv "$@"; } # NAME WANT DIR ARGS...
mk() { # NAME: a copy of the interrupted (SIGHUP) budget's directory
    rm -rf "$tmp/$1"
    cp -r "$tmp/hup" "$tmp/$1"
}
mk iter
bad_resume "another --iterations refused" "200 iterations (expected 7 x 250" "$tmp/iter" -n 250
mk seed
bad_resume "another --seed refused" "seed 8 differs from the checkpoint's 7" "$tmp/seed" -s 8
mk sum
sed -i 's/^iterations: 200$/iterations: 150/' "$tmp/sum/budget.ckpt"
bad_resume "edited index refused (checksum)" "budget.ckpt: checksum missing or wrong" "$tmp/sum"
mk trunc
head -c 500 "$tmp/hup/budget_00.ckpt" >"$tmp/trunc/budget_00.ckpt"
bad_resume "truncated configuration file refused" "budget_00.ckpt" "$tmp/trunc"
# resum DIR FILE SED-EXPRESSION: DIR/FILE edited by sed, its last line "checksum: HEX" made
# anew (FNV-1a 64 of the bytes before it, as mc_ckpt_fnv1a64), so that the reader gets past the
# checksum and judges the edited line itself
resum() {
    sed -i "$3" "$1/$2" && python3 - "$1/$2" <<'PY'
import sys
path = sys.argv[1]
text = open(path, "rb").read()
body = text[: text.rstrip(b"\n").rfind(b"\n") + 1]
h = 0xCBF29CE484222325
for c in body:
    h = ((h ^ c) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
open(path, "wb").write(body + b"checksum: %016x\n" % h)
PY
}
mk conf
resum "$tmp/conf" budget.ckpt 's/^configurations: 7$/configurations: 0/'
bad_resume "index: configurations out of range, at its line" \
    "budget.ckpt:2: expected 'configurations: N' with N from 1 to 201" "$tmp/conf"
mk row
resum "$tmp/row" budget.ckpt 's/^row: 0 [0-9]* /row: 0 99 /'
bad_resume "index: a row's blocks out of range, at its line" \
    "budget.ckpt:4: expected 'row: 0 BLOCKS TENTHS' (blocks 0 .. 4, tenths 0 .. 10)" "$tmp/row"
mk header
resum "$tmp/header" budget_00.ckpt 's/^seed: 7$/seed: x7/'
bad_resume "configuration file: a bad header value, at its line" \
    "budget_00.ckpt:8: seed: 'x7' (expected a non-negative whole number)" "$tmp/header"
mkdir -p "$tmp/empty"
bad_resume "no checkpoint refused" "empty: no budget checkpoint (budget.ckpt): an aided-mode budget keeps none" \
  "$tmp/empty"
budget "$scene" --resume "$tmp/hup"
check "SCENE with --resume: exit 2" [ $? -eq 2 ]
budget --resume "$tmp/hup" --set seed=3
check "--set with --resume: exit 2" [ $? -eq 2 ]
check "--set with --resume: names both" \
    grep -qF -- "--set seed=3 differs from the checkpoint's overrides (none)" "$tmp/last.err"
# last: the scene itself changes (every checkpoint of it is refused from now on)
echo "# changed" >>"$scene"
bad_resume "changed scene refused" "has changed since the checkpoint" "$tmp/hup"

t_done
