#!/usr/bin/env bash
# Whether a `marsim` binary gives the same bits as others: for each run,
# the digest of `BIN run --quiet ARGS` against each reference binary's.
# scripts/pgo.sh keeps its profile-guided build only if this passes
# (crates/marsim-cli/tests/same_bits.rs drives it, a wrong binary included).
#
#   bash scripts/same_bits.sh BIN REF [REF ...] -- "ARGS" ["ARGS" ...]
#
# Each ARGS is one run's arguments after `marsim run --quiet`, in one word.
# Exit status 0 when every digest agrees; 1 naming the first run and
# binary that differ; 2 on a bad command line, a run that fails or output
# without a digest.
set -euo pipefail
usage() {
  echo "same_bits.sh: $1; usage: bash scripts/same_bits.sh BIN REF [REF ...] -- \"ARGS\" [\"ARGS\" ...]" >&2
  exit 2
}
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  [ -x "$1" ] || usage "$1 is not an executable file"
  bins+=("$1")
  shift
done
[ $# -gt 0 ] || usage "no -- before the runs"
shift
[ "${#bins[@]}" -ge 2 ] || usage "a binary and at least one reference are needed"
[ $# -gt 0 ] || usage "no run after --"

# A run that fails is no verdict on the bits: exit status 2, not 1.
digest() {
  local out
  # shellcheck disable=SC2086 # ARGS is a list of arguments
  out=$("$1" run --quiet $2) || {
    echo "same_bits.sh: \`$1 run --quiet $2\` failed" >&2
    exit 2
  }
  # Output without a digest is no verdict either.
  python3 -c '
import json, sys
try:
    print(json.loads(sys.argv[2])["digest"])
except (ValueError, KeyError, TypeError):
    sys.exit(f"same_bits.sh: `{sys.argv[1]}` printed no JSON with a digest")
' "$1 run --quiet $2" "$out" || exit 2
}
for a in "$@"; do
  got=$(digest "${bins[0]}" "$a")
  for ref in "${bins[@]:1}"; do
    want=$(digest "$ref" "$a")
    if [ "$got" != "$want" ]; then
      echo "same_bits.sh: \`marsim run $a\`: ${bins[0]} gives $got, $ref gives $want" >&2
      exit 1
    fi
  done
done
