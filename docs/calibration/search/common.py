"""Running `marsim reproduce --score` and turning its verdicts into a score."""

import json
import math
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
MARSIM = os.environ.get("MARSIM", os.path.join(ROOT, "target", "release", "marsim"))


def score(sets, seeds, master_seed, steps=3000, world="default", threads=None):
    """The claims of `marsim reproduce` on `seeds` seeds derived from
    `master_seed`, with `sets` applied to all three presets on the named
    `world`. Returns the parsed JSON, or None when marsim refuses the
    configuration. `threads` caps marsim's worker threads (the same bits
    for any number)."""
    cmd = [MARSIM, "reproduce", "--score", "--seeds", str(seeds), "--steps", str(steps),
           "--master-seed", str(master_seed), "--world", world]
    if threads is not None:
        cmd += ["--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode == 2:
        return None
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {r.stderr}")
    return json.loads(r.stdout)


def objective_value(result, focus=None):
    """Claims met, plus a smooth term in (−0.5, 0.5): the mean of
    tanh(margin) over the claims, halved, so the search can climb between
    whole claims but never trades a claim for margins. With `focus` (a list
    of claim ids), only those claims count; without it, the primary ones
    (a second reading of a claim is shown beside it, not counted)."""
    claims = [c for c in result["claims"]
              if (c["id"] in focus if focus is not None else c.get("primary", True))]
    held = sum(c["holds"] for c in claims)
    smooth = sum(math.tanh(c["margin"]) for c in claims) / len(claims)
    return held + 0.5 * smooth
