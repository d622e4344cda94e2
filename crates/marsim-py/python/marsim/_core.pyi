"""Type stubs of ``marsim._core``, the Rust half of the package (see
``marsim`` for the documented API)."""

from os import PathLike
from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]

VERSION: str
STEP_COLUMNS: List[str]

class ConfigError(ValueError):
    """A bad key, value, flag or file: the message names the key, the value and what is allowed."""

def presets() -> List[str]:
    """The presets' names, in order."""

def resolve(
    preset_name: Optional[str] = None,
    toml_text: Optional[str] = None,
    sets: Sequence[Tuple[str, str]] = (),
    seed: Optional[int] = None,
) -> str:
    """The validated configuration as TOML: ``toml_text`` or else the preset, then ``sets``, then ``seed``."""

def config_json(toml_text: str) -> str:
    """The configuration ``toml_text`` as JSON text."""

def cli(argv: Sequence[str]) -> None:
    """Runs ``marsim`` with ``argv`` (without the program's name) in this process."""

def sweep_open(experiment: _Path, out: _Path, resume: bool) -> List[int]:
    """Opens (or, with ``resume``, reopens) a sweep directory; the ids of the runs still to do."""

def sweep_run(experiment: _Path, out: _Path, ids: Sequence[int]) -> None:
    """Runs the runs ``ids`` of the sweep in ``out`` into their part files."""

def sweep_finish(experiment: _Path, out: _Path) -> None:
    """Writes the sweep's ``timeseries.csv`` and ``summary.csv`` from its parts."""

class World:
    """One world of the model."""

    def __init__(self, toml_text: str) -> None: ...
    @staticmethod
    def resume(data: bytes) -> "World":
        """The world of a checkpoint file's bytes."""
    def checkpoint(self) -> bytes:
        """The checkpoint file of the world now."""
    def step(self, n: int = 1) -> Optional[Dict[str, float]]:
        """Runs ``n`` steps without the GIL; the last step's statistics."""
    @property
    def step_count(self) -> int:
        """Steps run so far."""
    def digest(self) -> str:
        """SHA-256 of the state, as ``summary.json``'s ``digest``."""
    def agents(self) -> Dict[str, npt.NDArray[np.float64]]:
        """x, y, heading, energy, g_fp, g_col, fitness."""
    def map_points(self) -> Dict[str, np.ndarray]:
        """x, y (float64) and searched (bool)."""
    def food(self) -> Dict[str, np.ndarray]:
        """id (uint64), x, y, energy (float64)."""
    def set_live(self, key: str, value: str) -> str:
        """Changes a live key (TOML text value); the old value."""
    def config_toml(self) -> str:
        """The world's configuration as TOML."""
