#!/bin/sh
# test_output_targets.sh - end-to-end: what a writer does with the path it is
# given (doc/robustness.md, "What an output replaces"). Every case failed
# before the rule (the behaviour then in brackets).
#
#   sh tests/test_output_targets.sh STRAPSIM_EXE SOURCE_ROOT
#
# Cases, for import -o, generate -o, imu -o and allan --write-scene:
#   - a character device at the path (a private `mknod` in the scratch
#     directory, never a /dev path; a FIFO where mknod is not permitted),
#     a FIFO, a directory: exit 2 before the
#     work, a message naming the path and its kind, the node still there and
#     no temporary left [replaced by a regular file, exit 0; the directory:
#     the work done, then exit 1];
#   - a symbolic link to a file in another directory: exit 0, the link
#     still a link, its target holds the output [the link replaced];
#   - a symbolic link to a character device: refused, both kept [the link
#     replaced];
#   - a symbolic link to /proc/self/fd/3, the writer's fd 3 open on a
#     scratch file deleted before it runs (what /dev/stdout is to strapsim,
#     whose stdout is a held temporary file): refused [a file "NAME
#     (deleted)" created beside it].
# and for run -o DIR: a character device named summary.csv in DIR refused
# up front; one named .strapsim.lock refused and kept [removed when the
# run let go of its lock]; summary.csv a link, on a first run and on a re-run through the
# staging directory, keeps the link and writes its target.
# Prints "ok NAME" / "FAIL NAME: why" per case, then "N passed, M failed".
set -u
. "$(dirname "$0")/lib.sh"
t_setup targets "$@"

scene=$tmp/scene.yaml
{
    echo "name: output targets"
    echo "trajectory: $(yaml_quote "$root/trajectories/aggressive_in_lane_stop_10s.csv")"
    echo "iterations: 20"
    echo "seed: 3"
    echo "imu:"
    echo "  gyro: {arw_mdps_rthz: 5, bis_dph: 5}"
    echo "  accel: {vrw_ug_rthz: 200, bis_ug: 50}"
    echo "outputs: [summary]"
} >"$scene"
{
    echo "t_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,yaw_deg"
    awk 'BEGIN { for (i = 0; i < 50; i++) printf "%.2f,%.9f,9.1,300,0,0,0\n", i * 0.01, 48.7 + i * 0.01 * 10 / 111200 }'
} >"$tmp/geo.csv"
cp "$root/trajectories/maneuvers/aggressive_in_lane_stop.yaml" "$tmp/m.yaml"
"$exe" imu "$scene" --iteration 1 -o "$tmp/log.csv" >/dev/null 2>&1 ||
    not_ok "setup: imu log" "exit $?"

# writer NAME OUT: run writer NAME with output path OUT (its output in d/)
writer() {
    case $1 in
    import) "$exe" import "$tmp/geo.csv" -o "$2" -q ;;
    generate) "$exe" generate "$tmp/m.yaml" -o "$2" ;;
    imu) "$exe" imu "$scene" --iteration 1 -o "$2" ;;
    allan) "$exe" allan --log "$tmp/log.csv" -o "$tmp/d/allan_out" --write-scene "$2" ;;
    esac >/dev/null 2>"$tmp/err" </dev/null
}
# node PATH: a character device (the null device's numbers, private to the scratch
# directory); a FIFO where mknod is not permitted (not root), also not a regular file
node() { mknod "$1" c 1 3 2>/dev/null || mkfifo "$1"; }
is_node() { [ -c "$1" ] || [ -p "$1" ]; }
kind='is \(a character device\|a FIFO\)'
# no_temporary DIR: no temporary of strapsim in DIR
no_temporary() { [ -z "$(ls -A "$1" | grep '\.strapsim-')" ]; }

for w in import generate imu allan; do
    rm -rf "$tmp/d" "$tmp/other"
    mkdir "$tmp/d" "$tmp/other"
    node "$tmp/d/null"
    writer $w "$tmp/d/null"
    rc=$?
    check "$w -o a character device: exit 2 (got $rc)" [ $rc -eq 2 ]
    check "$w -o a character device: still one" is_node "$tmp/d/null"
    check "$w -o a character device: message" \
        grep -q "$tmp/d/null: $kind, not replaced" "$tmp/err"
    check "$w -o a character device: no temporary" no_temporary "$tmp/d"
    mkfifo "$tmp/d/fifo"
    writer $w "$tmp/d/fifo"
    rc=$?
    check "$w -o a FIFO: exit 2, still a FIFO" [ $rc -eq 2 ] && [ -p "$tmp/d/fifo" ]
    mkdir "$tmp/d/dir"
    writer $w "$tmp/d/dir"
    rc=$?
    check "$w -o a directory: exit 2 (got $rc)" [ $rc -eq 2 ]
    check "$w -o a directory: message" grep -q "$tmp/d/dir: .*is a directory" "$tmp/err"
    echo "old" >"$tmp/other/target"
    ln -s ../other/target "$tmp/d/link"
    writer $w "$tmp/d/link"
    rc=$?
    check "$w -o a symbolic link: exit 0 (got $rc: $(head -c 200 "$tmp/err" | tr "\n" " "))" [ $rc -eq 0 ]
    check "$w -o a symbolic link: still the link" [ -L "$tmp/d/link" ]
    check "$w -o a symbolic link: its target written" \
        sh -c '[ "$(wc -l <"$1")" -gt 3 ]' - "$tmp/other/target"
    check "$w -o a symbolic link: no temporary" no_temporary "$tmp/other"
    ln -s ../d/null "$tmp/other/devlink"
    writer $w "$tmp/other/devlink"
    rc=$?
    check "$w -o a link to a device: exit 2, both kept" \
        [ $rc -eq 2 ] && [ -L "$tmp/other/devlink" ] && is_node "$tmp/d/null"
    check "$w -o a link to a device: message names the target" \
        grep -q "the target of the link, .*d/null, $kind" "$tmp/err"
    # a link of /proc to an open file that was deleted (as /dev/stdout is, to whatever
    # strapsim's stdout is): fd 3 of the writer, on a scratch file removed before it runs
    exec 3>"$tmp/d/gone"
    rm "$tmp/d/gone"
    ln -s /proc/self/fd/3 "$tmp/d/fdlink"
    writer $w "$tmp/d/fdlink"
    rc=$?
    exec 3>&-
    check "$w -o a link to a deleted open file: exit 2 (got $rc)" [ $rc -eq 2 ]
    check "$w -o a link to a deleted open file: message" \
        grep -q "fdlink: a link to an open or deleted file" "$tmp/err"
    check "$w -o a link to a deleted open file: nothing created" \
        sh -c '[ -z "$(ls -A "$1" | grep deleted)" ] && [ -L "$1/fdlink" ]' - "$tmp/d"
done

# ---- output directories ----------------------------------------------------
rm -rf "$tmp/d" "$tmp/other"
mkdir "$tmp/d" "$tmp/other"
node "$tmp/d/summary.csv"
"$exe" run "$scene" -o "$tmp/d" -q >/dev/null 2>"$tmp/err" </dev/null
rc=$?
check "run -o DIR, DIR/summary.csv a device: exit 2 (got $rc)" [ $rc -eq 2 ]
check "run -o DIR, DIR/summary.csv a device: still one" is_node "$tmp/d/summary.csv"
check "run -o DIR, DIR/summary.csv a device: message" \
    grep -q "summary.csv: $kind, not replaced" "$tmp/err"
check "run -o DIR, DIR/summary.csv a device: no checkpoint written" [ ! -e "$tmp/d/mc.ckpt" ]
rm -f "$tmp/d/summary.csv"
node "$tmp/d/.strapsim.lock"
"$exe" run "$scene" -o "$tmp/d" -q >/dev/null 2>"$tmp/err" </dev/null
rc=$?
check "run -o DIR, DIR/.strapsim.lock a device: exit 2 (got $rc)" [ $rc -eq 2 ]
check "run -o DIR, DIR/.strapsim.lock a device: kept" is_node "$tmp/d/.strapsim.lock"
rm -f "$tmp/d/.strapsim.lock"
ln -s ../other/summary.csv "$tmp/d/summary.csv"
"$exe" run "$scene" -o "$tmp/d" -q >/dev/null 2>"$tmp/err" </dev/null
rc=$?
check "run -o DIR, summary.csv a link: exit 0 (got $rc: $(head -c 200 "$tmp/err" | tr "\n" " "))" [ $rc -eq 0 ]
check "run -o DIR, summary.csv a link: still the link" [ -L "$tmp/d/summary.csv" ]
check "run -o DIR, summary.csv a link: its target written" grep -q '^axis,t_s' "$tmp/other/summary.csv"
rm -f "$tmp/other/summary.csv"
"$exe" run "$scene" -o "$tmp/d" -q >/dev/null 2>"$tmp/err" </dev/null
rc=$?
check "run -o DIR again (staged), summary.csv a link: exit 0 (got $rc: $(head -c 200 "$tmp/err" | tr "\n" " "))" [ $rc -eq 0 ]
check "run -o DIR again (staged): still the link" [ -L "$tmp/d/summary.csv" ]
check "run -o DIR again (staged): its target written" grep -q '^axis,t_s' "$tmp/other/summary.csv"
t_done
