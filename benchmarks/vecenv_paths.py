"""VecEnv.step against the two-pass path it replaced (issue 33), in one
process: two identical `VecEnv(64)` driven by the same actions, round after
round, one through `VecEnv.step` (each world writes its observations and
removals and says whether it ended as it finishes its step), the other
through `core.step` then `core.observe`, numpy's compare and a `step_count`
call per world (the path before 2026-12-24). Prints the median ratio of
their times (new over old) and its range; the two must give the same
observations. Not a test. Run with nothing else on the machine:

    RAYON_NUM_THREADS=1 python benchmarks/vecenv_paths.py [random|paper] [ROUNDS]
"""

import sys
import time

import numpy as np

from marsim import env

WORLDS, STEPS = 64, 150


def old_step(v, actions):
    """VecEnv.step as it was: the step, then a second pass over the worlds."""
    w = v._w
    a = np.ascontiguousarray(actions, dtype=np.float64)
    w.core.step(a, w.w_energy, w.w_map, w.rewards, w.parents)
    w.core.observe(w.obs)
    np.equal(w.parents, -3, out=v._term)
    ended = [
        k for k in range(v.num_envs)
        if w.core.step_count(k) >= w.max_steps or (w.remove and v._term[k].all())
    ]
    v._trunc[:] = False
    return ended


def main():
    policy = sys.argv[1] if len(sys.argv) > 1 else "random"
    rounds = sys.argv[2] if len(sys.argv) > 2 else "12"
    if policy not in ("random", "paper") or not rounds.isdigit() or int(rounds) < 1:
        print(f"invalid arguments {sys.argv[1:]} (allowed: [random|paper] [ROUNDS, a whole number >= 1])",
              file=sys.stderr)
        sys.exit(2)
    rounds = int(rounds)
    new, old = (env.VecEnv(WORLDS, seed=1, max_steps=100_000) for _ in range(2))
    new.reset()
    old.reset()
    rng = np.random.default_rng(0)
    acts = [rng.uniform(new.action_low, new.action_high, (WORLDS, new.agents, 4)) for _ in range(8)]
    ratios = []
    for _ in range(rounds):
        t = time.perf_counter()
        for i in range(STEPS):
            new.step(new.paper_gains() if policy == "paper" else acts[i % 8])
        t_new = time.perf_counter() - t
        t = time.perf_counter()
        for i in range(STEPS):
            old_step(old, old.paper_gains() if policy == "paper" else acts[i % 8])
        t_old = time.perf_counter() - t
        assert (new._w.obs == old._w.obs).all(), "the two paths disagree"
        ratios.append(t_new / t_old)
    ratios.sort()
    print(f"{policy}: VecEnv.step / the two-pass path {ratios[len(ratios) // 2]:.3f} "
          f"({ratios[0]:.3f}-{ratios[-1]:.3f}), {rounds} rounds of {STEPS} steps, {WORLDS} worlds")


if __name__ == "__main__":
    main()
