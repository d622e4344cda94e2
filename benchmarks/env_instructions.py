"""Instructions per agent-step of marsim.env's VecEnv against plain worlds
(issue 33's "within 1.5x one world's cost"), counted by callgrind, which
repeat on a noisy host where wall time does not (benchmarks/env_speed.py
gives the wall-time figures). Not a test. Needs valgrind.

    python benchmarks/env_instructions.py              # 16 worlds, whole 3000-step episodes, ~8 min
    python benchmarks/env_instructions.py --worlds 4 --steps 300

Three workloads, each in a fresh process on one thread (RAYON_NUM_THREADS=1):
- `VecEnv(worlds)` stepped with the paper's policy (`paper_gains()`, the
  dynamics of a plain run), observations and rewards included;
- the same with random actions (8 fixed batches, as env_speed.py);
- `worlds` plain `marsim.World(preset="2", seed=k)`, each `World.step(steps)`
  in one call (one world's cost, as env_speed.py's "one World.step").
Each is counted with `steps` steps and with none; the difference over
worlds × 20 × steps is its cost per agent-step (Python's start, the import
and the worlds' construction cancel out).
"""

import argparse
import os
import re
import subprocess
import sys

CHILD = """
import sys
import numpy as np
import marsim
from marsim import env
mode, worlds, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
if mode == "one":
    ws = [marsim.World(preset="2", seed=s + 1) for s in range(worlds)]
    for w in ws:
        if steps:
            w.step(steps)
else:
    v = env.VecEnv(worlds, seed=1, max_steps=steps + 1)
    v.reset()
    rng = np.random.default_rng(0)
    acts = [rng.uniform(v.action_low, v.action_high, (worlds, v.agents, 4)) for _ in range(8)]
    for i in range(steps):
        v.step(v.paper_gains() if mode == "paper" else acts[i % 8])
"""

LABELS = {
    "paper": "VecEnv, paper's policy",
    "random": "VecEnv, random actions",
    "one": "plain worlds, World.step(steps)",
}


def count(mode: str, worlds: int, steps: int) -> int:
    """Instructions of one child process under callgrind."""
    cmd = [
        "valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
        sys.executable, "-c", CHILD, mode, str(worlds), str(steps),
    ]
    env = {**os.environ, "RAYON_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.exit(f"env_instructions.py: {mode} failed:\n{out.stderr[-2000:]}")
    m = re.search(r"Collected : (\d+)", out.stderr)
    if not m:
        sys.exit("env_instructions.py: callgrind printed no count (is valgrind installed?)")
    return int(m.group(1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--worlds", type=int, default=16)
    ap.add_argument("--steps", type=int, default=3000)
    a = ap.parse_args()
    if a.worlds < 1 or a.steps < 1:
        sys.exit(f"invalid value for `--worlds`/`--steps`: {a.worlds}/{a.steps} (allowed: at least 1 each)")
    agent_steps = a.worlds * 20 * a.steps
    per = {}
    for mode in ("paper", "random", "one"):
        base, full = count(mode, a.worlds, 0), count(mode, a.worlds, a.steps)
        per[mode] = (full - base) / agent_steps
    print(f"{a.worlds} worlds x 20 agents x {a.steps} steps, one thread, callgrind instructions per agent-step:")
    for mode, label in LABELS.items():
        ratio = per[mode] / per["one"]
        print(f"  {label:34} {per[mode]:7.0f}   {ratio:.3f}x one world's")


if __name__ == "__main__":
    main()
