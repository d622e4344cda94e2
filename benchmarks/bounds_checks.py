"""What a run's bounds checks cost, and where they are (issue 33).

Each index or slice the compiler cannot prove in bounds compiles to a
compare and a conditional jump to a block that calls one of core's panics
(`panic_bounds_check`, `slice_index_fail`, `unwrap_failed`, ...). This
runs one marsim command under `valgrind --tool=callgrind --dump-instr=yes`
(each instruction's count), finds those jumps in the binary's disassembly
(`objdump -d`; the panics called directly or through the GOT, as a PIE
calls them), and prints how often they ran: in all, by kind, and by site,
each with its chain of inlined source lines (`addr2line -i`), innermost
first. A jump comes with its compare, so the instructions are about twice
the jumps.

    python3 benchmarks/bounds_checks.py MARSIM [--top 30] -- ARGS...

for example the paper's run:

    python3 benchmarks/bounds_checks.py target/release/marsim -- run --preset 2 --threads 1 --quiet

Needs valgrind and binutils, an x86-64 build (it reads x86's jumps and a
PIE's relocations; elsewhere it would find no checks), and line tables
(the release profile keeps them). About 10 s for the example. A count points at a site;
removing the check there may still cost more than it saves (an extra live
value, a spill), so each change is counted whole (benchmarks/instructions.sh).
Exit status 0, or 2 for a bad argument or a failed tool.
"""

import argparse
import collections
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile

import callgrind_costs

# core's panics that a failed check calls (v0 mangling, as rustc emits).
PANICS = re.compile(
    r"panic_bounds_check|slice_index_fail|slice_\w*index\w*fail|unwrap_failed"
    r"|expect_failed|9panicking5panic$|9panicking9panic_fmt|assert_failed"
)
INSTRUCTION = re.compile(r"\s+([0-9a-f]+):\s+(.*)")
JUMP = re.compile(r"(j[a-z]+)\s+([0-9a-f]+) ")


def fail(message: str) -> None:
    print(f"bounds_checks.py: {message}", file=sys.stderr)
    sys.exit(2)


def run(cmd: list[str]) -> str:
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.stderr.write(done.stderr[-2000:])
        fail(f"{' '.join(cmd[:3])} ... failed (exit {done.returncode})")
    return done.stdout


def instruction_counts(path: str, binary: str) -> collections.Counter:
    """Each instruction's count in `binary`'s object, from a callgrind file
    with `positions: instr line` (read by `callgrind_costs`)."""
    counts: collections.Counter = collections.Counter()
    for c in callgrind_costs.costs(path):
        if c.obj.endswith(binary):
            counts[c.instr] += c.cost
    return counts


def check_jumps(binary: str) -> dict[int, str]:
    """The conditional jumps into a block that ends in a call of a panic:
    address, the panic's name."""
    panics = {}
    for row in run(["nm", binary]).splitlines():
        parts = row.split()
        if len(parts) == 3 and PANICS.search(parts[2]):
            panics[int(parts[0], 16)] = parts[2]
    slots = {}
    for row in run(["readelf", "-rW", binary]).splitlines():
        parts = row.split()
        if len(parts) >= 4 and parts[2] == "R_X86_64_RELATIVE" and int(parts[3], 16) in panics:
            slots[int(parts[0], 16)] = panics[int(parts[3], 16)]
    code = [(int(m.group(1), 16), m.group(2).strip())
            for m in map(INSTRUCTION.match, run(["objdump", "-d", "--no-show-raw-insn", binary])
                         .splitlines()) if m]
    blocks: dict[int, str] = {}
    for i, (_, text) in enumerate(code):
        if not text.startswith("call"):
            continue
        slot = re.search(r"# ([0-9a-f]+)", text)
        direct = re.match(r"call\s+([0-9a-f]+) ", text)
        name = (slot and slots.get(int(slot.group(1), 16))) or (
            direct and panics.get(int(direct.group(1), 16)))
        if not name:
            continue
        # The block: back to the instruction after a jump, return or call.
        j = i
        while j > 0 and not re.match(r"(jmp|ret|ud2|call)", code[j - 1][1]):
            j -= 1
        for address, _ in code[j:i + 1]:
            blocks[address] = name
    jumps = {}
    for address, text in code:
        m = JUMP.match(text)
        if m and m.group(1) != "jmp" and int(m.group(2), 16) in blocks:
            jumps[address] = blocks[int(m.group(2), 16)]
    return jumps


def kind(name: str) -> str:
    """A panic's plain name: `panic_bounds_check`, `slice_index_fail`, ..."""
    for plain in ("panic_bounds_check", "slice_index_fail", "unwrap_failed", "expect_failed",
                  "assert_failed", "panic_fmt"):
        if plain in name:
            return plain
    m = re.search(r"slice_\w*fail", name)
    return m.group(0) if m else "panic"


def main() -> int:
    argv = sys.argv[1:]
    if "--" not in argv:
        fail("no -- before the marsim arguments; usage: bounds_checks.py MARSIM [--top N] -- ARGS...")
    cut = argv.index("--")
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("marsim")
    parser.add_argument("--top", type=int, default=30, help="sites to print (default 30)")
    args = parser.parse_args(argv[:cut])
    if args.top < 1:
        fail(f"--top {args.top}: at least 1")
    if not argv[cut + 1:]:
        fail("no marsim arguments after --")
    if not (os.path.isfile(args.marsim) and os.access(args.marsim, os.X_OK)):
        fail(f"{args.marsim} is not an executable file")
    for tool in ("valgrind", "objdump", "nm", "readelf", "addr2line"):
        if not shutil.which(tool):
            fail(f"{tool} is not installed (apt-get install valgrind binutils)")
    with tempfile.TemporaryDirectory() as tmp:
        out = f"{tmp}/callgrind.out"
        done = subprocess.run(["valgrind", "--tool=callgrind", "--dump-instr=yes",
                               f"--callgrind-out-file={out}", args.marsim, *argv[cut + 1:]],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            sys.stderr.write(done.stderr[-2000:])
            fail(f"{args.marsim} failed under callgrind (exit {done.returncode})")
        total = re.search(r"Collected : (\d+)", done.stderr)
        counts = instruction_counts(out, os.path.basename(args.marsim))
    if not counts or not total:
        fail("callgrind counted nothing in the binary")
    jumps = check_jumps(args.marsim)
    ran = {a: counts[a] for a in jumps if counts.get(a)}
    by_kind: collections.Counter = collections.Counter()
    for a, n in ran.items():
        by_kind[kind(jumps[a])] += n
    whole = sum(ran.values())
    print(f"{whole / 1e6:.2f} M checks' jumps ran, of {int(total.group(1)) / 1e6:.2f} M instructions"
          f" ({2 * whole / int(total.group(1)):.1%} with their compares); by kind:")
    for name, n in by_kind.most_common():
        print(f"  {n / 1e6:8.3f} M  {name}")
    top = sorted(ran.items(), key=lambda item: -item[1])[:args.top]
    chains = run(["addr2line", "-a", "-i", "-e", args.marsim, *(hex(a) for a, _ in top)])
    frames = re.split(r"^0x[0-9a-f]+\n", chains, flags=re.M)[1:]
    print(f"\nthe {len(top)} sites that ran most (M jumps, kind, inlined lines innermost first):")
    for (a, n), frame in zip(top, frames):
        lines = [row.rsplit("/", 1)[-1] for row in frame.splitlines()]
        print(f"  {n / 1e6:7.3f}  {kind(jumps[a]):18s} {' < '.join(lines[:6])}")
    return 0


if __name__ == "__main__":
    # A pipe into `head` closes early: end quietly, as a shell tool does.
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.exit(main())
