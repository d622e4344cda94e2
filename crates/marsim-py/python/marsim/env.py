"""The paper's task as a multi-agent reinforcement-learning environment.

:func:`parallel_env` is a PettingZoo ``ParallelEnv`` of one world;
:class:`VecEnv` steps many worlds in one call, across cores, without the
GIL, with its arrays written in place; :class:`GymVectorEnv` flattens the
agents of a :class:`VecEnv` into a Gymnasium ``VectorEnv`` (one shared
policy). Both run the same Rust code, ``marsim._core.VecWorld``, so world
``k`` of a :class:`VecEnv` is bit for bit a :func:`parallel_env` reset with
its seed.

Two controls (MODEL.md, "Outside control"):

- ``control="gains"``: an agent's action is its four gains
  ``[G_fp, G_col, G_sp, G_wall]``, each in ``[0, max]`` (``action_max``:
  learning's G_fpmax and G_colmax, and the larger of them for G_sp and
  G_wall, which the paper gives no maximum). The policy replaces the
  paper's learning, eqs (8)–(9); sensing, the fuzzy rules and eq (2)'s
  steering stay the paper's. :meth:`MarsimParallelEnv.paper_gains` is the
  paper's learning as a policy: with it the env walks ``marsim.World``'s
  course to the bit.
- ``control="steer"``: the action is the turn this step, in ``[-pi, pi]``,
  in place of eq (2).

Rewards: ``"energy"``, the change of the agent's own self-energy this step
(eq (7), before a restart); ``"team_map"``, the wall points the whole group
found this step, shared; or a dict of weights of the two, e.g.
``{"energy": 1.0, "team_map": 0.5}``.

Deaths: the dead restart as in the paper (``on_death="respawn"``; their
``infos`` say ``restarted`` and the ``parent`` whose gains they took with
``evolution=True``; without, they restart with the initial gains). With
``on_death="remove"`` a dead agent terminates instead: its last reward is
its loss of self-energy, its ``infos`` say ``removed``, and it leaves the
world (the others no longer sense, meet or feed beside it); the episode
ends when none is left. ``evolution`` then copies nothing, so it must be
False.
"""

from __future__ import annotations

import json
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from . import _core, _resolve, _whole
from ._core import ConfigError

try:
    from gymnasium import spaces
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
    from pettingzoo import ParallelEnv
except ImportError as e:  # pragma: no cover - the [rl] extra
    raise ImportError(
        "marsim.env needs gymnasium and pettingzoo: pip install './crates/marsim-py[rl]'"
    ) from e

__all__ = ["parallel_env", "MarsimParallelEnv", "VecEnv", "GymVectorEnv", "OBSERVATION_NAMES"]

#: The name of each entry of an agent's observation, in order.
OBSERVATION_NAMES = list(_core.VecWorld.observation_names())


def _weights(reward: Any) -> Tuple[float, float]:
    if reward == "energy":
        return 1.0, 0.0
    if reward == "team_map":
        return 0.0, 1.0
    if isinstance(reward, Mapping) and set(reward) <= {"energy", "team_map"} and reward:
        w = (float(reward.get("energy", 0.0)), float(reward.get("team_map", 0.0)))
        if all(np.isfinite(w)):
            return w
    raise ConfigError(
        f'invalid value for `reward`: {reward!r} (allowed: "energy", "team_map", or a dict of their weights)'
    )


class _Worlds:
    """The worlds of one env, their seeds and the buffers of their arrays."""

    def __init__(self, n, preset, config, seed, set, control, reward, max_steps, evolution, on_death):
        self.args = (n, preset, config, seed, set, control, reward, max_steps, evolution, on_death)
        if on_death not in ("respawn", "remove"):
            raise ConfigError(
                f'invalid value for `on_death`: {on_death!r} (allowed: "respawn", the paper\'s restart; '
                '"remove", the dead terminate)'
            )
        if on_death == "remove" and evolution:
            raise ConfigError(
                'invalid value for `evolution`: True with on_death="remove" (allowed: False; '
                "the removed take no gains, so evolution would copy nothing)"
            )
        if isinstance(max_steps, bool) or not isinstance(max_steps, int) or not 1 <= max_steps <= 100_000_000:
            raise ConfigError(f"invalid value for `max_steps`: {max_steps!r} (allowed: a whole number from 1 to 100000000)")
        self.w_energy, self.w_map = _weights(reward)
        self.preset, self.config, self.max_steps = preset, config, max_steps
        self.set = dict(set or {})
        self.set["run.steps"] = max_steps
        # The first seed of each world: given, or the configuration's.
        base = json.loads(_core.config_json(self._toml(seed)))["run"]["seed"]
        self.seeds = [base + k for k in range(n)]
        self.rngs = [np.random.default_rng(s) for s in self.seeds]
        self.remove = on_death == "remove"
        self.core = _core.VecWorld([self._toml(s) for s in self.seeds], control, bool(evolution), self.remove)
        self.agents = self.core.agents
        k = self.core.action_size
        self.obs = np.zeros((n, self.agents, _core.OBSERVATION), np.float32)
        self.actions = np.zeros((n, self.agents, k), np.float64)
        self.rewards = np.zeros((n, self.agents), np.float32)
        self.parents = np.full((n, self.agents), -1, np.int64)
        self.high = np.asarray(self.core.action_max, np.float64)
        self.low = np.zeros(k) if control == "gains" else -self.high

    def __getstate__(self) -> dict:
        # Pickled (for subprocess vector envs, Ray, SuperSuit's concat) as
        # the arguments, each world's checkpoint and the seed generators.
        # The control memory (the last action's G_sp and G_wall, the
        # paper's gains) goes too: a checkpoint holds the model's state only.
        c = self.core
        worlds = [(c.checkpoint(k), c.rows(k), c.control_memory(k)) for k in range(len(self.seeds))]
        return {"args": self.args, "worlds": worlds, "rngs": self.rngs}

    def __setstate__(self, state: dict) -> None:
        self.__init__(*state["args"])
        for k, (b, rows, memory) in enumerate(state["worlds"]):
            self.core.restore(k, b, rows, memory)
        self.rngs = state["rngs"]

    def _toml(self, seed: Optional[int]) -> str:
        return _resolve(self.preset, self.config, seed, self.set)

    def reset(self, k: int, seed: Optional[int]) -> int:
        """Starts world ``k`` again: with ``seed``, or the next of its own."""
        if seed is not None:
            self.rngs[k] = np.random.default_rng(seed)
        else:
            seed = int(self.rngs[k].integers(0, 2**62))
        self.core.reset(k, self._toml(seed))
        return seed


def parallel_env(
    preset: Optional[str] = "2",
    config: Any = None,
    seed: Optional[int] = None,
    set: Optional[Mapping[str, Any]] = None,
    control: str = "gains",
    reward: Any = "energy",
    max_steps: int = 3000,
    evolution: bool = False,
    on_death: str = "respawn",
    render_mode: Optional[str] = None,
) -> "MarsimParallelEnv":
    """One world as a PettingZoo ``ParallelEnv`` (see the module's text).
    Any configuration :class:`marsim.World` takes works: presets, files,
    ``set``, tiled fields and layouts. ``render_mode="rgb_array"`` makes
    ``render()`` return the field as :meth:`marsim.World.render` draws it
    (for ``gymnasium.wrappers.RecordVideo`` or imageio)."""
    return MarsimParallelEnv(preset, config, seed, set, control, reward, max_steps, evolution, on_death,
                             render_mode)


class MarsimParallelEnv(ParallelEnv):
    """A PettingZoo ``ParallelEnv`` over one marsim world."""

    metadata = {"name": "marsim_v0", "render_modes": ["rgb_array"], "render_fps": 30,
                "is_parallelizable": True}

    #: The width of a rendered frame, in pixels.
    render_width = 600

    def __init__(self, preset, config, seed, set, control, reward, max_steps, evolution, on_death,
                 render_mode=None):
        _check_render_mode(render_mode)
        self._w = _Worlds(1, preset, config, seed, set, control, reward, max_steps, evolution, on_death)
        self._seed = seed
        self._started = False
        self.possible_agents = [f"agent_{i}" for i in range(self._w.agents)]
        self._row = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents = []
        self.observation_names = OBSERVATION_NAMES
        self._obs_space = spaces.Box(-1.0, 1.0, (_core.OBSERVATION,), np.float32)
        self._act_space = spaces.Box(self._w.low, self._w.high, (len(self._w.high),), np.float64)
        self.render_mode = render_mode

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Box:
        return self._act_space

    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None):
        if seed is None and not self._started:
            seed = self._w.seeds[0]
        self._started = True
        self._w.reset(0, seed)
        self.agents = self.possible_agents[:]
        self._w.core.observe(self._w.obs)
        return self._observations(self.agents, slice(None)), {a: {} for a in self.agents}

    def _observations(self, agents, rows) -> Dict[str, np.ndarray]:
        """Each agent's observation (``rows``: the agents' rows, or all):
        one copy of the block, a view per agent."""
        block = self._w.obs[0][rows]  # a slice is a view, a row list a copy
        return dict(zip(agents, block.copy() if isinstance(rows, slice) else block))

    def step(self, actions: Mapping[str, Any]):
        if not self._started:
            raise ConfigError("invalid call of `step`: the env has not been reset (allowed: after reset())")
        if not self.agents:
            raise ConfigError("invalid call of `step`: the episode is over (allowed: after reset())")
        w, k = self._w, self._act_space.shape[0]
        try:
            a = np.array([actions[a] for a in self.agents], dtype=np.float64)
        except (KeyError, ValueError, TypeError):
            a = None
        n, agents = len(self.agents), self.agents
        if a is None or not (a.shape == (n, k) or (k == 1 and a.shape == (n,))):
            self._refuse(actions, k)
        whole = n == len(self.possible_agents)
        rows = slice(None) if whole else [self._row[x] for x in agents]
        w.actions[0][rows] = a.reshape(n, k)
        # The observations are written as the world finishes its step, and
        # it says whether it ended (max_steps reached, or no agent left).
        ended = w.core.step(w.actions, w.w_energy, w.w_map, w.rewards, w.parents, w.obs)
        obs = self._observations(agents, rows)
        rewards = dict(zip(agents, w.rewards[0][rows].tolist()))
        parents = w.parents[0][rows].tolist()
        gone = [p == -3 for p in parents]
        done = bool(ended)
        terminations = dict(zip(agents, gone))
        truncations = {x: done and not g for x, g in zip(agents, gone)}
        infos = {
            x: {"restarted": p not in (-1, -3), "parent": -1 if p == -3 else p, **({"removed": True} if g else {})}
            for x, p, g in zip(agents, parents, gone)
        }
        if done:
            self.agents = []
        elif any(gone):
            self.agents = [x for x, g in zip(agents, gone) if not g]
        return obs, rewards, terminations, truncations, infos

    def _refuse(self, actions: Mapping[str, Any], k: int) -> None:
        """Raises the ``ValueError`` that names the first agent whose action
        is missing or of the wrong shape."""
        for a in self.agents:
            if a not in actions:
                raise ValueError(f"invalid action for {a}: none given (allowed: an action for every agent)")
            v = np.asarray(actions[a], dtype=np.float64)
            if v.shape not in ((k,), () if k == 1 else (k,)):
                raise ValueError(f"invalid action for {a}: shape {v.shape} (allowed: shape ({k},))")
        raise ValueError(f"invalid value for `actions`: not one array of shape ({k},) per agent")

    def paper_gains(self) -> Dict[str, np.ndarray]:
        """The gains the paper's learning (eqs (8)–(9)) and evolution (eq
        (10)) would have set after the last step: as actions, the paper's
        own learning as a policy."""
        out = np.zeros((1, self._w.agents, 4))
        self._w.core.paper_gains(out)
        return {a: out[0, self._row[a]] for a in (self.agents or self.possible_agents)}

    def digest(self, aligned: bool = True) -> str:
        """The world's SHA-256 digest; ``aligned`` first sets the gains to
        :meth:`paper_gains` (what a ``marsim.World`` holds after the same
        step, where the env holds the gains it steered with)."""
        if aligned:
            self._w.core.align_gains(0)
        return self._w.core.digest(0)

    @property
    def step_count(self) -> int:
        return self._w.core.step_count(0)

    def render(self):
        """The field now, uint8 (height, width, 3), under
        ``render_mode="rgb_array"``; ``None`` without a render mode."""
        if self.render_mode is None:
            return None
        return self._w.core.render(0, self.render_width)

    def close(self):
        pass


class VecEnv:
    """``num_envs`` worlds stepped in one call, across cores, without the
    GIL. Observations ``[num_envs, agents, obs]`` (float32), rewards
    ``[num_envs, agents]`` and actions ``[num_envs, agents, action]`` are
    arrays; ``reset`` and ``step`` return the env's own buffers, written in
    place by the next call (copy what you keep). World ``k`` starts with
    seed ``seed + k`` and is, bit for bit, ``parallel_env(seed=seed + k)``.
    A world that reaches ``max_steps`` resets itself; its last observation
    is then in ``infos["final_observation"][k]``. With
    ``on_death="remove"`` the dead terminate: their rows read zeros and
    their actions are ignored until their world, once every agent is gone
    (or at ``max_steps``), resets itself.

    Its spaces are named as Gymnasium's vector envs name them:
    ``single_observation_space`` and ``single_action_space`` are one
    agent's, ``observation_space`` and ``action_space`` the whole batch's
    (``[num_envs, agents, ...]``). ``render(k)`` draws world ``k``."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        num_envs: int,
        preset: Optional[str] = "2",
        config: Any = None,
        seed: Optional[int] = None,
        set: Optional[Mapping[str, Any]] = None,
        control: str = "gains",
        reward: Any = "energy",
        max_steps: int = 3000,
        evolution: bool = False,
        on_death: str = "respawn",
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or not 1 <= num_envs <= 1_000_000:
            raise ConfigError(f"invalid value for `num_envs`: {num_envs!r} (allowed: a whole number from 1 to 1000000)")
        self._w = _Worlds(num_envs, preset, config, seed, set, control, reward, max_steps, evolution, on_death)
        self.num_envs = num_envs
        self.agents = self._w.agents
        self.observation_names = OBSERVATION_NAMES
        self.action_low, self.action_high = self._w.low, self._w.high
        k, n = len(self.action_high), self.agents
        self.single_observation_space = spaces.Box(-1.0, 1.0, (_core.OBSERVATION,), np.float32)
        self.single_action_space = spaces.Box(self.action_low, self.action_high, (k,), np.float64)
        # [num_envs, agents, ...]: a batch of worlds of a batch of agents.
        self.observation_space = batch_space(batch_space(self.single_observation_space, n), num_envs)
        self.action_space = batch_space(batch_space(self.single_action_space, n), num_envs)
        self._term = np.zeros((num_envs, self.agents), bool)
        self._trunc = np.zeros((num_envs, self.agents), bool)

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        """Every world anew (world k with ``seed + k``, or its first seed)."""
        for k in range(self.num_envs):
            self._w.reset(k, (seed + k) if seed is not None else self._w.seeds[k])
        self._w.core.observe(self._w.obs)
        return self._w.obs

    def step(self, actions: np.ndarray):
        """Steps every world; returns ``(obs, rewards, terminations,
        truncations, infos)``, the first four arrays of ``[num_envs,
        agents]`` (obs with the observation last), ``infos`` a dict of
        ``parent`` (−1: lived on; −2: restarted without one; −3: not in the
        world, removed) and, where a world ended, ``final_observation``."""
        w = self._w
        a = np.ascontiguousarray(actions, dtype=np.float64)
        if a.shape != w.actions.shape:
            raise ValueError(f"invalid value for `actions`: shape {a.shape} (allowed: shape {w.actions.shape})")
        # Each world writes its observations and terminations as it
        # finishes its step, while it is in cache, and says whether it
        # ended (max_steps reached, or, removing, no agent left).
        ended = w.core.step(a, w.w_energy, w.w_map, w.rewards, w.parents, w.obs, self._term)
        infos: Dict[str, Any] = {"parent": w.parents}
        self._trunc[:] = False
        if ended:
            infos["final_observation"] = {k: w.obs[k].copy() for k in ended}
            for k in ended:
                self._trunc[k] = ~self._term[k]
                w.reset(k, None)
            w.core.observe(w.obs)
        return w.obs, w.rewards, self._term, self._trunc, infos

    def paper_gains(self) -> np.ndarray:
        """:meth:`MarsimParallelEnv.paper_gains` of every world, ``[num_envs, agents, 4]``."""
        out = np.zeros((self.num_envs, self.agents, 4))
        self._w.core.paper_gains(out)
        return out

    def digest(self, k: int, aligned: bool = True) -> str:
        if aligned:
            self._w.core.align_gains(k)
        return self._w.core.digest(k)

    def measures(self, k: int) -> Tuple[float, float]:
        """World ``k``'s map creation rate and mean fitness now."""
        return self._w.core.measures(k)

    def step_count(self, k: int) -> int:
        return self._w.core.step_count(k)

    def render(self, k: int, width: int = MarsimParallelEnv.render_width) -> np.ndarray:
        """World ``k``'s field now, uint8 (height, width, 3), as
        :meth:`marsim.World.render` draws it."""
        return self._w.core.render(_index("k", k, self.num_envs), _whole("width", width, 8, 8192))

    def close(self) -> None:
        """Nothing to free (the worlds go with the env); here for the
        vector-env protocol."""


def _check_render_mode(mode: Any) -> None:
    if mode not in (None, "rgb_array"):
        raise ConfigError(f'invalid value for `render_mode`: {mode!r} (allowed: None or "rgb_array")')


def _index(name: str, k: Any, n: int) -> int:
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < n:
        raise ConfigError(f"invalid value for `{name}`: {k!r} (allowed: a world's index, 0 to {n - 1})")
    return int(k)


class GymVectorEnv(VectorEnv):
    """A :class:`VecEnv` as a Gymnasium-style vector env with parameter
    sharing: every agent of every world is one sub-env of the batch
    (``num_envs = worlds × agents``), so one policy acts for all. ``reset``
    and ``step`` follow ``gymnasium.vector.VectorEnv``: ``(obs, infos)``
    and ``(obs, rewards, terminations, truncations, infos)`` with a leading
    batch axis; a world that ends resets itself. It subclasses
    ``gymnasium.vector.VectorEnv``, so Gymnasium's vector wrappers take it;
    ``render()`` (with ``render_mode="rgb_array"``) gives one frame per
    world, not per sub-env, since the sub-envs of a world share its field."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, num_worlds: int, render_mode: Optional[str] = None, **kwargs: Any) -> None:
        _check_render_mode(render_mode)
        self.render_mode = render_mode
        if kwargs.get("on_death", "respawn") != "respawn":
            raise ConfigError(
                f"invalid value for `on_death`: {kwargs['on_death']!r} (allowed: \"respawn\"; a batch of "
                "one shared policy has a fixed set of agents: use VecEnv or parallel_env to remove the dead)"
            )
        self.vec = VecEnv(num_worlds, **kwargs)
        self.num_envs = num_worlds * self.vec.agents
        self.single_observation_space = self.vec.single_observation_space
        self.single_action_space = self.vec.single_action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None):
        obs = self.vec.reset(seed)
        return obs.reshape(self.num_envs, -1), {}

    def step(self, actions: np.ndarray):
        k = self.single_action_space.shape[0]
        a = np.asarray(actions, dtype=np.float64).reshape(self.vec.num_envs, self.vec.agents, k)
        obs, rew, term, trunc, infos = self.vec.step(a)
        out = {"parent": infos["parent"].reshape(-1)}
        if "final_observation" in infos:
            n = self.vec.agents
            out["final_observation"] = {
                k * n + i: o[i] for k, o in infos["final_observation"].items() for i in range(n)
            }
        return (
            obs.reshape(self.num_envs, -1),
            rew.reshape(-1),
            term.reshape(-1),
            trunc.reshape(-1),
            out,
        )

    def render(self) -> Optional[Tuple[np.ndarray, ...]]:
        """Each world's field, under ``render_mode="rgb_array"``; ``None``
        without a render mode."""
        if self.render_mode is None:
            return None
        return tuple(self.vec.render(k) for k in range(self.vec.num_envs))


def sb3_vec_env(num_worlds: int, **kwargs: Any):
    """A :class:`GymVectorEnv` as a Stable-Baselines3 ``VecEnv`` (one shared
    policy over every agent of ``num_worlds`` worlds), for SB3's PPO and
    the like. Needs ``stable-baselines3`` (not a dependency of marsim)."""
    try:
        from stable_baselines3.common.vec_env.base_vec_env import VecEnv as _Base
    except ImportError as e:
        raise ImportError(
            "sb3_vec_env needs Stable-Baselines3, which marsim does not install: "
            "pip install stable-baselines3 (it brings PyTorch)"
        ) from e

    class _SB3(_Base):
        def __init__(self) -> None:
            self.g = GymVectorEnv(num_worlds, **kwargs)
            super().__init__(self.g.num_envs, self.g.single_observation_space, self.g.single_action_space)
            self._actions = None

        def reset(self):
            obs, _ = self.g.reset()
            return obs.copy()

        def step_async(self, actions):
            self._actions = actions

        def step_wait(self):
            obs, rew, term, trunc, info = self.g.step(self._actions)
            dones = term | trunc
            infos = [{} for _ in range(self.num_envs)]
            final = info.get("final_observation", {})
            for i in np.flatnonzero(dones):
                infos[i]["TimeLimit.truncated"] = bool(trunc[i])
                infos[i]["terminal_observation"] = final.get(int(i), obs[i]).copy()
            return obs.copy(), rew.copy(), dones.copy(), infos

        def close(self):
            pass

        def get_attr(self, name, indices=None):
            return [getattr(self, name, None)] * self.num_envs

        def set_attr(self, name, value, indices=None):
            setattr(self, name, value)

        def env_method(self, name, *args, indices=None, **kw):
            return [None] * self.num_envs

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * self.num_envs

    return _SB3()
