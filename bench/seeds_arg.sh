# Sourced by the campaign scripts (bench/tc_phase_seeds.sh, bench/rtk_sim_seeds.sh,
# bench/tc_phase_fl_seeds.sh): their SEEDS argument is N (seeds 1..N) or FIRST:N (seeds
# FIRST..FIRST+N-1, e.g. 21:20 for the hold-out seeds 21..40). Sets seeds_first, seeds_count.
seeds_parse() {  # SEEDS
  # Whole-argument match, decimal (10#: "08" is eight, not an octal error), at most 6 digits
  # (a campaign of a million seeds is a typo, and bash arithmetic would wrap a 20-digit one).
  [[ "$1" =~ ^(([0-9]{1,6}):)?([0-9]{1,6})$ ]] ||
    { echo "SEEDS must be N or FIRST:N, numbers of up to 6 digits (got '$1')" >&2; exit 2; }
  seeds_first=$((10#${BASH_REMATCH[2]:-1}))
  seeds_count=$((10#${BASH_REMATCH[3]}))
  ((seeds_first >= 1 && seeds_count >= 1)) ||
    { echo "SEEDS: FIRST and N must be at least 1 (got '$1')" >&2; exit 2; }
}
# The old first-seed argument of a script (one session of grace): FIRST_SEED as given, with a
# deprecation line on stderr; refused together with FIRST:N.
seeds_old_first() {  # SCRIPT SEEDS FIRST_SEED
  [[ "$3" != -* ]] ||
    { echo "$1: options for the solver go after '--' (got '$3' as FIRST_SEED)" >&2; exit 2; }
  [[ "$2" != *:* ]] || { echo "$1: FIRST:N and FIRST_SEED both given" >&2; exit 2; }
  [[ "$3" =~ ^[0-9]{1,6}$ ]] && ((10#$3 >= 1)) ||
    { echo "$1: FIRST_SEED must be a number >= 1 (got '$3')" >&2; exit 2; }
  echo "$1: the FIRST_SEED argument is deprecated; give SEEDS as FIRST:N" \
    "(here $((10#$3)):$seeds_count)" >&2
  seeds_first=$((10#$3))
}
