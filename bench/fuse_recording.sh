#!/usr/bin/env bash
# plnav fuse end to end on a simulated recording of the default scenario (README "Performance"):
# the default's trajectory (examples/parking_lot/scenario.yaml, 67.6 s) repeated to fill HOURS
# hours of drive, simulated (200 Hz IMU CSV, RINEX rover/base), plnav ls (GPS+2PL, the 4
# highest GPS, 10 deg mask: the experiment's LS), then `plnav fuse --timing` (batch, the run
# file's defaults, lever arm of the scenario) RUNS times; prints each run's --timing lines and
# /usr/bin/time's user/sys/wall/peak RSS, and plnav evaluate's 3D error of the fused and the LS
# positions against the truth. Prints figures; not a test.
#
#   bench/fuse_recording.sh [PLNAV_BINARY] [HOURS] [RUNS] [DIR]   (defaults: build/plnav, 1, 3,
#                                                                  /tmp/plnav_fuse_recording)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
plnav="$(realpath "${1:-$here/../build/plnav}")"
hours="${2:-1}"
runs="${3:-3}"
dir="${4:-/tmp/plnav_fuse_recording}/${hours}h"
[[ -x "$plnav" ]] || { echo "no plnav binary at $plnav (build it first)" >&2; exit 1; }
mkdir -p "$dir"
src="$here/../examples/parking_lot"

# The scenario: the drive lasts HOURS h (after the 30 s settling); the segments repeated as
# often as they fit (the vehicle then holds still to the end).
drive_s=$(echo "$hours * 3600" | bc -l | cut -d. -f1)
awk -v drive="$drive_s" -v nav="$src/brdc0010.22n" '
  /^nav_file:/ { print "nav_file: " nav; next }
  /^duration_s:/ { print "duration_s: " drive; next }
  /^  segments:/ { print; inseg = 1; next }
  inseg && /^    - / { seg[n++] = $0; next }
  inseg && !/^    - / {
    # one loop lasts 67.57 s (the simulator says so for 55 loops: 3716.150 s)
    loops = int(drive / 67.6)
    for (k = 0; k < loops; ++k) for (i = 0; i < n; ++i) print seg[i]
    inseg = 0
  }
  { print }
' "$src/scenario.yaml" > "$dir/scenario.yaml"

if [[ ! -f "$dir/sim/imu.csv" ]]; then
  t0=$(date +%s.%N)
  "$plnav" simulate "$dir/scenario.yaml" --out "$dir/sim" > "$dir/simulate.log" 2>&1
  "$plnav" ls --rover "$dir/sim/rover.obs" --base "$dir/sim/base.obs" --nav "$dir/sim/brdc0010.22n" \
    --pl-config "$dir/sim/pl.yaml" --max-gps 4 --elev-mask 10 --out "$dir/sim/ls.csv" \
    > "$dir/ls.log" 2>&1
  echo "simulated and solved LS in $(echo "$(date +%s.%N) - $t0" | bc -l | cut -c1-6) s:" \
    "IMU $(du -m "$dir/sim/imu.csv" | cut -f1) MB, $(grep -vc '^gps_week' "$dir/sim/ls.csv") LS epochs"
fi
cat > "$dir/run.yaml" <<EOF
imu: {file: sim/imu.csv}
positions: {file: sim/ls.csv}
lever_arm_frd_m: [0.0, 0.0, -0.1249]
solver: {mode: batch}
EOF
sync
for ((r = 0; r < runs; r++)); do
  (cd "$dir" && /usr/bin/time -f "time: user %U s, sys %S s, wall %e s, peak RSS %M KB" \
    "$plnav" fuse --config run.yaml --out fused.csv --timing 2>&1 | grep -E "timing:|^time:")
done
"$plnav" evaluate --truth "$dir/sim/truth.csv" --est "$dir/fused.csv" 2>&1 | grep -A2 "3D MAE" | tail -1
"$plnav" evaluate --truth "$dir/sim/truth.csv" --est "$dir/sim/ls.csv" 2>&1 | grep -A2 "3D MAE" | tail -1
