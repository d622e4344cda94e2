"""Time against instructions, source line by source line (issue 33).

A line whose share of the time runs well ahead of its share of the
instructions waits on something the instruction count does not see: a
cache miss, a mispredicted jump, a long division or root. This runs one
marsim command under callgrind (its instructions by source line, the
innermost inlined line as the line tables give it) and several times under
`perf record -e cpu-clock` (its samples by the same lines, `perf report
--sort srcline`), and prints the lines whose time most exceeds their
instructions, the lines that take at least twice their share of the
instructions in time, summed, and the time in lines callgrind does not
see (the kernel's).

    python3 benchmarks/line_shares.py MARSIM [--runs 5] [--top 15] [--line FILE:LINE ...] -- ARGS...

for example, 600 steps of 10 000 agents:

    python3 benchmarks/line_shares.py target/release/marsim -- run --preset 2 \
        --set 'field.tiles=[20,25]' --agents 10000 --agents-every 0 \
        --threads 1 --quiet --steps 601

Needs valgrind and perf (Debian `linux-perf`), and a build with line
tables (the release profile keeps them). Both tools name a line by its
file's base name. The shares are of the whole process: time on a shared
host also carries the neighbours' use of the caches. About 2 minutes
under callgrind and 10 s of perf for the example; `perf report` then takes
a minute a run to map the samples to lines. Exit status 0, or 2 for a bad
argument or a failed tool.
"""

import argparse
import collections
import os
import shutil
import subprocess
import sys
import tempfile

import callgrind_costs

def fail(message: str) -> None:
    print(f"line_shares.py: {message}", file=sys.stderr)
    sys.exit(2)


def run(cmd: list[str]) -> subprocess.CompletedProcess:
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.stderr.write(done.stderr[-2000:])
        fail(f"{' '.join(cmd[:3])} ... failed (exit {done.returncode})")
    return done


def callgrind_lines(path: str) -> collections.Counter:
    """Exclusive instructions by (file's base name:line) from a callgrind
    output file (read by `callgrind_costs`)."""
    lines: collections.Counter = collections.Counter()
    for c in callgrind_costs.costs(path):
        lines[f"{os.path.basename(c.file)}:{c.line}"] += c.cost
    return lines


def perf_lines(path: str) -> collections.Counter:
    out = run(["perf", "report", "-i", path, "--no-children", "--sort", "srcline",
               "--stdio", "-n"]).stdout
    lines: collections.Counter = collections.Counter()
    for row in out.splitlines():
        parts = row.split()
        if row.startswith("#") or len(parts) < 3 or not parts[1].isdigit():
            continue
        lines[parts[2]] += int(parts[1])
    return lines


def file_line(text: str) -> str:
    name, _, line = text.rpartition(":")
    if not name or not line.isdigit():
        raise argparse.ArgumentTypeError(f"{text!r} is not FILE:LINE (e.g. wall_blocks.rs:78)")
    return text


def main() -> int:
    argv = sys.argv[1:]
    if "--" not in argv:
        fail("usage: line_shares.py MARSIM [--runs N] [--top N] -- ARGS... (no --)")
    cut = argv.index("--")
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("marsim")
    ap.add_argument("--runs", type=int, default=5, help="perf runs (default 5)")
    ap.add_argument("--top", type=int, default=15, help="lines printed (default 15)")
    ap.add_argument("--line", action="append", default=[], metavar="FILE:LINE", type=file_line,
                    help="print this line's shares too (repeatable), e.g. wall_blocks.rs:78")
    args = ap.parse_args(argv[:cut])
    command = argv[cut + 1:]
    if not (os.path.isfile(args.marsim) and os.access(args.marsim, os.X_OK)):
        ap.error(f"marsim: {args.marsim!r} is not an executable file")
    if args.runs < 1 or args.top < 1:
        ap.error(f"--runs {args.runs} and --top {args.top} must be at least 1")
    if not command:
        ap.error("no marsim arguments after --")
    for tool in ("valgrind", "perf"):
        if shutil.which(tool) is None:
            fail(f"{tool} is not installed (Debian: valgrind, linux-perf)")

    with tempfile.TemporaryDirectory() as tmp:
        cg = os.path.join(tmp, "cg.out")
        run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}", args.marsim, *command])
        instructions = callgrind_lines(cg)
        samples: collections.Counter = collections.Counter()
        for k in range(args.runs):
            data = os.path.join(tmp, f"perf.{k}")
            run(["perf", "record", "-q", "-e", "cpu-clock", "-F", "4000", "-o", data,
                 args.marsim, *command])
            samples += perf_lines(data)

    ti, ts = sum(instructions.values()), sum(samples.values())
    if ti == 0 or ts == 0:
        fail(f"no counts ({ti} instructions, {ts} samples)")
    share = {k: (100 * samples[k] / ts, 100 * instructions[k] / ti)
             for k in set(samples) | set(instructions)}
    print(f"{ti:,} instructions; {ts:,} samples over {args.runs} runs")
    print(f"{'time %':>7} {'instr %':>7}  line")
    ahead = sorted(share.items(), key=lambda kv: (kv[1][1] - kv[1][0], kv[0]))
    for line, (t, i) in ahead[:args.top]:
        print(f"{t:7.2f} {i:7.2f}  {line}")
    for line in args.line:
        t, i = share.get(line, (0.0, 0.0))
        seen = "asked for" if line in share else "asked for; neither tool saw it"
        print(f"{t:7.2f} {i:7.2f}  {line} ({seen})")
    unseen = sum(t for t, i in share.values() if i == 0)
    lead = [(t, i) for t, i in share.values() if t > 2 * i > 0 and t >= 0.2]
    print(f"lines at least twice as slow as their instructions (each >= 0.2 % of the time): "
          f"{sum(t for t, _ in lead):.1f} % of the time, {sum(i for _, i in lead):.1f} % of the "
          f"instructions; lines callgrind does not see (the kernel's): {unseen:.1f} % of the time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
