"""Checks the study's best candidates on seeds the search never used, and
tabulates which claims can hold together.

- Validation: the best `--top` candidates of each study are rerun on 30
  seeds of master seed 2: of the main study by training score, of the
  outcome study (which optimised only the four claims of the paper's
  central outcome) by claims met in all, then its score. The candidate that
  meets the most claims there is the pick; ties go to the one meeting more
  of the central outcome (1-plateau, 2-best, 3-left-10, conclusion), then
  to the higher validation score, then to the earlier in the list.
- Test: the pick and the current defaults are rerun on 30 seeds each of
  master seeds 1 and 3, which neither the search nor the pick looked at.
- Compatibility: for every pair of claims, how many of the study's trials
  met both on the training seeds (a pair never met together is evidence
  that, in this space, the two claims conflict).

Writes results/validation.json and results/validation.md.
"""

import argparse
import json
import os

import optuna

from common import HERE, objective_value, score
from space import to_sets

VALIDATION_MASTER_SEED = 2
OUTCOME = ["1-plateau", "2-best", "3-left-10", "conclusion"]
TEST_MASTER_SEEDS = [1, 3]
SEEDS = 30


def objective_value_all(trial):
    """The training score over all claims (the outcome study's own value
    counts four), from the margins the trial kept."""
    claims = [{"id": k, "margin": m, "holds": k in trial.user_attrs["holds"]}
              for k, m in trial.user_attrs["margins"].items()]
    return objective_value({"claims": claims})


def completed(study):
    return [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]


def rounded(params):
    """`params` with continuous values rounded to two significant digits: a
    default must read as a number a person would choose, and the rounded
    candidate is the one validated."""
    return {k: (float(f"{v:.2g}") if isinstance(v, float) else v) for k, v in params.items()}


def params_of(trial):
    """The trial's parameters, rounded (see `rounded`)."""
    return rounded(trial.params)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--top", type=int, default=5)
    ap.add_argument("--storage", default=os.path.join(HERE, "results", "study.db"))
    ap.add_argument("--outcome", default=os.path.join(HERE, "results", "outcome.db"))
    a = ap.parse_args()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(study_name="issue9", storage=f"sqlite:///{a.storage}")
    trials = sorted(completed(study), key=lambda t: (-t.value, t.number))[: a.top]
    defaults = next(t for t in completed(study) if t.number == 0)
    pool = [("main", t) for t in trials]
    everything = completed(study)
    if os.path.exists(a.outcome):
        outcome = optuna.load_study(study_name="outcome", storage=f"sqlite:///{a.outcome}")
        best = sorted(completed(outcome),
                      key=lambda t: (-len(t.user_attrs["holds"]), -t.value, t.number))
        pool += [("outcome", t) for t in best[: a.top]]
        everything += completed(outcome)

    candidates = []
    for rank, (name, t) in enumerate(pool):
        v = score(to_sets(params_of(t)), SEEDS, VALIDATION_MASTER_SEED)
        held = [c["id"] for c in v["claims"] if c["holds"]]
        candidates.append({
            "study": name, "trial": t.number, "rank": rank,
            "train_value": objective_value_all(t),
            "outcome_held": len([c for c in held if c in OUTCOME]),
            "train_holds": t.user_attrs["holds"], "params": params_of(t),
            "validation_value": objective_value(v),
            "validation_holds": held,
        })
        print(f"{name} trial {t.number}: {len(t.user_attrs['holds'])} claims in training, "
              f"{len(held)} in validation", flush=True)
    pick = max(candidates, key=lambda c: (len(c["validation_holds"]), c["outcome_held"],
                                          c["validation_value"], -c["rank"]))
    test = {}
    for name, params in [("defaults", dict(defaults.params)), ("pick", pick["params"])]:
        test[name] = {}
        for ms in TEST_MASTER_SEEDS:
            r = score(to_sets(params), SEEDS, ms)
            test[name][str(ms)] = {
                "value": objective_value(r),
                "holds": [c["id"] for c in r["claims"] if c["holds"]],
                "claims": r["claims"],
            }
    ids = [c["id"] for c in test["pick"]["1"]["claims"]]
    pairs = {i: {j: 0 for j in ids} for i in ids}
    for t in everything:
        h = set(t.user_attrs["holds"])
        for i in h:
            for j in h:
                pairs[i][j] += 1
    out = {
        "trials": len(everything),
        "candidates": candidates,
        "pick": pick,
        "test": test,
        "compatibility": pairs,
    }
    with open(os.path.join(HERE, "results", "validation.json"), "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
    with open(os.path.join(HERE, "results", "validation.md"), "w") as f:
        f.write(markdown(out, ids))


def markdown(out, ids):
    s = [f"# Validation of the search ({out['trials']} trials)\n"]
    s.append("## The best candidates of both studies, rerun on 30 validation seeds (master seed 2)\n")
    s.append("| study | trial | training score | training claims | validation score "
             "| validation claims | of the central outcome |")
    s.append("|---|---|---|---|---|---|---|")
    for c in out["candidates"]:
        s.append(f"| {c['study']} | {c['trial']} | {c['train_value']:.2f} | "
                 f"{len(c['train_holds'])} | {c['validation_value']:.2f} | "
                 f"{len(c['validation_holds'])} | {c['outcome_held']} |")
    p = out["pick"]
    s.append(f"\nThe pick: {p['study']} study, trial {p['trial']}.\n")
    s.append("| key | value |\n|---|---|")
    for k, v in sorted(p["params"].items()):
        s.append(f"| `{k}` | {v:.4g} |" if isinstance(v, float) else f"| `{k}` | `{v}` |")
    s.append("\n## Held-out test: 30 seeds each of master seeds 1 and 3\n")
    s.append("| claim | defaults, seed 1 | defaults, seed 3 | pick, seed 1 | pick, seed 3 |")
    s.append("|---|---|---|---|---|")
    for i in ids:
        row = [("yes" if i in out["test"][n][ms]["holds"] else "no")
               for n in ["defaults", "pick"] for ms in ["1", "3"]]
        s.append(f"| `{i}` | " + " | ".join(row) + " |")
    tot = [str(len(out["test"][n][ms]["holds"])) for n in ["defaults", "pick"] for ms in ["1", "3"]]
    s.append("| **claims met** | " + " | ".join(tot) + " |")
    s.append("\n## Which claims held together (trials of both studies meeting both, training seeds)\n")
    s.append("| | " + " | ".join(f"`{j}`" for j in ids) + " |")
    s.append("|---|" + "---|" * len(ids))
    for i in ids:
        s.append(f"| `{i}` | " + " | ".join(str(out["compatibility"][i][j]) for j in ids) + " |")
    return "\n".join(s) + "\n"


if __name__ == "__main__":
    main()
