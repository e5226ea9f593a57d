# Sourced by the campaign scripts (bench/tc_phase_seeds.sh, bench/rtk_sim_seeds.sh,
# bench/tc_phase_fl_seeds.sh): their SEEDS argument is N (seeds 1..N) or FIRST:N (seeds
# FIRST..FIRST+N-1, e.g. 21:20 for the hold-out seeds 21..40). Sets seeds_first, seeds_count.
seeds_parse() {  # SEEDS
  if [[ "$1" == *:* ]]; then seeds_first="${1%%:*}"; seeds_count="${1##*:}"
  else seeds_first=1; seeds_count="$1"; fi
  [[ "$seeds_first" =~ ^[0-9]+$ && "$seeds_count" =~ ^[0-9]+$ ]] ||
    { echo "SEEDS must be N or FIRST:N (got '$1')" >&2; exit 2; }
}
# The old first-seed argument of a script (one session of grace): FIRST_SEED as given, with a
# deprecation line on stderr; refused together with FIRST:N.
seeds_old_first() {  # SCRIPT SEEDS FIRST_SEED
  echo "$1: the FIRST_SEED argument is deprecated; give SEEDS as FIRST:N" \
    "(here $3:$seeds_count)" >&2
  [[ "$2" != *:* ]] || { echo "$1: FIRST:N and FIRST_SEED both given" >&2; exit 2; }
  [[ "$3" =~ ^[0-9]+$ ]] || { echo "$1: FIRST_SEED must be a number (got '$3')" >&2; exit 2; }
  seeds_first="$3"
}
