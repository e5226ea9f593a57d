#!/usr/bin/env bash
# End-to-end timing and answer check: `plnav rtk` against RTKLIB's `rnx2rtkp` kinematic RTK on
# the MatRTKLIB static pair, same files, same settings (examples/rtk/*.conf: 15 deg mask,
# broadcast orbits, continuous AR, ratio 3, base at base_position.txt), for two cases:
#   gps_l1     GPS L1                          (plnav --systems G   --nfreq 1)
#   gej_l1l2   GPS+Galileo+QZSS L1+L2 (E5b)    (plnav --systems GEJ --nfreq 2)
# Each command runs REPEATS times, alternating plnav / rnx2rtkp; prints the median wall times,
# the ratio plnav / rnx2rtkp (issue 22's goal: <= 0.5), and each answer's fixed epochs and 3D
# mean error against rover_position.txt. Prints figures; not a test.
#
#   bench/rtk_vs_rtklib.sh [PLNAV_BINARY] [REPEATS]      (defaults: build/plnav, 7)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/rtklib_setup.sh"
rtklib_setup "${1:-}" matrtklib_static_mosaic base_position.txt
repeats="${2:-7}"
conf="$here/../examples/rtk"
rtklib_base_llh

# Wall seconds of one run of a command (output thrown away).
wall() {
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > /dev/null 2>&1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

run_plnav() {  # case systems nfreq
  "$plnav" rtk --rover "$data/rover.obs" --base "$data/base.obs" --nav "$data/base.nav" \
    --base-pos "$blat $blon $bh" --mode kinematic --systems "$2" --nfreq "$3" \
    --out "$tmp/plnav_$1.pos"
}
run_rtklib() {  # case (the option file sets systems and frequencies; -sys is ignored by 2.4.3)
  rnx2rtkp -k "$conf/rtklib_$1_kinematic.conf" -l "$blat" "$blon" "$bh" -o "$tmp/rtklib_$1.pos" \
    "$data/rover.obs" "$data/base.obs" "$data/base.nav" 2>/dev/null
}

for c in "gps_l1 G 1" "gej_l1l2 GEJ 2"; do
  set -- $c
  : > "$tmp/t_plnav"; : > "$tmp/t_rtklib"
  run_plnav "$@" 2>/dev/null; run_rtklib "$1"  # warm-up (page cache), also the answers below
  for ((i = 0; i < repeats; i++)); do
    wall run_plnav "$@" >> "$tmp/t_plnav"
    wall run_rtklib "$1" >> "$tmp/t_rtklib"
  done
  tp=$(median < "$tmp/t_plnav"); tr=$(median < "$tmp/t_rtklib")
  python3 - "$1" "$tmp/plnav_$1.pos" "$tmp/rtklib_$1.pos" "$data/rover_position.txt" \
    "$tp" "$tr" "$repeats" <<'PY'
import math, sys
def ecef(lat, lon, h):  # WGS84
    a = 6378137.0; f = 1 / 298.257223563; e2 = f * (2 - f)
    la, lo = math.radians(lat), math.radians(lon)
    n = a / math.sqrt(1 - e2 * math.sin(la) ** 2)
    return ((n + h) * math.cos(la) * math.cos(lo), (n + h) * math.cos(la) * math.sin(lo),
            (n * (1 - e2) + h) * math.sin(la))
def read_pos(path):  # .pos, week/tow time, x/y/z ECEF: (Q, xyz) per line
    rows = []
    for line in open(path):
        if line.startswith('%') or not line.strip(): continue
        f = line.split()
        rows.append((int(f[5]), tuple(map(float, f[2:5]))))
    return rows
case, pp, rp, truth_file, tp, tr, n = sys.argv[1:8]
truth = ecef(*map(float, open(truth_file).read().split()))
def figures(rows):
    fixed = sum(q == 1 for q, _ in rows)
    first = next((i for i, (q, _) in enumerate(rows) if q == 1), -1)
    err = sum(math.dist(p, truth) for _, p in rows) / max(len(rows), 1)
    return f"{len(rows)} epochs, fixed {fixed}, first fix {first}, 3D mean {err:.4f} m"
tp, tr = float(tp), float(tr)
print(f"{case}: wall (median of {n}): plnav rtk {tp:.3f} s, rnx2rtkp {tr:.3f} s, "
      f"ratio {tp / tr:.2f}")
print(f"  plnav rtk: {figures(read_pos(pp))}")
print(f"  rnx2rtkp : {figures(read_pos(rp))}")
PY
done
