"""Docking two versions of marsim (issue 33): a change that moves the golden
digests for speed is accepted only if its runs are statistically
indistinguishable from the version before it.

The rule, fixed before any result is read:
- both versions run `marsim reproduce --seeds 30 --steps 3000` (presets 1–3,
  the same derived seeds);
- for every measure of `summary.csv` (each run's outcome) and every
  condition, a two-sided Mann–Whitney U test of the 30 runs against the 30;
- Holm's correction over all those tests at a family-wise α = 0.01;
- the versions dock when no test rejects after the correction **and** every
  claim's verdict in `summary.json` is the same.

    python3 benchmarks/dock.py OLD_MARSIM NEW_MARSIM [--seeds 30] [--out docs/docking.md]

OLD_MARSIM and NEW_MARSIM are `marsim` binaries (build the old one from its
commit in a worktree). The table it writes names each measure's medians,
U's p-value and the Holm threshold. Exit status 0 when they dock, 1 when
not. With equal binaries every p-value is 1 (a check of the script).
"""

import argparse
import csv
import json
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    from scipy.stats import mannwhitneyu
except ImportError:
    sys.exit("dock.py needs SciPy: pip install scipy")

ALPHA = 0.01
# Columns that are not measures of the model's outcome.
NOT_MEASURES = {"condition", "seed", "digest"}


def reproduce(marsim: str, seeds: int, steps: int, out: Path, master: int = 1, sets: tuple = ()) -> None:
    """`marsim reproduce` of `seeds` seeds a condition into `out`, at
    master seed `master`, with the `--set` overrides `sets`."""
    args = [marsim, "reproduce", "--seeds", str(seeds), "--steps", str(steps),
            "--master-seed", str(master), "--quiet", "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)


def check_args(ap: argparse.ArgumentParser, marsims: list, seeds: int, steps: int) -> None:
    """Refuses, by the parser's error (exit status 2), a binary that is not
    an executable file, fewer than 2 seeds (a rank test needs two runs a
    side) or no step."""
    for m in marsims:
        if shutil.which(m) is None:
            ap.error(f"{m!r}: not an executable marsim binary")
    if seeds < 2:
        ap.error(f"--seeds {seeds}: at least 2 (a rank test needs two runs a side)")
    if steps < 1:
        ap.error(f"--steps {steps}: at least 1")


def runs(out: Path) -> dict:
    """(condition, measure) -> list of values; a milestone never reached
    (an empty cell) counts as beyond the run's end."""
    rows = list(csv.DictReader((out / "summary.csv").open()))
    table: dict = {}
    for r in rows:
        for k, v in r.items():
            if k in NOT_MEASURES:
                continue
            table.setdefault((r["condition"], k), []).append(float(v) if v != "" else math.inf)
    return table


def mann_whitney_p(x: list, y: list) -> float:
    """Two-sided p of SciPy's Mann–Whitney U test (1 for equal samples,
    where SciPy's statistic is undefined for all-tied data)."""
    if sorted(x) == sorted(y):
        return 1.0
    return float(mannwhitneyu(x, y, alternative="two-sided").pvalue)


def median(v: list) -> float:
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else (s[n // 2 - 1] + s[n // 2]) / 2


def verdicts(out: Path) -> dict:
    return {c["id"]: c["holds"] for c in json.loads((out / "summary.json").read_text())["claims"]}


def compare(old: Path, new: Path) -> tuple:
    """The rule on two reproductions' folders: the tests ((condition,
    measure), p) from the least p up, the keys Holm's correction rejects,
    and the claims whose verdict changed."""
    x, y = runs(old), runs(new)
    tests = sorted(
        ((k, mann_whitney_p(x[k], y[k])) for k in x if k in y),
        key=lambda kp: kp[1],
    )
    m = len(tests)
    rejected = set()
    for i, (k, p) in enumerate(tests):
        if p <= ALPHA / (m - i):
            rejected.add(k)
        else:
            break
    v_old, v_new = verdicts(old), verdicts(new)
    changed = sorted(c for c in v_old if v_old[c] != v_new.get(c))
    return tests, rejected, changed, (x, y)


def emit(lines: list, out) -> None:
    """Prints the table's `lines` and, if `out` is a path, writes them
    there whole: to a file beside it first, then renamed over it, so that
    an interrupted run leaves no half-written table."""
    text = "\n".join(lines) + "\n"
    print(text)
    if out:
        tmp = out.with_name(out.name + ".tmp")
        tmp.write_text(text)
        tmp.replace(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--out", type=Path, help="write the table here (markdown)")
    a = ap.parse_args()
    check_args(ap, [a.old, a.new], a.seeds, a.steps)
    with tempfile.TemporaryDirectory() as t:
        old, new = Path(t) / "old", Path(t) / "new"
        reproduce(a.old, a.seeds, a.steps, old)
        reproduce(a.new, a.seeds, a.steps, new)
        tests, rejected, changed, (x, y) = compare(old, new)
    m = len(tests)
    docks = not rejected and not changed
    lines = [
        f"Docking `{a.old}` against `{a.new}`: {a.seeds} seeds × presets 1–3 × {a.steps} steps,",
        f"two-sided Mann–Whitney U per measure and condition, Holm over {m} tests at α = {ALPHA}.",
        "",
        "| condition | measure | median old | median new | p | rejected |",
        "|---|---|---:|---:|---:|---|",
    ]
    for k, p in sorted(tests):
        lines.append(
            f"| #{k[0]} | {k[1]} | {median(x[k]):.4g} | {median(y[k]):.4g} | {p:.3g} | {'**yes**' if k in rejected else 'no'} |"
        )
    lines += [
        "",
        f"Claims whose verdict changed: {', '.join(changed) if changed else 'none'}.",
        f"**{'Docks' if docks else 'Does not dock'}**: {len(rejected)} of {m} tests rejected after Holm.",
    ]
    emit(lines, a.out)
    return 0 if docks else 1


if __name__ == "__main__":
    sys.exit(main())
