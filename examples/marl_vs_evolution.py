"""MARL against the paper's learning and evolution, on the same world.

One policy, shared by every agent, is trained with PPO (Stable-Baselines3)
on ``control="gains"``, ``reward="energy"``: each step it sets each agent's
four gains from the agent's observation, in place of eqs (8)-(9). It is
then evaluated on held-out seeds against the paper's own online learning
and group evolution (``marsim.World``), both under ``evolution=True`` (the
dead take the fittest's gains), on preset 2 for 3000 steps. Measures: the
map creation rate at steps 1500 and 3000, deaths per agent, and the mean
fitness at the end.

    pip install './crates/marsim-py[rl]' stable-baselines3   # PyTorch: several GB
    python examples/marl_vs_evolution.py --minutes 15 --out docs/marl

``--reward team_map`` trains on the group's shared reward (the wall points
the group found this step), ``--reward mixed`` on their sum with equal
weights (energy 1, team_map 1). The trained policy is saved as
``policy.zip`` in ``--out``; ``examples/record_episode.py`` records it.
``--combine DIR ...`` gathers the results.json of several runs (one per
reward) into one table and figure in ``--out``.

``--smoke`` (what CI runs, about a minute, no PyTorch) trains a linear
numpy policy by random search for a few iterations instead, and evaluates
on 2 seeds for 300 steps: it checks the pipeline, not the result.
"""

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

import marsim
from marsim import env

PRESET = "2"
TRAIN_SEED = 1
HELD_OUT = list(range(1001, 1031))  # never trained on
REWARDS = {"energy": "energy", "team_map": "team_map", "mixed": {"energy": 1.0, "team_map": 1.0}}


def evaluate(policy, seeds, steps):
    """Each seed's measures under ``policy`` (obs [worlds*agents, 22] ->
    gains [worlds*agents, 4]), all seeds as one VecEnv."""
    # Seeds in a row: world k is seed seeds[0] + k. One step past the
    # measured ones, so that no world resets itself before they are read.
    assert seeds == list(range(seeds[0], seeds[0] + len(seeds)))
    v = env.VecEnv(len(seeds), preset=PRESET, seed=seeds[0], max_steps=steps + 1, evolution=True)
    obs = v.reset()
    deaths = np.zeros(len(seeds))
    half = {}
    for t in range(1, steps + 1):
        a = policy(obs.reshape(-1, obs.shape[-1])).reshape(len(seeds), v.agents, 4)
        obs, _, _, _, infos = v.step(np.clip(a, v.action_low, v.action_high))
        deaths += (infos["parent"] != -1).sum(axis=1)
        if t == steps // 2:
            half = {k: v.measures(k)[0] for k in range(len(seeds))}
    final = [v.measures(k) for k in range(len(seeds))]
    return [
        {"seed": s, "map_1500": half[k], "map_3000": final[k][0], "deaths_per_agent": deaths[k] / v.agents,
         "mean_fitness": final[k][1]}
        for k, s in enumerate(seeds)
    ]


def paper(seeds, steps):
    out = []
    for s in seeds:
        w = marsim.World(preset=PRESET, seed=s, set={"run.steps": steps})
        deaths = 0
        for t in range(1, steps + 1):
            st = w.step()
            deaths += st["deaths"]
            if t == steps // 2:
                m1500 = st["map_rate"]
        out.append({"seed": s, "map_1500": m1500, "map_3000": st["map_rate"],
                    "deaths_per_agent": deaths / w.agents()["x"].size, "mean_fitness": st["mean_fitness"]})
    return out


def train_ppo(minutes, worlds, reward, out):
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    venv = env.sb3_vec_env(worlds, preset=PRESET, seed=TRAIN_SEED, max_steps=3000, evolution=True,
                           reward=REWARDS[reward])

    class Budget(BaseCallback):
        def __init__(self):
            super().__init__()
            self.end = time.time() + 60 * minutes

        def _on_step(self):
            return time.time() < self.end

    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=4096, n_epochs=4, learning_rate=3e-4,
                policy_kwargs={"net_arch": [64, 64]}, seed=TRAIN_SEED, verbose=0)
    start = time.time()
    model.learn(total_timesteps=10**9, callback=Budget())
    info = {"library": "stable-baselines3 PPO", "minutes": (time.time() - start) / 60,
            "agent_steps": int(model.num_timesteps), "worlds": worlds, "reward": REWARDS[reward]}
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / "policy.zip")
    return (lambda o: model.predict(o, deterministic=True)[0]), info


def train_smoke(iterations, steps):
    """Random search over a linear policy (numpy only): the CI smoke run."""
    rng = np.random.default_rng(TRAIN_SEED)
    hi = env.VecEnv(1, preset=PRESET).action_high
    w = np.zeros((22, 4))
    bias = hi / 2

    def policy_of(w):
        return lambda o: np.clip(o @ w + bias, 0, hi)

    def score(w):
        return statistics.mean(r["mean_fitness"] for r in evaluate(policy_of(w), [TRAIN_SEED], steps))

    best = score(w)
    for _ in range(iterations):
        cand = w + rng.normal(0, 0.5, w.shape)
        s = score(cand)
        if s > best:
            w, best = cand, s
    return policy_of(w), {"library": "numpy random search (smoke)", "iterations": iterations}


def table(rows_by_name):
    keys = ["map_1500", "map_3000", "deaths_per_agent", "mean_fitness"]
    lines = ["| policy | " + " | ".join(keys) + " |", "|---|" + "---|" * len(keys)]
    for name, rows in rows_by_name.items():
        cells = []
        for k in keys:
            xs = [r[k] for r in rows]
            q = np.percentile(xs, [25, 50, 75])
            cells.append(f"{q[1]:.3f} [{q[0]:.3f}, {q[2]:.3f}]")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def reward_name(info):
    r = info.get("reward", "energy")
    return r if isinstance(r, str) else " + ".join(f"{w:g} {k}" for k, w in r.items())


def write(out, rows_by_name):
    """table.md and comparison.png of ``rows_by_name`` (name -> per-seed rows)."""
    out.mkdir(parents=True, exist_ok=True)
    text = table(rows_by_name)
    (out / "table.md").write_text(text + "\n")
    print(text)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    names = list(rows_by_name)
    fig, axes = plt.subplots(1, 4, figsize=(3.4 * 4, 3.4))
    for ax, k in zip(axes, ["map_1500", "map_3000", "deaths_per_agent", "mean_fitness"]):
        ax.boxplot([[r[k] for r in rows_by_name[n]] for n in names])
        ax.set_xticks(range(1, len(names) + 1), [_label(n) for n in names], fontsize=8)
        ax.set_title(k)
    fig.tight_layout()
    fig.savefig(out / "comparison.png", dpi=110)
    plt.close(fig)


def _label(name):
    """A table row's name, short enough for a box plot's axis."""
    short = name.split(" (")[0].replace("trained, ", "").replace(" reward", "")
    return short.replace(" + ", " +\n").replace(": ", ":\n")


def combine(dirs, out):
    """One table of several runs' results.json: each trained policy, then
    the paper's learning once (the same seeds and world in every run)."""
    rows, paper_rows = {}, None
    for d in dirs:
        r = json.loads((Path(d) / "results.json").read_text())
        rows[f"trained, {reward_name(r['training'])} reward ({r['training']['library']})"] = r["trained"]
        if paper_rows is not None and paper_rows != r["paper"]:
            raise SystemExit(f"{d}: its paper rows differ from the first run's: not the same seeds")
        paper_rows = r["paper"]
    rows["paper: eqs (8)-(10)"] = paper_rows
    write(Path(out), rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--minutes", type=float, default=15.0, help="PPO's training budget")
    ap.add_argument("--worlds", type=int, default=16, help="worlds trained on at once")
    ap.add_argument("--reward", choices=sorted(REWARDS), default="energy", help="what PPO is trained on")
    ap.add_argument("--out", default="runs/marl")
    ap.add_argument("--smoke", action="store_true", help="numpy policy, 2 seeds, 300 steps (CI)")
    ap.add_argument("--combine", nargs="+", metavar="DIR", help="gather these runs' results into --out")
    a = ap.parse_args()
    out = Path(a.out)
    if a.combine:
        return combine(a.combine, out)
    steps, seeds = (300, HELD_OUT[:2]) if a.smoke else (3000, HELD_OUT)
    policy, info = train_smoke(3, 100) if a.smoke else train_ppo(a.minutes, a.worlds, a.reward, out)
    results = {"trained": evaluate(policy, seeds, steps), "paper": paper(seeds, steps)}
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps({"training": info, "steps": steps, **results}, indent=1))
    write(out, {f"trained ({info['library']})": results["trained"], "paper: eqs (8)-(10)": results["paper"]})


if __name__ == "__main__":
    main()
