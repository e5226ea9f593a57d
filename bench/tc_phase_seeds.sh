#!/usr/bin/env bash
# The TC + carrier-phase campaign (docs/fgo.md "Carrier phase", issue 22's acceptance):
# `plnav simulate` on examples/parking_lot and examples/parking_garage with seeds 1..N, then
# `plnav run` of the written experiment with `fgo: {tc: true, tight: {carrier_phase: true}}`
# (ablations, plots and KML off), scored against truth.csv by bench/tc_phase_seeds.py: fixed
# share after 30 s, 3D MAE over the fixed epochs, wrong fixes (> 0.10 m while labelled fixed),
# the re-fix time after each blocked stretch, the TC NEES. Extra `fgo.tight` keys (an ablation)
# go in as a YAML flow-map body. Prints figures; not a test.
#
#   bench/tc_phase_seeds.sh [SEEDS] [PLNAV_BINARY] [EXTRA_TIGHT_KEYS]
#   (defaults: 20, build/plnav, none; SEEDS is N for seeds 1..N or FIRST:N for seeds
#   FIRST..FIRST+N-1, e.g. the hold-out seeds 21..40:
#   bench/tc_phase_seeds.sh 21:20 build/plnav 'phase_variance_factor: false'). The old 4th
#   argument FIRST_SEED still works this session (a deprecation line on stderr).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/seeds_arg.sh"
seeds_parse "${1:-20}"
plnav="$(realpath "${2:-$here/../build/plnav}")"
extra="${3:-}"
[[ $# -ge 4 ]] && seeds_old_first "$0" "$1" "$4"
first="$seeds_first"
last=$((first + seeds_count - 1))
[[ -x "$plnav" ]] || { echo "no plnav binary at $plnav (build it first)" >&2; exit 1; }
ex="$(realpath "$here/../examples")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
tight="carrier_phase: true${extra:+, $extra}"

runs="$tmp/runs.tsv"
: > "$runs"
for name in parking_lot parking_garage; do
  for seed in $(seq "$first" "$last"); do
    d="$tmp/$name/$seed"
    "$plnav" simulate "$ex/$name/scenario.yaml" --out "$d" --seed "$seed" > /dev/null 2>&1
    {
      echo "fgo: {tc: true, ablations: false, tight: {$tight}}"
      echo "outputs: {plots: false, kml: false}"
    } >> "$d/experiment.yaml"
    "$plnav" run "$d/experiment.yaml" --out "$d/out" --quiet > "$d/run.log" 2>&1 ||
      { echo "plnav run failed: $name seed $seed" >&2; cat "$d/run.log" >&2; exit 1; }
    for cfg in $(sed -nE 's/^ +- \{name: ([^,]+),.*/\1/p' "$d/experiment.yaml"); do
      [[ "$cfg" == GPS ]] && continue  # 3 GPS DDs: float by the batch's 4-DD rule
      s="$(python3 "$here/tc_phase_seeds.py" --run "$d" "$d/out/${cfg}_tc.csv" \
        "$d/out/results.json" "$cfg")"
      printf '%s\t%s\t%s\t%s\n' "$name" "$cfg" "$seed" "$s" >> "$runs"
    done
  done
done
echo "TC + carrier phase, seeds $first..$last; extra tight keys: '${extra:-none}'"
python3 "$here/tc_phase_seeds.py" --table "$runs"
