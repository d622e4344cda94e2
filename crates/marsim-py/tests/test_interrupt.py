"""Ctrl-C from Python: a long `World.step` or `marsim.run` stops within a
second of SIGINT with `KeyboardInterrupt`, the world whole, and a run with
`out` saves a checkpoint and its rows first, from which it goes on to the
bytes of the run that was never stopped. The interrupt button of a notebook
(a Jupyter kernel's SIGINT) stops a step as well.

Each case runs in a child Python that is sent SIGINT while it steps; the
time counted is from the signal to the child's report of the exception."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import marsim

# The bound: a person's Ctrl-C is obeyed within a second.
WITHIN_S = 1.0


def interrupted(code: str, after_s: float = 0.5):
    """Runs `code` in a child Python, which prints `ready` before it steps
    and one JSON line once it caught the interrupt; sends SIGINT `after_s`
    after `ready`. Returns (seconds from SIGINT to the JSON line, the JSON)."""
    child = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(code)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert child.stdout.readline().strip() == "ready", child.stderr.read()
        time.sleep(after_s)
        # A run with `out` syncs its checkpoint and rows to disk when it
        # stops; the disk's backlog of other writes (a CI machine's fresh
        # build) is flushed first, so that the time counted is marsim's.
        # Once in CI the run took 1.11 s, against about 0.03 s on the same
        # machine after, most likely a sync behind that backlog.
        os.sync()
        child.send_signal(signal.SIGINT)
        sent = time.monotonic()
        line = child.stdout.readline()
        took = time.monotonic() - sent
        assert line, f"no report after SIGINT: {child.stderr.read()}"
        child.wait(timeout=60)
        return took, json.loads(line)
    finally:
        child.kill()
        child.wait()


def test_ctrl_c_stops_a_long_step_within_a_second_leaving_a_whole_world():
    took, got = interrupted(
        """
        import json, marsim
        w = marsim.World(preset="2", seed=3)
        print("ready", flush=True)
        try:
            w.step(10**8)
            print(json.dumps({"caught": None}), flush=True)
        except KeyboardInterrupt:
            print(json.dumps({"caught": "KeyboardInterrupt", "step": w.step_count,
                              "digest": w.digest()}), flush=True)
        """
    )
    assert got["caught"] == "KeyboardInterrupt"
    assert took < WITHIN_S, f"{took:.2f} s from SIGINT to KeyboardInterrupt"
    # Stopped between two steps: the state is that of a world stepped
    # exactly that many times.
    assert 0 < got["step"] < 10**8
    fresh = marsim.World(preset="2", seed=3)
    fresh.step(got["step"])
    assert fresh.digest() == got["digest"]


def test_ctrl_c_stops_a_run_which_saves_and_goes_on_to_the_same_bytes(tmp_path):
    out = tmp_path / "long"
    took, got = interrupted(
        f"""
        import json, marsim
        print("ready", flush=True)
        try:
            marsim.run(preset="2", seed=4, steps=10**7, agents_every=0, out={str(out)!r})
            print(json.dumps({{"caught": None}}), flush=True)
        except KeyboardInterrupt as e:
            print(json.dumps({{"caught": "KeyboardInterrupt", "message": str(e)}}), flush=True)
        """,
        after_s=1.0,
    )
    assert got["caught"] == "KeyboardInterrupt"
    assert took < WITHIN_S, f"{took:.2f} s from SIGINT to KeyboardInterrupt"
    msg = got["message"]
    assert "go on with:\n  marsim.run(resume=" in msg, msg
    ckpts = sorted((out / "checkpoints").glob("step-*.ckpt"))
    assert len(ckpts) == 1, msg
    step = int(ckpts[0].stem.split("-")[1])
    assert f"stopped at step {step}; saved {ckpts[0]}" in msg
    # No hidden file is left beside the output.
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    # Going on as the message says, to a nearer end, gives the files of the
    # run that was never stopped.
    end = step + 100
    resumed = marsim.run(resume=ckpts[0], out=out, steps=end, agents_every=0)
    whole = marsim.run(preset="2", seed=4, steps=end, agents_every=0, out=tmp_path / "whole")
    assert resumed.digest == whole.digest
    assert (out / "timeseries.csv").read_bytes() == (tmp_path / "whole" / "timeseries.csv").read_bytes()
    assert (out / "events.csv").read_bytes() == (tmp_path / "whole" / "events.csv").read_bytes()


def test_ctrl_c_on_a_run_without_out_says_nothing_was_saved():
    took, got = interrupted(
        """
        import json, marsim
        print("ready", flush=True)
        try:
            marsim.run(preset="2", steps=10**7, agents_every=0)
            print(json.dumps({"caught": None}), flush=True)
        except KeyboardInterrupt as e:
            print(json.dumps({"caught": "KeyboardInterrupt", "message": str(e)}), flush=True)
        """
    )
    assert got["caught"] == "KeyboardInterrupt"
    assert took < WITHIN_S
    assert "nothing saved (give `out` to keep a checkpoint)" in got["message"], got["message"]


def test_a_notebooks_interrupt_button_stops_a_step():
    # The button sends the kernel SIGINT, as Jupyter's KernelManager does.
    jc = pytest.importorskip("jupyter_client", reason="jupyter_client is in the [test] extra")
    pytest.importorskip("ipykernel", reason="ipykernel is in the [test] extra")
    km, kc = jc.manager.start_new_kernel(kernel_name="python3")
    try:
        kc.execute_interactive("import marsim; w = marsim.World(preset='2', seed=1)", timeout=60)
        msg_id = kc.execute("w.step(10**8)")
        # The step is under way once the kernel says it is busy with it.
        while True:
            m = kc.get_iopub_msg(timeout=60)
            if m["parent_header"].get("msg_id") == msg_id and m["content"].get("execution_state") == "busy":
                break
        time.sleep(0.5)
        km.interrupt_kernel()
        sent = time.monotonic()
        reply = kc.get_shell_msg(timeout=30)
        took = time.monotonic() - sent
        assert reply["content"]["status"] == "error"
        assert reply["content"]["ename"] == "KeyboardInterrupt"
        assert took < WITHIN_S, f"{took:.2f} s from the interrupt to the reply"
        # The kernel goes on: the world is whole and steps again.
        r = kc.execute_interactive("n = w.step_count; w.step(5); assert w.step_count == n + 5", timeout=60)
        assert r["content"]["status"] == "ok", r["content"]
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)
