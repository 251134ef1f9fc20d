# tests/lib_gnss.sh - the set-up shared by the end-to-end tests of navigation mode ekf_gnss on
# the shipped drive (test_gnss_cli.sh, test_gnss_sweep_cli.sh) and on a short one
# (test_gnss_resume.sh, test_stop_outputs.sh, test_modes_cli.sh), POSIX sh. Source it after
# lib.sh, then start with gnss_drive_setup:
#   . "$(dirname "$0")/lib.sh"
#   . "$(dirname "$0")/lib_gnss.sh"
#   gnss_drive_setup NAME GNSS-KEYS "$@"

# gnss_drive_setup NAME GNSS-KEYS "$@": t_setup NAME "$@", then in $tmp the shipped drive (120 s
# of cruise with lane changes, then the in-lane stop; 26001 samples at 200 Hz) generated into
# drive.csv, and the scene ok.yaml on it: 3 iterations of the seed's MEMS, mode ekf_gnss, the
# receiver `gnss: {GNSS-KEYS}` on line 7 and the outage at 120 s on line 8 (the refusals'
# messages name these lines).
# shellcheck disable=SC2154 # tmp, S and root are set by t_setup (lib.sh)
gnss_drive_setup() {
    gnss_drive_name=$1 gnss_drive_keys=$2
    shift 2
    t_setup "$gnss_drive_name" "$@"
    cd "$tmp" || exit 1
    "$S" generate "$root/trajectories/drives/highway_drive_then_in_lane_stop.yaml" -o drive.csv -q
    cat >ok.yaml <<YAML
trajectory: drive.csv
iterations: 3
imu:
  gyro: {arw_mdps_rthz: 5, bis_dph: 5}
  accel: {vrw_ug_rthz: 200, bis_ug: 50}
navigation: {mode: ekf_gnss}
gnss: {$gnss_drive_keys}
outage_s: 120
YAML
}

# bad_scene NAME EXPECTED-TEXT SED-EXPRESSION: ok.yaml edited by SED-EXPRESSION into NAME.yaml
# is refused by run at its line: three cases, exit 2, EXPECTED-TEXT in its stderr, and no
# output folder out_NAME.
bad_scene() {
    sed "$3" ok.yaml >"$1.yaml"
    "$S" run "$1.yaml" -o "out_$1" >"$1.out" 2>"$1.err"
    rc=$?
    check "$1: exit 2" [ $rc -eq 2 ]
    check "$1: the message" grep -qF "$2" "$1.err"
    check "$1: nothing written" [ ! -e "out_$1" ]
}

# short_drive: in the current directory (after t_setup and cd "$tmp") drive.csv generated from
# tests/data/short_drive.yaml, a 10 s drive at 100 km/h with a lane change, then a 4 s stop, at
# 100 Hz (1401 samples); a check that it was generated.
short_drive() {
    "$S" generate "$root/tests/data/short_drive.yaml" -o drive.csv -q >gen.out 2>gen.err
    check "the drive generated ($(head -c 200 gen.err))" [ -s drive.csv ]
}
