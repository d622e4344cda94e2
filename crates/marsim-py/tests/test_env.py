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


def test_rgb_array_renders_the_field_as_the_world_draws_it():
    e = env.parallel_env(seed=3, render_mode="rgb_array")
    assert "rgb_array" in e.metadata["render_modes"] and e.metadata["render_fps"] > 0
    e.reset(seed=3)
    for _ in range(20):
        e.step({a: e.action_space(a).sample() for a in e.agents})
    frame = e.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.shape[1] == e.render_width
    pink = int((frame.reshape(-1, 3) == [255, 105, 180]).all(axis=1).sum())
    assert pink > 1000, pink
    assert env.parallel_env(seed=3).render() is None
    with pytest.raises(marsim.ConfigError, match="`render_mode`: 'human'"):
        env.parallel_env(render_mode="human")


def test_pettingzoos_render_test_passes_on_the_aec_form():
    # render_test is written for AEC envs and opens one with "human" first,
    # only to read its metadata; marsim has no window mode, so that one is
    # made without a render mode (render() is then None, as "human" wants).
    from pettingzoo.test import render_test
    from pettingzoo.utils.conversions import parallel_to_aec

    def make(render_mode=None):
        mode = None if render_mode == "human" else render_mode
        return parallel_to_aec(env.parallel_env(max_steps=30, seed=2, render_mode=mode))

    render_test(make)


def test_a_vecenv_has_gymnasium_vector_faces_and_renders_each_world():
    v = env.VecEnv(3, seed=4, max_steps=20)
    n, k, obs = v.agents, len(v.action_high), len(env.OBSERVATION_NAMES)
    assert v.single_observation_space.shape == (obs,) and v.single_action_space.shape == (k,)
    assert v.observation_space.shape == (3, n, obs) and v.action_space.shape == (3, n, k)
    first = v.reset()
    assert v.observation_space.contains(first)
    v.step(v.action_space.sample())
    frames = [v.render(i, width=200) for i in range(3)]
    assert all(f.shape[1] == 200 and f.dtype == np.uint8 for f in frames)
    pink = [int((f.reshape(-1, 3) == [255, 105, 180]).all(axis=1).sum()) for f in frames]
    assert min(pink) > 200, pink
    assert not np.array_equal(frames[0], frames[1]), "world k is its own world"
    for bad in (3, -1, True, "0"):
        with pytest.raises(marsim.ConfigError, match="`k`"):
            v.render(bad)
    v.close()
    v.close()  # closing twice is harmless


def test_the_gymnasium_adapter_is_a_gymnasium_vector_env_and_renders():
    import gymnasium

    g = env.GymVectorEnv(2, max_steps=10, seed=1, render_mode="rgb_array")
    assert isinstance(g, gymnasium.vector.VectorEnv)
    assert g.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.SAME_STEP
    g.reset(seed=1)
    frames = g.render()
    assert len(frames) == 2 and all(f.ndim == 3 and f.dtype == np.uint8 for f in frames)
    assert env.GymVectorEnv(1, max_steps=10).render() is None
    with pytest.raises(marsim.ConfigError, match="`render_mode`: 'human'"):
        env.GymVectorEnv(1, render_mode="human")
    # Gymnasium's own wrappers take it.
    w = gymnasium.wrappers.vector.RecordEpisodeStatistics(g)
    w.reset(seed=1)
    w.step(g.action_space.sample())
    g.close()
    assert g.closed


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
    v = env.VecEnv(2)
    for call in (v.digest, v.measures, v.step_count):  # no such world: an error, not a panic
        with pytest.raises(ValueError, match="world"):
            call(7)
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
    # --combine gathers runs (here the same one twice) into one table.
    both = tmp_path / "both"
    p = subprocess.run([sys.executable, str(ex), "--combine", str(tmp_path), str(tmp_path), "--out", str(both)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = (both / "table.md").read_text().splitlines()
    assert len(rows) == 4 and "energy reward" in rows[2] and rows[3].startswith("| paper")


def test_an_episode_of_the_paper_policy_records_as_a_gif(tmp_path):
    iio = pytest.importorskip("imageio.v3", reason="imageio missing: pip install imageio")
    ex = Path(__file__).resolve().parents[3] / "examples" / "record_episode.py"
    gif, still = tmp_path / "ep.gif", tmp_path / "last.png"
    p = subprocess.run([sys.executable, str(ex), "--steps", "60", "--every", "20", "--width", "160",
                        "--out", str(gif), "--still", str(still)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    frames = iio.imread(gif, index=None)
    assert frames.shape[0] == 4 and frames.shape[2] == 160, frames.shape  # steps 0, 20, 40, 60
    last = iio.imread(still)
    assert last.shape == frames.shape[1:3] + (3,)
    pink = int((last.reshape(-1, 3) == [255, 105, 180]).all(axis=1).sum())
    assert pink > 50, pink
    p = subprocess.run([sys.executable, str(ex), "--out", str(tmp_path / "ep.avi")], capture_output=True, text=True)
    assert p.returncode != 0 and "allowed: a .gif or .mp4" in p.stderr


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
    # What a checkpoint does not hold goes too: the observation shows the
    # last action's G_sp and G_wall, and the paper's gains are the same.
    for x in (e, copy):
        x._w.core.observe(x._w.obs)
    assert (copy._w.obs == e._w.obs).all()
    assert all((copy.paper_gains()[a] == g).all() for a, g in e.paper_gains().items())
    for _ in range(30):
        acts = {a: rng.uniform(space.low, space.high) for a in e.agents}
        e.step(acts)
        copy.step(acts)
    assert copy.digest(aligned=False) == e.digest(aligned=False)


REMOVE = dict(preset="3", set=LOSSY, on_death="remove")


def test_removed_agents_pass_pettingzoo_tests_and_leave_the_world():
    parallel_api_test(env.parallel_env(max_steps=300, **REMOVE), num_cycles=300)
    parallel_seed_test(lambda: env.parallel_env(max_steps=150, **REMOVE), num_cycles=150)
    e = env.parallel_env(max_steps=400, **REMOVE)
    r = env.parallel_env(preset="3", set=LOSSY, max_steps=400)  # the same world, respawning
    e.reset(seed=4)
    r.reset(seed=4)
    n = len(e.possible_agents)
    high = e.action_space("agent_0").high
    removed, first = [], None
    while e.agents:
        # Each agent's own G_sp, so that its observation shows whether its
        # action reached it after others were removed.
        acts = {a: np.array([*g[:2], high[2] * (e._row[a] + 1) / (n + 1), g[3]]) for a, g in e.paper_gains().items()}
        obs, rew, term, trunc, infos = e.step(acts)
        if first is None:
            r.step({a: acts[a] for a in r.agents})
            if any(term.values()):
                first = e.step_count
            else:
                assert e.digest(aligned=False) == r.digest(aligned=False)
        for a, t in term.items():
            assert infos[a].get("removed", False) == t and not (t and trunc[a])
            if t:
                assert rew[a] < 0 and a not in e.agents
                removed.append(a)
            else:
                assert obs[a][20] == np.float32((e._row[a] + 1) / (n + 1))
        assert set(e.agents) == {f"agent_{i}" for i in e._w.core.rows(0)}
    assert first is not None and len(removed) > 5, f"agents died: {len(removed)} by step {e.step_count}"
    assert len(set(removed)) == len(removed)
    with pytest.raises(marsim.ConfigError, match="evolution"):
        env.parallel_env(evolution=True, **REMOVE)
    with pytest.raises(marsim.ConfigError, match="on_death"):
        env.GymVectorEnv(1, **REMOVE)


def test_a_step_writing_the_observations_is_a_step_then_observe():
    # VecEnv.step has each world write its observations and removals as it
    # finishes its step (core.step(..., obs, removed)) and name the worlds
    # that ended; the same as observe() after the step and the rule worked
    # out from the step counts, with deaths and removals among them.
    a, b = (env.VecEnv(3, seed=5, max_steps=160, **REMOVE) for _ in range(2))
    a.reset()
    b.reset()
    rng = np.random.default_rng(3)
    wa, wb = a._w, b._w
    removed, seen = np.zeros(wa.parents.shape, bool), 0
    for t in range(160):
        act = rng.uniform(a.action_low, a.action_high, wa.actions.shape)
        ended = wa.core.step(act, wa.w_energy, wa.w_map, wa.rewards, wa.parents, wa.obs, removed)
        assert wb.core.step(act, wb.w_energy, wb.w_map, wb.rewards, wb.parents) == ended
        wb.core.observe(wb.obs)
        assert (wa.obs == wb.obs).all() and (wa.rewards == wb.rewards).all()
        assert (wa.parents == wb.parents).all() and (removed == (wb.parents == -3)).all()
        rule = [k for k in range(3) if wb.core.step_count(k) >= 160 or (wb.parents[k] == -3).all()]
        assert ended == rule
        seen += int(removed.sum())
    assert ended == [0, 1, 2], "the worlds did not end at max_steps"
    assert seen > 0, "no agent was removed: the removal path went untested"
    with pytest.raises(ValueError, match="obs"):
        wa.core.step(act, wa.w_energy, wa.w_map, wa.rewards, wa.parents, wa.obs[:, :1])
    with pytest.raises(ValueError, match="removed"):
        wa.core.step(act, wa.w_energy, wa.w_map, wa.rewards, wa.parents, wa.obs, removed[:1])


def removed_rows_are_not_read(pickled):
    # A removed agent's row is not read: NaN there steps as any value does,
    # while NaN in a live row is refused, naming it.
    import pickle

    holed_env, clean_env = pickle.loads(pickled), pickle.loads(pickled)
    n = holed_env.agents
    live = [set(holed_env._w.core.rows(k)) for k in range(2)]
    dead = [(k, i) for k in range(2) for i in range(n) if i not in live[k]]
    assert dead, "some rows are removed"
    clean = np.random.default_rng(4).uniform(holed_env.action_low, holed_env.action_high, (2, n, 4))
    holed = clean.copy()
    for k, i in dead:
        holed[k, i] = np.nan
    holed_env.step(holed)
    clean_env.step(clean)
    digests = [[e.digest(k, aligned=False) for k in range(2)] for e in (holed_env, clean_env)]
    assert digests[0] == digests[1]
    live = [set(holed_env._w.core.rows(k)) for k in range(2)]
    k = next(k for k in range(2) if live[k])
    i = min(live[k])
    holed[k, i, 2] = np.nan
    with pytest.raises(ValueError, match=f"agent_{i} \\(world {k}\\), entry 2"):
        holed_env.step(holed)


def test_a_vecenv_removes_as_separate_envs_and_pickles():
    import pickle

    v = env.VecEnv(2, seed=21, max_steps=200, **REMOVE)
    single = [env.parallel_env(seed=21 + k, max_steps=200, **REMOVE) for k in range(2)]
    v.reset()
    for e in single:
        e.reset()
    rng = np.random.default_rng(3)
    gone, actions = 0, []
    for t in range(260):
        a = rng.uniform(v.action_low, v.action_high, (2, v.agents, 4))
        actions.append(a)
        obs, rew, term, trunc, infos = v.step(a)
        gone += int(term.sum())
        for k, e in enumerate(single):
            if not e.agents:
                e.reset()
            o, rw, tm, _, _ = e.step({x: a[k, e._row[x]] for x in e.agents})
            if "final_observation" not in infos or k not in infos["final_observation"]:
                for x in o:
                    assert (obs[k, e._row[x]] == o[x]).all() and rew[k, e._row[x]] == rw[x]
                    assert term[k, e._row[x]] == tm[x]
        if t == 150:
            assert len(v._w.core.rows(0)) < v.agents, "some were removed before the pickling"
            v2 = pickle.loads(pickle.dumps(v))
            removed_rows_are_not_read(pickle.dumps(v))
    assert gone > 5
    assert [v.digest(k, aligned=False) for k in range(2)] == [e.digest(aligned=False) for e in single]
    for a in actions[151:]:
        v2.step(a)
    assert [v2.digest(k, aligned=False) for k in range(2)] == [v.digest(k, aligned=False) for k in range(2)]


def test_the_envs_say_what_to_do_first():
    # Issue 35, friction 3: step before reset() says so (it said "the
    # episode is over").
    e = env.parallel_env(max_steps=10)
    with pytest.raises(marsim.ConfigError, match="has not been reset"):
        e.step({})
    e.reset(seed=1)
    for _ in range(10):
        e.step(e.paper_gains())
    with pytest.raises(marsim.ConfigError, match="episode is over"):
        e.step({})


def test_sb3_vec_env_without_stable_baselines3_says_how_to_install_it():
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pip install stable-baselines3"):
            env.sb3_vec_env(2)
    else:
        pytest.skip("Stable-Baselines3 is installed here: its absence cannot be shown")
