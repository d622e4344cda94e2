"""The optimizer-driven calibration of issue 9: Optuna's TPE over the
readings and the open constants, each candidate scored by the claims it
meets on training seeds. The study lives in SQLite, so a killed search
resumes where it stopped: run the same command again.

    python study.py --trials 400          # adds trials until 400 are done

A second study asks whether the paper's central outcome can hold at all,
optimising only the four claims no candidate of the first met together:

    python study.py --name outcome --storage results/outcome.db \
        --focus 1-plateau,2-best,3-left-10,conclusion --trials 300
"""

import argparse
import os

import optuna

from common import HERE, objective_value, score
from space import suggest, to_sets

# Training seeds: derived from this master seed, never used to validate.
TRAIN_MASTER_SEED = 1001
TRAIN_SEEDS = 10


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=400, help="total trials wanted")
    ap.add_argument("--storage", default=os.path.join(HERE, "results", "study.db"))
    ap.add_argument("--focus", default="",
                    help="comma-separated claim ids to optimise alone (default: all)")
    ap.add_argument("--name", default="issue9", help="the study's name in the storage")
    a = ap.parse_args()
    focus = [f for f in a.focus.split(",") if f] or None
    os.makedirs(os.path.dirname(a.storage), exist_ok=True)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(
        study_name=a.name,
        storage=f"sqlite:///{a.storage}",
        load_if_exists=True,
        direction="maximize",
        sampler=optuna.samplers.TPESampler(seed=9, multivariate=True, n_startup_trials=60),
    )
    done = len([t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE])
    if done == 0:
        # The defaults first: the search starts from what is committed.
        study.enqueue_trial(DEFAULTS)

    def objective(trial):
        params = suggest(trial)
        result = score(to_sets(params), TRAIN_SEEDS, TRAIN_MASTER_SEED)
        if result is None:
            raise optuna.TrialPruned("marsim refused the configuration")
        trial.set_user_attr("holds", [c["id"] for c in result["claims"] if c["holds"]])
        trial.set_user_attr("margins", {c["id"]: c["margin"] for c in result["claims"]})
        trial.set_user_attr("wall_time_s", result["wall_time_s"])
        return objective_value(result, focus)

    def report(study, trial):
        if trial.state == optuna.trial.TrialState.COMPLETE:
            print(f"trial {trial.number}: {trial.value:.3f} "
                  f"({len(trial.user_attrs['holds'])} claims; best {study.best_value:.3f})",
                  flush=True)

    left = max(0, a.trials - done)
    study.optimize(objective, n_trials=left, callbacks=[report])


# marsim's current defaults, in the space's terms.
DEFAULTS = {
    "steering.sp_angle": "unit_sum",
    "map.sp_target": "centre",
    "map.sp_area": "highest",
    "sonar.marks": "echo",
    "field.layout": "default",
    "collision.nearest": "in_range",
    "learning.col_rule": "printed",
    "learning.fp_rule": "three_band",
    "energy.ca_reward": "band",
    "energy.sp_reward": "per_step",
    "evolution.restart": "in_place",
    "collision.far_row": "zero",
    "energy.loss_per_step": 0.25,
    "energy.e_spmax": 2.0,
    "energy.g_p": 0.005,
    "food.e_reumax": 50.0,
    "food.energy": 400.0,
    "sonar.range": 10.0,
    "sonar.mark_fraction": 1.0,
    "collision.danger_radius": 3.0,
    "steering.g_s": 1.0,
    "steering.wall_r": 3.141592653589793,
    "field.scale": 1.0,
    "map.spacing": 2.0,
    "agents.speed": 1.0,
}

if __name__ == "__main__":
    main()
