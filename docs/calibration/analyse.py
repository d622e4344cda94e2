#!/usr/bin/env python3
"""Summarise a calibration sweep (`marsim sweep` output with a `preset` axis).

For every combination of the other swept keys, prints the medians over seeds
for presets 1, 2 and 3 and how many of the report's nine claims they meet
(the same tests as `marsim reproduce`, read at the sweep's recorded steps;
fitness is the mean over the second half, as the report's #3 claim reads it).

    python3 docs/calibration/analyse.py runs/cal-01
"""
import csv
import math
import statistics
import sys
from collections import defaultdict

out = sys.argv[1]
summary = list(csv.DictReader(open(f"{out}/summary.csv")))
series = defaultdict(dict)  # run -> step -> map_rate
fitness = defaultdict(dict)  # run -> step -> mean_fitness
for r in csv.DictReader(open(f"{out}/timeseries.csv")):
    series[r["run"]][int(r["step"])] = float(r["map_rate"])
    fitness[r["run"]][int(r["step"])] = float(r["mean_fitness"])
cols = list(summary[0].keys())
keys = cols[2 : cols.index("map_rate")]
others = [k for k in keys if k != "preset"]


def at(run, step):
    s = series[run]
    best = max((t for t in s if t <= step), default=None)
    return s[best] if best is not None else float("nan")


def late_fitness(run, mid):
    """Mean fitness over the recorded steps of the second half."""
    xs = [f for t, f in fitness[run].items() if t > mid]
    return sum(xs) / len(xs)


def med(xs):
    return statistics.median(xs)


groups = defaultdict(lambda: defaultdict(list))
for r in summary:
    groups[tuple(r[k] for k in others)][r["preset"]].append(r)

rows = []
for g, by in groups.items():
    m = {}
    for p, runs in by.items():
        steps = max(series[runs[0]["run"]])
        m[p] = dict(
            early=med([at(r["run"], steps // 10) for r in runs]),
            mid=med([at(r["run"], steps // 2) for r in runs]),
            fin=med([float(r["map_rate"]) for r in runs]),
            gain=med([float(r["map_rate"]) - at(r["run"], steps // 2) for r in runs]),
            t90=med([float(r["step_map_0_9"]) if r["step_map_0_9"] else math.inf for r in runs]),
            fit=med([late_fitness(r["run"], steps // 2) for r in runs]),
            deaths=med([float(r["deaths"]) for r in runs]),
        )
    if set(m) != {"1", "2", "3"}:
        continue
    a, b, c = m["1"], m["2"], m["3"]
    tests = [
        0.40 <= a["fin"] <= 0.65 and a["gain"] < 0.05,
        a["t90"] > b["t90"],
        a["deaths"] < b["deaths"] and a["deaths"] < c["deaths"],
        b["mid"] >= 0.95,
        b["fin"] > a["fin"] and b["fin"] > c["fin"] and b["t90"] < a["t90"] and b["t90"] < c["t90"],
        c["early"] > a["early"],
        c["fin"] < b["fin"],
        c["fit"] < a["fit"] and c["fit"] < b["fit"],
        b["fin"] > a["fin"] and b["fin"] > c["fin"] and not (b["fit"] < a["fit"] and b["fit"] < c["fit"]),
    ]
    rows.append((sum(tests), g, m, tests))

rows.sort(key=lambda r: -r[0])
print("keys:", ", ".join(others))
for score, g, m, tests in rows:
    print(f"\n{score}/9  {' | '.join(g)}   tests {''.join('x' if t else '.' for t in tests)}")
    for p in "123":
        v = m[p]
        print(
            f"  #{p}: map@early {v['early']:.3f} @mid {v['mid']:.3f} final {v['fin']:.3f} "
            f"gain2 {v['gain']:.3f} t90 {v['t90']:.0f} fit {v['fit']:.1f} deaths {v['deaths']:.0f}"
        )
