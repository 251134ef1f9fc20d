#!/bin/sh
# Golden outputs: short deterministic runs of the scenes of tests/golden/scenes/
# (free inertial heading north, with the Euler hand-over, every noise kind;
# free inertial on a road heading 37° with a lane change; dead reckoning; the
# EKF on that rotated road) through run, predict, budget, allan and modes,
# compared with the files committed in tests/golden/expected/. They guard
# refactors: a change that moves a number fails here, and its commit must say
# why and regenerate the files.
#
#   sh tests/test_golden.sh STRAPSIM_EXE SOURCE_ROOT           compare
#   sh tests/test_golden.sh STRAPSIM_EXE SOURCE_ROOT --update  rewrite expected/
#
# GOLDEN_THREADS=N runs with N worker threads (default 2): the expected files
# are the same for any N.
#
# Tolerance: none by default. The build has no FMA contraction
# (-ffp-contract=off project-wide), the random streams are counter-based
# (Philox, keyed by seed and iteration) and the statistics are merged in
# block order, so on one platform (x86-64, glibc, the Debian 12 toolchain)
# the outputs are the same bytes for any thread count. What may
# legitimately move them: a different libm (exp/log/sqrt outside the
# project's own kernels), FFTW choosing another algorithm (another FFTW
# version; the plans are FFTW_ESTIMATE), another compiler's constant folding.
# For those, GOLDEN_RTOL=1e-9 compares every number with that relative
# tolerance (absolute below 1e-300) and all other text exactly.
#
# What is compared (wall times, rates and the thread count are removed: they
# are the only fields that depend on the machine or the options):
#   run      its stdout and stderr (the table, the mode's notes), summary.csv,
#            every 50th row and the last of error_vs_time.csv and, for the EKF,
#            of ekf_consistency.csv
#   predict  the table on stdout, or the refusal and its exit status where the
#            mode has no exact prediction (the EKF)
#   budget   the table on stdout, budget.csv, every 100th row of
#            budget_vs_time.csv, convergence.csv without its wall_s column
#   allan    (wide scene only) allan.csv and every 10th row of psd.csv
#   modes    (EKF scene only) the table on stdout, every 50th row of modes.csv,
#            modes_budget.csv
exe=$1
root=$2
update=${3:-}
golden="$root/tests/golden"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
threads=${GOLDEN_THREADS:-2}
pass=0
fail=0

# strip_times: "2.41 s" -> "T s" (wall times of the table headers and convergence lines)
strip_times() { sed -E 's/[0-9]+(\.[0-9]+)? s([,)]|$)/T s\2/g'; }
# strip_rate: the run line's thread count, wall time and iterations per second
strip_rate() { sed -E 's/, [0-9]+ threads?, /, N threads, /; s/[0-9.]+ s \([0-9.]+ iterations\/s\)/T s (R iterations\/s)/'; }
# strip_root: the scene's path in messages, relative to tests/golden/
strip_root() { sed "s#$golden/##g"; }
# every N: the header, every N-th data row and the last
every() { awk -v n="$1" 'NR == 1 || (NR - 2) % n == 0 { print; last = NR } { l = $0 } END { if (NR != last) print l }'; }
# no_wall: drop the wall_s column of convergence.csv
no_wall() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_s") w = i }
           { s = ""; for (i = 1; i <= NF; i++) if (i != w) s = s (s == "" && i == 1 ? "" : ",") $i; print s }'
}

produce() { # SCENE-NAME OUTDIR: the compared files of one scene into OUTDIR
  sc="$golden/scenes/$1.yaml"
  out=$2
  mkdir -p "$out"
  "$exe" run "$sc" -o "$tmp/$1.run" --threads "$threads" --quiet >"$tmp/$1.run.txt" 2>&1 ||
    echo "run exit $?" >>"$out/errors.txt"
  strip_rate <"$tmp/$1.run.txt" | strip_times | strip_root | grep -v '^outputs in' >"$out/run.txt"
  cp "$tmp/$1.run/summary.csv" "$out/summary.csv" 2>/dev/null
  every 50 <"$tmp/$1.run/error_vs_time.csv" >"$out/error_vs_time.csv" 2>/dev/null
  if [ -f "$tmp/$1.run/ekf_consistency.csv" ]; then
    every 50 <"$tmp/$1.run/ekf_consistency.csv" >"$out/ekf_consistency.csv"
  fi
  "$exe" predict "$sc" >"$tmp/$1.predict.txt" 2>&1
  st=$?
  strip_times <"$tmp/$1.predict.txt" | strip_root >"$out/predict.txt"
  [ "$st" -eq 0 ] || echo "exit $st" >>"$out/predict.txt"
  "$exe" budget "$sc" -o "$tmp/$1.budget" --iterations 40 --threads "$threads" --quiet 2>&1 |
    strip_times | strip_root | grep -v '^outputs in' >"$out/budget.txt"
  cp "$tmp/$1.budget/budget.csv" "$out/budget.csv" 2>/dev/null
  every 100 <"$tmp/$1.budget/budget_vs_time.csv" >"$out/budget_vs_time.csv" 2>/dev/null
  no_wall <"$tmp/$1.budget/convergence.csv" >"$out/convergence.csv" 2>/dev/null
  if [ "$1" = wide_library_filter ]; then
    "$exe" allan "$sc" -o "$tmp/$1.allan" -d 3600 2>&1 | grep -v '^outputs in' >"$out/allan.txt"
    cp "$tmp/$1.allan/allan.csv" "$out/allan.csv" 2>/dev/null
    every 10 <"$tmp/$1.allan/psd.csv" >"$out/psd.csv" 2>/dev/null
  fi
  if [ "$1" = ekf ]; then
    # the three modes on the EKF scene's IMU and odometry, a short EKF budget
    "$exe" modes "$sc" -o "$tmp/$1.modes" -n 40 --ekf-budget-iterations 20 --threads "$threads" -q 2>&1 |
      grep -v '^outputs in' >"$out/modes.txt"
    every 50 <"$tmp/$1.modes/modes.csv" >"$out/modes.csv" 2>/dev/null
    cp "$tmp/$1.modes/modes_budget.csv" "$out/modes_budget.csv" 2>/dev/null
  fi
}

# same EXPECTED ACTUAL: exactly, or every number within GOLDEN_RTOL
same() {
  if [ -z "${GOLDEN_RTOL:-}" ]; then
    cmp -s "$1" "$2"
    return
  fi
  awk -v rtol="$GOLDEN_RTOL" -v f2="$2" '
    function isnum(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
    function near(a, b,  d, m) { d = a - b; if (d < 0) d = -d; m = (a < 0 ? -a : a); if ((b < 0 ? -b : b) > m) m = (b < 0 ? -b : b); return d <= rtol * m || d < 1e-300 }
    {
      if ((getline l2 < f2) <= 0) exit 1
      n1 = split($0, a, /[ ,\[\]()|]+/); n2 = split(l2, b, /[ ,\[\]()|]+/)
      if (n1 != n2) exit 1
      for (i = 1; i <= n1; i++) if (a[i] != b[i] && !(isnum(a[i]) && isnum(b[i]) && near(a[i] + 0, b[i] + 0))) exit 1
    }
    END { if ((getline l2 < f2) > 0) exit 1 }' "$1"
}

for f in "$golden"/scenes/*.yaml; do
  name=$(basename "$f" .yaml)
  if [ "$update" = --update ]; then
    rm -rf "$golden/expected/$name"
    produce "$name" "$golden/expected/$name"
    echo "wrote $golden/expected/$name"
    continue
  fi
  produce "$name" "$tmp/$name"
  if [ -f "$tmp/$name/errors.txt" ]; then
    fail=$((fail + 1))
    echo "FAIL $name: $(cat "$tmp/$name/errors.txt")"
  fi
  for e in "$golden/expected/$name"/*; do
    file=$(basename "$e")
    if same "$e" "$tmp/$name/$file"; then
      pass=$((pass + 1))
      echo "ok $name/$file"
    else
      fail=$((fail + 1))
      echo "FAIL $name/$file differs from tests/golden/expected/$name/$file:"
      diff "$e" "$tmp/$name/$file" | head -n 20
    fi
  done
done
[ "$update" = --update ] && exit 0
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
