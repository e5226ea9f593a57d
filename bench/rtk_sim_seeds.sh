#!/usr/bin/env bash
# The simulated RTK campaign (docs/rtk.md "Simulated campaign"): `plnav simulate` on
# examples/parking_lot and examples/parking_garage with seeds 1..N, then `plnav rtk` as a user
# runs it (rover.obs, base.obs, the nav file, pl.yaml, the base position of experiment.yaml =
# the surveyed base, the experiment's 10 deg mask; all GPS satellites of the file), scored
# against truth.csv (antenna) by bench/rtk_sim_seeds.py. Signal sets: GPS L1, and GPS L1 + the
# PLs (their DDs on L1 against the GPS reference). A stress case lowers errors.cn0 (satellites
# 21..28 dB-Hz, PLs 24..30) so random slips, a share without LLI, occur. The estimator is told
# none of the simulator's error values. Prints figures; not a test.
#
#   bench/rtk_sim_seeds.sh [SEEDS] [PLNAV_BINARY] [-- extra plnav rtk options]
#   (defaults: 20, build/plnav; SEEDS is N for seeds 1..N or FIRST:N for seeds
#   FIRST..FIRST+N-1; the hold-out campaign of docs/rtk.md is
#   `bench/rtk_sim_seeds.sh 21:20 build/plnav`). The old 3rd argument FIRST_SEED still works
#   this session (a deprecation line on stderr).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/seeds_arg.sh"
seeds_parse "${1:-20}"
plnav="$(realpath "${2:-$here/../build/plnav}")"
if [[ $# -ge 3 && "$3" != "--" ]]; then
  seeds_old_first "$0" "$1" "$3"
  shift 3
else
  shift $(( $# >= 2 ? 2 : $# ))
fi
first="$seeds_first"
seeds="$seeds_count"
[[ "${1:-}" == "--" ]] && shift
extra=("$@")
[[ -x "$plnav" ]] || { echo "no plnav binary at $plnav (build it first)" >&2; exit 1; }
ex="$(realpath "$here/../examples")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# A scenario copy with the nav file's path made absolute; with "stress", lower C/N0.
scenario() {  # name src stress
  local out="$tmp/$1.yaml" dir
  dir="$(dirname "$2")"
  sed -E "s#^nav_file: (.*)#nav_file: $dir/\1#" "$2" > "$out"
  if [[ "$3" == stress ]]; then
    python3 - "$out" <<'PY'
import re, sys
p = sys.argv[1]
t = open(p).read()
t = re.sub(r'cn0: \{[^}]*\}', 'cn0: {sat_zenith_dbhz: 28, sat_horizon_dbhz: 21, '
           'pl_at_ref_dbhz: 30, pl_ref_distance_m: 50, pl_min_dbhz: 24, pl_max_dbhz: 34}', t)
open(p, 'w').write(t)
PY
  fi
  echo "$out"
}

runs="$tmp/runs.tsv"
: > "$runs"
for spec in "parking_lot:$ex/parking_lot/scenario.yaml:" \
            "parking_garage:$ex/parking_garage/scenario.yaml:" \
            "parking_garage_low_cn0:$ex/parking_garage/scenario.yaml:stress"; do
  IFS=: read -r name src stress <<< "$spec"
  sc="$(scenario "$name" "$src" "$stress")"
  for seed in $(seq "$first" $(( first + seeds - 1 ))); do
    d="$tmp/$name/$seed"
    "$plnav" simulate "$sc" --out "$d" --seed "$seed" > /dev/null 2>&1
    base="$(sed -nE 's/^ +ecef_m: \[(.*)\]/\1/p' "$d/experiment.yaml")"
    mask="$(sed -nE 's/^ +elevation_mask_deg: (.*)/\1/p' "$d/experiment.yaml")"
    nav="$(sed -nE 's/^ +nav: (.*)/\1/p' "$d/experiment.yaml")"
    for sig in GPS GPS+PL; do
      pl=(); withpl=0
      [[ "$sig" == GPS+PL ]] && { pl=(--pl "$d/pl.yaml"); withpl=1; }
      "$plnav" rtk --rover "$d/rover.obs" --base "$d/base.obs" --nav "$d/$nav" "${pl[@]}" \
        --base-xyz "$base" --elev-mask "$mask" "${extra[@]}" --out "$d/$sig.pos" \
        --csv "$d/$sig.csv" 2> "$d/$sig.log"
      python3 "$here/rtk_sim_seeds.py" --run "$name" "$sig" "$seed" "$d/truth.csv" \
        "$d/$sig.csv" "$d/rover.obs" "$withpl" >> "$runs"
    done
  done
done
echo "per run: scenario signals seed fix_rate n_fixed mean3d max3d wrong refix_s..."
cat "$runs"
echo
python3 "$here/rtk_sim_seeds.py" --table "$runs"
