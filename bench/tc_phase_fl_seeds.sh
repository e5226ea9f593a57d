#!/usr/bin/env bash
# Carrier phase in the fixed-lag TC (docs/fgo.md "Carrier phase in the fixed lag"), seeds 1..N:
# `plnav simulate` of examples/parking_lot and examples/parking_garage, then `plnav run` of the
# simulated experiment with `fgo: {tc_solver: fixed-lag, tight: {carrier_phase: true}}` (the
# TC row is the fixed lag's causal output, the `fixed` flag of each node as the newest), scored
# against truth.csv (antenna) by bench/tc_phase_fl_eval.py: fix rate from 30 s, 3D MAE over the
# fixed epochs, wrong fixes (fixed and > 0.10 m off), and for the garage the re-fix time after
# its blocked stretches end (file times 80, 105 and 125 s: drive 50, 75, 95 s of its
# rover_sky_mask; the last one ends the 3-signal stretch). The estimator is told none of the
# simulator's values. Each line ends with nees= (the runner's TC NEES of the run, from the fixed
# lag's newest-node covariance), with tight.ar_prior_hold_updates also prior_holds= and
# prior_conflicts= (TightResult::ar_prior_holds / ar_prior_conflicts). Prints figures; not a
# test (a few seconds per seed and scenario).
#
#   bench/tc_phase_fl_seeds.sh [SEEDS] [PLNAV_BINARY] [CONFIG ...]
#   (defaults: 20, build/plnav, GPS+2PL; SEEDS is N for seeds 1..N or FIRST:N for seeds
#   FIRST..FIRST+N-1, e.g. 21:20 for the hold-out seeds 21..40). Environment: TC_FL_KEEP=DIR
#   keeps the simulated runs in DIR; TC_FL_DRIVES="parking_garage" runs only those drives;
#   TC_FL_TIGHT='{"phase_sigma_scale": 5.48}' adds keys to the run's fgo.tight.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/seeds_arg.sh"
seeds_parse "${1:-20}"
first="$seeds_first"
count="$seeds_count"
plnav="$(realpath "${2:-$here/../build/plnav}")"
shift $(( $# >= 2 ? 2 : $# ))
configs=("$@")
tight_json="${TC_FL_TIGHT:-}"
[[ -n "$tight_json" ]] || tight_json='{}'
[[ ${#configs[@]} -eq 0 ]] && configs=(GPS+2PL)
[[ -x "$plnav" ]] || { echo "no plnav binary at $plnav (build it first)" >&2; exit 1; }
ex="$(realpath "$here/../examples")"
if [[ -n "${TC_FL_KEEP:-}" ]]; then tmp="$TC_FL_KEEP"; mkdir -p "$tmp"
else tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT; fi

declare -A ends=([parking_lot]="" [parking_garage]="80 105 125")
for name in ${TC_FL_DRIVES:-parking_lot parking_garage}; do
  sc="$tmp/$name.yaml"
  sed -E "s#^nav_file: (.*)#nav_file: $ex/$name/\1#" "$ex/$name/scenario.yaml" > "$sc"
  for seed in $(seq "$first" $((first + count - 1))); do
    d="$tmp/$name/$seed"
    "$plnav" simulate "$sc" --out "$d" --seed "$seed" > /dev/null 2>&1
    TIGHT="$tight_json" python3 - "$d/experiment.yaml" "${configs[@]}" <<'PY'
import json, os, sys, yaml
p, keep = sys.argv[1], set(sys.argv[2:])
e = yaml.safe_load(open(p))
e['configurations'] = [c for c in e['configurations'] if c['name'] in keep]
e['fgo'] = {'tc': True, 'tc_solver': 'fixed-lag', 'ablations': False,
            'tight': {'carrier_phase': True, **json.loads(os.environ['TIGHT'])}}
e['outputs'] = {'plots': False, 'kml': False}
yaml.safe_dump(e, open(p, 'w'), sort_keys=False)
PY
    "$plnav" run "$d/experiment.yaml" --out "$d/out" > "$d/run.log" 2>&1 || {
      echo "$name seed $seed: plnav run failed:"; tail -3 "$d/run.log"; continue; }
    for cfg in "${configs[@]}"; do
      echo "$name $cfg seed=$seed $(python3 "$here/tc_phase_fl_eval.py" "$d/out/${cfg}_tc.csv" \
        "$d/truth.csv" ${ends[$name]}) $(grep -o 'fixed lag: [^;]*; gap returns [^;]*new arcs' "$d/run.log" |
        head -1 | tr ' ' '_') nees=$(grep -o 'NEES [0-9.e+-]*' "$d/run.log" | head -1 | cut -d' ' -f2)$(
        grep -o '[0-9]* held relations into the prior, [0-9]* prior conflicts' "$d/run.log" |
        head -1 | awk '{print " prior_holds=" $1 " prior_conflicts=" $7}')"
    done
  done
done
