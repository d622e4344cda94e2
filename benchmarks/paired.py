"""Whole-process times of a command, alone or paired with a second one
(issue 33's paired runs): A, or A and B in turn (A B A B ...), each run
timed from its start to its exit with its start-up included, and the ratio
A/B taken pair by pair, so that a host's changes of pace during the call
cancel. Python's standard library only (the wall clock is
`time.perf_counter`; CPU time and peak memory are the kernel's account of
the reaped child, `os.wait4`). Run it with nothing else on the machine.

    python3 benchmarks/paired.py -n 31 --vs 'OLD run --preset 2 --threads 1 --quiet' \\
        -- NEW run --preset 2 --threads 1 --quiet

Prints, per command, the minimum, median and maximum of its wall seconds,
CPU seconds (user + system) and peak resident MiB, then A/B's for wall and
CPU: quote the medians, and read a wide range as a noisy host. A peak
never reads below this script's own (about 14 MiB): Linux carries a
process's peak across the exec that starts the command. The
commands' output is thrown away; they run without a shell (write `sh -c
'...'` for a pipe). Exit status 2 on unusable arguments or a command that
cannot start.
"""
import argparse
import os
import shlex
import statistics
import sys
import time


def timed(cmd: list[str]) -> tuple[float, float, float]:
    """One run of `cmd`, its streams on /dev/null: wall seconds, CPU
    seconds, peak MiB."""
    null = [(os.POSIX_SPAWN_OPEN, fd, os.devnull, flags, 0) for fd, flags in ((0, os.O_RDONLY), (1, os.O_WRONLY), (2, os.O_WRONLY))]
    start = time.perf_counter()
    pid = os.posix_spawnp(cmd[0], cmd, os.environ, file_actions=null)
    _, _, usage = os.wait4(pid, 0)
    wall = time.perf_counter() - start
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024


def row(name: str, values: list[float]) -> str:
    v = sorted(values)
    return f"{name:16s} {v[0]:11.4f} {statistics.median(v):11.4f} {v[-1]:11.4f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-n", "--runs", type=int, default=5, help="timed runs of each command (default 5)")
    ap.add_argument("--warmup", type=int, default=1, help="untimed runs of each first (default 1)")
    ap.add_argument("--vs", metavar="COMMAND_B", help="the baseline, one string split as a shell splits words")
    ap.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND [ARG ...]")
    a = ap.parse_args()
    cmd_a = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not cmd_a:
        ap.error("a command after --")
    if not 1 <= a.runs <= 1000:
        ap.error(f"invalid value for `-n`: {a.runs} (allowed: 1 to 1000)")
    if not 0 <= a.warmup <= 100:
        ap.error(f"invalid value for `--warmup`: {a.warmup} (allowed: 0 to 100)")
    cmds = {"A": cmd_a}
    if a.vs is not None:
        cmds["B"] = shlex.split(a.vs)
        if not cmds["B"]:
            ap.error("invalid value for `--vs`: an empty command")
    runs: dict[str, list[tuple[float, float, float]]] = {k: [] for k in cmds}
    try:
        for i in range(a.warmup + a.runs):
            for k, c in cmds.items():
                t = timed(c)
                if i >= a.warmup:
                    runs[k].append(t)
    except OSError as e:
        print(f"paired.py: cannot start {e.filename}: {e.strerror}", file=sys.stderr)
        sys.exit(2)
    print(f"{'':16s} {'min':>11s} {'median':>11s} {'max':>11s}")
    for k, r in runs.items():
        for j, what in enumerate(("wall s", "cpu s", "peak MiB")):
            print(row(f"{k} {what}", [x[j] for x in r]))
    if "B" in runs:
        for j, what in enumerate(("wall", "cpu")):
            ratios = [x[j] / y[j] for x, y in zip(runs["A"], runs["B"]) if y[j] > 0]
            if ratios:
                print(row(f"A/B {what}", ratios))


if __name__ == "__main__":
    main()
