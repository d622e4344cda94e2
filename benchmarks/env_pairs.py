"""Two builds of the `marsim` Python package against each other on whole
VecEnv episodes (issue 33): 64 worlds x 20 agents, 3000 steps, one
thread, then five plain worlds' `World.step(3000)` one after another in
the same process. Runs alternate between the builds (ABBA...), each in a
fresh Python, so that a noisy host's changes of pace fall on both. Not a
test. Run it with nothing else running.

    python benchmarks/env_pairs.py OLD_DIR NEW_DIR [PAIRS] [POLICY]

OLD_DIR and NEW_DIR each hold a `marsim` package directory (a copy of
crates/marsim-py/python/marsim after `maturin develop --release` of
each build); POLICY is "paper" (each agent's learnt gains: a plain run's
dynamics; the default) or "random", or "one" for the five plain worlds
alone (no VecEnv in the process). Prints each build's median ns per
agent-step, its VecEnv-to-one-world ratio taken run by run, and the new
build's time over the old's, pair by pair (median and range): the
VecEnv's, or with "one" the plain worlds'.
"""

import json
import os
import statistics
import subprocess
import sys

CODE = r"""
import json, time
import numpy as np
import marsim
from marsim import env
policy = {policy!r}
vec = float("nan")
if policy != "one":
    v = env.VecEnv(64, seed=1, max_steps=3000)
    v.reset()
    rng = np.random.default_rng(0)
    acts = [rng.uniform(v.action_low, v.action_high, (64, v.agents, 4)) for _ in range(8)]
    t = time.perf_counter()
    for i in range(3000):
        v.step(v.paper_gains() if policy == "paper" else acts[i % 8])
    vec = (time.perf_counter() - t) / (64 * 20 * 3000)
ws = [marsim.World(preset="2", seed=s) for s in range(1, 6)]
t = time.perf_counter()
for w in ws:
    w.step(3000)
one = (time.perf_counter() - t) / (5 * 20 * 3000)
print(json.dumps([vec, one]))
"""


def refuse(message: str) -> None:
    print(f"env_pairs.py: {message}", file=sys.stderr)
    sys.exit(2)


def main() -> None:
    if len(sys.argv) < 3:
        refuse("usage: " + __doc__.split("\n\n")[1].strip())
    dirs = {"old": sys.argv[1], "new": sys.argv[2]}
    pairs = sys.argv[3] if len(sys.argv) > 3 else "9"
    policy = sys.argv[4] if len(sys.argv) > 4 else "paper"
    for name, d in dirs.items():
        if not os.path.isdir(os.path.join(d, "marsim")):
            refuse(f"invalid value for {name.upper()}_DIR: {d!r} (allowed: a directory holding a marsim package)")
    if not pairs.isdigit() or int(pairs) < 1:
        refuse(f"invalid value for PAIRS: {pairs!r} (allowed: a whole number, at least 1)")
    if policy not in ("paper", "random", "one"):
        refuse(f"invalid value for POLICY: {policy!r} (allowed: paper, random, one)")
    pairs = int(pairs)
    runs = {"old": [], "new": []}
    for k in range(pairs):
        for name in ("old", "new") if k % 2 == 0 else ("new", "old"):
            env = {**os.environ, "RAYON_NUM_THREADS": "1", "PYTHONPATH": dirs[name]}
            out = subprocess.run(
                [sys.executable, "-c", CODE.format(policy=policy)],
                capture_output=True, text=True, env=env, check=True,
            )
            runs[name].append(json.loads(out.stdout))
    for name, r in runs.items():
        if policy == "one":
            print(f"{name}: one world {statistics.median(o for _, o in r) * 1e9:.0f} ns an agent-step")
            continue
        ratios = sorted(v / o for v, o in r)
        print(
            f"{name}: VecEnv {statistics.median(v for v, _ in r) * 1e9:.0f} ns an agent-step, "
            f"one world {statistics.median(o for _, o in r) * 1e9:.0f} ns; VecEnv / one world "
            f"{statistics.median(ratios):.3f} ({ratios[0]:.3f}-{ratios[-1]:.3f})"
        )
    part = 1 if policy == "one" else 0
    paired = sorted(n[part] / o[part] for n, o in zip(runs["new"], runs["old"]))
    what = "one world's" if policy == "one" else "VecEnv"
    print(
        f"new / old {what} time, {pairs} pairs, {policy} policy: "
        f"{statistics.median(paired):.3f} ({paired[0]:.3f}-{paired[-1]:.3f})"
    )


if __name__ == "__main__":
    main()
