#!/usr/bin/env bash
# FGO 3D MAE of the shipped default scenario against the weighting of the position factors:
# fgo.solver.position_cov_scale S, and the AR(1) whitening model
# fgo.solver.position_whitening {tau_s: T, interval_s: DT} (docs/run.md "Position weighting"),
# over seeds that the README does NOT report: the default experiment is simulated with seed 1,
# then `plnav run --seeds N --seed-offset K` runs seeds 1+K .. K+N (default 21-40), with the
# experiments' defaults otherwise (init: auto, the data-sheet IMU densities, the unmodelled IMU
# errors of the scenario). The TC smoother is off (fgo.tc: false): it has no position factors.
# Prints one Markdown row per candidate: the loosely coupled FGO's 3D MAE (m, mean over seeds)
# per configuration and the mean over GPS+2PL, GPS+PL01 and GPS+PL02. Since issue 18 the default
# weighting is the estimator receiver class's (docs/ls.md "Receiver classes"), not this sweep:
# the sweep checks it, on seeds the README does not report.
#
#   bench/whitening_sweep.sh [PLNAV] [SEED_OFFSET] [SEEDS] [JOBS] [CANDIDATE...]
#   CANDIDATE: scale:S | whiten:TAU_S:INTERVAL_S
#   defaults: build/plnav 20 20 1 scale:1 scale:4 scale:8 scale:16 scale:32 whiten:5:1 whiten:10:1
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
plnav="${1:-$here/../build/plnav}"
offset="${2:-20}"
seeds="${3:-20}"
jobs="${4:-1}"
shift $(($# < 4 ? $# : 4))
cands=("$@")
[[ ${#cands[@]} -gt 0 ]] ||
  cands=(scale:1 scale:4 scale:8 scale:16 scale:32 whiten:5:1 whiten:10:1)
scenario="$here/../examples/parking_lot/scenario.yaml"
[[ -x "$plnav" ]] || { echo "no plnav binary at $plnav (build it first)" >&2; exit 1; }
command -v jq > /dev/null || { echo "jq not found" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$plnav" simulate "$scenario" --out "$tmp/sim" --seed 1 > /dev/null 2>&1
exp="$tmp/sim/experiment.yaml"
grep -q "^seed: 1\$" "$exp" || { echo "simulated experiment is not seed 1" >&2; exit 1; }
grep -q "^fgo:" "$exp" && { echo "$exp already has an fgo: key; edit the script" >&2; exit 1; }

configs=("GPS+2PL" "GPS+PL01" "GPS+PL02" "GPS")
printf '| weighting |'
printf ' %s |' "${configs[@]}"
printf ' mean of the 3 PL configurations | run time (s) |\n|---|'
printf -- '---|%.0s' "${configs[@]}"
printf -- '---|---|\n'
for cand in "${cands[@]}"; do
  IFS=: read -r kind a b <<< "$cand"
  case "$kind" in
    scale) solver="position_cov_scale: $a"; label="position_cov_scale $a" ;;
    whiten)
      solver="position_whitening: {tau_s: $a, interval_s: $b}"
      label="whitening tau $a s, dt $b s" ;;
    *) echo "unknown candidate $cand (scale:S or whiten:TAU:DT)" >&2; exit 1 ;;
  esac
  e="$tmp/sim/experiment_${kind}_${a}_${b:-}.yaml"
  { cat "$exp"; printf 'fgo:\n  tc: false\n  solver: {%s}\n' "$solver"; } > "$e"
  start=$(date +%s)
  "$plnav" run "$e" --seeds "$seeds" --seed-offset "$offset" --jobs "$jobs" --quiet \
    --out "$tmp/run" > /dev/null
  secs=$(( $(date +%s) - start ))
  r="$tmp/run/results.json"
  printf '| %s |' "$label"
  sum=0
  for c in "${configs[@]}"; do
    v=$(jq -r --arg c "$c" '.configurations[] | select(.name == $c) | .fgo.mae_3d_m' "$r")
    printf ' %.3f |' "$v"
    [[ "$c" == "GPS" ]] || sum=$(echo "$sum + $v" | bc -l)
  done
  printf ' %.3f | %s |\n' "$(echo "$sum / 3" | bc -l)" "$secs"
  rm -rf "$tmp/run"
done
echo "(FGO 3D MAE in m, mean over seeds $((1 + offset))-$((offset + seeds)); $plnav)"
