#!/usr/bin/env bash
# End-to-end timing and answer check: `plnav ls` against RTKLIB's `rnx2rtkp -p 1` (DGPS) on the
# MatRTKLIB static pair, same files, same settings (GPS L1 C/A code, 15 deg mask, base at its
# reference position), in one run. Prints the best-of-N wall times, the speed-up and the mean
# 3D difference between the two answers (and each one's error against the rover reference).
#
#   bench/ls_vs_rtklib.sh [PLNAV_BINARY] [REPEATS]      (defaults: build/plnav, 5)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/rtklib_setup.sh"
rtklib_setup "${1:-}" matrtklib_static_mosaic base_position.txt
repeats="${2:-5}"
rtklib_base_llh
# rnx2rtkp settings equal to plnav's defaults: GPS only, L1, 15 deg mask (DGPS = code only).
printf 'pos1-posmode=dgps\npos1-frequency=l1\npos1-elmask=15\npos1-navsys=1\n' > "$tmp/rtk.conf"

# Best of N wall-clock seconds of a command.
best_time() {
  local best="" t0 t1 dt
  for ((i = 0; i < repeats; i++)); do
    t0=$(date +%s.%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s.%N)
    dt=$(echo "$t1 - $t0" | bc -l)
    if [[ -z "$best" ]] || (( $(echo "$dt < $best" | bc -l) )); then best=$dt; fi
  done
  printf '%.4f' "$best"
}

run_plnav() {
  "$plnav" ls --rover "$data/rover.obs" --base "$data/base.obs" --nav "$data/base.nav" \
    --base-llh "$blat,$blon,$bh" --format pos --out "$tmp/plnav.pos"
}
run_rtklib() {
  rnx2rtkp -k "$tmp/rtk.conf" -p 1 -l "$blat" "$blon" "$bh" -o "$tmp/rtklib.pos" \
    "$data/rover.obs" "$data/base.obs" "$data/base.nav" 2>/dev/null
}
run_rtklib_default() {
  rnx2rtkp -p 1 -l "$blat" "$blon" "$bh" -o "$tmp/rtklib_default.pos" \
    "$data/rover.obs" "$data/base.obs" "$data/base.nav" 2>/dev/null
}

t_plnav=$(best_time run_plnav)
t_rtk=$(best_time run_rtklib)
t_rtk_def=$(best_time run_rtklib_default)
run_plnav 2>/dev/null; run_rtklib; run_rtklib_default

python3 - "$tmp/plnav.pos" "$tmp/rtklib.pos" "$tmp/rtklib_default.pos" "$data/rover_position.txt" \
  "$t_plnav" "$t_rtk" "$t_rtk_def" <<'PY'
import math, sys
def ecef(lat, lon, h):
    a = 6378137.0; f = 1 / 298.257223563; e2 = f * (2 - f)
    la, lo = math.radians(lat), math.radians(lon)
    n = a / math.sqrt(1 - e2 * math.sin(la) ** 2)
    return ((n + h) * math.cos(la) * math.cos(lo), (n + h) * math.cos(la) * math.sin(lo),
            (n * (1 - e2) + h) * math.sin(la))
def read_pos(path):  # RTKLIB .pos, GPST calendar time, lat/lon/h
    out = {}
    for line in open(path):
        if line.startswith('%') or not line.strip(): continue
        f = line.split()
        out[f[0] + ' ' + f[1][:10]] = ecef(float(f[2]), float(f[3]), float(f[4]))
    return out
pl, rk, rd = (read_pos(p) for p in sys.argv[1:4])
truth = ecef(*map(float, open(sys.argv[4]).read().split()))
tp, tr, td = map(float, sys.argv[5:8])
common = sorted(set(pl) & set(rk))
diff = [math.dist(pl[t], rk[t]) for t in common]
def err(sol): return sum(math.dist(p, truth) for p in sol.values()) / len(sol)
print(f"epochs: plnav {len(pl)}, rnx2rtkp {len(rk)}, common {len(common)}")
print(f"wall time (best of N): plnav ls {tp:.3f} s, rnx2rtkp -p 1 (GPS L1) {tr:.3f} s "
      f"-> {tr / tp:.1f}x; rnx2rtkp -p 1 defaults (GPS+GLO L1+L2) {td:.3f} s -> {td / tp:.1f}x")
print(f"answer: mean 3D difference plnav - rnx2rtkp {sum(diff) / len(diff):.4f} m "
      f"(max {max(diff):.4f} m)")
print(f"3D mean error vs rover reference: plnav {err(pl):.3f} m, rnx2rtkp GPS L1 {err(rk):.3f} m, "
      f"rnx2rtkp defaults {err(rd):.3f} m")
PY
