"""How well issue 33's docking rule (benchmarks/dock.py) tells a change of
bits alone from a change of the model: its false alarms and its power.

A change that moves the golden digests but not the model decorrelates every
run's trajectory, so to the rule it is another set of seeds of the same
model. A change of the model is a change of what the runs measure. The rule
has two halves, and this measures each:
- M: no two-sided Mann–Whitney U test of a measure and condition of
  `summary.csv` rejects after Holm's correction at α = 0.01 (dock.py's);
- V: every claim's verdict in `summary.json` is the same.
The issue's rule docks a change when M and V both pass.

The protocol, committed before any of its results was read:
- null pairs: one build, `marsim reproduce --seeds 30 --steps 3000` at
  master seed 1 against the same at master seeds 2-11 (10 pairs);
- model pairs: master seed 1 at today's defaults against master seed 2 with
  one change of the model (`--set`): each reading of issue 34's ablation
  (docs/calibration/search/ablation.py) switched away from today's value
  (8 keys; `food.respawn_region` has no `--set` form and is left out), and
  four changes of a constant: `steering.g_s` 0.26 -> 0.286 (+10 %),
  `sonar.range` 9.6 -> 9.12 (-5 %), `agents.speed` 1.4 -> 1.47 (+5 %),
  `energy.loss_per_step` 0.69 -> 0.759 (+10 %);
- for each pair, whether M refuses it and whether V refuses it;
- the decision: M alone is a usable docking rule if it refuses at most 1 of
  the 10 null pairs and refuses each of the readings whose switch changed
  a primary claim on both of the ablation's test sets (its table A in
  docs/calibration/search/results/ablation.md: `agents.initial_energy`,
  `energy.sp_reward`, `learning.fp_rule`, `evolution.restart`; the fifth,
  `food.respawn_region`, is left out above). The constants' rows are
  reported and not part of the decision.

    python3 benchmarks/docking_rule.py MARSIM [--out docs/docking/rule.md]

23 reproductions: 41 s in all at 30 seeds on two cores, 2 min at 100.
Needs SciPy. Exit status 0; 2 for bad arguments.
"""

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import dock  # noqa: E402  (the rule's own tests, not a copy of them)

NULL_MASTERS = range(2, 12)
# The ablation's readings (its READINGS), each as the --set that switches
# it away from today's default (as `marsim explain` prints it), and
# whether its switch changed a primary claim on both of the ablation's
# test sets (the decision's "matters").
READINGS = [
    ("agents.initial_energy=100.0", True),
    ("steering.wall_sense=walls", False),
    ("energy.sp_reward=per_step", True),
    ("learning.fp_rule=two_band", True),
    ("learning.col_rule=printed", False),
    ("evolution.select=fitness", False),
    ("evolution.fitness_weights=uniform", False),
    ("evolution.restart=start_region", True),
]
CONSTANTS = [
    "steering.g_s=0.286",
    "sonar.range=9.12",
    "agents.speed=1.47",
    "energy.loss_per_step=0.759",
]


def refusals(old: Path, new: Path) -> tuple:
    """(M refuses, V refuses, least p, the claims whose verdict changed,
    tests rejected, tests)."""
    tests, rejected, changed, _ = dock.compare(old, new)
    return bool(rejected), bool(changed), tests[0][1], changed, len(rejected), len(tests)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("marsim")
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--out", type=Path, help="write the tables here (markdown)")
    a = ap.parse_args()
    dock.check_args(ap, [a.marsim], a.seeds, a.steps)
    rows = []
    with tempfile.TemporaryDirectory() as t:
        base = Path(t) / "base"
        dock.reproduce(a.marsim, a.seeds, a.steps, base)
        for ms in NULL_MASTERS:
            d = Path(t) / f"null{ms}"
            dock.reproduce(a.marsim, a.seeds, a.steps, d, master=ms)
            rows.append(("null", f"master seed {ms}", None, refusals(base, d)))
            print(rows[-1], flush=True)
        for s, matters in READINGS + [(c, None) for c in CONSTANTS]:
            d = Path(t) / s.replace("=", "_")
            dock.reproduce(a.marsim, a.seeds, a.steps, d, master=2, sets=(s,))
            rows.append(("model", f"`{s}`", matters, refusals(base, d)))
            print(rows[-1], flush=True)
    lines = [
        f"`python3 benchmarks/docking_rule.py {a.marsim}`: {a.seeds} seeds × presets 1–3 × {a.steps} steps;",
        "M = a Mann–Whitney test rejects after Holm (α = 0.01), V = a claim's verdict changed.",
        "",
        "| pair | against master seed 1 | matters (ablation) | M refuses | tests rejected | least p | V refuses | verdicts changed |",
        "|---|---|---|---|---:|---:|---|---|",
    ]
    for kind, name, matters, (m_ref, v_ref, p, changed, rej, m) in rows:
        mat = "" if matters is None else ("yes" if matters else "no")
        lines.append(
            f"| {kind} | {name} | {mat} | {'**yes**' if m_ref else 'no'} | {rej} of {m} | {p:.2g} | "
            f"{'**yes**' if v_ref else 'no'} | {', '.join(changed) or 'none'} |"
        )
    nulls = [r for r in rows if r[0] == "null"]
    m_false = sum(r[3][0] for r in nulls)
    v_false = sum(r[3][1] for r in nulls)
    both_false = sum(r[3][0] or r[3][1] for r in nulls)
    needed = [r for r in rows if r[2] is True]
    m_found = sum(r[3][0] for r in needed)
    usable = m_false <= 1 and m_found == len(needed)
    lines += [
        "",
        f"Null pairs refused: M {m_false} of {len(nulls)}, V {v_false} of {len(nulls)}, "
        f"the issue's rule (M or V refuses) {both_false} of {len(nulls)}.",
        f"Readings that matter refused by M: {m_found} of {len(needed)}.",
        f"**M alone {'is' if usable else 'is not'} a usable docking rule** by the protocol's decision.",
    ]
    dock.emit(lines, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
