"""The printed world's best (issue 34, part 1): issue 27's constrained
search, with every reading fixed at its printed form (`--world printed`;
MODEL.md, "The printed world") and only the free numeric parameters
searched. Committed, with its decision rule and seeds, before it ran.

- Space: `space.CONSTANTS`, the thirteen numeric constants the text leaves
  open, over the same ranges as issue 27's search. Nothing categorical is
  searched: the readings are the printed world's, and the field's layout,
  the fuzzy table's far row, the sensing's marks and reach stay at the
  printed world's (today's) values.
- Search: Optuna's TPE (multivariate, seed 34, 60 random start-up trials),
  the same budget as issue 27 (1,217 trials), the same training seeds (10
  of master seed 1001), the same objective (primary claims met plus the
  smooth margin term, `common.objective_value`) and the same constraint:
  `evolution-acts` and `1-high-gfp` hold on the training seeds
  (`constrained.violations`). The printed world as it is (no constant
  changed) is the first trial.
- Decision, fixed before the study ran: the candidates are the six best
  trials by training value in which both mechanism claims held (filled by
  those in which `evolution-acts` held, if fewer), their constants rounded
  to two significant digits (`validate.rounded`), and the printed world as
  it is. Each runs on 30 seeds of master seed 2 (validation). The pick is
  the candidate that meets both mechanism claims there and the most
  primary claims; if none meets both, the one meeting `evolution-acts`;
  ties go to the higher validation score, then the better training rank.
- Test: the pick, the printed world as it is and today's defaults, on 30
  seeds each of master seeds 1 and 3 (neither the search nor the pick saw
  them): which primary claims hold, and the model's health (deaths per
  agent, gains at a bound) from `marsim reproduce` on the same seeds.

    python printed.py search --trials 1217     # resumes results/printed.db
    python printed.py decide                   # writes results/printed.json and printed.md
"""

import argparse
import json
import os

import optuna

from common import HERE, objective_value, score
from constrained import CONSTRAINTS, violations
from space import CONSTANTS, to_sets
from study import TRAIN_MASTER_SEED, TRAIN_SEEDS
from validate import completed, rounded

WORLD = "printed"
TRIALS = 1217
VALIDATION_MASTER_SEED = 2
TEST_MASTER_SEEDS = [1, 3]
SEEDS = 30
TOP = 6
STORAGE = os.path.join(HERE, "results", "printed.db")


def suggest(trial):
    """One candidate: the thirteen open constants, nothing else."""
    return {k: trial.suggest_float(k, lo, hi, log=log) for k, (lo, hi, log) in CONSTANTS.items()}


def search(trials):
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(
        study_name="issue34-printed",
        storage=f"sqlite:///{STORAGE}",
        load_if_exists=True,
        direction="maximize",
        sampler=optuna.samplers.TPESampler(seed=34, multivariate=True, n_startup_trials=60),
    )
    done = len(completed(study))
    if not study.trials:
        # The printed world as it is: no constant changed.
        study.enqueue_trial({}, skip_if_exists=True)

    def objective(trial):
        params = suggest(trial) if trial.number > 0 else {}
        result = score(to_sets(params), TRAIN_SEEDS, TRAIN_MASTER_SEED, world=WORLD)
        if result is None:
            trial.set_user_attr("refused", True)
            for k in CONSTRAINTS:
                trial.set_constraint(k, 1e3)
            trial.set_user_attr("violations", [1e3] * len(CONSTRAINTS))
            trial.set_user_attr("holds", [])
            return -1.0
        v = violations(result)
        for k, x in zip(CONSTRAINTS, v):
            trial.set_constraint(k, x)
        trial.set_user_attr("violations", v)
        trial.set_user_attr("holds", [c["id"] for c in result["claims"] if c["holds"]])
        trial.set_user_attr("margins", {c["id"]: c["margin"] for c in result["claims"]})
        return objective_value(result)

    def report(study, trial):
        if trial.state == optuna.trial.TrialState.COMPLETE:
            ok = all(v == 0 for v in trial.user_attrs["violations"])
            print(f"trial {trial.number}: {trial.value:.3f} "
                  f"({'feasible' if ok else 'infeasible'}, {len(trial.user_attrs['holds'])} held)",
                  flush=True)

    study.optimize(objective, n_trials=max(0, trials - done), callbacks=[report])


def summary(result):
    """What a check keeps: the primary claims held, the mechanism claims
    held, and the score."""
    prim = [c for c in result["claims"] if c.get("primary", True)]
    return {"held": [c["id"] for c in prim if c["holds"]],
            "mechanisms": [k for k in CONSTRAINTS if any(c["id"] == k and c["holds"] for c in prim)],
            "value": objective_value(result),
            "claims": [{"id": c["id"], "holds": c["holds"], "margin": c["margin"]} for c in prim]}


def decide():
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(study_name="issue34-printed", storage=f"sqlite:///{STORAGE}")
    trials = [t for t in completed(study) if not t.user_attrs.get("refused")]
    mech = lambda t: [k for k in CONSTRAINTS if k in t.user_attrs["holds"]]
    by_value = sorted(trials, key=lambda t: (-t.value, t.number))
    both = [t for t in by_value if len(mech(t)) == len(CONSTRAINTS)]
    evo = [t for t in by_value if "evolution-acts" in mech(t) and t not in both]
    chosen = [t for t in both + evo if t.number > 0][:TOP]
    pool = [(f"trial {t.number}", rounded(t.params), t.value) for t in chosen]
    pool.append(("the printed world as it is", {}, None))
    candidates = []
    for rank, (name, params, train) in enumerate(pool):
        r = score(to_sets(params), SEEDS, VALIDATION_MASTER_SEED, world=WORLD)
        if r is None:
            print(f"{name}: refused by marsim, skipped", flush=True)
            continue
        candidates.append({"name": name, "rank": rank, "params": params, "train_value": train,
                           "validation": summary(r)})
        print(f"{name}: validation {len(candidates[-1]['validation']['held'])} primary claims, "
              f"mechanisms {candidates[-1]['validation']['mechanisms']}", flush=True)

    def best(pred):
        pool = [c for c in candidates if pred(c)]
        return max(pool, key=lambda c: (len(c["validation"]["held"]), c["validation"]["value"],
                                        -c["rank"]), default=None)

    pick = (best(lambda c: len(c["validation"]["mechanisms"]) == 2)
            or best(lambda c: "evolution-acts" in c["validation"]["mechanisms"]))
    as_is = next(c for c in candidates if not c["params"])
    test = {}
    for label, params, world in [("pick", pick["params"] if pick else None, WORLD),
                                 ("printed as it is", {}, WORLD),
                                 ("today's defaults", {}, "default")]:
        if params is None:
            continue
        test[label] = {"params": params, "world": world, "seeds": {}}
        for ms in TEST_MASTER_SEEDS:
            r = score(to_sets(params), SEEDS, ms, world=world)
            test[label]["seeds"][str(ms)] = summary(r) if r else None
            print(f"test {label}, master seed {ms}: {len(summary(r)['held']) if r else None} claims",
                  flush=True)
    out = {"trials": len(trials), "feasible": len(both), "evolution_only": len(evo),
           "candidates": candidates, "pick": pick, "as_is": as_is, "test": test,
           "share_held": {i: sum(i in t.user_attrs["holds"] for t in both) / max(1, len(both))
                          for i in (c["id"] for c in candidates[0]["validation"]["claims"])}}
    with open(os.path.join(HERE, "results", "printed.json"), "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
    with open(os.path.join(HERE, "results", "printed.md"), "w") as f:
        f.write(markdown(out))


def markdown(out):
    ids = [c["id"] for c in out["candidates"][0]["validation"]["claims"]]
    lines = [
        "# The printed world's best (issue 34)\n",
        f"Generated by `python printed.py decide` from {out['trials']} trials "
        f"({out['feasible']} with both mechanism claims on the training seeds, "
        f"{out['evolution_only']} with `evolution-acts` only). Every reading is printed "
        "(`--world printed`); only the open constants were searched.\n",
        "## Validation (30 seeds of master seed 2)\n",
        "| candidate | training value | primary claims held | mechanisms |",
        "|---|---:|---:|---|",
    ]
    for c in out["candidates"]:
        v = c["validation"]
        tv = "–" if c["train_value"] is None else f"{c['train_value']:.3f}"
        lines.append(f"| {c['name']} | {tv} | {len(v['held'])} | {', '.join(v['mechanisms']) or 'none'} |")
    pick = out["pick"]
    lines += ["", f"**Pick:** {pick['name'] if pick else 'none'}"
              + (f", constants `{json.dumps(pick['params'], sort_keys=True)}`" if pick else "") + "\n",
              "## Test (30 seeds each of master seeds 1 and 3)\n",
              "| claim | " + " | ".join(f"{l} ({ms})" for l in out["test"] for ms in map(str, TEST_MASTER_SEEDS)) + " |",
              "|---|" + "---|" * (len(out["test"]) * len(TEST_MASTER_SEEDS))]
    for i in ids:
        row = []
        for l, t in out["test"].items():
            for ms in map(str, TEST_MASTER_SEEDS):
                s = t["seeds"][ms]
                row.append("–" if s is None else ("yes" if i in s["held"] else "no"))
        lines.append(f"| `{i}` | " + " | ".join(row) + " |")
    totals = []
    for l, t in out["test"].items():
        for ms in map(str, TEST_MASTER_SEEDS):
            s = t["seeds"][ms]
            totals.append("–" if s is None else str(len(s["held"])))
    lines.append("| **primary claims held** | " + " | ".join(totals) + " |")
    lines += ["", "Share of the feasible trials in which each claim held (training seeds):\n",
              "| claim | share |", "|---|---:|"]
    lines += [f"| `{i}` | {out['share_held'][i]:.2f} |" for i in ids]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="what", required=True)
    s = sub.add_parser("search")
    s.add_argument("--trials", type=int, default=TRIALS)
    sub.add_parser("decide")
    a = ap.parse_args()
    if a.what == "search":
        search(a.trials)
    else:
        decide()


if __name__ == "__main__":
    main()
