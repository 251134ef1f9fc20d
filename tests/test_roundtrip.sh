#!/bin/sh
# test_roundtrip.sh - end-to-end: every file strapsim writes reads back.
#
#   sh tests/test_roundtrip.sh STRAPSIM_EXE SOURCE_ROOT
#
# Each writer's output is given to the reader that takes it, which must
# accept it (exit 0): `generate` -> a scene's trajectory (check); `import`
# of a 100 Hz log -> a scene's trajectory (check); `imu` -> `allan --log`;
# `allan --write-scene` -> a scene's imu: include (check); `run`'s CSVs ->
# `plot` (every figure drawn, with gnuplot). An import that exits 0 with a
# file every run refuses (a log in milliseconds: 0.1 Hz) was the defect;
# such a log must now fail at import, never after it.
# Prints "ok NAME" or "FAIL NAME: why" per case, then "N passed, M failed".

set -u

. "$(dirname "$0")/lib.sh"
t_setup roundtrip "$@"
cd "$tmp" || exit 1

# step NAME CMD...: CMD exits 0.
step() {
    name=$1
    shift
    if "$@" >"$tmp/stdout" 2>"$tmp/stderr" </dev/null; then
        ok "$name"
    else
        not_ok "$name" "exit $? ($(head -c 300 "$tmp/stderr"))"
    fi
}

imu=$root/scenarios/imu/bosch_bmi088.yaml
step "generate writes" "$exe" generate "$root/trajectories/maneuvers/aggressive_in_lane_stop.yaml" \
    -o gen.csv -q
printf 'trajectory: gen.csv\niterations: 4\nimu: %s\nnoise:\n  record_s: 20\n  pre_period_s: 1\n' \
    "$imu" >gen.yaml
printf 'outputs: [error_vs_time, summary, samples, convergence]\n' >>gen.yaml
step "generate reads back" "$exe" check gen.yaml

# a 2 s log at 100 Hz, 10 m/s east (lon step of 0.1 m at 48.7 deg: 0.1 / 73.5 km per deg)
awk 'BEGIN { print "t_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,yaw_deg";
             for (k = 0; k < 200; k++) printf "%g,48.7,%.10f,300,0,0,90\n", k * 0.01, 9.1 + k * 0.1 / 73500 }' \
    >log.csv
step "import writes" "$exe" import log.csv -o imp.csv -q
printf 'trajectory: imp.csv\niterations: 4\nnoise:\n  record_s: 10\n  pre_period_s: 1\n' >imp.yaml
step "import reads back" "$exe" check imp.yaml
# the same log in milliseconds: refused at import, nothing written
awk -F, 'NR == 1 { print; next } { $1 = $1 * 1000; print }' OFS=, log.csv >log_ms.csv
if "$exe" import log_ms.csv -o imp_ms.csv -q 2>"$tmp/stderr"; then
    not_ok "import of a millisecond log" "exit 0: wrote a trajectory no run takes"
elif ! grep -q "log_ms.csv:3: t_s: .*time stamps in milliseconds" "$tmp/stderr" || [ -e imp_ms.csv ]; then
    not_ok "import of a millisecond log" "$(head -c 300 "$tmp/stderr")"
else
    ok "import of a millisecond log"
fi

step "imu writes" "$exe" imu gen.yaml --iteration 1 -o imu.csv
step "imu reads back (allan --log)" "$exe" allan --log imu.csv -o allan
# allan --write-scene: what it writes must read back as an imu: include; a
# fit it cannot write (a value outside the key's bounds) is refused with no
# file at all
"$exe" allan --log imu.csv -o allan2 --write-scene allan_imu.yaml >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
printf 'trajectory: gen.csv\niterations: 4\nimu: allan_imu.yaml\nnoise:\n  record_s: 20\n  pre_period_s: 1\n' \
    >allan.yaml
if [ "$rc" -eq 0 ]; then
    step "allan --write-scene reads back" "$exe" check allan.yaml
elif [ "$rc" -eq 2 ] && grep -q "no scene written" "$tmp/stderr" && [ ! -e allan_imu.yaml ]; then
    ok "allan --write-scene refuses a fit it cannot write, writing nothing"
else
    not_ok "allan --write-scene" "exit $rc ($(head -c 300 "$tmp/stderr"))"
fi

step "run writes" "$exe" run gen.yaml -o run -q
if command -v gnuplot >/dev/null 2>&1; then
    step "run's CSVs read back (plot)" "$exe" plot run
    for f in error_vs_time birdseye; do
        [ -s "run/$f.svg" ] || not_ok "plot draws $f" "no run/$f.svg"
    done
else
    not_ok "run's CSVs read back (plot)" "gnuplot is not installed (.ci/setup installs gnuplot-nox)"
fi

t_done
