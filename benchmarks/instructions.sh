#!/usr/bin/env bash
# The guard against slipping back (issue 33): counts the instructions of the
# paper's run (`marsim run --preset 2 --threads 1`, 20 agents, 3000 steps,
# the whole process) under callgrind, which repeat where wall time does not,
# and compares them with the figure committed in benchmarks/instructions.txt.
# It fails when the count is more than 5 % above that figure: a change that
# makes the step dearer on purpose updates the figure in the same commit.
# It says so, without failing, when the count is more than 5 % below.
#
#   bash benchmarks/instructions.sh          # builds target/release/marsim if missing
#   MARSIM_RELEASE_BIN=path bash benchmarks/instructions.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${MARSIM_RELEASE_BIN:-target/release/marsim}"
if [ ! -x "$BIN" ]; then
  cargo build --release -q -p marsim-cli --no-default-features
fi
if ! command -v valgrind >/dev/null 2>&1; then
  echo "instructions.sh: valgrind is not installed (apt-get install valgrind)" >&2
  exit 2
fi
# The hot kernels run in AVX2's lanes where the CPU has them
# (crates/marsim-core/src/index/wide.rs), and the committed figure is
# counted so: on a CPU without AVX2 the count is higher, and not comparable.
if ! grep -qw avx2 /proc/cpuinfo 2>/dev/null; then
  echo "instructions.sh: skipped: this CPU has no AVX2, and benchmarks/instructions.txt is counted with it" >&2
  exit 0
fi
count=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null \
  "$BIN" run --preset 2 --threads 1 --quiet 2>&1 >/dev/null |
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
committed=$(grep -v '^#' benchmarks/instructions.txt | grep -m1 -o '^[0-9]*')
if [ -z "$count" ] || [ -z "$committed" ]; then
  echo "instructions.sh: no count (callgrind said nothing, or benchmarks/instructions.txt has no figure)" >&2
  exit 2
fi
python3 - "$count" "$committed" <<'PY'
import sys
count, committed = int(sys.argv[1]), int(sys.argv[2])
ratio = count / committed
per = count / 60_000
print(f"the paper's run: {count / 1e6:.2f} M instructions ({per:.0f} an agent-step, whole process), "
      f"committed {committed / 1e6:.2f} M: {ratio - 1:+.1%}")
if ratio > 1.05:
    print("instructions.sh: more than 5 % above benchmarks/instructions.txt; if this is meant, "
          "update the figure there in the same commit and say why", file=sys.stderr)
    sys.exit(1)
if ratio < 0.95:
    print("instructions.sh: more than 5 % below the committed figure: update "
          "benchmarks/instructions.txt to keep the guard tight")
PY
