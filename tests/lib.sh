# tests/lib.sh - helpers shared by the end-to-end tests tests/test_*.sh
# (POSIX sh). Source it first thing:
#   . "$(dirname "$0")/lib.sh"
# Each test prints "ok NAME" / "FAIL NAME: why" per case and ends with
# t_done, which prints "N passed, M failed" and is the test's exit status.
# Safe under `set -u`.

passed=0
failed=0

# ok NAME / not_ok NAME WHY: count and print one case.
ok() {
    echo "ok $1"
    passed=$((passed + 1))
}
not_ok() {
    echo "FAIL $1: $2"
    failed=$((failed + 1))
}

# check NAME COMMAND...: passes when COMMAND succeeds.
check() {
    name=$1
    shift
    if "$@"; then ok "$name"; else not_ok "$name" "$*"; fi
}

# t_done: the summary line; succeeds when no case failed (the last command of a test).
t_done() {
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
}

# t_tmpdir NAME: a fresh directory in $tmp (strapsim-NAME.XXXXXX), removed on
# exit; a signal ends the test with status 1 (and the removal).
t_tmpdir() {
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/strapsim-$1.XXXXXX") || exit 1
    trap 'rm -rf "$tmp"' EXIT
    trap 'exit 1' HUP INT TERM
}

# t_args N ARGS-TEXT "$@": exactly N arguments, else "usage: sh $0 ARGS-TEXT"
# and exit 2.
t_args() {
    if [ $(($# - 2)) -ne "$1" ]; then
        echo "usage: sh $0 $2" >&2
        exit 2
    fi
}

# t_abs PATH: PATH made absolute against the current directory (not resolved).
t_abs() {
    case $1 in
    /*) echo "$1" ;;
    *) echo "$(pwd)/$1" ;;
    esac
}

# rel_close A B REL: |A - B| <= REL * |B| (A not empty).
rel_close() { awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= r * m) }'; }
# abs_below A BOUND: |A| < BOUND (A not empty).
abs_below() { awk -v a="$1" -v b="$2" 'BEGIN { if (a < 0) a = -a; exit !(a != "" && a < b) }'; }
# no_nonfinite DIR: no NaN or Inf in any CSV of DIR (and at least one CSV).
no_nonfinite() { ls "$1"/*.csv >/dev/null 2>&1 && ! grep -qiE 'nan|inf' "$1"/*.csv; }

# yaml_quote TEXT: TEXT as a single-quoted YAML scalar (' written as '').
yaml_quote() {
    printf "'%s'" "$(printf '%s' "$1" | sed "s/'/''/g")"
}

# scene_copy SRC DST [SED-ARGS...]: the scene SRC (of $root/scenarios or
# below) into DST, with the SED-ARGS applied first and then its relative
# `trajectory: ../(../)trajectories/` path made absolute ($root/trajectories/).
scene_copy() {
    src=$1
    dst=$2
    shift 2
    sed "$@" -e "s#^trajectory: \(\.\./\)*trajectories/#trajectory: $root/trajectories/#" \
        "$src" >"$dst"
}

# t_tier FULL QUICK: FULL, or QUICK when STRAPSIM_TEST_TIER=quick (the
# sanitizer run of .ci/run: fewer iterations for the slowest Monte-Carlo
# cases; tests/test_tier.h says why). Another value of the variable ends
# every test at once with status 2 (checked here, when lib.sh is sourced).
case ${STRAPSIM_TEST_TIER:-full} in
full | quick) ;;
*)
    echo "STRAPSIM_TEST_TIER: '$STRAPSIM_TEST_TIER' (expected quick or full)" >&2
    exit 2
    ;;
esac
t_tier() {
    if [ "${STRAPSIM_TEST_TIER:-full}" = quick ]; then echo "$2"; else echo "$1"; fi
}

# t_setup NAME "$@": the usual start of a test of the command line: exactly
# the two arguments STRAPSIM_EXE SOURCE_ROOT (else usage, exit 2), $exe (and
# $S, the shorter name some tests use) the first made absolute, $root the
# second resolved, and a fresh $tmp (t_tmpdir NAME).
# shellcheck disable=SC2034 # exe, S and root are for the test that sources this
t_setup() {
    t_setup_name=$1
    shift
    t_args 2 "STRAPSIM_EXE SOURCE_ROOT" "$@"
    exe=$(t_abs "$1")
    S=$exe
    root=$(cd "$2" && pwd) || exit 1
    t_tmpdir "$t_setup_name"
}
