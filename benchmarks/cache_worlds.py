"""Many small worlds stepped in turn, as VecEnv steps them, against one:
the pattern whose cache misses README's speed section counts.

    python benchmarks/cache_worlds.py WORLDS MODE AGENT_STEPS_DIV_20

MODE "step" steps every world once, in turn, until WORLDS × steps =
AGENT_STEPS_DIV_20 world-steps; "world" steps each world through all its
steps at once; "create" only builds the worlds (the baseline to subtract).
Run it under cachegrind, e.g.

    RAYON_NUM_THREADS=1 valgrind --tool=cachegrind --cache-sim=yes \\
        --LL=1048576,16,64 --cachegrind-out-file=/dev/null \\
        python benchmarks/cache_worlds.py 64 step 3200

and compare the "LLd misses" of 64 worlds with 1, each less its "create".
"""

import sys

import marsim

n, mode, total = int(sys.argv[1]), sys.argv[2], int(sys.argv[3])
worlds = [marsim.World(preset="2", seed=100 + k, set={"run.steps": 100000}) for k in range(n)]
steps = total // n
if mode == "world":
    for w in worlds:
        w.step(steps)
elif mode == "step":
    for _ in range(steps):
        for w in worlds:
            w.step(1)
elif mode != "create":
    sys.exit(f"invalid value for MODE: {mode!r} (allowed: step, world, create)")
