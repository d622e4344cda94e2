"""A run's field, played in a notebook: ipywidgets' Play button and a slider
over frames, with the map-rate curve beside the field (the ``[notebook]``
extra: ``pip install 'marsim[notebook]'``).

    import marsim, marsim.notebook
    w = marsim.World(preset="2", seed=1)
    marsim.notebook.play(w, steps=1500, every=15)

The frames are the renderer of :meth:`marsim.World.render` (the window's
drawing, no display needed), made once while the world steps; the slider
then only shows them, so moving it back and forth costs nothing.
"""

import io
from typing import List

import numpy as np

try:
    import ipywidgets as widgets
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - the message is the point
    raise ImportError(
        f"marsim.notebook needs ipywidgets and matplotlib ({e.name} is missing): "
        "pip install 'marsim[notebook]'"
    ) from e

from . import ConfigError, World, _whole

__all__ = ["Player", "play"]


class Player(widgets.VBox):
    """The widget :func:`play` returns: ``play`` (the Play button),
    ``slider`` (the frame), ``field`` and ``curve`` (the two images), and the
    data behind them: ``steps`` (the step of each frame), ``map_rate``
    (the map rate at each frame's step) and ``frames`` (each frame as PNG
    bytes)."""

    def __init__(self, steps: List[int], map_rate: List[float], frames: List[bytes],
                 fps: int, width: int) -> None:
        self.steps, self.map_rate, self.frames = steps, map_rate, frames
        last = len(frames) - 1
        self.play = widgets.Play(value=last, min=0, max=last, step=1,
                                 interval=max(1, 1000 // fps), description="play")
        self.slider = widgets.IntSlider(value=last, min=0, max=last, description="frame",
                                        readout=False)
        widgets.jslink((self.play, "value"), (self.slider, "value"))
        self.label = widgets.Label()
        self.field = widgets.Image(format="png", width=width)
        self.curve = widgets.Image(format="png")
        self._curves = {}
        self.slider.observe(lambda change: self.show(change["new"]), names="value")
        self.show(last)
        super().__init__([widgets.HBox([self.play, self.slider, self.label]),
                          widgets.HBox([self.field, self.curve])])

    def show(self, i: int) -> None:
        """Shows frame ``i`` (the slider does this)."""
        self.field.value = self.frames[i]
        if i not in self._curves:
            self._curves[i] = _curve_png(self.steps, self.map_rate, i)
        self.curve.value = self._curves[i]
        self.label.value = f"step {self.steps[i]}, map rate {self.map_rate[i]:.3f}"


def _curve_png(steps: List[int], rate: List[float], i: int) -> bytes:
    """The map rate against the step, with frame ``i`` marked."""
    fig, ax = plt.subplots(figsize=(4.2, 3.2), dpi=90)
    ax.plot(steps, rate, color="tab:blue", lw=1.5)
    ax.axvline(steps[i], color="grey", lw=0.8, ls="--")
    ax.plot([steps[i]], [rate[i]], "o", color="tab:red")
    ax.set_xlabel("step")
    ax.set_ylabel("map rate (walls searched)")
    ax.set_ylim(0, 1)
    ax.set_xlim(steps[0], max(steps[-1], steps[0] + 1))
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()


def play(world: World, steps: int = 1500, every: int = 15, width: int = 480,
         fps: int = 10) -> Player:
    """Steps ``world`` on by ``steps`` steps, rendering its field ``width``
    pixels wide every ``every`` steps (and before the first), and returns a
    :class:`Player` of those frames. ``fps`` is the Play button's pace.
    The world is left at its last step, so a second ``play`` goes on from
    there. Ctrl-C (a notebook's interrupt) stops within a few tens of
    milliseconds, as :meth:`World.step` does."""
    if not isinstance(world, World):
        raise ConfigError(f"invalid value for `world`: {type(world).__name__} "
                          "(allowed: a marsim.World)")
    steps = _whole("steps", steps, 1, 10_000_000)
    every = _whole("every", every, 1, steps)
    width = _whole("width", width, 8, 4096)
    fps = _whole("fps", fps, 1, 100)
    at, rate, frames = [], [], []

    def keep():
        # The map rate of the world now (the share of searched points, as
        # timeseries.csv's map_rate), so a loaded world starts right too.
        at.append(world.step_count)
        rate.append(float(np.mean(world.map_points()["searched"])))
        frames.append(world._world.png(width))

    keep()
    done = 0
    while done < steps:
        n = min(every, steps - done)
        world.step(n)
        done += n
        keep()
    return Player(at, rate, frames, fps, width)

