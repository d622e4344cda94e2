"""The decision of issue 27: validates the constrained study's best
candidates on held-out seeds, picks the defaults, tests them, and reports
the front between the claims met with the mechanisms acting and without.

- Candidates. "with": the best `--top` trials (by training score) in which
  both mechanism claims held on the training seeds; if fewer exist, those
  in which `evolution-acts` held fill the list. "without": the best `--top`
  trials in which `evolution-acts` failed (evolution idle), and the two
  earlier defaults (issue 9's pick and the pre-calibration defaults), each
  once.
- Validation: every candidate on 30 seeds of master seed 2 (never used by
  the search). The pick is the "with" candidate meeting both mechanism
  claims there and the most primary claims; if none meets both, the one
  meeting `evolution-acts`. Ties go to the higher validation score, then
  the better training rank. These rules were fixed before the study ran.
- Test: the pick, the best candidate whose evolution was idle on the
  validation seeds ("best without") and the two earlier defaults, on 30 seeds each of master seeds 1 and 3.
- The front: the most outcome claims (the primary claims other than the
  two mechanism claims, so that feasibility earns nothing by itself) met
  with the mechanisms acting, with evolution idle, and by any trial, on
  the training seeds (all trials) and the validation seeds (the
  candidates); and how often each claim held in each group of trials.

Writes results/mechanisms.json and results/mechanisms.md.
"""

import argparse
import json
import os

import optuna

from common import HERE, objective_value, score
from constrained import CONSTRAINTS, ISSUE9_PICK, PRE_CALIBRATION
from space import to_sets
from validate import completed, params_of, rounded

VALIDATION_MASTER_SEED = 2
TEST_MASTER_SEEDS = [1, 3]
SEEDS = 30


def primaries(result):
    return [c for c in result["claims"] if c.get("primary", True)]


def summary(result):
    held = [c["id"] for c in primaries(result) if c["holds"]]
    every = [c["id"] for c in result["claims"] if c["holds"]]
    return {
        "value": objective_value(result),
        "held": held,
        "held_all_readings": every,
        "mechanisms": [k for k in CONSTRAINTS if k in every],
        "claims": result["claims"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--top", type=int, default=6)
    ap.add_argument("--seeds", type=int, default=SEEDS, help="seeds per check (30)")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--storage", default=os.path.join(HERE, "results", "mechanisms.db"))
    a = ap.parse_args()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(study_name="issue27", storage=f"sqlite:///{a.storage}")
    trials = [t for t in completed(study) if not t.user_attrs.get("refused")]
    mech = lambda t: [k for k in CONSTRAINTS if k in t.user_attrs["holds"]]
    by_value = sorted(trials, key=lambda t: (-t.value, t.number))
    both = [t for t in by_value if len(mech(t)) == len(CONSTRAINTS)]
    evo = [t for t in by_value if "evolution-acts" in mech(t) and t not in both]
    idle = [t for t in by_value if "evolution-acts" not in mech(t)]
    earlier = [rounded(ISSUE9_PICK), rounded(PRE_CALIBRATION)]
    fresh = lambda t: params_of(t) not in earlier
    with_ = [t for t in both + evo if fresh(t)][: a.top]
    without = [t for t in idle if fresh(t)][: a.top]

    pool = [("with", f"trial {t.number}", params_of(t), t) for t in with_]
    pool += [("without", f"trial {t.number}", params_of(t), t) for t in without]
    pool += [("earlier", "issue 9's pick (the defaults before)", ISSUE9_PICK, None),
             ("earlier", "pre-calibration defaults", PRE_CALIBRATION, None)]
    candidates = []
    for rank, (side, name, params, t) in enumerate(pool):
        r = score(to_sets(params), a.seeds, VALIDATION_MASTER_SEED)
        if r is None:
            print(f"{side} {name}: refused by marsim, skipped", flush=True)
            continue
        v = summary(r)
        candidates.append({
            "side": side, "name": name, "rank": rank, "params": params,
            "train_value": t.value if t else None,
            "train_held": ([k for k in t.user_attrs["holds"]] if t else None),
            "validation": v,
        })
        print(f"{side} {name}: validation {len(v['held'])} primary claims, "
              f"mechanisms {v['mechanisms']}", flush=True)

    def best(pred):
        pool = [c for c in candidates if pred(c)]
        return max(pool, key=lambda c: (len(c["validation"]["held"]), c["validation"]["value"],
                                        -c["rank"]), default=None)

    withs = lambda c: c["side"] == "with"
    pick = (best(lambda c: withs(c) and len(c["validation"]["mechanisms"]) == 2)
            or best(lambda c: withs(c) and "evolution-acts" in c["validation"]["mechanisms"]))
    # The best with evolution idle on the validation seeds themselves.
    rival = best(lambda c: "evolution-acts" not in c["validation"]["mechanisms"])
    tested = [("pick", pick), ("best without", rival),
              ("issue 9's pick", next(c for c in candidates if c["name"].startswith("issue 9"))),
              ("pre-calibration", next(c for c in candidates if c["name"].startswith("pre-")))]
    test = {}
    for label, c in tested:
        if c is None:
            continue
        test[label] = {"name": c["name"], "params": c["params"], "seeds": {}}
        for ms in TEST_MASTER_SEEDS:
            r = score(to_sets(c["params"]), a.seeds, ms)
            test[label]["seeds"][str(ms)] = summary(r) if r else None
            print(f"test {label}, master seed {ms}: "
                  f"{len(test[label]['seeds'][str(ms)]['held'])} claims", flush=True)

    ids = [c["id"] for c in candidates[0]["validation"]["claims"]]
    freq = {}
    for label, group in [("both mechanisms", both), ("evolution only", evo),
                         ("neither or 1-high-gfp only",
                          [t for t in trials if "evolution-acts" not in mech(t)])]:
        n = max(1, len(group))
        freq[label] = {"trials": len(group),
                       "share": {i: sum(i in t.user_attrs["holds"] for t in group) / n
                                 for i in ids}}
    outcome = lambda held: len([k for k in held if k in primary_ids(candidates)
                                and k not in CONSTRAINTS])
    most = lambda group: max((outcome(t.user_attrs["holds"]) for t in group), default=None)
    most_v = lambda pred: max((outcome(c["validation"]["held"]) for c in candidates
                               if pred(c["validation"]["mechanisms"])), default=None)
    front = {
        "training": {"both mechanisms acting": most(both),
                     "evolution-acts only": most(evo),
                     "evolution idle": most(idle),
                     "any trial": most(trials)},
        "validation": {"both mechanisms acting": most_v(lambda m: len(m) == 2),
                       "evolution-acts only": most_v(lambda m: m == ["evolution-acts"]),
                       "evolution idle": most_v(lambda m: "evolution-acts" not in m),
                       "any candidate": most_v(lambda m: True)},
    }
    out = {"trials": len(trials), "feasible": len(both), "evolution_only": len(evo),
           "candidates": candidates, "pick": pick, "test": test, "frequency": freq,
           "front": front}
    out["seeds"] = a.seeds
    with open(os.path.join(a.out, "mechanisms.json"), "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
    with open(os.path.join(a.out, "mechanisms.md"), "w") as f:
        f.write(markdown(out, ids))


def primary_ids(candidates):
    """The ids of the primary claims."""
    return {c["id"] for c in candidates[0]["validation"]["claims"] if c.get("primary", True)}


def markdown(out, ids):
    s = [f"# The search under the mechanisms' constraint ({out['trials']} trials)\n"]
    s.append(f"Trials meeting both mechanism claims on the training seeds: {out['feasible']}; "
             f"`evolution-acts` alone: {out['evolution_only']}.\n")
    n_out = len(primary_ids(out["candidates"])) - len(CONSTRAINTS)
    s.append(f"## The front: most outcome claims met (of the {n_out} primary claims other "
             "than the two mechanism claims)\n")
    s.append("| trials | training seeds (all trials) |\n|---|---|")
    for k, v in out["front"]["training"].items():
        s.append(f"| {k} | {v} |")
    s.append("\n| candidates | validation seeds |\n|---|---|")
    for k, v in out["front"]["validation"].items():
        s.append(f"| {k} | {v} |")
    n = out["seeds"]
    s.append(f"\n## Candidates on {n} validation seeds (master seed 2)\n")
    s.append("| side | candidate | training score | validation score | primary claims "
             "| mechanisms holding |")
    s.append("|---|---|---|---|---|---|")
    for c in out["candidates"]:
        tv = f"{c['train_value']:.2f}" if c["train_value"] is not None else "–"
        v = c["validation"]
        s.append(f"| {c['side']} | {c['name']} | {tv} | {v['value']:.2f} | {len(v['held'])} "
                 f"| {', '.join(v['mechanisms']) or 'none'} |")
    p = out["pick"]
    if p:
        s.append(f"\nThe pick: {p['name']}.\n")
        s.append("| key | value |\n|---|---|")
        for k, v in sorted(p["params"].items()):
            s.append(f"| `{k}` | {v:.4g} |" if isinstance(v, float) else f"| `{k}` | `{v}` |")
    labels = [l for l in out["test"] if all(out["test"][l]["seeds"].values())]
    s.append(f"\n## Held-out test: {n} seeds each of master seeds 1 and 3\n")
    s.append("| claim | " + " | ".join(f"{l}, seed {ms}" for l in labels
                                       for ms in map(str, TEST_MASTER_SEEDS)) + " |")
    s.append("|---|" + "---|" * (2 * len(labels)))
    for i in ids:
        row = ["yes" if i in out["test"][l]["seeds"][ms]["held_all_readings"] else "no"
               for l in labels for ms in map(str, TEST_MASTER_SEEDS)]
        s.append(f"| `{i}` | " + " | ".join(row) + " |")
    tot = [str(len(out["test"][l]["seeds"][ms]["held"])) for l in labels
           for ms in map(str, TEST_MASTER_SEEDS)]
    s.append("| **primary claims met** | " + " | ".join(tot) + " |")
    s.append("\n## How often each claim held (share of trials, training seeds)\n")
    groups = list(out["frequency"])
    s.append("| claim | " + " | ".join(f"{g} ({out['frequency'][g]['trials']})" for g in groups)
             + " |")
    s.append("|---|" + "---|" * len(groups))
    for i in ids:
        s.append(f"| `{i}` | " + " | ".join(f"{out['frequency'][g]['share'][i]:.2f}"
                                           for g in groups) + " |")
    return "\n".join(s) + "\n"


if __name__ == "__main__":
    main()
