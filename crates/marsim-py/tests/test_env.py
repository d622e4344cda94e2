"""marsim.env against PettingZoo's own tests and against marsim.World: the
paper's learning as the policy walks the paper's course to the bit, the
same seed and actions give the same bits, VecEnv's worlds are separate
envs' bits at any thread count, and bad actions are refused whole."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import marsim

env = pytest.importorskip("marsim.env", reason="the [rl] extra (pettingzoo, gymnasium) is not installed")
from pettingzoo.test import parallel_api_test, parallel_seed_test  # noqa: E402

LOSSY = {"energy.loss_per_step": 1.5}  # agents die, so restarts and evolution run


def test_pettingzoo_api_and_seed_tests_pass():
    parallel_api_test(env.parallel_env(max_steps=60), num_cycles=100)
    parallel_api_test(env.parallel_env(control="steer", reward="team_map", max_steps=40), num_cycles=50)
    parallel_seed_test(lambda: env.parallel_env(set=LOSSY, max_steps=50), num_cycles=50)


def test_the_paper_learning_as_policy_is_the_paper_world_to_the_bit():
    e = env.parallel_env(preset="3", set=LOSSY, max_steps=300, evolution=True)
    e.reset(seed=5)
    w = marsim.World(preset="3", seed=5, set={**LOSSY, "run.steps": 300})
    restarts = 0
    for _ in range(300):
        _, _, _, _, infos = e.step(e.paper_gains())
        w.step()
        restarts += sum(i["restarted"] for i in infos.values())
    assert restarts > 10, f"evolution ran: {restarts} restarts"
    # Unaligned, the env holds the gains it steered with, not the learnt ones.
    assert e.digest(aligned=False) != w.digest()
    assert e.digest() == w.digest()


def run(seed, actions_seed, steps=80, **kw):
    e = env.parallel_env(set=LOSSY, max_steps=steps, **kw)
    obs, _ = e.reset(seed=seed)
    rng = np.random.default_rng(actions_seed)
    trace = [np.stack([obs[a] for a in e.possible_agents])]
    for _ in range(steps):
        acts = {a: rng.uniform(e.action_space(a).low, e.action_space(a).high) for a in e.agents}
        obs, rew, _, _, _ = e.step(acts)
        if obs:
            trace.append(np.stack([obs[a] for a in e.possible_agents]))
            trace.append(np.array([rew[a] for a in e.possible_agents]))
    return e.digest(aligned=False), trace


def test_same_seed_and_actions_give_the_same_bits_and_others_do_not():
    d1, t1 = run(3, 7)
    d2, t2 = run(3, 7)
    assert d1 == d2 and all(np.array_equal(a, b) for a, b in zip(t1, t2))
    assert run(3, 8)[0] != d1 and run(4, 7)[0] != d1


def test_bad_actions_raise_naming_the_agent_and_change_nothing():
    e = env.parallel_env(max_steps=10)
    e.reset(seed=1)
    before = e.digest(aligned=False)
    good = {a: e.action_space(a).high / 2 for a in e.agents}
    for bad, needle in [
        ({**good, "agent_3": np.array([np.nan, 1, 1, 1])}, "agent_3"),
        ({**good, "agent_4": np.array([1.0, 1.0])}, "agent_4"),
        ({**good, "agent_5": np.array([1, 1, 1, 1e9])}, "agent_5"),
        ({k: v for k, v in good.items() if k != "agent_0"}, "agent_0"),
    ]:
        with pytest.raises(ValueError, match=needle):
            e.step(bad)
        assert e.digest(aligned=False) == before and e.step_count == 0
    with pytest.raises(ValueError, match="world"):
        env.VecEnv(2).digest(7)  # no such world: an error, not a panic
    with pytest.raises(marsim.ConfigError, match="on_death"):
        env.parallel_env(on_death="vanish")
    with pytest.raises(marsim.ConfigError, match="reward"):
        env.parallel_env(reward="money")


VEC = """
import sys
import numpy as np
from marsim import env
n, steps = 3, 40
v = env.VecEnv(n, seed=11, set={"energy.loss_per_step": 1.5}, max_steps=25)
v.reset()
rng = np.random.default_rng(0)
for _ in range(steps):
    v.step(rng.uniform(v.action_low, v.action_high, (n, v.agents, 4)))
print(" ".join(v.digest(k, aligned=False) for k in range(n)))
"""


def test_a_vecenv_is_separate_envs_at_any_thread_count():
    # World k is parallel_env(seed=11 + k) under the same actions, through
    # an automatic reset at step 25; at 1 and 2 threads alike.
    out = {}
    for threads in ("1", "2"):
        p = subprocess.run([sys.executable, "-c", VEC], capture_output=True, text=True,
                           env={**os.environ, "RAYON_NUM_THREADS": threads})
        assert p.returncode == 0, p.stderr
        out[threads] = p.stdout.split()
    assert out["1"] == out["2"]
    single = [env.parallel_env(seed=11 + k, set={"energy.loss_per_step": 1.5}, max_steps=25) for k in range(3)]
    for e in single:
        e.reset()
    low, high = single[0].action_space("agent_0").low, single[0].action_space("agent_0").high
    rng = np.random.default_rng(0)
    for _ in range(40):
        a = rng.uniform(low, high, (3, 20, 4))
        for k, e in enumerate(single):
            if not e.agents:
                e.reset()
            e.step({f"agent_{i}": a[k, i] for i in range(20)})
    assert [e.digest(aligned=False) for e in single] == out["1"]


def test_the_gymnasium_adapter_batches_every_agent():
    g = env.GymVectorEnv(2, max_steps=5, seed=1)
    obs, _ = g.reset()
    assert obs.shape == (40, len(env.OBSERVATION_NAMES)) and g.num_envs == 40
    for _ in range(6):
        obs, rew, term, trunc, _ = g.step(g.action_space.sample())
        assert obs.shape == (40, 22) and rew.shape == (40,) and g.single_observation_space.contains(obs[0])
    assert trunc.sum() == 0  # reset at step 5, then one step more


def test_the_marl_example_smoke_run_writes_its_table(tmp_path):
    # The CI-sized run: a numpy policy, 2 held-out seeds, 300 steps.
    ex = Path(__file__).resolve().parents[3] / "examples" / "marl_vs_evolution.py"
    p = subprocess.run([sys.executable, str(ex), "--smoke", "--out", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = (tmp_path / "table.md").read_text().splitlines()
    assert len(rows) == 4 and rows[2].startswith("| trained") and rows[3].startswith("| paper")
    res = json.loads((tmp_path / "results.json").read_text())
    assert [r["seed"] for r in res["paper"]] == [1001, 1002]


def test_a_pickled_env_goes_on_to_the_same_bits():
    # Subprocess vector envs (SB3, SuperSuit's concat, Ray) pickle envs.
    import pickle

    e = env.parallel_env(set=LOSSY, max_steps=100)
    e.reset(seed=2)
    rng = np.random.default_rng(1)
    space = e.action_space("agent_0")
    for _ in range(30):
        e.step({a: rng.uniform(space.low, space.high) for a in e.agents})
    copy = pickle.loads(pickle.dumps(e))
    assert copy.digest(aligned=False) == e.digest(aligned=False) and copy.step_count == 30
    for _ in range(30):
        acts = {a: rng.uniform(space.low, space.high) for a in e.agents}
        e.step(acts)
        copy.step(acts)
    assert copy.digest(aligned=False) == e.digest(aligned=False)
