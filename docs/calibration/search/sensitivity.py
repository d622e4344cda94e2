"""Sensitivity of today's world (issue 34, part 5): Morris screening of the
thirteen open constants on every claim's margin, then Sobol' indices
(SALib, Saltelli's scheme) for the six that Morris ranks first. Committed,
with its rules, before it ran.

World: today's defaults (`--world default`), every reading at its default;
only the constants of `space.CONSTANTS` move, over the ranges stated there
(log-scaled ones uniformly in log). Every evaluation is
`marsim reproduce --score` on issue 9's training seeds (10 seeds of master
seed 1001, presets 1-3, 3000 steps): no validation or test seed is used.

Outputs: each claim's margin (mechanism claims included), clipped to ±3 as
issue 9's morris.py did, so that one run far from a threshold cannot
dominate an effect; and the search's objective (primary claims met plus
the smooth term, common.objective_value).

Rules, fixed before the results:
1. Morris: 20 trajectories, 4 levels, SALib's seed 34: 20 × 14 = 280
   evaluations. μ* (mean absolute elementary effect, inputs scaled to
   their range) and σ per constant and output, with μ*'s 95 % bootstrap
   interval (1,000 resamples).
2. The six for Sobol': the constants with the largest mean μ* over the
   primary claims' margins; ties by μ* on the objective.
3. Sobol': N = 128 base points (Saltelli, scrambled, seed 34),
   first-order and total indices only: 128 × 8 = 1,024 evaluations; the
   seven other constants at today's defaults. S1 and ST with 95 %
   bootstrap intervals (1,000 resamples) per output.
4. A constant is called influential on an output where its ST's interval
   lies above 0.05; the table marks those.

Evaluations are kept, one JSON line each, in results/sensitivity.jsonl, so a
killed run resumes where it stopped: run the same command again.

    python sensitivity.py --jobs 1 --threads 2
Writes results/sensitivity.{json,md}, sensitivity_morris.png and
sensitivity_sobol.png.
"""

import argparse
import concurrent.futures
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from SALib.analyze import morris as morris_analyze  # noqa: E402
from SALib.analyze import sobol as sobol_analyze  # noqa: E402
from SALib.sample import morris as morris_sample  # noqa: E402
from SALib.sample import sobol as sobol_sample  # noqa: E402

from common import HERE, objective_value, score  # noqa: E402
from morris import heatmap  # noqa: E402
from space import CONSTANTS, to_sets  # noqa: E402
from study import TRAIN_MASTER_SEED, TRAIN_SEEDS  # noqa: E402

CLIP = 3.0
SEED = 34
TRAJECTORIES = 20
LEVELS = 4
SOBOL_N = 128
SOBOL_K = 6
RESAMPLES = 1000
INFLUENTIAL = 0.05
RESULTS = os.path.join(HERE, "results")
CACHE = os.path.join(RESULTS, "sensitivity.jsonl")


def problem(names):
    bounds = []
    for k in names:
        lo, hi, log = CONSTANTS[k]
        bounds.append([math.log(lo), math.log(hi)] if log else [lo, hi])
    return {"num_vars": len(names), "names": names, "bounds": bounds}


def values(names, x):
    """A row of the sample matrix as the constants' own values."""
    return {k: (math.exp(v) if CONSTANTS[k][2] else float(v)) for k, v in zip(names, x)}


def evaluate(params, threads):
    r = score(to_sets(params), TRAIN_SEEDS, TRAIN_MASTER_SEED, threads=threads)
    if r is None:
        raise RuntimeError(f"marsim refused {params}")
    return {
        "margins": {c["id"]: c["margin"] for c in r["claims"]},
        "holds": [c["id"] for c in r["claims"] if c["holds"]],
        "primary": [c["id"] for c in r["claims"] if c.get("primary", True)],
        "objective": objective_value(r),
    }


def run_all(stage, names, X, jobs, threads):
    """Every row of X evaluated (from the cache where it is there), in order."""
    done = {}
    if os.path.exists(CACHE):
        with open(CACHE) as f:
            for line in f:
                e = json.loads(line)
                if e["stage"] == stage:
                    done[e["i"]] = e
    todo = [i for i in range(len(X)) if i not in done]
    with open(CACHE, "a") as out, concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        futures = {pool.submit(evaluate, values(names, X[i]), threads): i for i in todo}
        for fut in concurrent.futures.as_completed(futures):
            i = futures[fut]
            e = {"stage": stage, "i": i, "x": values(names, X[i]), **fut.result()}
            out.write(json.dumps(e) + "\n")
            out.flush()
            done[i] = e
            if len(done) % 10 == 0 or len(done) == len(X):
                print(f"{stage} {len(done)}/{len(X)}", flush=True)
    return [done[i] for i in range(len(X))]


def outputs_of(rows):
    claims = list(rows[0]["margins"])
    Y = np.array([[max(-CLIP, min(CLIP, r["margins"][c])) for c in claims] + [r["objective"]]
                  for r in rows])
    return claims + ["objective"], Y


def morris(jobs, threads):
    names = list(CONSTANTS)
    prob = problem(names)
    X = morris_sample.sample(prob, TRAJECTORIES, num_levels=LEVELS, seed=SEED)
    rows = run_all("morris", names, X, jobs, threads)
    outs, Y = outputs_of(rows)
    res = {}
    for j, out in enumerate(outs):
        a = morris_analyze.analyze(prob, X, Y[:, j], num_levels=LEVELS, num_resamples=RESAMPLES,
                                   conf_level=0.95, seed=SEED)
        res[out] = {k: {"mu_star": float(a["mu_star"][n]), "sigma": float(a["sigma"][n]),
                        "mu_star_conf": float(a["mu_star_conf"][n])} for n, k in enumerate(names)}
    primary = rows[0]["primary"]
    mean_mu = {k: float(np.mean([res[c][k]["mu_star"] for c in primary])) for k in names}
    ranked = sorted(names, key=lambda k: (-mean_mu[k], -res["objective"][k]["mu_star"]))
    return {"evaluations": len(X), "outputs": outs, "primary": primary, "effects": res,
            "mean_mu_star_primary": mean_mu, "ranked": ranked,
            "holds_share": {c: float(np.mean([c in r["holds"] for r in rows])) for c in outs[:-1]}}


def sobol(names, jobs, threads):
    prob = problem(names)
    X = sobol_sample.sample(prob, SOBOL_N, calc_second_order=False, scramble=True, seed=SEED)
    rows = run_all("sobol", names, X, jobs, threads)
    outs, Y = outputs_of(rows)
    res = {}
    for j, out in enumerate(outs):
        a = sobol_analyze.analyze(prob, Y[:, j], calc_second_order=False, num_resamples=RESAMPLES,
                                  conf_level=0.95, seed=SEED)
        res[out] = {k: {"S1": float(a["S1"][n]), "S1_conf": float(a["S1_conf"][n]),
                        "ST": float(a["ST"][n]), "ST_conf": float(a["ST_conf"][n]),
                        "influential": bool(a["ST"][n] - a["ST_conf"][n] > INFLUENTIAL)}
                    for n, k in enumerate(names)}
    return {"evaluations": len(X), "names": names, "outputs": outs, "indices": res,
            "holds_share": {c: float(np.mean([c in r["holds"] for r in rows])) for c in outs[:-1]}}


def span(k):
    lo, hi, log = CONSTANTS[k]
    return f"{lo:g}–{hi:g}" + (" (log)" if log else "")


def markdown(m, s):
    outs = m["outputs"]
    md = ["# Sensitivity of today's world: Morris screening, then Sobol' indices\n",
          "Made by `docs/calibration/search/sensitivity.py` (its rules are in its docstring, "
          "committed before it ran). Today's defaults, readings fixed; only the thirteen open "
          "constants of `space.CONSTANTS` move. Each evaluation: `marsim reproduce --score`, presets "
          f"1-3, {TRAIN_SEEDS} training seeds of master seed {TRAIN_MASTER_SEED}, 3000 steps. "
          f"Margins clipped to ±{CLIP:g}; inputs scaled to their range (log range where marked).\n",
          f"## Morris ({TRAJECTORIES} trajectories, {LEVELS} levels: {m['evaluations']} evaluations)\n",
          "Ranked by the mean μ* over the primary claims (the rule that picks Sobol's six). "
          "μ* ± its 95 % interval on the objective, σ beside it: σ near μ* or above means the effect "
          "depends on the other constants (interaction or a bend).\n",
          "| rank | constant | range | mean μ* (primary) | μ* objective | σ objective |",
          "|---:|---|---|---:|---:|---:|"]
    for n, k in enumerate(m["ranked"], 1):
        o = m["effects"]["objective"][k]
        md.append(f"| {n} | `{k}` | {span(k)} | {m['mean_mu_star_primary'][k]:.2f} | "
                  f"{o['mu_star']:.2f} ± {o['mu_star_conf']:.2f} | {o['sigma']:.2f} |")
    md += ["", "μ* per claim (rows in rank order):\n",
           "| constant | " + " | ".join(f"`{o}`" for o in outs) + " |",
           "|---|" + "---:|" * len(outs)]
    for k in m["ranked"]:
        md.append(f"| `{k}` | " + " | ".join(f"{m['effects'][o][k]['mu_star']:.2f}" for o in outs) + " |")
    md += ["", "Share of the Morris evaluations in which each claim holds: " +
           ", ".join(f"`{c}` {v:.2f}" for c, v in m["holds_share"].items()) + ".\n"]
    if s is not None:
        names = s["names"]
        md += [f"## Sobol' ({SOBOL_N} base points, first-order and total: {s['evaluations']} evaluations)\n",
               f"The six of Morris's ranking; the seven others at today's defaults. Each cell: "
               f"S1 / ST, with ST's 95 % half-interval; **bold** where ST's interval lies above "
               f"{INFLUENTIAL:g} (influential). ST − S1 is the share the constant owes to "
               "interactions.\n",
               "| output | " + " | ".join(f"`{k}`" for k in names) + " |",
               "|---|" + "---|" * len(names)]
        for o in s["outputs"]:
            cells = []
            for k in names:
                v = s["indices"][o][k]
                c = f"{v['S1']:.2f} / {v['ST']:.2f} ± {v['ST_conf']:.2f}"
                cells.append(f"**{c}**" if v["influential"] else c)
            md.append(f"| `{o}` | " + " | ".join(cells) + " |")
        md += ["", "Share of the Sobol' evaluations in which each claim holds: " +
               ", ".join(f"`{c}` {v:.2f}" for c, v in s["holds_share"].items()) + ".\n"]
    return "\n".join(md) + "\n"


def figures(m, s):
    outs = m["outputs"]
    names = m["ranked"]
    M = np.array([[m["effects"][o][k]["mu_star"] for o in outs] for k in names])
    heatmap(M, names, outs, "μ* (clipped margin per input range)",
            "Today's world: Morris μ* of each open constant on each claim's margin",
            os.path.join(RESULTS, "sensitivity_morris.png"), size=(13, 6), dpi=100)
    if s is None:
        return
    fig, ax = plt.subplots(figsize=(13, 5))
    outs = s["outputs"]
    width = 0.8 / len(s["names"])
    for n, k in enumerate(s["names"]):
        st = [s["indices"][o][k]["ST"] for o in outs]
        err = [s["indices"][o][k]["ST_conf"] for o in outs]
        ax.bar(np.arange(len(outs)) + n * width, st, width, yerr=err, label=k, capsize=1.5)
    ax.axhline(INFLUENTIAL, color="grey", lw=0.8, ls="--")
    ax.set_xticks(np.arange(len(outs)) + 0.4 - width / 2, outs, rotation=60, ha="right")
    ax.set_ylabel("total Sobol' index ST (95 % interval)")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=8, ncol=3, loc="upper right")
    ax.set_title("Today's world: total Sobol' indices of Morris's six on each claim's margin")
    fig.tight_layout()
    fig.savefig(os.path.join(RESULTS, "sensitivity_sobol.png"), dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=1, help="evaluations at once")
    ap.add_argument("--threads", type=int, default=None, help="marsim's threads per evaluation")
    ap.add_argument("--morris-only", action="store_true")
    a = ap.parse_args()
    os.makedirs(RESULTS, exist_ok=True)
    m = morris(a.jobs, a.threads)
    six = m["ranked"][:SOBOL_K]
    print("Sobol's six:", ", ".join(six), flush=True)
    s = None if a.morris_only else sobol(six, a.jobs, a.threads)
    with open(os.path.join(RESULTS, "sensitivity.json"), "w") as f:
        json.dump({"morris": m, "sobol": s}, f, indent=1)
    with open(os.path.join(RESULTS, "sensitivity.md"), "w") as f:
        f.write(markdown(m, s))
    figures(m, s)


if __name__ == "__main__":
    main()
