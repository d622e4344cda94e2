"""The figures behind docs/calibration/failing-claims.md (issue 34, part
4): why `1-early-food` cannot hold under today's eq (8) reading, measured on
preset 1's first 300 steps, under today's defaults and with eq (8) as
printed (`learning.fp_rule = two_band`), 10 seeds each.

    python docs/calibration/failing_claims.py      # needs target/release/marsim

Prints, per reading: the share of agent-steps 1-300 at E_all >= E_high
(eq (8)'s decrease under three_band needs it), the mean G_fp change by step
300 (the claim wants <= -0.5) and the food visits per agent in steps 1-300
(the claim wants <= 0.5); each as the median over seeds and its range.
"""

import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MARSIM = os.environ.get("MARSIM", os.path.join(ROOT, "target", "release", "marsim"))
SEEDS = range(1, 11)
STEPS = 300


def one(seed, sets, out):
    cmd = [MARSIM, "run", "--preset", "1", "--seed", str(seed), "--steps", str(STEPS),
           "--agents-every", "1", "--quiet", "--out", out]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True)
    cfg = json.load(open(os.path.join(out, "summary.json")))
    e_high = cfg["config"]["learning"]["e_high"] * cfg["config"]["energy"]["e_max"]
    g0 = cfg["config"]["learning"]["g_fp"]
    n = cfg["agents"]
    rows = list(csv.DictReader(open(os.path.join(out, "agents.csv"))))
    high = sum(float(r["energy"]) >= e_high for r in rows) / len(rows)
    last = [float(r["g_fp"]) for r in rows if int(r["step"]) == STEPS]
    return high, statistics.mean(last) - g0, cfg["totals"]["food_visits"] / n


def main():
    if not os.path.isfile(MARSIM):
        sys.exit(f"no marsim at {MARSIM}: cargo build --release -p marsim-cli --no-default-features")
    for name, sets in [("today's defaults (three_band)", []),
                       ("eq (8) as printed (two_band)", ["learning.fp_rule=two_band"])]:
        cols = []
        with tempfile.TemporaryDirectory() as tmp:
            for s in SEEDS:
                cols.append(one(s, sets, os.path.join(tmp, str(s))))
        print(name)
        for i, what in enumerate(["share of agent-steps at E_all >= E_high",
                                  "mean G_fp change by step 300",
                                  "food visits per agent, steps 1-300"]):
            xs = [c[i] for c in cols]
            print(f"  {what}: median {statistics.median(xs):.3f} (range {min(xs):.3f} to {max(xs):.3f})")


if __name__ == "__main__":
    main()
