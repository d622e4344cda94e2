"""The browser build in a real browser: headless Chromium (Debian's
package, driven by playwright-core through web/look.mjs, which waits on the
page's own status in real time) loads web/dist/ from a local server on
127.0.0.1, runs preset 2 with seed 1 to step 500, and the digest the page
writes into its document must be the one `marsim run --preset 2 --seed 1
--steps 500` prints. A screenshot of that step must show pink (unmapped)
and black (mapped) walls and agents. The checks are tried on the faults
they must catch: a blank page, a wrong digest, a page that never reaches
step 500. And the page's files, clicked as a user would
(web/files_test.mjs, playwright-core): the time series and summary it
downloads are `marsim run`'s, and Load state goes on from `marsim run`'s
checkpoint.

Needs web/dist/ (bash web/build.sh), chromium, node with playwright-core
on NODE_PATH, and the marsim binary (MARSIM_BIN, or target/debug/marsim).
Without them every test here skips and says why, unless
MARSIM_WEB_REQUIRED=1 (as in .ci/run), when it fails.
"""

import contextlib
import functools
import http.server
import json
import os
import shutil
import socketserver
import subprocess
import tempfile
import threading
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DIST = ROOT / "web" / "dist"
# The browser web/page.mjs launches (Debian's).
CHROMIUM = "/usr/bin/chromium"
MARSIM = os.environ.get("MARSIM_BIN") or str(ROOT / "target" / "debug" / "marsim")
RUN = "preset=2&seed=1&run_to=500&fastest=1"
# A page that is not to stop is looked at after this much real time.
NEVER_MS = 5000


def need(ok: bool, why: str) -> None:
    if not ok:
        if os.environ.get("MARSIM_WEB_REQUIRED") == "1":
            pytest.fail(why)
        pytest.skip(why)


@pytest.fixture(scope="module")
def server():
    need((DIST / "index.html").is_file(), "web/dist/ is not built: bash web/build.sh")
    need(Path(CHROMIUM).is_file(), "no chromium: apt-get install chromium")
    with served(DIST) as url:
        yield url


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map, ".wasm": "application/wasm"}

    def log_message(self, *args):
        pass


def look(url: str, wait_ms: int = 120000, png: Path | None = None) -> dict:
    """The page at `url` once it has stopped or failed, or after `wait_ms`
    of real time (web/look.mjs): its #marsim-status attributes and title,
    and with `png` a screenshot."""
    p = subprocess.run(
        ["node", str(ROOT / "web" / "look.mjs"), url, str(wait_ms), *([str(png)] if png else [])],
        capture_output=True, text=True, timeout=wait_ms / 1000 + 120,
        env={**os.environ, "NODE_PATH": playwright_path()},
    )
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads(p.stdout.splitlines()[-1])


def native_digest(preset: str, seed: int, steps: int, world: str = "default") -> str:
    need(Path(MARSIM).is_file(), f"no marsim binary at {MARSIM}: cargo build -p marsim-cli")
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([MARSIM, "run", "--preset", preset, "--world", world, "--seed", str(seed),
                        "--steps", str(steps), "--quiet", "--out", out], check=True, capture_output=True)
        return json.loads((Path(out) / "summary.json").read_text())["digest"]


def check_status(status: dict, digest: str, step: int = 500) -> None:
    """What the page must show: the step reached, stopped, with the native digest."""
    assert "error" not in status, f"the page failed: {status['error']}"
    assert status.get("step") == str(step), f"the page is at step {status.get('step')!r}, not {step}: {status}"
    assert status.get("state") == "stopped", status
    assert status.get("digest") == digest, f"digest {status.get('digest')} in the page, {digest} natively"


def check_picture(png: Path) -> dict:
    """Pixel counts of the field's colours: PINK walls not yet mapped,
    black mapped walls (field.rs's PINK and WALL), and agents, whose
    fill runs from red (no energy) to green (E_max) with blue 60."""
    from PIL import Image

    a = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = a[..., 0], a[..., 1], a[..., 2]
    t_r, t_g = (220 - r) / 190, (g - 40) / 130
    counts = {
        "pink": int(((abs(r - 255) <= 8) & (abs(g - 105) <= 12) & (abs(b - 180) <= 12)).sum()),
        "black": int(((r < 40) & (g < 40) & (b < 40)).sum()),
        "agents": int(((abs(b - 60) <= 8) & (abs(t_r - t_g) < 0.1) & (t_r > -0.05) & (t_r < 1.05)).sum()),
        "distinct": len(np.unique(a.reshape(-1, 3), axis=0)),
    }
    assert counts["distinct"] > 50, f"a blank page: {counts}"
    assert counts["pink"] > 300, f"no pink walls: {counts}"
    assert counts["black"] > 2000, f"no black (mapped) walls: {counts}"
    assert counts["agents"] > 20 * 15, f"no agents: {counts}"
    return counts


def test_the_page_at_step_500_shows_the_native_digest(server):
    check_status(look(f"{server}/index.html?{RUN}"), native_digest("2", 1, 500))


def test_the_printed_world_in_the_query_is_the_native_printed_world(server):
    query = "preset=1&world=printed&seed=1&run_to=500&fastest=1"
    check_status(look(f"{server}/index.html?{query}"), native_digest("1", 1, 500, "printed"))


def test_the_screenshot_shows_walls_of_both_colours_and_agents(server, tmp_path):
    png = tmp_path / "web-500.png"
    check_status(look(f"{server}/index.html?{RUN}", png=png), native_digest("2", 1, 500))
    assert png.is_file(), "chromium wrote no screenshot"
    shutil.copy(png, ROOT / "web" / "dist" / "test-step-500.png")  # kept for a look
    check_picture(png)


def test_the_checks_fail_on_a_wrong_digest_a_stalled_page_and_a_blank_one(server, tmp_path):
    digest = native_digest("2", 1, 500)
    # A wrong digest: another seed's page.
    with pytest.raises(AssertionError, match="digest"):
        check_status(look(f"{server}/index.html?preset=2&seed=2&run_to=500&fastest=1"), digest)
    # A page that never reaches step 500: no run_to, so it waits at step 0.
    with pytest.raises(AssertionError, match="not 500"):
        check_status(look(f"{server}/index.html?preset=2&seed=1", NEVER_MS), digest)
    # A bad query is an error in the page, named.
    status = look(f"{server}/index.html?preset=9", NEVER_MS)
    assert "preset" in status.get("error", ""), status
    # A blank page: the page without its module.
    blank = tmp_path / "blank"
    blank.mkdir()
    (blank / "index.html").write_text((DIST / "index.html").read_text().replace("marsim-web.js", "missing.js"))
    with served(blank) as url:
        with pytest.raises(AssertionError, match="not 500"):
            check_status(look(f"{url}/index.html?{RUN}", NEVER_MS), digest)
        png = tmp_path / "blank.png"
        look(f"{url}/index.html?{RUN}", NEVER_MS, png)
        with pytest.raises(AssertionError):
            check_picture(png)


@contextlib.contextmanager
def served(directory: Path):
    """`directory` on a local server at 127.0.0.1 (a free port), as its URL."""
    handler = functools.partial(Handler, directory=str(directory))
    with socketserver.TCPServer(("127.0.0.1", 0), handler) as httpd:
        threading.Thread(target=httpd.serve_forever, daemon=True).start()
        try:
            yield f"http://127.0.0.1:{httpd.server_address[1]}"
        finally:
            httpd.shutdown()


def playwright_path() -> str:
    """NODE_PATH holding playwright-core (from npm; .ci/run installs it)."""
    path = os.environ.get("NODE_PATH", "")
    found = any((Path(p) / "playwright-core").is_dir() for p in path.split(os.pathsep) if p)
    need(bool(shutil.which("node")) and found,
         "no node with playwright-core on NODE_PATH: npm install --prefix /tmp/pw playwright-core")
    return path


def test_files_download_and_load_as_marsim_runs(server, tmp_path):
    # Clicked as a user would: Export's "time series CSV" and "summary.json"
    # download marsim run's files, and Load state takes its checkpoint.
    node_path = playwright_path()
    need(Path(MARSIM).is_file(), f"no marsim binary at {MARSIM}")
    native = tmp_path / "native"
    subprocess.run([MARSIM, "run", "--preset", "2", "--seed", "1", "--steps", "200", "--checkpoint-every", "100",
                    "--quiet", "--out", str(native)], check=True, capture_output=True)
    got = tmp_path / "page"
    got.mkdir()
    p = subprocess.run(
        ["node", str(ROOT / "web" / "files_test.mjs"), f"{server}/index.html?preset=2&seed=1&run_to=200&fastest=1",
         str(got), str(native / "checkpoints" / "step-100.ckpt")],
        capture_output=True, text=True, timeout=400, env={**os.environ, "NODE_PATH": node_path},
    )
    assert p.returncode == 0, p.stderr[-2000:]
    result = json.loads((got / "result.json").read_text())
    assert result["saved"] == {"timeseries": "timeseries.csv", "summary": "summary.json"}
    assert (got / "timeseries.csv").read_bytes() == (native / "timeseries.csv").read_bytes()
    summary = json.loads((native / "summary.json").read_text())
    for k in ("wall_time_s", "agent_steps_per_s"):
        del summary[k]
    assert json.loads((got / "summary.json").read_text()) == summary
    loaded = result["loaded"]
    assert (loaded["step"], loaded["digest"]) == ("100", native_digest("2", 1, 100))
