#!/bin/sh
# tests/test_progress.sh STRAPSIM ROOT - progress of long jobs when stderr is
# a file (a batch log): a line every --progress-s with the time left, a
# last line at 100 %, nothing with -q or --progress-s 0, and budget's lines
# naming the configuration that runs ("budget 2/13 gyro x BIS").
# Known answers: the iteration counts are whole blocks of 50 (mc_run.h) up
# to the total; the time left printed is elapsed × left / done, so it is
# positive before the end and absent at 100 %.
. "$(dirname "$0")/lib.sh"
t_setup progress "$@"
cd "$tmp" || exit 1
scene=$root/tests/golden/scenes/inlane.yaml

"$S" run "$scene" -n 200 -t 1 -o r --progress-s 0.001 >/dev/null 2>r.err
if awk '
    /^  [0-9]+\/200 iterations \( *[0-9]+ %\), [0-9.]+ s/ {
        split($1, a, "/"); n = a[1]
        if (n % 50 != 0 || n < last) bad = 1
        if (n < 200 && $0 !~ /about [0-9]+ s left$/) bad = 1
        if (n == 200 && $0 ~ /left/) bad = 1
        last = n; lines++; next }
    { bad = 1 }
    END { exit !(lines >= 2 && last == 200 && !bad) }' r.err; then
    ok "run: progress lines with the time left, last at 100 %"
else
    not_ok "run: progress lines with the time left, last at 100 %" "$(cat r.err)"
fi
for opt in -q "--progress-s 0"; do
    # shellcheck disable=SC2086 # the option and its value
    "$S" run "$scene" -n 100 -o q $opt >/dev/null 2>q.err
    if [ ! -s q.err ]; then ok "run $opt: no progress"; else not_ok "run $opt: no progress" "$(cat q.err)"; fi
done
# the default (10 s) prints nothing for a run of a few seconds
"$S" run "$scene" -n 100 -o d >/dev/null 2>d.err
if [ ! -s d.err ]; then ok "a short run prints no progress line"; else not_ok "a short run prints no progress line" "$(cat d.err)"; fi
"$S" budget "$scene" -n 100 -o b --progress-s 0.001 >/dev/null 2>b.err
if grep -q '^  budget 1/[0-9]* [a-z].*: 100/100 iterations (100 %)' b.err &&
    grep -q '^  budget \([0-9]*\)/\1 all terms: 100/100 iterations (100 %)' b.err; then
    ok "budget: each configuration named"
else
    not_ok "budget: each configuration named" "$(cat b.err)"
fi
"$S" run "$scene" --progress-s -1 >/dev/null 2>bad.err
if grep -qF -- "--progress-s expects seconds from 0 to 86400" bad.err; then
    ok "--progress-s refuses a negative interval"
else
    not_ok "--progress-s refuses a negative interval" "$(cat bad.err)"
fi
t_done
