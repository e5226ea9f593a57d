#!/usr/bin/env bash
# `plnav ls` SPP against RTKLIB's `rnx2rtkp -p 0` on the real rtklibexplorer walk (u-blox F9P
# rover RINEX converted from its UBX; tests/data/rtklibexplorer_gnss_imu/DATA.md "Rover RINEX"),
# same settings (GPS C1C, 15 deg mask, Klobuchar with RTKLIB's fallback coefficients,
# Saastamoinen). Prints the epoch counts, plnav - rnx2rtkp (3D mean/max), both against the RTK
# reference (gnss_1730_sf_ellh.pos: ellipsoidal heights, DATA.md), and checks that rnx2rtkp gives
# the same answer when the nav header carries the fallback coefficients explicitly (so both
# programs model the same ionosphere).
#
#   bench/walk_spp_vs_rtklib.sh [PLNAV_BINARY]      (default: build/plnav)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/rtklib_setup.sh"
rtklib_setup "${1:-}" rtklibexplorer_gnss_imu/walk_0827 gnss_1730.obs
iono="1.118e-08,-7.451e-09,-5.961e-08,1.192e-07,1.167e+05,-2.294e+05,-1.311e+05,1.049e+06"
printf 'pos1-posmode=single\npos1-frequency=l1\npos1-elmask=15\npos1-navsys=1\npos1-ionoopt=brdc\npos1-tropopt=saas\n' \
  > "$tmp/rtk.conf"
"$plnav" ls --rover "$data/gnss_1730.obs" --nav "$data/gnss_1730.nav" --iono-coeffs "$iono" \
  --format pos --out "$tmp/plnav.pos" 2>/dev/null
rnx2rtkp -k "$tmp/rtk.conf" -p 0 -o "$tmp/rtklib.pos" "$data/gnss_1730.obs" "$data/gnss_1730.nav" \
  2>/dev/null
# The same nav file with the fallback coefficients written into its header (RINEX 3 GPSA/GPSB).
awk '/END OF HEADER/ {
  print "GPSA   .1118D-07 -.7451D-08 -.5961D-07  .1192D-06       IONOSPHERIC CORR    "
  print "GPSB   .1167D+06 -.2294D+06 -.1311D+06  .1049D+07       IONOSPHERIC CORR    " } { print }' \
  "$data/gnss_1730.nav" > "$tmp/with_ion.nav"
rnx2rtkp -k "$tmp/rtk.conf" -p 0 -o "$tmp/rtklib_ion.pos" "$data/gnss_1730.obs" "$tmp/with_ion.nav" \
  2>/dev/null
if diff -q <(grep -v '^%' "$tmp/rtklib.pos") <(grep -v '^%' "$tmp/rtklib_ion.pos") >/dev/null; then
  echo "rnx2rtkp: nav without coefficients == nav with the fallback set in its header (same ionosphere)"
else
  echo "rnx2rtkp: the fallback set in the header CHANGES the answer (not RTKLIB's default set?)"
fi

python3 - "$tmp/plnav.pos" "$tmp/rtklib.pos" "$data/gnss_1730_sf_ellh.pos" <<'PY'
import math, sys
def ecef(lat, lon, h):
    a = 6378137.0; f = 1 / 298.257223563; e2 = f * (2 - f)
    la, lo = math.radians(lat), math.radians(lon)
    n = a / math.sqrt(1 - e2 * math.sin(la) ** 2)
    return ((n + h) * math.cos(la) * math.cos(lo), (n + h) * math.cos(la) * math.sin(lo),
            (n * (1 - e2) + h) * math.sin(la))
def enu(d, lat, lon):
    la, lo = math.radians(lat), math.radians(lon)
    return (-math.sin(lo) * d[0] + math.cos(lo) * d[1],
            -math.sin(la) * math.cos(lo) * d[0] - math.sin(la) * math.sin(lo) * d[1] + math.cos(la) * d[2],
            math.cos(la) * math.cos(lo) * d[0] + math.cos(la) * math.sin(lo) * d[1] + math.sin(la) * d[2])
def read_pos(path):  # keyed by the quarter second: plnav .748, the reference .749, rnx2rtkp .750
    out = {}
    for line in open(path):
        if line.startswith('%') or not line.strip(): continue
        f = line.split(); hh, mm, ss = f[1].split(':')
        out[round((int(hh) * 3600 + int(mm) * 60 + float(ss)) * 4)] = tuple(map(float, f[2:5]))
    return out
pl, rk, ref = (read_pos(p) for p in sys.argv[1:4])
common = sorted(set(pl) & set(rk))
d = [math.dist(ecef(*pl[t]), ecef(*rk[t])) for t in common]
print(f"epochs: plnav {len(pl)}, rnx2rtkp {len(rk)}, common {len(common)}, reference {len(ref)}")
print(f"plnav - rnx2rtkp: 3D mean {sum(d) / len(d):.4f} m, max {max(d):.4f} m")
for name, sol in (("plnav", pl), ("rnx2rtkp", rk)):
    e3, e2, up = [], [], []
    for t in sorted(set(sol) & set(ref)):
        r = ref[t]; e, n, u = enu([a - b for a, b in zip(ecef(*sol[t]), ecef(*r))], r[0], r[1])
        e3.append(math.sqrt(e * e + n * n + u * u)); e2.append(math.hypot(e, n)); up.append(u)
    print(f"{name} vs RTK reference ({len(e3)} epochs): 3D mean {sum(e3) / len(e3):.3f} max "
          f"{max(e3):.3f} m, 2D mean {sum(e2) / len(e2):.3f} max {max(e2):.3f} m, "
          f"up mean {sum(up) / len(up):.3f} m")
PY
