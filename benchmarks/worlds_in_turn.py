"""Where the many-world cost goes (issue 33): 64 plain `marsim.World`s of
20 agents stepped through the same steps three ways, one thread, so that
the differences are the call's own cost and the cache (docs/performance.md):

- "whole": each world runs all its steps in one `World.step(n)` call;
- "inturn1": world after world, one step a call (cache warm, call cost paid);
- "interleaved": every world one step, then the next step (the order a
  `VecEnv` steps them: each world's state cold again).

    RAYON_NUM_THREADS=1 python benchmarks/worlds_in_turn.py [WORLDS] [STEPS]

Prints agent-steps per second for each, twice, in turn.
"""

import sys
import time

import marsim


def rate(n, steps, mode):
    ws = [marsim.World(preset="2", seed=i + 1) for i in range(n)]
    t = time.perf_counter()
    if mode == "interleaved":
        for _ in range(steps):
            for w in ws:
                w.step(1)
    elif mode == "inturn1":
        for w in ws:
            for _ in range(steps):
                w.step(1)
    else:
        for w in ws:
            w.step(steps)
    return n * 20 * steps / (time.perf_counter() - t)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 64
    steps = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    for _ in range(2):
        for mode in ("whole", "inturn1", "interleaved"):
            print(f"{mode}: {rate(n, steps, mode) / 1e6:.3f} M agent-steps/s", flush=True)


if __name__ == "__main__":
    main()
