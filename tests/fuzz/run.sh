#!/bin/sh
# run.sh - run the libFuzzer targets of tests/fuzz for a bounded time.
#
#   sh tests/fuzz/run.sh [SECONDS|budget] [TARGET...]   (default: budget, all targets)
#
# Targets: traj (trajectory CSV reader), scene (scene YAML reader), ckpt
# (checkpoint reader), log (IMU-log reader), maneuver (maneuver YAML reader),
# geo (geodetic log of import), cov (initial covariance file), set (--set and
# --variant overrides), incl (a scene with its include files in a directory),
# bckpt (budget.ckpt), pct (strapsim.pct), cli (command-line number and list
# parsers), plot (what plot reads of a directory).
# Without SECONDS each target runs for its budget: 40 s for the first six,
# 30 s for the others, 7.5 min in all, so that CI's fuzz stage stays under 8
# minutes; with SECONDS every target runs that long. Builds them with clang/clang++ (-Dfuzz=true, ASan +
# UBSan, -fsanitize=fuzzer-no-link on every library) in $FUZZ_BUILD (default
# build-fuzz; a directory configured before with another compiler must be
# removed first), then runs each for SECONDS on a scratch corpus seeded from
# tests/fuzz/corpus/TARGET, the kept crash inputs tests/fuzz/regressions/TARGET
# and the shipped files (scenarios/*.yaml, the first 40 lines of every
# trajectories/*.csv, the bad-input catalogue tests/bad/). The checked-in
# corpus is not changed.
# A finding (crash, leak, UB, timeout) is written to
# tests/fuzz/regressions/TARGET/ — where the normal suite replays it from then
# on (fuzz_TARGET_replay) — and fails the run.
# Per target prints "fuzz TARGET: S s, N executions, K findings", then
# "N passed, M failed" (one per target).
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
secs=${1:-budget}
[ $# -gt 0 ] && shift
targets=${*:-traj scene ckpt log maneuver geo cov set incl bckpt pct cli plot}
build=${FUZZ_BUILD:-$root/build-fuzz}
case $secs in budget) ;; '' | *[!0-9]*)
    echo "usage: sh $0 [SECONDS|budget] [TARGET...]" >&2
    exit 2
    ;;
esac

if [ ! -f "$build/build.ninja" ]; then
    CC=clang CXX=clang++ meson setup "$build" "$root" --buildtype=debugoptimized -Dfuzz=true \
        -Db_sanitize=address,undefined -Db_lundef=false -Dc_args=-fsanitize=fuzzer-no-link \
        -Dcpp_args=-fsanitize=fuzzer-no-link \
        >"$build.setup.log" 2>&1 || {
        tail -n 30 "$build.setup.log"
        echo "fuzz: setup failed"
        echo "0 passed, 1 failed"
        exit 1
    }
fi
bins=""
for t in $targets; do bins="$bins fuzz_$t"; done
# shellcheck disable=SC2086 # one word per target
if ! meson compile -C "$build" $bins >"$build.compile.log" 2>&1; then
    tail -n 40 "$build.compile.log"
    echo "fuzz: build failed"
    echo "0 passed, 1 failed"
    exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/strapsim-fuzz.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM

# seed TARGET DIR: copy the seeds of TARGET into DIR
seed() {
    cp "$here/corpus/$1/"* "$2/" 2>/dev/null
    cp "$here/regressions/$1/"* "$2/" 2>/dev/null
    case $1 in
    traj)
        cp "$root"/tests/bad/traj_*.csv "$root"/tests/bad/run_*.csv "$2/"
        for f in "$root"/trajectories/*.csv; do # the head of each shipped trajectory
            head -n 40 "$f" >"$2/head_$(basename "$f")"
        done
        ;;
    scene) cp "$root"/scenarios/*.yaml "$root"/tests/bad/scene_*.yaml "$root"/tests/bad/run_*.yaml "$2/" ;;
    log) cp "$root"/tests/bad/log_*.csv "$2/" ;;
    maneuver) cp "$root"/trajectories/maneuvers/*.yaml "$root"/tests/bad/maneuver_*.yaml "$2/" ;;
    geo) cp "$root"/tests/bad/geo_*.csv "$2/" ;;
    cov) cp "$root"/tests/bad/initial_*.csv "$2/" ;;
    esac
    return 0
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
passed=0
failed=0
for t in $targets; do
    exe=$(find "$build" -name "fuzz_$t" -type f -perm -u+x | head -n 1)
    if [ -z "$exe" ]; then
        echo "FAIL fuzz $t: no binary fuzz_$t in $build"
        failed=$((failed + 1))
        continue
    fi
    mkdir -p "$work/$t" "$here/regressions/$t"
    seed "$t" "$work/$t"
    case $t in # the targets of another reader's format share its dictionary
    set | incl) d=scene ;;
    bckpt | pct) d=ckpt ;;
    *) d=$t ;;
    esac
    dict=""
    [ -f "$here/$d.dict" ] && dict="-dict=$here/$d.dict"
    t_secs=$secs
    if [ "$secs" = budget ]; then
        case $t in
        traj | scene | ckpt | log | maneuver | geo) t_secs=40 ;;
        *) t_secs=30 ;;
        esac
    fi
    log=$work/$t.log
    # -timeout: an input taking > 10 s is a finding; -rss_limit_mb: so is > 2 GB
    # shellcheck disable=SC2086 # $dict is one option or nothing
    "$exe" "$work/$t" $dict -max_total_time="$t_secs" -max_len=8192 -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$here/regressions/$t/" >"$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    took=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -n 1)
    found=$(grep -c -E '^==[0-9]+==ERROR|^SUMMARY: |Test unit written to' "$log")
    echo "fuzz $t: ${took:-?} s, ${execs:-?} executions, $([ $rc -eq 0 ] && echo 0 || echo "$found") findings"
    if [ $rc -eq 0 ]; then
        passed=$((passed + 1))
    else
        tail -n 60 "$log"
        echo "FAIL fuzz $t: exit $rc; input kept in tests/fuzz/regressions/$t/"
        failed=$((failed + 1))
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
