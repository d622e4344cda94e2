"""The calibration of issue 27: the search of issue 9 (Optuna's TPE over the
readings and the open constants, scored on training seeds) under the
mechanisms' constraint. A candidate is feasible only where the paper's
mechanisms act: `evolution-acts` and `1-high-gfp` hold on the training
seeds (Optuna's `Trial.set_constraint`, which TPE reads: a value ≤ 0 is
met; infeasible trials rank below every feasible one, by total violation). The objective is
the number of primary claims met, plus issue 9's smooth term in margins.
The space is issue 9's, widened by the readings of `space.WIDENED`.

The study lives in SQLite, so a killed search resumes: run it again.

    python constrained.py --trials 1500
"""

import argparse
import os

import optuna

from common import HERE, objective_value, score
from space import suggest, to_sets
from study import DEFAULTS, TRAIN_MASTER_SEED, TRAIN_SEEDS

# The mechanism claims that make a candidate feasible.
CONSTRAINTS = ["evolution-acts", "1-high-gfp"]

# The defaults adopted by issue 9 (its trial 46, rounded), in the space's
# terms, with the widened readings at their marsim defaults.
WIDENED_DEFAULTS = {
    "evolution.select": "fitness",
    "evolution.fitness_weights": "linear",
    "steering.wall_sense": "walls",
    "agents.start_energy": "table1",
}
ISSUE9_PICK = {
    "agents.speed": 1.1, "collision.danger_radius": 4.5, "collision.far_row": "attract",
    "collision.nearest": "in_range", "energy.ca_reward": "none", "energy.e_spmax": 1.1,
    "energy.g_p": 0.0018, "energy.loss_per_step": 0.074, "energy.sp_reward": "per_step",
    "evolution.restart": "start_region", "field.layout": "default", "field.scale": 2.2,
    "food.e_reumax": 45.0, "food.energy": 3400.0, "learning.col_rule": "printed",
    "learning.fp_rule": "two_band", "map.sp_area": "highest", "map.sp_target": "nearest",
    "map.spacing": 3.0, "sonar.mark_fraction": 0.67, "sonar.marks": "echo",
    "sonar.range": 5.4, "steering.g_s": 1.3, "steering.sp_angle": "unit_sum",
    "steering.wall_r": 2.4, **WIDENED_DEFAULTS,
}
PRE_CALIBRATION = {**DEFAULTS, "collision.far_row": "zero", **WIDENED_DEFAULTS}


def violations(result):
    """One value per constraint: 0 where it holds, else its distance to
    holding (−margin, at least 0.001 so a tie on the threshold fails)."""
    by_id = {c["id"]: c for c in result["claims"]}
    return [0.0 if by_id[k]["holds"] else max(1e-3, -by_id[k]["margin"]) for k in CONSTRAINTS]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=1500, help="total trials wanted")
    ap.add_argument("--storage", default=os.path.join(HERE, "results", "mechanisms.db"))
    a = ap.parse_args()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(
        study_name="issue27",
        storage=f"sqlite:///{a.storage}",
        load_if_exists=True,
        direction="maximize",
        sampler=optuna.samplers.TPESampler(seed=27, multivariate=True, n_startup_trials=60),
    )
    done = len([t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE])
    if not study.trials:
        # Both earlier defaults first, scored under the new claims.
        study.enqueue_trial(ISSUE9_PICK)
        study.enqueue_trial(PRE_CALIBRATION)

    def objective(trial):
        params = suggest(trial, widened=True)
        result = score(to_sets(params), TRAIN_SEEDS, TRAIN_MASTER_SEED)
        if result is None:
            # Refused by marsim: the worst infeasible trial (not pruned: TPE
            # would rank a pruned trial above every infeasible one).
            trial.set_user_attr("refused", True)
            for k in CONSTRAINTS:
                trial.set_constraint(k, 1e3)
            trial.set_user_attr("violations", [1e3] * len(CONSTRAINTS))
            trial.set_user_attr("holds", [])
            trial.set_user_attr("margins", {})
            return -1.0
        v = violations(result)
        for k, x in zip(CONSTRAINTS, v):
            trial.set_constraint(k, x)
        trial.set_user_attr("violations", v)
        trial.set_user_attr("holds", [c["id"] for c in result["claims"] if c["holds"]])
        trial.set_user_attr("margins", {c["id"]: c["margin"] for c in result["claims"]})
        trial.set_user_attr("wall_time_s", result["wall_time_s"])
        return objective_value(result)

    def report(study, trial):
        if trial.state == optuna.trial.TrialState.COMPLETE:
            ok = all(v == 0 for v in trial.user_attrs["violations"])
            print(f"trial {trial.number}: {trial.value:.3f} "
                  f"({'feasible' if ok else 'infeasible'}, {len(trial.user_attrs['holds'])} held)",
                  flush=True)

    study.optimize(objective, n_trials=max(0, a.trials - done), callbacks=[report])


if __name__ == "__main__":
    main()
