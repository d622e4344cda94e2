"""What each reading buys (issue 34, part 2): two one-at-a-time tables and
the backward elimination that decides the defaults. Committed, with its
rule, before it ran.

Readings: the nine keys whose default departs from the printed form
(MODEL.md, "The printed world"), each as (today's value, printed value).

- Table A, from today's defaults: each reading switched to its printed
  form, all else unchanged.
- Table B, from the printed world's best (`results/printed.json`'s pick;
  the printed world as it is if there is none): each of today's readings
  switched on alone.
- Each row, on both test sets (30 seeds each of master seeds 1 and 3): the
  primary claims met, the claims that change against the row's base, named,
  deaths per agent in #1-#3, and the shares of agent-steps with G_fp and
  G_col at a bound (second half).

Decision, backward elimination from today's defaults (issue 34's rule):
1. Among the departures still in force, take the one whose switch to its
   printed form loses the fewest primary claims: the larger loss of the
   two test sets first, then their sum; ties go to the departure the text
   supports least (SUPPORT, least first).
2. Keep the switch only if it loses no primary claim, net, on either test
   set, and both mechanism claims still hold on both.
3. Repeat until every remaining switch would lose a claim (or a
   mechanism): then the departures left pay for themselves.

    python ablation.py            # writes results/ablation.json and ablation.md
"""

import json
import os

from common import HERE, score
from space import to_sets

TEST_MASTER_SEEDS = [1, 3]
SEEDS = 30
MECHANISMS = ["evolution-acts", "1-high-gfp"]

# key -> (today's value, printed value), as --set values.
READINGS = {
    "agents.initial_energy": ("200.0", "100.0"),
    "steering.wall_sense": ("objects", "walls"),
    "energy.sp_reward": ("per_point", "per_step"),
    "learning.fp_rule": ("three_band", "two_band"),
    "learning.col_rule": ("reversed", "printed"),
    "evolution.select": ("energy", "fitness"),
    "evolution.fitness_weights": ("uniform", "linear"),
    "evolution.restart": ("start_region", "in_place"),
    # The layout's pocket (today's) against anywhere on the tile (unset).
    "food.respawn_region": (None, ""),
}

# The departures, the least supported by the text first (for ties):
SUPPORT = [
    "food.respawn_region",        # the text: "a random place"; the pocket is ours
    "evolution.restart",          # the text moves no body
    "evolution.fitness_weights",  # the weights are not given; "weighting" suggests unequal
    "energy.sp_reward",           # eq (6) is one reward; per point is ours
    "learning.col_rule",          # against eq (9) as printed, for its legend's words
    "learning.fp_rule",           # against eq (8)'s two cases, for its legend's E_high
    "steering.wall_sense",        # eq (1)'s "nearest object" against ΔS_wall's "wall"
    "evolution.select",           # "the largest self-energy" against eq (10)'s "fitness"
    "agents.initial_energy",      # eq (4)'s legend against Table 1's row
]


def sets_for(choice, base_sets=()):
    """--set overrides choosing, per reading, 'today' or 'printed'."""
    out = list(base_sets)
    for key, which in choice.items():
        today, printed = READINGS[key]
        value = today if which == "today" else printed
        if value is None:
            # Today's pocket: the layout's own region, set by field.layout.
            out.append("field.layout=food_behind_walls")
        else:
            out.append(f"{key}={value}")
    return out


def check(sets, world="default"):
    """Both test sets: per master seed, the primary claims held, the
    mechanisms held and the health."""
    out = {}
    for ms in TEST_MASTER_SEEDS:
        r = score(sets, SEEDS, ms, world=world)
        if r is None:
            return None
        prim = [c for c in r["claims"] if c.get("primary", True)]
        out[str(ms)] = {"held": sorted(c["id"] for c in prim if c["holds"]),
                        "mechanisms": [k for k in MECHANISMS
                                       if any(c["id"] == k and c["holds"] for c in prim)],
                        "health": r["health"]}
    return out


def row(name, result, base):
    """A table row: per test set, claims met and changed against `base`."""
    r = {"name": name, "result": result}
    if result is None:
        r["refused"] = True
        return r
    r["changes"] = {}
    for ms in result:
        now, was = set(result[ms]["held"]), set(base[ms]["held"])
        r["changes"][ms] = {"gained": sorted(now - was), "lost": sorted(was - now)}
    return r


def printed_best():
    path = os.path.join(HERE, "results", "printed.json")
    if not os.path.exists(path):
        return {}
    pick = json.load(open(path)).get("pick")
    return (pick or {}).get("params", {})


def main():
    today = {k: "today" for k in READINGS}
    base_a = check(sets_for(today))
    table_a = [row("today's defaults", base_a, base_a)]
    for k in READINGS:
        table_a.append(row(f"{k} printed", check(sets_for({**today, k: "printed"})), base_a))
        print(table_a[-1]["name"], flush=True)

    best = to_sets(printed_best())
    printed = {k: "printed" for k in READINGS}
    base_b = check(sets_for(printed, best), world="printed")
    table_b = [row("the printed world's best", base_b, base_b)]
    for k in READINGS:
        table_b.append(row(f"{k} today's", check(sets_for({**printed, k: "today"}, best),
                                                 world="printed"), base_b))
        print(table_b[-1]["name"], flush=True)

    # Backward elimination from today's defaults.
    current, current_result, steps = dict(today), base_a, []
    while True:
        trials = []
        for k in [k for k in SUPPORT if current[k] == "today"]:
            r = check(sets_for({**current, k: "printed"}))
            if r is None:
                continue
            losses = [len(current_result[ms]["held"]) - len(r[ms]["held"]) for ms in r]
            mech = all(len(r[ms]["mechanisms"]) == len(MECHANISMS) for ms in r)
            trials.append({"key": k, "losses": losses, "mechanisms": mech, "result": r,
                           "order": (max(losses), sum(losses), SUPPORT.index(k))})
        trials.sort(key=lambda t: t["order"])
        chosen = next((t for t in trials if max(t["losses"]) <= 0 and t["mechanisms"]), None)
        steps.append({"tried": [{k: t[k] for k in ("key", "losses", "mechanisms")} for t in trials],
                      "switched": chosen["key"] if chosen else None})
        print("elimination round:", steps[-1]["switched"], flush=True)
        if chosen is None:
            break
        current[chosen["key"]] = "printed"
        current_result = chosen["result"]
    out = {"table_a": table_a, "table_b": table_b, "printed_best": printed_best(),
           "elimination": steps, "decision": current, "decision_result": current_result}
    with open(os.path.join(HERE, "results", "ablation.json"), "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
    with open(os.path.join(HERE, "results", "ablation.md"), "w") as f:
        f.write(markdown(out))


def cells(r):
    if r.get("refused"):
        return ["refused"] * 4
    res, ch = r["result"], r["changes"]
    held = " / ".join(str(len(res[ms]["held"])) for ms in res)
    changed = "; ".join(
        f"{ms}: " + (", ".join([f"+`{c}`" for c in ch[ms]["gained"]] + [f"−`{c}`" for c in ch[ms]["lost"]]) or "none")
        for ms in ch)
    deaths = " / ".join(
        ", ".join(f"{res[ms]['health'][c]['deaths_per_agent']:.2f}" for c in "123") for ms in res)
    bound = " / ".join(
        ", ".join(f"{res[ms]['health'][c]['fp_bound'][1]:.2f}|{res[ms]['health'][c]['col_bound'][1]:.2f}"
                  for c in "123") for ms in res)
    return [held, changed, deaths, bound]


def markdown(out):
    head = ("| row | primary claims met (seeds 1 / 3) | claims changed | deaths per agent #1, #2, #3 "
            "(1 / 3) | G_fp\\|G_col at a bound, 2nd half, #1, #2, #3 (1 / 3) |\n|---|---|---|---|---|")
    lines = ["# What each reading buys (issue 34)\n",
             "Generated by `python ablation.py` (docs/calibration/search). Test sets: 30 seeds each "
             "of master seeds 1 and 3.\n",
             "## A. From today's defaults, each reading switched to its printed form\n", head]
    lines += ["| " + " | ".join([r["name"], *cells(r)]) + " |" for r in out["table_a"]]
    lines += ["", "## B. From the printed world's best, each of today's readings switched on\n",
              f"The printed world's best: constants `{json.dumps(out['printed_best'], sort_keys=True)}` "
              "on `--world printed`.\n", head]
    lines += ["| " + " | ".join([r["name"], *cells(r)]) + " |" for r in out["table_b"]]
    lines += ["", "## The decision: backward elimination from today's defaults\n"]
    for i, s in enumerate(out["elimination"], 1):
        tried = ", ".join(f"`{t['key']}` loses {t['losses'][0]} / {t['losses'][1]}"
                          + ("" if t["mechanisms"] else " (a mechanism fails)") for t in s["tried"])
        lines.append(f"{i}. tried: {tried or 'nothing left'}; switched: "
                     + (f"`{s['switched']}`" if s["switched"] else "none, so the elimination ends"))
    kept = [k for k, v in out["decision"].items() if v == "today"]
    printed = [k for k, v in out["decision"].items() if v == "printed"]
    res = out["decision_result"]
    lines += ["", f"**Departures that pay for themselves (kept):** {', '.join(f'`{k}`' for k in kept) or 'none'}.",
              f"**Switched to the printed form:** {', '.join(f'`{k}`' for k in printed) or 'none'}.",
              "Primary claims met by the result: " + " / ".join(str(len(res[ms]['held'])) for ms in res)
              + " (master seeds 1 / 3)."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
