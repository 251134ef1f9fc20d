#!/bin/sh
# tests/test_generate_cli.sh STRAPSIM - `until: stop` on a braking segment and
# what `strapsim generate` reports (traj_stats.h).
#
# Known answers, computed here independently of the generator: the speed
# profile of the maneuver below is piecewise analytic (cruise, raised-cosine
# ramp to -6 m/s² over 0.4 s, hold, raised-cosine release over 0.4 s to
# standstill). Each raised-cosine ramp's mean is half its step, so the stop
# comes at t = 1 + 0.4 + (v0 - 1.2)/6 - 0.2 + 0.4 s; the distance is the
# integral of the speed, integrated here with 1e5 steps per second (error
# below 1e-6 m); the peak jerk of a raised-cosine ramp of 6 m/s² over 0.4 s
# is pi·6/(2·0.4). The generator samples at 200 Hz: the reported standstill
# is the first sample at or after the analytic time, within one step; the
# distance agrees within 1e-3 m (trapezoid on 5 ms samples of a smooth
# speed); the sampled peak jerk is below the analytic one and within 0.5 %.
. "$(dirname "$0")/lib.sh"
t_args 1 "STRAPSIM" "$@"
S=$(t_abs "$1")
t_tmpdir generate
cd "$tmp" || exit 1
cat >u.yaml <<'YAML'
name: brake at 6 m/s2 until standstill
fs_hz: 200
duration_s: 8
speed:
  v0_kmh: 130
  segments:
    - {duration_s: 1, to_mps2: 0}
    - {duration_s: 0.4, to_mps2: -6, until: stop, release_s: 0.4}
YAML
"$S" generate u.yaml -o u.csv >u.out 2>u.err
rc=$?
if [ $rc -eq 0 ] && python3 - u.out <<'PY'; then
import math, re, sys
out = open(sys.argv[1]).read()
peak = float(re.search(r"longitudinal ([0-9.]+) m/s\^2", out).group(1))
jerk = float(re.search(r"peak jerk: longitudinal ([0-9.]+)", out).group(1))
m = re.search(r"standstill at t = ([0-9.]+) s after ([0-9.]+) m", out)
t_stop, d_stop = float(m.group(1)), float(m.group(2))
v0, D, R = 130 / 3.6, 6.0, 0.4
t_hold = (v0 - D * R / 2) / D - R / 2
t_end = 1 + R + t_hold + R
def accel(t):
    if t < 1: return 0.0
    if t < 1 + R: return -D * (1 - math.cos(math.pi * (t - 1) / R)) / 2
    if t < 1 + R + t_hold: return -D
    if t < t_end: return -D * (1 + math.cos(math.pi * (t - 1 - R - t_hold) / R)) / 2
    return 0.0
n = int(t_end * 1e5)
h = t_end / n
v, dist = v0, 0.0
for i in range(n):  # midpoint rule for v, trapezoid for the distance
    a = accel((i + 0.5) * h)
    v_new = v + a * h
    dist += 0.5 * (v + v_new) * h
    v = v_new
assert abs(v) < 1e-6, v
assert t_end <= t_stop + 1e-9 and t_stop < t_end + 0.005 + 1e-9, (t_stop, t_end)
assert abs(d_stop - dist) < 1e-3, (d_stop, dist)
assert abs(peak - D) < 5e-4, peak
j = math.pi * D / (2 * R)
assert jerk <= j * (1 + 1e-9) and jerk > j * 0.995, (jerk, j)
PY
    ok "until: stop: standstill time, distance and peaks against the analytic profile"
else
    not_ok "until: stop: standstill time, distance and peaks against the analytic profile" "exit $rc: $(cat u.err u.out)"
fi
# The shipped in-lane stop: standstill at its at_s (10 s) after the distance the
# trajectory README states (180.556 m), peak 3.801 m/s^2 (plateau 36.11/9.5).
cat >s.yaml <<'YAML'
name: stop at 10 s
fs_hz: 200
duration_s: 10
speed:
  v0_kmh: 130
  stop: {onset_s: 0.5, release_s: 0.5, at_s: 10}
YAML
"$S" generate s.yaml -o s.csv >s.out 2>&1
if grep -q "standstill at t = 10.000 s after 180.556 m" s.out &&
    grep -q "longitudinal 3.801 m/s^2" s.out; then
    ok "stop: at_s reported as the standstill"
else
    not_ok "stop: at_s reported as the standstill" "$(cat s.out)"
fi
# --odometry: the true odometry beside the trajectory (ins_odo.h). Known answers for a straight
# stop heading north: the rear and front rolling speeds are v_N of the trajectory's row (the
# heading-frame speed; rounding 1e-12 m/s), the road-wheel and steering angles 0, and the
# trapezoid sum of the rear speed the README's 180.556 m (within 1e-3 m, the printed digits).
# The trajectory's own odometry columns (20-23) are the same doubles as the --odometry file's
# (both written from one computation, each with a round-trip format: compared exactly).
"$S" generate s.yaml -o s2.csv --odometry s_odo.csv -q >s2.out 2>&1
if [ -s s_odo.csv ] && cmp -s s.csv s2.csv && python3 - s2.csv s_odo.csv <<'PY'; then
import csv, sys
tr = [r for r in csv.reader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
od = list(csv.reader(open(sys.argv[2])))
assert od[0] == ['t_s', 'wheel_rear_mps', 'wheel_front_mps', 'road_wheel_rad', 'steer_wheel_rad'], od[0]
h = tr[0]
assert h[19:] == od[0][1:], h[19:]
tr, od = tr[1:], od[1:]
assert len(tr) == len(od), (len(tr), len(od))
vn = h.index('v_n_mps')
d = 0.0
for i, (a, b) in enumerate(zip(tr, od)):
    assert float(a[0]) == float(b[0]), (a[0], b[0])
    assert abs(float(b[1]) - float(a[vn])) < 1e-12 and abs(float(b[2]) - float(a[vn])) < 1e-12
    assert float(b[3]) == 0.0 and float(b[4]) == 0.0
    assert [float(x) for x in a[19:]] == [float(x) for x in b[1:]], (i, a[19:], b[1:])
    if i:
        d += 0.5 * (float(b[1]) + float(od[i - 1][1])) * (float(b[0]) - float(od[i - 1][0]))
assert abs(d - 180.556) < 1e-3, d
PY
    ok "generate --odometry: rolling speeds, angles and distance of a straight stop"
else
    not_ok "generate --odometry: rolling speeds, angles and distance of a straight stop" "$(cat s2.out)"
fi
"$S" generate s.yaml -o s3.csv --odometry s3.csv >s3.out 2>&1
rc=$?
if [ $rc -eq 2 ] && [ ! -e s3.csv ]; then
    ok "generate --odometry onto the trajectory itself: exit 2, nothing written"
else
    not_ok "generate --odometry onto the trajectory itself: exit 2, nothing written" "exit $rc"
fi
t_done
