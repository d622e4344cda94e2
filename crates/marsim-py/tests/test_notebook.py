"""The notebook player (`marsim.notebook`, the `[notebook]` extra) and
examples/notebook.ipynb, executed headless with nbclient as a user's Jupyter
would run it. `.ci/run` installs the extra, so these tests run there; where
ipywidgets or nbclient is missing they skip, saying which."""

import base64
import io
from pathlib import Path

import numpy as np
import pytest

import marsim

widgets = pytest.importorskip("ipywidgets", reason="ipywidgets missing: pip install 'marsim[notebook]'")
import marsim.notebook  # noqa: E402  (needs ipywidgets)

ROOT = Path(__file__).resolve().parents[3]
PINK = [255, 105, 180]  # unsearched walls
FOOD = [255, 165, 0]


def field(png: bytes) -> np.ndarray:
    import matplotlib.image

    img = matplotlib.image.imread(io.BytesIO(png), format="png")
    return np.round(img[..., :3] * 255).astype(np.uint8)


def count(img, colour):
    return int((img.reshape(-1, 3) == colour).all(axis=1).sum())


def test_play_keeps_a_frame_every_n_steps_with_the_map_rate_of_a_plain_run():
    w = marsim.World(preset="2", seed=4)
    p = marsim.notebook.play(w, steps=100, every=30, width=200)
    assert p.steps == [0, 30, 60, 90, 100] and w.step_count == 100
    plain = marsim.World(preset="2", seed=4)
    want = [0.0] + [plain.step(n)["map_rate"] for n in (30, 30, 30, 10)]
    assert p.map_rate == want
    assert plain.digest() == w.digest()
    first, last = field(p.frames[0]), field(p.frames[-1])
    assert first.shape == (200, 200, 3)
    assert count(first, PINK) > count(last, PINK) > 0
    # The slider shows its frame, and the label says which step it is.
    p.slider.value = 1
    assert p.field.value == p.frames[1] and p.label.value.startswith("step 30,")
    assert p.curve.value[:4] == b"\x89PNG"
    # A second play goes on from where the first stopped.
    assert marsim.notebook.play(w, steps=10, every=10, width=50).steps == [100, 110]


def test_play_refuses_bad_arguments_by_name():
    w = marsim.World(preset="1", seed=1)
    for kwargs, name in [({"every": 0}, "every"), ({"steps": 0}, "steps"),
                         ({"width": 2}, "width"), ({"steps": "9"}, "steps")]:
        with pytest.raises(marsim.ConfigError, match=f"`{name}`"):
            marsim.notebook.play(w, **kwargs)
    with pytest.raises(marsim.ConfigError, match="`world`: dict"):
        marsim.notebook.play({})
    assert w.step_count == 0


def test_the_example_notebook_runs_and_shows_fields():
    nbformat = pytest.importorskip("nbformat", reason="nbformat missing: pip install nbformat")
    nbclient = pytest.importorskip("nbclient", reason="nbclient missing: pip install nbclient")
    nb = nbformat.read(ROOT / "examples" / "notebook.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", store_widget_state=True,
                            resources={"metadata": {"path": str(ROOT / "examples")}}).execute()
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count for c in code)
    outputs = [o for c in code for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    # The cell ending in `w` shows the field: pink walls and food.
    pngs = [base64.b64decode(o.data["image/png"]) for o in outputs
            if o.output_type in ("display_data", "execute_result") and "image/png" in o.get("data", {})]
    assert pngs, "no picture in the notebook's outputs"
    img = field(pngs[0])
    assert count(img, PINK) > 500 and count(img, FOOD) > 10
    # The player's cell shows a widget, and its saved state holds the field.
    assert any("application/vnd.jupyter.widget-view+json" in o.get("data", {}) for o in outputs)
    state = nb.metadata.widgets["application/vnd.jupyter.widget-state+json"]["state"]
    images = [b for m in state.values() if m["model_name"] == "ImageModel"
              for b in m.get("buffers", []) if b["path"] == ["value"]]
    assert len(images) >= 2  # the field and the curve
    shown = [field(base64.b64decode(b["data"])) for b in images]
    assert any(count(s, PINK) > 100 for s in shown)
    printed = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "31 frames, steps 300-1200" in printed
