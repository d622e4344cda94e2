"""The Python package against the command line: same digests, same tables,
same errors. Each test runs the `marsim` binary (MARSIM_BIN, default the
workspace's target/debug/marsim, which `.ci/run` builds) beside the package
and compares."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import polars as pl
import pytest

import marsim

ROOT = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("MARSIM_BIN", ROOT / "target" / "debug" / "marsim"))


def cli(*args, check=True):
    assert BIN.is_file(), f"no marsim binary at {BIN}: build it (cargo build -p marsim-cli) or set MARSIM_BIN"
    p = subprocess.run([str(BIN), *args], capture_output=True, text=True)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def cli_digest(*args):
    return json.loads(cli("run", *args).stdout)["digest"]


def test_digest_after_500_steps_equals_marsim_run():
    for preset, seed in [("2", 1), ("3", 7)]:
        want = cli_digest("--preset", preset, "--seed", str(seed), "--steps", "500")
        w = marsim.World(preset=preset, seed=seed)
        stats = w.step(500)
        assert w.step_count == 500
        assert stats["step"] == 500
        assert w.digest() == want
        assert marsim.run(preset=preset, seed=seed, steps=500).digest == want


def test_the_printed_world_is_the_cli_world():
    assert marsim.worlds() == ["default", "printed", "issue9_calibration", "pre_calibration"]
    want = cli_digest("--world", "printed", "--preset", "1", "--seed", "3", "--steps", "200")
    w = marsim.World(preset="1", seed=3, world="printed")
    w.step(200)
    assert w.digest() == want
    assert marsim.run(preset="1", seed=3, steps=200, world="printed").digest == want
    assert marsim.config(world="printed")["learning"]["fp_rule"] == "two_band"
    assert want != cli_digest("--preset", "1", "--seed", "3", "--steps", "200")
    with pytest.raises(marsim.ConfigError, match="`world`: printd"):
        marsim.World(world="printd")
    with pytest.raises(marsim.ConfigError, match="`world`"):
        marsim.World(world="printed", config={"run": {"seed": 1}})


def test_a_world_renders_its_field_without_a_display(tmp_path):
    w = marsim.World(preset="2", seed=1)
    img = w.render(width=400)
    assert img.shape == (400, 400, 3) and img.dtype == np.uint8
    px = img.reshape(-1, 3)
    pink = int((px == [255, 105, 180]).all(axis=1).sum())
    green = int((px == [30, 170, 60]).all(axis=1).sum())  # agents at E_max
    assert pink > 1000 and green > 100, (pink, green)
    w.step(400)
    later = w.render(width=400).reshape(-1, 3)
    black = int((later == [0, 0, 0]).all(axis=1).sum())
    assert black > int((px == [0, 0, 0]).all(axis=1).sum()) + 300
    assert w._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    out = w.to_png(tmp_path / "field.png", width=300)
    assert out.read_bytes()[:4] == b"\x89PNG" and not list(tmp_path.glob(".*tmp*"))
    with pytest.raises(marsim.ConfigError, match="`width`: 3"):
        w.render(width=3)


def test_a_big_swarm_steps_as_marsim_run_does():
    # 600 agents: both step the swarm on the pool with its workers kept
    # awake (from 512 agents), in batches of steps or one at a time. Six
    # tiles, so that each start region holds its 100 agents.
    tiles = {"field.tiles": [3, 2], "agents.count": 600}
    want = cli_digest("--preset", "2", "--seed", "5", "--steps", "30",
                      "--set", "field.tiles=[3, 2]", "--set", "agents.count=600")
    batch = marsim.World(preset="2", seed=5, set=tiles)
    batch.step(20)
    batch.step(10)
    single = marsim.World(preset="2", seed=5, set=tiles)
    for _ in range(30):
        single.step()
    assert batch.digest() == single.digest() == want

def test_world_of_a_dict_or_a_file_is_the_same_world(tmp_path):
    cfg = marsim.config(preset="1", set={"agents.count": 12})
    assert cfg["agents"]["count"] == 12
    path = tmp_path / "c.toml"
    path.write_text(cli("config", "--preset", "1", "--set", "agents.count=12").stdout)
    a = marsim.World(config=cfg, seed=4)
    b = marsim.World(config=path, seed=4)
    a.step(50)
    b.step(50)
    assert a.digest() == b.digest() == cli_digest("--config", str(path), "--seed", "4", "--steps", "50")


def test_agents_match_agents_csv_and_energy_is_capped(tmp_path):
    out = tmp_path / "run"
    cli("run", "--preset", "2", "--steps", "100", "--agents-every", "100", "--out", str(out))
    rows = pl.read_csv(out / "agents.csv", infer_schema_length=None).filter(pl.col("step") == 100)
    w = marsim.World(preset="2", seed=1)
    w.step(100)
    a = w.agents()
    n = marsim.config()["agents"]["count"]
    assert set(a) == {"x", "y", "heading", "energy", "g_fp", "g_col", "fitness"}
    for k, v in a.items():
        assert isinstance(v, np.ndarray) and v.shape == (n,) and v.dtype == np.float64, k
        np.testing.assert_allclose(v, rows[k].to_numpy(), rtol=1e-12, atol=1e-12, err_msg=k)
    assert (a["energy"] <= marsim.config()["energy"]["e_max"]).all()
    m = w.map_points()
    assert m["searched"].dtype == np.bool_ and m["x"].shape == m["searched"].shape
    searched = int(m["searched"].sum())
    assert searched == len(m["x"]) - w.step(0)["unsearched_points"]
    f = w.food()
    assert f["x"].shape == f["energy"].shape and (f["energy"] >= 0).all()


def test_run_tables_are_the_cli_files(tmp_path):
    out = tmp_path / "cli"
    cli("run", "--preset", "2", "--seed", "3", "--steps", "120", "--agents-every", "40", "--out", str(out))
    r = marsim.run(preset="2", seed=3, steps=120, agents_every=40)
    for name, frame in [("timeseries", r.timeseries), ("agents", r.agents), ("events", r.events)]:
        want = pl.read_csv(out / f"{name}.csv", infer_schema_length=None)
        assert frame.columns == want.columns, name
        assert frame.equals(want.cast(frame.schema)), name
    assert r.summary["digest"] == json.loads((out / "summary.json").read_text())["digest"]
    assert r.timeseries.to_pandas().shape == (120, len(marsim.STEP_COLUMNS))


def test_each_step_call_returns_its_own_dict_of_the_step_columns():
    # World.step's dict is copied from one made once: each call's is new,
    # in STEP_COLUMNS' order, and holds that step's row of the timeseries.
    rows = marsim.run(preset="2", seed=3, steps=3).timeseries.rows(named=True)
    w = marsim.World(preset="2", seed=3)
    first = w.step(1)
    first["step"] = -5.0
    second, third = w.step(1), w.step(1)
    assert second is not first and third is not second
    for got, want in [(second, rows[1]), (third, rows[2])]:
        assert list(got) == marsim.STEP_COLUMNS
        assert got == {k: float(v) for k, v in want.items()}


def test_empty_tables_have_their_real_column_types():
    # issue 35, friction 8: an empty `events` (no death in 5 steps) and
    # `agents` (none recorded before step 50) read as text columns.
    r = marsim.run(preset="2", seed=1, steps=5)
    assert r.events.height == 0 and r.agents.height == 0
    assert r.events.schema["step"] == pl.Int64 and r.events.schema["event"] == pl.String
    assert r.events.schema["g_fp"] == pl.Float64 and r.agents.schema["energy"] == pl.Float64
    assert r.agents.schema["parent"] == pl.Int64 and r.timeseries.schema["deaths"] == pl.Int64
    # A gain at its bound (10) stays a float column, not an integer one.
    lossy = marsim.run(preset="2", seed=1, steps=300, set={"energy.loss_per_step": 1.5})
    assert lossy.events.height > 0 and lossy.events.schema["g_fp"] == pl.Float64


def test_set_live_changes_the_run_as_events_do(tmp_path):
    events = tmp_path / "events.toml"
    events.write_text(
        '[[change]]\nstep = 100\nkey = "steering.g_sp"\nold = "{old}"\nnew = "2.5"\n'.format(
            old=marsim.config()["steering"]["g_sp"]
        )
    )
    want = cli_digest("--preset", "2", "--steps", "300", "--events", str(events))
    w = marsim.World(preset="2")
    w.step(100)
    old = w.set_live("steering.g_sp", 2.5)
    assert float(old) == marsim.config()["steering"]["g_sp"]
    w.step(200)
    assert w.digest() == want
    plain = marsim.World(preset="2")
    plain.step(300)
    assert plain.digest() != want, "the change must change the run"
    assert marsim.run(preset="2", steps=300, events=events).digest == want


@pytest.mark.parametrize(
    "call, key",
    [
        (lambda: marsim.World(set={"learning.e_low": 0.99}), "learning.e_low"),
        (lambda: marsim.World(set={"no.such_key": 1}), "no.such_key"),
        (lambda: marsim.World(set={"field.tiles": [0, 3]}), "field.tiles"),
        (lambda: marsim.World(config={"agents": {"count": "twenty"}}), "agents.count"),
        (lambda: marsim.World(preset="7"), "preset"),
        (lambda: marsim.World(config="/definitely/not/here.toml"), "config"),
        (lambda: marsim.World(seed=-1), "seed"),
        (lambda: marsim.World().set_live("agents.count", 5), "agents.count"),
        (lambda: marsim.World().set_live("energy.g_p", "nan"), "energy.g_p"),
        (lambda: marsim.World().step(-1), "n"),
        (lambda: marsim.run(steps=0), "steps"),
        (lambda: marsim.run(steps=-5), "steps"),
        (lambda: marsim.run(steps=100_000_001), "steps"),
        (lambda: marsim.config(set={"agents.count": 0}), "agents.count"),
        (lambda: marsim.sweep({"steps": 10, "seeds": [1], "nope": 1}, out="/tmp/marsim-bad-sweep"), "nope"),
    ],
)
def test_config_error_names_the_key(call, key):
    with pytest.raises(marsim.ConfigError) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert f"`{key}" in str(e.value), str(e.value)


EXPERIMENT = """preset = "2"
steps = 60
record_every = 20
seeds = [3, 4]
[grid]
preset = ["1", "3"]
"learning.fp_rule" = ["three_band", "two_band"]
"""


def sweep_files(out):
    return {f: (out / f).read_bytes() for f in ("timeseries.csv", "summary.csv")}


@pytest.fixture(scope="module")
def cli_sweep(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    exp = d / "exp.toml"
    exp.write_text(EXPERIMENT)
    cli("sweep", "--experiment", str(exp), "--out", str(d / "cli"))
    return exp, sweep_files(d / "cli")


def test_sweep_on_a_local_cluster_equals_the_cli(cli_sweep, tmp_path):
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed")
    exp, want = cli_sweep
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        with distributed.Client(c) as client:
            r = marsim.sweep(exp, client=client, out=tmp_path / "dask")
    assert sweep_files(tmp_path / "dask") == want
    assert r.summary.height == 8 and r.timeseries.height == 8 * 3
    local = marsim.sweep(exp, out=tmp_path / "local")
    assert sweep_files(tmp_path / "local") == want
    assert local.summary.equals(r.summary) and local.timeseries.equals(r.timeseries)


def test_a_stopped_sweep_resumes(cli_sweep, tmp_path):
    exp, want = cli_sweep
    out = tmp_path / "s"
    marsim.sweep(exp, out=out)
    # Stop it after a few runs: the later runs' parts and the tables gone.
    for f in ["timeseries.csv", "summary.csv"] + [f"runs/{i:06}.{e}" for i in range(5, 8) for e in ("csv", "json")]:
        (out / f).unlink()
    with pytest.raises(marsim.ConfigError, match="resume=True") as e:
        marsim.sweep(exp, out=out)
    assert "--" not in str(e.value), str(e.value)
    # A resumed run reruns only what is missing: a kept part stays as it was.
    kept = (out / "runs/000002.json").stat().st_mtime_ns
    marsim.sweep(exp, out=out, resume=True)
    assert sweep_files(out) == want
    assert (out / "runs/000002.json").stat().st_mtime_ns == kept
    assert len(json.loads((out / "manifest.json").read_text())["resumed_at"]) == 1


def test_a_stopped_dask_sweep_resumes_and_says_so(cli_sweep, tmp_path):
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed")
    exp, want = cli_sweep
    out = tmp_path / "s"
    marsim.sweep(exp, out=out)
    for f in ["timeseries.csv", "summary.csv", "runs/000007.csv", "runs/000007.json"]:
        (out / f).unlink()
    with distributed.Client(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as client:
        marsim.sweep(exp, client=client, out=out, resume=True)
    assert sweep_files(out) == want
    assert len(json.loads((out / "manifest.json").read_text())["resumed_at"]) == 1


def test_a_dict_experiment_is_the_file(cli_sweep, tmp_path):
    exp, want = cli_sweep
    spec = {
        "preset": "2",
        "steps": 60,
        "record_every": 20,
        "seeds": [3, 4],
        "grid": {"preset": ["1", "3"], "learning.fp_rule": ["three_band", "two_band"]},
    }
    marsim.sweep(spec, out=tmp_path / "d")
    assert sweep_files(tmp_path / "d") == want


def test_examples_run(tmp_path):
    ex = ROOT / "examples"
    png = tmp_path / "map_rate.png"
    subprocess.run([sys.executable, str(ex / "quickstart.py"), "--steps", "300", "--out", str(png)], check=True)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # Without --out the figure goes under runs/ of where it runs, not into
    # the directory itself (issue 35, friction 10).
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    subprocess.run([sys.executable, str(ex / "quickstart.py"), "--steps", "50"], check=True, cwd=fresh)
    assert (fresh / "runs" / "quickstart" / "map_rate.png").is_file()
    assert not (fresh / "map_rate.png").exists()
    subprocess.run([sys.executable, str(ex / "sweep_dask.py"), "--out", str(tmp_path / "sw")], check=True)
    assert (tmp_path / "sw" / "summary.csv").is_file()
    shutil.rmtree(tmp_path / "sw")


def test_a_saved_world_loads_and_goes_on_to_the_bit(tmp_path):
    busy = {"energy.loss_per_step": 1.5}
    w = marsim.World(preset="2", seed=3, set=busy)
    w.step(120)
    path = w.save(tmp_path / "w.ckpt")
    loaded = marsim.World.load(path)
    assert loaded.step_count == 120 and loaded.digest() == w.digest()
    w.step(80)
    loaded.step(80)
    whole = cli_digest("--preset", "2", "--seed", "3", "--set", "energy.loss_per_step=1.5", "--steps", "200")
    assert w.digest() == loaded.digest() == whole
    # The file is the CLI's: it resumes there to the same end, totals too.
    out = tmp_path / "resumed"
    cli("run", "--resume", str(path), "--steps", "200", "--out", str(out))
    summary = json.loads((out / "summary.json").read_text())
    assert summary["digest"] == whole
    full = json.loads(cli("run", "--preset", "2", "--seed", "3", "--set", "energy.loss_per_step=1.5", "--steps", "200").stdout)
    assert summary["totals"] == full["totals"]


def test_run_checkpoints_and_resumes_and_forks(tmp_path):
    base = marsim.run(preset="2", steps=300, out=tmp_path / "base", checkpoint_every=100)
    ckpt = tmp_path / "base" / "checkpoints" / "step-100.ckpt"
    assert ckpt.is_file()
    assert marsim.World.load(ckpt).digest() == cli_digest("--preset", "2", "--steps", "100")
    again = marsim.run(resume=ckpt, steps=300)
    assert again.digest == base.digest
    # The rows before the checkpoint too: the resumed tables are the whole run's.
    assert again.timeseries.equals(base.timeseries)
    assert again.agents.equals(base.agents)
    fork = marsim.run(resume=ckpt, steps=300, set={"steering.g_sp": 8})
    assert fork.digest != base.digest
    with pytest.raises(marsim.ConfigError, match="agents.count"):
        marsim.run(resume=ckpt, set={"agents.count": 30})
    with pytest.raises(marsim.ConfigError, match="checkpoint_every"):
        marsim.run(steps=10, checkpoint_every=5)


def test_a_damaged_checkpoint_raises_config_error(tmp_path):
    w = marsim.World(preset="2")
    w.step(5)
    data = w.save(tmp_path / "w.ckpt").read_bytes()
    for name, bad, why in [
        ("cut", data[: len(data) // 2], "truncated"),
        ("flip", data[:100] + bytes([data[100] ^ 1]) + data[101:], "corrupted"),
        ("csv", b"step,map_rate\n", "not a marsim checkpoint"),
    ]:
        p = tmp_path / name
        p.write_bytes(bad)
        with pytest.raises(marsim.ConfigError, match=why):
            marsim.World.load(p)
    with pytest.raises(marsim.ConfigError, match="path"):
        marsim.World.load(tmp_path / "missing.ckpt")


def test_errors_speak_python_and_ranges_agree_with_the_cli(tmp_path):
    with pytest.raises(marsim.ConfigError) as e:
        marsim.run(resume=tmp_path / "missing.ckpt", out=tmp_path / "o")
    assert "`resume`" in str(e.value) and "--" not in str(e.value), str(e.value)
    for steps in (0, -5, 100_000_001):
        with pytest.raises(marsim.ConfigError) as e:
            marsim.run(steps=steps)
        assert "`steps`" in str(e.value) and "1 to 100000000" in str(e.value), str(e.value)
        assert "--" not in str(e.value), str(e.value)
    # The CLI's range is the same.
    for steps in ("0", "-5", "100000001"):
        assert "1 to 100000000" in cli("run", "--steps", steps, check=False).stderr


def test_a_refused_dict_sweep_leaves_no_file_and_names_none(tmp_path):
    out = tmp_path / "s"
    with pytest.raises(marsim.ConfigError) as e:
        marsim.sweep({"steps": 10, "seeds": [1], "set": {"learning.elow": 0.3}}, out=out)
    assert "learning.e_low" in str(e.value), str(e.value)
    assert ".experiment.toml" not in str(e.value), str(e.value)
    assert "the experiment dict" in str(e.value), str(e.value)
    assert list(tmp_path.iterdir()) == []


def test_python_words_for_python_arguments(tmp_path):
    # Issue 35, friction 8: a whole-number argument given as text is refused
    # as the other types are; an error about a `set` key says `set`, not
    # --set; a refused experiment dict is named once.
    for bad in ("10", 1.5, True):
        with pytest.raises(marsim.ConfigError, match=r"invalid value for `steps`: .* \(allowed: a whole number"):
            marsim.run(steps=bad)
    with pytest.raises(marsim.ConfigError, match=r"agents_every"):
        marsim.run(steps=10, agents_every="5")
    with pytest.raises(marsim.ConfigError) as e:
        marsim.World(set={"learning.elow": 0.3})
    assert "in `set` learning.elow=0.3" in str(e.value) and "--set" not in str(e.value), str(e.value)
    with pytest.raises(marsim.ConfigError) as e:
        marsim.sweep({"preset": "2", "step": 10}, out=tmp_path / "s")
    msg = str(e.value)
    assert "in the experiment dict" in msg and "in experiment the experiment dict" not in msg, msg
