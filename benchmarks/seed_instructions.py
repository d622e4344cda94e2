"""Instructions of the paper's world over many seeds, two builds paired
(issue 33). A change that moves the golden digests also moves every run's
trajectory, and with it the work: on one seed the instructions of the
paper's run swing by several per cent either way (at 50cb9e4, seeds 1-6
of preset 2 cost 152.7-165.4 M), so one seed cannot say whether such a
change made the step cheaper. This counts, under callgrind, `marsim run
--preset 2 --threads 1 --seed K` for each seed K of a range with both
builds, and prints each pair, the means and the paired ratio.

The rule, fixed before the result is read: a change that moves the digests
for speed is kept only if it docks (benchmarks/dock.py) and the mean count
over seeds 101-110 (seeds no tuning has looked at) is lower with it.

    python3 benchmarks/seed_instructions.py OLD_MARSIM NEW_MARSIM [--first 101] [--count 10]

Takes about 15 s a run (5 minutes with the defaults). Exit status 0 when the
new mean is lower, 1 when not.
"""

import argparse
import re
import statistics
import subprocess
import sys


def count(marsim: str, seed: int) -> int:
    run = subprocess.run(
        ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
         marsim, "run", "--preset", "2", "--threads", "1", "--quiet", "--seed", str(seed)],
        capture_output=True, text=True, check=True,
    )
    m = re.search(r"Collected : (\d+)", run.stderr)
    if not m:
        sys.exit(f"seed_instructions.py: callgrind gave no count for seed {seed}")
    return int(m.group(1))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--first", type=int, default=101)
    ap.add_argument("--count", type=int, default=10)
    a = ap.parse_args()
    if a.count < 1:
        ap.error(f"--count {a.count}: at least 1")
    olds, news = [], []
    print(f"{'seed':>6} {'old':>13} {'new':>13} {'new/old':>8}")
    for seed in range(a.first, a.first + a.count):
        o, n = count(a.old, seed), count(a.new, seed)
        olds.append(o)
        news.append(n)
        print(f"{seed:>6} {o:>13,} {n:>13,} {n / o:>8.3f}", flush=True)
    mo, mn = statistics.mean(olds), statistics.mean(news)
    fewer = sum(n < o for o, n in zip(olds, news))
    print(f"{'mean':>6} {mo:>13,.0f} {mn:>13,.0f} {mn / mo:>8.3f}  (new fewer on {fewer} of {a.count})")
    return 0 if mn < mo else 1


if __name__ == "__main__":
    sys.exit(main())
