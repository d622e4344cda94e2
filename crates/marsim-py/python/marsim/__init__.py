"""marsim from Python: the Maeda (1999) multi-agent robot model.

The model runs in Rust (``marsim._core``, over ``marsim-core``); this module
is thin over it. Runs and sweeps go through the very code of the ``marsim``
command, so they write the bytes ``marsim run`` and ``marsim sweep`` write:

>>> import marsim
>>> w = marsim.World(preset="2", seed=1)
>>> stats = w.step(100)          # the GIL is released while it steps
>>> a = w.agents()               # numpy arrays: x, y, heading, energy, ...
>>> r = marsim.run(preset="2", steps=500)
>>> r.timeseries                 # a polars DataFrame, as timeseries.csv

Bad keys and values raise :class:`ConfigError` (a ``ValueError``) with the
command line's message: the key, the value and what is allowed.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from . import _core
from ._core import STEP_COLUMNS, ConfigError

__all__ = [
    "ConfigError",
    "STEP_COLUMNS",
    "World",
    "RunResult",
    "SweepResult",
    "presets",
    "worlds",
    "config",
    "run",
    "sweep",
    "__version__",
]

__version__: str = _core.VERSION

PathLike = Union[str, "os.PathLike[str]"]
Config = Union[Mapping[str, Any], PathLike, None]


def worlds() -> List[str]:
    """The named worlds a preset goes on (``world=``): ``"default"`` (today's
    defaults), ``"printed"`` (every reading as the printed equations and
    Table 1 give it), ``"issue9_calibration"`` and ``"pre_calibration"``."""
    return list(_core.worlds())


def presets() -> List[str]:
    """The names of the presets (Table 1's initial conditions): ``["1", "2", "3"]``."""
    return list(_core.presets())


def _value_text(key: str, v: Any) -> str:
    """A Python value as the TOML text ``--set KEY=VALUE`` takes."""
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):  # numpy scalars
        v = v.item()
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v) if isinstance(v, int) else _float_text(v)
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_inner_text(key, x) for x in v) + "]"
    raise ConfigError(
        f"invalid value for `{key}`: {v!r} (allowed: a number, a bool, a string or a list of them)"
    )


def _inner_text(key: str, v: Any) -> str:
    if isinstance(v, str):
        return json.dumps(v)
    return _value_text(key, v)


def _float_text(x: float) -> str:
    if x != x:
        return "nan"
    if x in (float("inf"), float("-inf")):
        return "inf" if x > 0 else "-inf"
    return repr(x)


def _sets(set: Optional[Mapping[str, Any]]) -> List[tuple]:
    if set is None:
        return []
    if not isinstance(set, Mapping):
        raise ConfigError(
            f"invalid value for `set`: {set!r} (allowed: a dict of dotted keys to values)"
        )
    return [(str(k), _value_text(str(k), v)) for k, v in set.items()]


def _config_text(config: Config) -> Optional[str]:
    """A configuration given as a dict or a TOML file's path, as TOML text."""
    if config is None:
        return None
    if isinstance(config, Mapping):
        return _toml_text("config", config)
    if isinstance(config, (str, os.PathLike)):
        try:
            return Path(config).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise ConfigError(f"invalid value for `config`: {os.fspath(config)} ({e})") from None
    raise ConfigError(
        f"invalid value for `config`: {config!r} (allowed: a dict, a path to a TOML file, or None)"
    )


def _without_none(v: Any) -> Any:
    """TOML has no null: a key set to ``None`` is a key left out (as
    ``marsim config`` leaves out an unset optional key)."""
    if isinstance(v, Mapping):
        return {str(k): _without_none(x) for k, x in v.items() if x is not None}
    if isinstance(v, (list, tuple)):
        return [_without_none(x) for x in v]
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):  # numpy scalars
        return v.item()
    return v


def _toml_text(what: str, table: Mapping[str, Any]) -> str:
    """A dict as TOML text, its keys in the dict's order (tomli-w)."""
    import tomli_w

    try:
        return tomli_w.dumps(_without_none(table))
    except (TypeError, ValueError) as e:
        raise ConfigError(f"invalid value for `{what}`: {e}") from None


_FLAG = re.compile(r"'?`?--([a-z][a-z-]*)(?: <[A-Z_.]+>)?`?'?")


def _cli(argv: List[str], names: Mapping[str, str], files: Mapping[str, str] = {}) -> None:
    """``marsim`` with ``argv``, its errors in this API's words: a flag
    ``--agents-every`` is the argument ``agents_every`` (or what ``names``
    gives), and a file marsim wrote for the call is named as ``files``
    says, not by its path."""
    try:
        _core.cli(argv)
    except ConfigError as e:
        raise ConfigError(_pythonic(str(e), names, files)) from None


def _pythonic(msg: str, names: Mapping[str, str], files: Mapping[str, str] = {}) -> str:
    msg = msg.split("\n\nFor more information")[0].strip()
    msg = msg[len("error: ") :] if msg.startswith("error: ") else msg
    msg = _FLAG.sub(lambda m: f"`{names.get(m.group(1), m.group(1).replace('-', '_'))}`", msg)
    for path, name in files.items():
        msg = msg.replace(path, name)
    return msg


def _resolve(
    preset: Optional[str],
    config: Config,
    seed: Optional[int],
    set: Optional[Mapping[str, Any]],
    world: Optional[str] = None,
) -> str:
    """The validated configuration as TOML: ``config`` or else ``preset`` on
    ``world``, then ``set``, then ``seed``."""
    if preset is not None and not isinstance(preset, str):
        preset = str(preset)
    if world is not None and not isinstance(world, str):
        raise ConfigError(f"invalid value for `world`: {world!r} (allowed: {', '.join(worlds())})")
    if world is not None and config is not None:
        raise ConfigError("invalid value for `world`: given with `config` (allowed: `world` with a preset, or a `config`)")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise ConfigError(f"invalid value for `seed`: {seed!r} (allowed: a whole number, 0 or more)")
    try:
        return _core.resolve(preset, _config_text(config), _sets(set), seed, world)
    except ConfigError as e:
        # The command line's words for a --set are `set`'s here.
        raise ConfigError(str(e).replace("in --set ", "in `set` ", 1)) from None


def config(
    preset: Optional[str] = "2",
    set: Optional[Mapping[str, Any]] = None,
    config: Config = None,
    world: Optional[str] = None,
) -> Dict[str, Any]:
    """The full, validated configuration as a nested dict, with the keys of
    ``marsim config`` (a preset on ``world``, or ``config``, then ``set``
    applied); an
    optional key left unset (``food.respawn_region``) is ``None``. The dict
    can be edited and given back as ``config=``."""
    return json.loads(_core.config_json(_resolve(preset, config, None, set, world)))


def _whole(name: str, v: Any, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise ConfigError(f"invalid value for `{name}`: {v!r} (allowed: a whole number from {lo} to {hi})")
    return v


class World:
    """One world of the model, stepped from Python.

    ``config`` is a dict (the keys of :func:`config`) or a path to a TOML
    file; without it ``preset`` is used, on the named world ``world``
    (:func:`worlds`; ``None``: the defaults). ``set`` maps dotted keys to values,
    as ``--set`` does, and ``seed`` overrides ``run.seed`` (``None`` keeps
    the configuration's). The same configuration and seed give the same
    digest as ``marsim run`` after the same steps.
    """

    def __init__(
        self,
        preset: Optional[str] = "2",
        config: Config = None,
        seed: Optional[int] = 1,
        set: Optional[Mapping[str, Any]] = None,
        world: Optional[str] = None,
    ) -> None:
        self._world = _core.World(_resolve(preset, config, seed, set, world))

    def step(self, n: int = 1) -> Optional[Dict[str, float]]:
        """Runs ``n`` steps, without the GIL, and returns the last step's
        statistics (the columns of ``timeseries.csv``); ``None`` if no step
        has run yet. Ctrl-C (or a notebook's interrupt) raises
        ``KeyboardInterrupt`` within a few tens of milliseconds, the world
        left after its last whole step (``step_count`` says which)."""
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise ConfigError(f"invalid value for `n`: {n!r} (allowed: a whole number, 0 or more)")
        return self._world.step(n)

    @property
    def step_count(self) -> int:
        """The number of steps run so far."""
        return self._world.step_count

    def digest(self) -> str:
        """SHA-256 of the state, in hex: ``summary.json``'s ``digest``."""
        return self._world.digest()

    def agents(self) -> Dict[str, Any]:
        """The agents as numpy arrays of one length: ``x, y, heading,
        energy, g_fp, g_col, fitness`` (copies; the world is not shared)."""
        return self._world.agents()

    def render(self, width: int = 800) -> "np.ndarray":
        """The field now as the window draws it, ``width`` pixels wide: a
        uint8 array of shape (height, width, 3). Walls pink (unsearched) or
        black (searched), food orange, agents as triangles along their
        heading, red (no energy) to green (E_max). No display is needed."""
        return self._world.render(_whole("width", width, 8, 8192))

    def to_png(self, path: PathLike, width: int = 800) -> Path:
        """Writes :meth:`render`'s picture to ``path`` as a PNG (through a
        temporary file, so a stopped write leaves no half file)."""
        data = self._world.png(_whole("width", width, 8, 8192))
        target = Path(path)
        tmp = target.with_name(f".{target.name}.tmp{os.getpid()}")
        tmp.write_bytes(data)
        os.replace(tmp, target)
        return target

    def _repr_png_(self) -> bytes:
        """A notebook cell ending in a world shows its field."""
        return self._world.png(600)

    def map_points(self) -> Dict[str, Any]:
        """The map's search points along the walls: ``x, y`` and the bool
        array ``searched``."""
        return self._world.map_points()

    def food(self) -> Dict[str, Any]:
        """The food points: ``id, x, y`` and the ``energy`` left in each."""
        return self._world.food()

    def set_live(self, key: str, value: Any) -> str:
        """Changes a live key between steps, as the window's sliders (and
        ``marsim run --events``) do; returns the old value as TOML text.
        A key that needs a restart raises :class:`ConfigError`."""
        return self._world.set_live(key, _value_text(key, value))

    def config(self) -> Dict[str, Any]:
        """The world's configuration (with any live changes) as a nested dict."""
        return json.loads(_core.config_json(self._world.config_toml()))

    def save(self, path: PathLike) -> Path:
        """Writes a checkpoint of the world now to ``path`` (whole: a hidden
        file renamed into place), in the format ``marsim run --resume`` and
        the window's *Load state* read; its directory is made if need be.
        Returns the path."""
        target = Path(path)
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}")
        try:
            tmp.write_bytes(self._world.checkpoint())
            os.replace(tmp, target)
        finally:
            tmp.unlink(missing_ok=True)
        return target

    @classmethod
    def load(cls, path: PathLike) -> "World":
        """The world of a checkpoint file (written by :meth:`save`,
        ``marsim run --checkpoint-every`` or the window's *Save state*): it
        goes on to the bit as the world that was saved. A truncated,
        corrupted or newer-format file raises :class:`ConfigError`."""
        try:
            data = Path(path).read_bytes()
        except OSError as e:
            raise ConfigError(f"invalid value for `path`: {os.fspath(path)} ({e})") from None
        w = cls.__new__(cls)
        w._world = _core.World.resume(data)
        return w

    def __repr__(self) -> str:
        return f"<marsim.World step={self.step_count} digest={self.digest()[:12]}…>"


# The columns of the run's tables whose type the data alone could get
# wrong: an empty table would read as text, and a column of floats whose
# values happen to be whole (a gain at its bound, 10) as integers. Columns
# not named here (a sweep's parameters, digests) are inferred.
_WHOLE = ["step", "deaths", "collisions", "blocked_wall", "blocked_agent", "in_danger", "food_visits",
          "new_points", "unsearched_points", "agent", "parent"]
_TEXT = ["event"]
_FLOATS = ["map_rate", "mean_energy", "mean_fitness", "min_fitness", "max_fitness", "mean_g_fp", "mean_g_col",
           "x", "y", "heading", "energy", "g_fp", "g_col", "fitness", "parent_fitness"]


_AGENT_COLUMNS = ["step", "agent", "x", "y", "heading", "energy", "g_fp", "g_col", "fitness", "parent"]


def _types(columns):
    import polars as pl

    kinds = [(_WHOLE, pl.Int64), (_TEXT, pl.String), (_FLOATS, pl.Float64)]
    return {c: t for c in columns for names, t in kinds if c in names}


def _read_csv(path: Path):
    import polars as pl

    # The whole file decides the other columns' types: an empty `parent`
    # early on must not make a later number a parse error.
    header = path.read_text(encoding="utf-8").split("\n", 1)[0].split(",")
    return pl.read_csv(path, schema_overrides=_types(header), infer_schema_length=None)


@dataclass
class RunResult:
    """The outputs of one run, as ``marsim run --out`` writes them.

    ``timeseries``, ``agents`` and ``events`` are polars DataFrames with the
    CSVs' columns (``agents`` is empty with ``agents_every=0``); call
    ``.to_pandas()`` on any of them for pandas. ``summary`` is
    ``summary.json`` as a dict."""

    timeseries: Any
    agents: Any
    events: Any
    summary: Dict[str, Any]
    out: Optional[Path] = None

    @property
    def digest(self) -> str:
        """The final state's digest."""
        return self.summary["digest"]


def run(
    preset: Optional[str] = "2",
    config: Config = None,
    seed: Optional[int] = 1,
    steps: Optional[int] = 3000,
    set: Optional[Mapping[str, Any]] = None,
    agents_every: Optional[int] = None,
    events: Optional[PathLike] = None,
    out: Optional[PathLike] = None,
    checkpoint_every: Optional[int] = None,
    resume: Optional[PathLike] = None,
    world: Optional[str] = None,
) -> RunResult:
    """One headless run through ``marsim run``'s own code.

    ``world`` names the world the preset goes on (:func:`worlds`; ``None``:
    the defaults).

    ``steps`` overrides ``run.steps`` (``None`` keeps the configuration's),
    ``agents_every`` writes the agents' rows every N steps (0: none;
    ``None``: as ``marsim run``, every 50 steps, or a resumed run's own),
    ``events`` replays an events file recorded at the window, and ``out``
    keeps the files there (a new directory) instead of a temporary one.
    ``checkpoint_every`` writes ``out/checkpoints/step-<step>.ckpt`` every N
    steps (it needs ``out``). ``resume`` goes on from a checkpoint file, as
    ``marsim run --resume`` does: its configuration is the checkpoint's
    (``preset``, ``config`` and ``seed`` are not used), ``set`` may change
    live keys only (a fork), ``steps`` is the run's last step, and the
    tables hold the rows before the checkpoint too where its files are at
    hand. Resumed into its own ``out``, a run completes that output, as
    ``marsim run --resume`` does.

    Ctrl-C stops the run after its step and raises ``KeyboardInterrupt``;
    with ``out`` it first saves a checkpoint and the rows there, and the
    message gives the call that goes on."""
    for name, v in (("steps", steps), ("agents_every", agents_every), ("checkpoint_every", checkpoint_every)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, int)):
            raise ConfigError(f"invalid value for `{name}`: {v!r} (allowed: a whole number, or None)")
    tmp = tempfile.mkdtemp(prefix="marsim-")
    try:
        target = Path(out) if out is not None else Path(tmp) / "run"
        if resume is None:
            cfg = Path(tmp) / "config.toml"
            cfg.write_text(_resolve(preset, config, seed, set, world), encoding="utf-8")
            source = ["--config", str(cfg)]
        else:
            source = ["--resume", os.fspath(resume)]
            for k, v in _sets(set):
                source += ["--set", f"{k}={v}"]
        argv = ["run", "--quiet", *source, "--out", str(target)]
        if agents_every is not None:
            argv += ["--agents-every", str(agents_every)]
        if checkpoint_every is not None:
            if out is None:
                raise ConfigError("invalid value for `checkpoint_every`: needs `out`, where the checkpoints go")
            argv += ["--checkpoint-every", str(checkpoint_every)]
        if steps is not None:
            argv += ["--steps", str(steps)]
        if events is not None:
            argv += ["--events", os.fspath(events)]
        try:
            _cli(argv, {}, {str(Path(tmp) / "config.toml"): "the configuration"})
        except KeyboardInterrupt as e:
            raise KeyboardInterrupt(_how_to_go_on(str(e), out, events)) from None
        import polars as pl

        agents_csv = target / "agents.csv"
        return RunResult(
            timeseries=_read_csv(target / "timeseries.csv"),
            agents=_read_csv(agents_csv) if agents_csv.is_file() else pl.DataFrame(schema=_types(_AGENT_COLUMNS)),
            events=_read_csv(target / "events.csv"),
            summary=json.loads((target / "summary.json").read_text(encoding="utf-8")),
            out=target if out is not None else None,
        )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


_STOPPED = re.compile(r"stopped at step (\d+); saved (.+?); go on with")


def _how_to_go_on(msg: str, out: Optional[PathLike], events: Optional[PathLike]) -> str:
    """What a run stopped by Ctrl-C says, in this API's words: where it
    stopped and the call that goes on (with ``out``: its checkpoint and
    rows were saved there)."""
    m = _STOPPED.search(msg)
    if m is None:
        return msg
    step, ckpt = m.group(1), m.group(2)
    if out is None:
        return f"stopped at step {step}; nothing saved (give `out` to keep a checkpoint)"
    more = f", events={os.fspath(events)!r}" if events is not None else ""
    return (
        f"stopped at step {step}; saved {ckpt}; go on with:\n"
        f"  marsim.run(resume={ckpt!r}, out={os.fspath(out)!r}{more})"
    )


@dataclass
class SweepResult:
    """A sweep's tables, as ``marsim sweep`` writes them: ``timeseries``
    (one row per run per recorded step) and ``summary`` (one row per run),
    polars DataFrames; ``out`` is the sweep directory."""

    timeseries: Any
    summary: Any
    out: Path = field(default_factory=Path)


def _experiment_file(experiment: Union[Mapping[str, Any], PathLike], out: Path) -> tuple:
    """The experiment file to run, and what to put back if the run is
    refused: for a dict, written as ``<out name>.experiment.toml`` beside
    ``out``, the file's earlier text (``""`` where there was none);
    ``None`` where nothing was written."""
    if isinstance(experiment, Mapping):
        path = out.parent / f"{out.name}.experiment.toml"
        text = _toml_text("experiment", experiment)
        before = path.read_text(encoding="utf-8") if path.is_file() else ""
        if before == text:
            return path.resolve(), None
        out.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return path.resolve(), before
    if isinstance(experiment, (str, os.PathLike)):
        return Path(experiment).resolve(), None
    raise ConfigError(
        f"invalid value for `experiment`: {experiment!r} (allowed: a path to an experiment file, or a dict of its content)"
    )


def _run_parts(experiment: str, out: str, ids: Sequence[int]) -> int:
    """One Dask task: the runs ``ids`` of the sweep in ``out``."""
    _core.sweep_run(experiment, out, list(ids))
    return len(ids)


def sweep(
    experiment: Union[Mapping[str, Any], PathLike],
    client: Any = None,
    out: Optional[PathLike] = None,
    resume: bool = False,
) -> SweepResult:
    """Every run of an experiment (the files ``marsim sweep`` takes, or
    their content as a dict), into ``out`` (default
    ``runs/sweep-<experiment name>``).

    Without ``client`` the runs use all local cores. With a
    ``dask.distributed.Client`` each run is one Dask task, on a
    ``LocalCluster`` or a cluster from ``dask-jobqueue`` (the workers must
    see ``out``, e.g. on a shared file system). ``resume=True`` keeps the
    runs a stopped sweep finished, as ``--resume`` does. The tables are the
    same bytes whatever runs them. A dict's relative paths (``base``) are
    read from the directory that holds ``out``, where the dict is written as
    ``<out name>.experiment.toml``."""
    if out is None:
        stem = Path(experiment).stem if isinstance(experiment, (str, os.PathLike)) else "sweep"
        out = Path("runs") / f"sweep-{stem}"
    out = Path(out).resolve()
    path, before = _experiment_file(experiment, out)
    names = {"resume": "resume=True", "experiment": "experiment"}
    files = {f"experiment {path}": "the experiment dict", str(path): "the experiment dict"} if isinstance(experiment, Mapping) else {}
    try:
        if client is None:
            argv = ["sweep", "--quiet", "--experiment", str(path), "--out", str(out)]
            try:
                _cli(argv + (["--resume"] if resume else []), names, files)
            except KeyboardInterrupt as e:
                done = str(e).split(";")[0]
                raise KeyboardInterrupt(
                    f"{done}; finish with: marsim.sweep(..., out={str(out)!r}, resume=True)"
                ) from None
        else:
            try:
                todo = _core.sweep_open(str(path), str(out), resume)
            except ConfigError as e:
                raise ConfigError(_pythonic(str(e), names, files)) from None
            futures = client.map(
                _run_parts, [str(path)] * len(todo), [str(out)] * len(todo), [[i] for i in todo], pure=False
            )
            client.gather(futures)
            _core.sweep_finish(str(path), str(out))
    except ConfigError:
        # A refused dict leaves no file of ours behind.
        if before == "":
            path.unlink(missing_ok=True)
        elif before is not None:
            path.write_text(before, encoding="utf-8")
        raise
    return SweepResult(
        timeseries=_read_csv(out / "timeseries.csv"),
        summary=_read_csv(out / "summary.csv"),
        out=out,
    )
