#!/usr/bin/env bash
# Two builds of `marsim` against each other by swarm size (issue 33): for
# each size, preset 2 with its layout repeated over `field.tiles` and 20
# agents a tile, one thread, whole processes paired by benchmarks/paired.py
# (A = NEW, B = OLD, run in turn), and each build's start alone (`--steps 1`).
# Prints per size the pairs' median ratio A/B with its range, and each
# build's median time an agent-step less its start. Noisy hosts move the
# nanoseconds from hour to hour; the paired ratio is the figure to quote.
#
#   bash benchmarks/swarm_sizes.sh NEW_BINARY OLD_BINARY [PAIRS]
#
# Takes about 3 minutes with the default 11 pairs. Run it with nothing
# else running.
set -euo pipefail
if [ $# -lt 2 ] || [ ! -x "$1" ] || [ ! -x "$2" ]; then
  echo "usage: bash benchmarks/swarm_sizes.sh NEW_BINARY OLD_BINARY [PAIRS] (both executable)" >&2
  exit 2
fi
new=$1 old=$2 pairs=${3:-11}
paired() { python3 "$(dirname "$0")/paired.py" "$@"; }
# tiles, agents, steps: about half a second a run each.
sizes=("1,1 20 30000" "5,10 1000 600" "20,25 10000 150" "50,50 50000 24")
median() { paired -n "$1" -- "${@:2}" | awk '/^A wall s/ {print $5}'; }
per() { # a whole run's median less its start's, per agent-step: seconds, start, agents, steps
  python3 -c "print(round(($1 - $2) / ($3 * ($4 - 1)) * 1e9))"
}
printf '%-8s %7s %6s  %-26s %10s %10s\n' tiles agents steps "A/B wall (min-max)" "A ns" "B ns"
for s in "${sizes[@]}"; do
  read -r t n k <<<"$s"
  args=(run --preset 2 --threads 1 --quiet --set "field.tiles=[$t]" --agents "$n" --agents-every 0)
  ratio=$(paired -n "$pairs" --vs "$old ${args[*]} --steps $k" -- "$new" "${args[@]}" --steps "$k" |
    awk '/^A\/B wall/ {printf "%s (%s-%s)", $4, $3, $5}')
  a=$(per "$(median 5 "$new" "${args[@]}" --steps "$k")" "$(median 3 "$new" "${args[@]}" --steps 1)" "$n" "$k")
  b=$(per "$(median 5 "$old" "${args[@]}" --steps "$k")" "$(median 3 "$old" "${args[@]}" --steps 1)" "$n" "$k")
  printf '%-8s %7s %6s  %-26s %10s %10s\n' "[$t]" "$n" "$k" "$ratio" "$a" "$b"
done
