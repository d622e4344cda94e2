"""Nanoseconds an agent-step of a tiled swarm, whole processes (issue 33):
preset 2's layout repeated over `field.tiles`, `marsim run` with K steps
and with 1 step (its start: the world's construction, the first step, the
output) in turn, N times each; prints the median of the long runs less the
median start, over the agents and the K − 1 steps, and the same for the
fastest long run. Python's standard library only; the timing is
`paired.py`'s. Run it with nothing else on the machine: the host's pace
moves these figures from hour to hour (the paired ratios of `paired.py
--vs` do not).

    python3 benchmarks/agent_step_ns.py MARSIM --agents 10000 --tiles 20,25 \\
        [--steps 301] [-n 11] [--threads 1]

Exit status 0, or 2 on a bad argument or a run that fails to start.
"""

import argparse
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired import timed  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("marsim", help="the marsim binary")
    ap.add_argument("--agents", type=int, required=True, help="agents (20 a tile keeps preset 2's density)")
    ap.add_argument("--tiles", required=True, help="field.tiles as NX,NY, e.g. 20,25")
    ap.add_argument("--steps", type=int, default=301, help="steps of the long run (default 301)")
    ap.add_argument("-n", "--runs", type=int, default=11, help="runs of each (default 11)")
    ap.add_argument("--threads", type=int, default=1, help="worker threads (default 1)")
    a = ap.parse_args()
    if not (os.path.isfile(a.marsim) and os.access(a.marsim, os.X_OK)):
        ap.error(f"invalid value for `marsim`: {a.marsim} (allowed: an executable file)")
    parts = a.tiles.split(",")
    if len(parts) != 2 or not all(p.strip().isdigit() and int(p) >= 1 for p in parts):
        ap.error(f"invalid value for `--tiles`: {a.tiles} (allowed: NX,NY, two whole numbers >= 1)")
    for name, value, low in (("--agents", a.agents, 1), ("--steps", a.steps, 2), ("-n", a.runs, 1), ("--threads", a.threads, 1)):
        if value < low:
            ap.error(f"invalid value for `{name}`: {value} (allowed: a whole number >= {low})")
    base = [a.marsim, "run", "--preset", "2", "--quiet", "--threads", str(a.threads),
            "--set", f"field.tiles=[{a.tiles}]", "--agents", str(a.agents), "--agents-every", "0"]
    # A warm-up, untimed, that must succeed: a failing run's time means nothing.
    try:
        done = subprocess.run(base + ["--steps", str(a.steps)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    except OSError as e:
        print(f"agent_step_ns.py: cannot start {a.marsim}: {e.strerror}", file=sys.stderr)
        sys.exit(2)
    if done.returncode != 0:
        sys.stderr.write(done.stderr[-2000:])
        print(f"agent_step_ns.py: the run failed (exit {done.returncode})", file=sys.stderr)
        sys.exit(2)
    long_runs, starts = [], []
    try:
        for _ in range(a.runs):
            long_runs.append(timed(base + ["--steps", str(a.steps)])[0])
            starts.append(timed(base + ["--steps", "1"])[0])
    except OSError as e:
        print(f"agent_step_ns.py: cannot start {e.filename}: {e.strerror}", file=sys.stderr)
        sys.exit(2)
    start = statistics.median(starts)
    per = a.agents * (a.steps - 1) / 1e9
    median = statistics.median(long_runs)
    print(f"{a.agents} agents, [{a.tiles}], {a.steps} steps, {a.threads} thread(s), {a.runs} runs: "
          f"{(median - start) / per:.0f} ns an agent-step at the median "
          f"({median:.4f} s less a start of {start:.4f} s), {(min(long_runs) - start) / per:.0f} ns at the fastest")


if __name__ == "__main__":
    main()
