"""Global sensitivity of each claim's margin to the open constants: Morris
elementary effects (SALib), with the readings fixed at the pick of
validate.py, on the training seeds. Writes results/morris.csv, morris.md
and morris.png (μ*, the mean absolute elementary effect, per constant and
claim, normalised by the constant's range).

    python morris.py --trajectories 10
"""

import argparse
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from SALib.analyze import morris as analyze  # noqa: E402
from SALib.sample import morris as sample  # noqa: E402

from common import HERE, objective_value, score  # noqa: E402
from space import CONDITIONAL, CONSTANTS, READINGS, to_sets  # noqa: E402
from study import TRAIN_MASTER_SEED, TRAIN_SEEDS  # noqa: E402

# Margins far from a threshold say little; clip them so one run cannot
# dominate an elementary effect.
CLIP = 3.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trajectories", type=int, default=10)
    a = ap.parse_args()
    with open(os.path.join(HERE, "results", "validation.json")) as f:
        pick = json.load(f)["pick"]["params"]
    readings = {k: v for k, v in pick.items() if k in READINGS}
    names = list(CONSTANTS)
    bounds = []
    for k in names:
        lo, hi, log = CONSTANTS[k]
        bounds.append([math.log(lo), math.log(hi)] if log else [lo, hi])
    problem = {"num_vars": len(names), "names": names, "bounds": bounds}
    X = sample.sample(problem, a.trajectories, num_levels=4, seed=9)
    ids, Y = None, []
    for n, x in enumerate(X):
        params = dict(readings)
        for k, v in zip(names, x):
            params[k] = math.exp(v) if CONSTANTS[k][2] else float(v)
        for k, (when, value, _) in CONDITIONAL.items():
            if k in pick and readings.get(when) == value:
                params[k] = pick[k]
        r = score(to_sets(params), TRAIN_SEEDS, TRAIN_MASTER_SEED)
        if r is None:
            raise RuntimeError(f"refused: {params}")
        ids = [c["id"] for c in r["claims"]]
        Y.append([max(-CLIP, min(CLIP, c["margin"])) for c in r["claims"]] + [objective_value(r)])
        print(f"{n + 1}/{len(X)}", flush=True)
    Y = np.array(Y)
    outputs = ids + ["objective"]
    mu = {}
    for j, out in enumerate(outputs):
        res = analyze.analyze(problem, X, Y[:, j], num_levels=4, seed=9)
        mu[out] = dict(zip(names, res["mu_star"]))
    with open(os.path.join(HERE, "results", "morris.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["constant"] + outputs)
        for k in names:
            w.writerow([k] + [f"{mu[o][k]:.4f}" for o in outputs])
    md = ["# Morris elementary effects (μ*) of the open constants on each claim's margin\n",
          f"{a.trajectories} trajectories × {len(names) + 1} points = {len(X)} evaluations, "
          f"each 3 conditions × {TRAIN_SEEDS} training seeds × 3000 steps; readings fixed at the pick. "
          "Inputs are scaled to their range (log range for log-scaled constants), margins clipped "
          f"to ±{CLIP}. Larger μ* = the claim's margin moves more with that constant.\n",
          "| constant | " + " | ".join(f"`{o}`" for o in outputs) + " |",
          "|---|" + "---|" * len(outputs)]
    for k in names:
        md.append(f"| `{k}` | " + " | ".join(f"{mu[o][k]:.2f}" for o in outputs) + " |")
    with open(os.path.join(HERE, "results", "morris.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    M = np.array([[mu[o][k] for o in outputs] for k in names])
    heatmap(M, names, outputs, "μ* (margin units per input range)",
            "Sensitivity of each claim's margin to the open constants (Morris μ*)",
            os.path.join(HERE, "results", "morris.png"))


def heatmap(M, rows, cols, label, title, path, size=(12, 6), dpi=110):
    """μ* (rows: constants, columns: outputs) as a coloured grid."""
    fig, ax = plt.subplots(figsize=size)
    im = ax.imshow(M, cmap="viridis", aspect="auto")
    ax.set_xticks(range(len(cols)), cols, rotation=60, ha="right")
    ax.set_yticks(range(len(rows)), rows)
    fig.colorbar(im, ax=ax, label=label)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


if __name__ == "__main__":
    main()
