"""Agent-steps per second of marsim.env with random actions, observations
included (issue 24's benchmark; not a test). Run with nothing else on the
machine:

    python benchmarks/env_speed.py            # VecEnv 64 x 20 at 1 and 2 threads, parallel_env
    python benchmarks/env_speed.py --vmas     # and VMAS's discovery, if `vmas` is installed
    python benchmarks/env_speed.py --episode  # whole 3000-step episodes, random and paper policy,
                                              # against one world's World.step(3000)

Each figure is the median of --repeats timings of --steps steps after a
warm-up; VecEnv's thread counts run in fresh processes (RAYON_NUM_THREADS).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

VEC = """
import json, sys, time
import numpy as np
from marsim import env
worlds, steps, repeats = {worlds}, {steps}, {repeats}
v = env.VecEnv(worlds, seed=1, max_steps=100_000)
v.reset()
rng = np.random.default_rng(0)
acts = [rng.uniform(v.action_low, v.action_high, (worlds, v.agents, 4)) for _ in range(8)]
for i in range(50):
    v.step(acts[i % 8])
rates = []
for _ in range(repeats):
    t = time.perf_counter()
    for i in range(steps):
        v.step(acts[i % 8])
    rates.append(worlds * v.agents * steps / (time.perf_counter() - t))
print(json.dumps(rates))
"""


EPISODE = """
import json, time
import numpy as np
import marsim
from marsim import env
worlds, policy, steps = {worlds}, {policy!r}, {steps}
v = env.VecEnv(worlds, seed=1, max_steps=steps)
v.reset()
rng = np.random.default_rng(0)
acts = [rng.uniform(v.action_low, v.action_high, (worlds, v.agents, 4)) for _ in range(8)]
t = time.perf_counter()
for i in range(steps):
    v.step(v.paper_gains() if policy == "paper" else acts[i % 8])
vec = worlds * v.agents * steps / (time.perf_counter() - t)
# One world at a time, five of them (one alone is over in 30 ms, too short
# to time on a noisy host).
ones = [marsim.World(preset="2", seed=s) for s in range(1, 6)]
t = time.perf_counter()
for one in ones:
    one.step(steps)
print(json.dumps({{"vec": vec, "one": 5 * 20 * steps / (time.perf_counter() - t)}}))
"""


def episode(threads: int, worlds: int, policy: str, steps: int = 3000) -> dict:
    """A whole episode of `worlds` worlds under `policy` ("random" or
    "paper": each agent's own learnt gains, so the dynamics are a plain
    run's), and one world's `World.step(steps)` (five worlds, one after
    another) in the same process."""
    return child(EPISODE.format(worlds=worlds, policy=policy, steps=steps), threads)


def child(code: str, threads: int):
    """What `code`, run in a fresh Python on `threads` rayon threads, prints
    as JSON."""
    p = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, "RAYON_NUM_THREADS": str(threads)},
        check=True,
    )
    return json.loads(p.stdout)


def vecenv(threads: int, worlds: int, steps: int, repeats: int) -> float:
    return statistics.median(child(VEC.format(worlds=worlds, steps=steps, repeats=repeats), threads))


def parallel(steps: int, repeats: int) -> float:
    import numpy as np
    from marsim import env

    e = env.parallel_env(max_steps=100_000)
    e.reset(seed=1)
    rng = np.random.default_rng(0)
    space = e.action_space("agent_0")
    acts = [{a: rng.uniform(space.low, space.high) for a in e.possible_agents} for _ in range(8)]
    for i in range(50):
        e.step(acts[i % 8])
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for i in range(steps):
            e.step(acts[i % 8])
        rates.append(len(e.possible_agents) * steps / (time.perf_counter() - t))
    return statistics.median(rates)


def vmas(worlds: int, steps: int, repeats: int) -> float:
    import torch
    import vmas as vm

    torch.set_num_threads(2)
    e = vm.make_env("discovery", num_envs=worlds, device="cpu", n_agents=20, continuous_actions=True)
    e.reset()
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(steps):
            e.step([e.get_random_action(a) for a in e.agents])
        rates.append(worlds * 20 * steps / (time.perf_counter() - t))
    return statistics.median(rates)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", type=int, default=64)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--vmas", action="store_true", help="also VMAS's discovery scenario (needs vmas and torch)")
    ap.add_argument("--vmas-worlds", type=int, default=1024, help="VMAS's batch beside --worlds (its best is 1k-4k)")
    ap.add_argument("--episode", action="store_true", help="whole episodes, random and paper policy, beside one world")
    a = ap.parse_args()
    if a.episode:
        for threads in (1, 2):
            for policy in ("random", "paper"):
                runs = [episode(threads, a.worlds, policy) for _ in range(a.repeats)]
                vec = statistics.median(r["vec"] for r in runs)
                one = statistics.median(r["one"] for r in runs)
                # Each run's ratio is taken within its process, so that the
                # host's changes of pace between runs cancel.
                ratios = sorted(r["one"] / r["vec"] for r in runs)
                print(
                    f"{a.worlds} worlds, {policy:6s} policy, {threads} thread(s): VecEnv {vec / 1e6:.3f} M agent-steps/s "
                    f"over 3000 steps; one World.step(3000) {one / 1e6:.3f} M; cost per agent-step "
                    f"{statistics.median(ratios):.2f}x one world's ({ratios[0]:.2f}-{ratios[-1]:.2f})"
                )
        return
    rows = []
    for threads in (1, 2):
        r = vecenv(threads, a.worlds, a.steps, a.repeats)
        rows.append((f"VecEnv {a.worlds} worlds x 20 agents, {threads} thread(s)", r))
    rows.append(("parallel_env, one world stepped from Python", parallel(a.steps * 10, a.repeats)))
    if a.vmas:
        try:
            for n, steps in ((a.worlds, a.steps), (a.vmas_worlds, max(a.steps // 10, 10))):
                rows.append((f"VMAS discovery, {n} worlds x 20 agents, 2 threads", vmas(n, steps, a.repeats)))
        except ImportError as e:
            rows.append((f"VMAS: not installed ({e.name})", float("nan")))
    for name, r in rows:
        print(f"{name:60s} {r / 1e6:8.3f} M agent-steps/s")


if __name__ == "__main__":
    main()
