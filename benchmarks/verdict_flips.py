"""How often the paper's claims change verdict between two sets of seeds of
one and the same build (issue 33): the false-alarm rate of the docking
rule's second half ("every claim's verdict unchanged", benchmarks/dock.py).

A change that moves the golden digests decorrelates every run's trajectory,
so docking compares, in effect, two independent sets of 30 seeds. This runs
`marsim reproduce --seeds 30 --score` of one build at master seed 1 and at
each master seed of a range, and prints which claims' verdicts differ from
master seed 1's. A claim whose measured value sits near its threshold flips
with the seeds alone.

    python3 benchmarks/verdict_flips.py MARSIM [--masters 2-11] [--seeds 30] [--steps 3000]

About 2 s a master seed on two cores. Exit status 0.
"""

import argparse
import json
import subprocess
import sys


def verdicts(marsim: str, master: int, seeds: int, steps: int) -> dict:
    out = subprocess.run(
        [marsim, "reproduce", "--seeds", str(seeds), "--steps", str(steps), "--master-seed", str(master),
         "--quiet", "--score"],
        capture_output=True, text=True, check=True,
    ).stdout
    return {c["id"]: c["holds"] for c in json.loads(out)["claims"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("marsim")
    ap.add_argument("--masters", default="2-11", help="a range FIRST-LAST of master seeds to compare with 1")
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--steps", type=int, default=3000)
    a = ap.parse_args()
    try:
        first, last = (int(v) for v in a.masters.split("-"))
    except ValueError:
        ap.error(f"--masters {a.masters!r}: a range FIRST-LAST of integers, such as 2-11")
    if first > last or first < 0:
        ap.error(f"--masters {a.masters!r}: FIRST at most LAST, neither negative")
    base = verdicts(a.marsim, 1, a.seeds, a.steps)
    differ = 0
    for m in range(first, last + 1):
        v = verdicts(a.marsim, m, a.seeds, a.steps)
        flips = sorted(k for k in base if v.get(k) != base[k])
        differ += bool(flips)
        print(f"master seed {m}: {', '.join(flips) if flips else 'the same verdicts'}", flush=True)
    n = last - first + 1
    print(f"{differ} of {n} master seeds change at least one of the {len(base)} verdicts of master seed 1")
    return 0


if __name__ == "__main__":
    sys.exit(main())
