#!/usr/bin/env bash
# A `marsim` built with profile-guided optimisation, for batch work (sweeps,
# reproductions, big swarms): rustc's `-Cprofile-generate`, a set of
# training runs, `llvm-profdata merge`, then `-Cprofile-use` (the workflow
# of the rustc book's chapter "Profile-guided Optimization"). The profile
# moves code, branches and inlining, never an operation on a number, so the
# result gives the same bits as `cargo build --release`: this script checks
# that on every training run and on the three presets' paper runs, and
# installs nothing that differs (exit status 1). On Linux with glibc it is
# also linked statically (below).
#
#   bash scripts/pgo.sh            # target/pgo/marsim (headless)
#   bash scripts/pgo.sh OUT        # the binary at OUT
#
# Needs llvm-profdata of rustc's own LLVM major version: rustup's
# llvm-tools, or Debian's (`apt-get install llvm-22` for rustc's LLVM 22).
# Takes about 6 minutes on 2 cores: two builds of the headless CLI, in
# target/pgo, and a few seconds of runs. RUSTFLAGS, if set, goes to both
# builds (say `-C target-cpu=native`); the digests are checked all the same.
#
# The training runs use seeds 11-15: the paper's run (seed 1) and the
# held-out seeds 101-110 of benchmarks/seed_instructions.py measure the
# result on runs the profile has not seen.
set -euo pipefail
if [ $# -gt 1 ]; then
  echo "usage: bash scripts/pgo.sh [OUT] (one path at most, got $#)" >&2
  exit 2
fi
OUT=$(realpath -m "${1:-$(dirname "$0")/../target/pgo/marsim}")
cd "$(dirname "$0")/.."
WORK="$PWD/target/pgo"

major=$(rustc -vV | sed -n 's/^LLVM version: \([0-9]*\).*/\1/p')
profdata=""
for c in "$(rustc --print target-libdir)/../bin/llvm-profdata" \
  "/usr/lib/llvm-$major/bin/llvm-profdata" "llvm-profdata-$major"; do
  if command -v "$c" >/dev/null 2>&1; then
    profdata=$(command -v "$c")
    break
  fi
done
if [ -z "$profdata" ]; then
  echo "pgo.sh: no llvm-profdata for rustc's LLVM $major: apt-get install llvm-$major (or rustup component add llvm-tools)" >&2
  exit 2
fi

# Linked statically where the host's C library allows it (glibc's
# `libc.a`, Debian's libc6-dev): a process then starts about 0.5 ms
# sooner, with no dynamic loader and no shared libraries to map (the
# paper's run's start, 2.0 ms -> 1.5 ms). The window needs the dynamic loader for its
# graphics libraries, but this build is headless. The host's triple is
# given as `--target`, so that the flag reaches the binary's crates and not
# the proc-macros, which a static C library cannot load. MARSIM_DYNAMIC=1
# builds it dynamic.
HOST=$(rustc -vV | sed -n 's/^host: //p')
static=""
if [ "${MARSIM_DYNAMIC:-0}" != 1 ] && [[ "$HOST" == *-linux-gnu ]]; then
  static="-C target-feature=+crt-static"
fi
build() { # target dir, extra rustflags
  RUSTFLAGS="${RUSTFLAGS:-} $static $2" cargo build --release -q -p marsim-cli \
    --no-default-features --target "$HOST" --target-dir "$1"
}
# The runs the profile is trained on, and checked by: one per line, the
# arguments after `marsim run --quiet`.
TRAIN=(
  "--preset 1 --threads 1 --seed 11"
  "--preset 2 --threads 1 --seed 12"
  "--preset 2 --threads 1 --seed 13"
  "--preset 3 --threads 1 --seed 14"
  "--preset 2 --threads 1 --seed 15 --set sonar.marks=beam"
  "--preset 2 --threads 1 --seed 15 --set collision.nearest=any_distance"
  "--preset 2 --threads 1 --seed 15 --set steering.wall_sense=walls"
  "--preset 2 --threads 2 --seed 11 --set field.tiles=[5,10] --agents 1000 --agents-every 0 --steps 300"
  "--preset 2 --threads 1 --seed 12 --set field.tiles=[20,25] --agents 10000 --agents-every 0 --steps 40"
)
# And the three presets' paper runs (seed 1), which it has not seen.
CHECK=("${TRAIN[@]}" "--preset 1 --threads 1" "--preset 2 --threads 1" "--preset 3 --threads 1")

echo "pgo.sh: the instrumented build"
rm -rf "$WORK/data"
build "$WORK/gen" "-Cprofile-generate=$WORK/data"
echo "pgo.sh: ${#TRAIN[@]} training runs"
for a in "${TRAIN[@]}"; do
  # shellcheck disable=SC2086
  "$WORK/gen/$HOST/release/marsim" run --quiet $a >/dev/null
done
"$profdata" merge -o "$WORK/marsim.profdata" "$WORK/data"
echo "pgo.sh: the optimised build"
build "$WORK/use" "-Cprofile-use=$WORK/marsim.profdata"

# Each run's digest against the instrumented build's (compiled without the
# profile), and MARSIM_PLAIN's if set (a plain release build of the same
# source, as .ci/run checks).
status=0
bash scripts/same_bits.sh "$WORK/use/$HOST/release/marsim" "$WORK/gen/$HOST/release/marsim" \
  ${MARSIM_PLAIN:+"$MARSIM_PLAIN"} -- "${CHECK[@]}" || status=$?
if [ "$status" -eq 1 ]; then
  echo "pgo.sh: the optimised build changed the bits: not installed" >&2
fi
[ "$status" -eq 0 ] || exit "$status"
mkdir -p "$(dirname "$OUT")"
cp "$WORK/use/$HOST/release/marsim" "$OUT.tmp"
mv "$OUT.tmp" "$OUT"
echo "pgo.sh: $OUT (${static:+static, }the same digests as the build without the profile on ${#CHECK[@]} runs)"
