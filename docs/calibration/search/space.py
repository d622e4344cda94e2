"""The search space of the calibration (issue 9): the readings the paper's
text allows (categorical) and the constants it leaves open (continuous, with
stated ranges). Table 1's values are never touched: every candidate runs the
three presets with the same overrides.

`suggest(trial)` draws one candidate from an Optuna trial and returns it as
the `--set KEY=VALUE` overrides that `marsim reproduce` takes.
"""

# Categorical readings: key -> choices. Each is one `--set` of MODEL.md.
READINGS = {
    "steering.sp_angle": ["unit_sum", "vector_sum", "full"],
    "map.sp_target": ["centre", "centre_then_nearest", "nearest", "nearest_anywhere"],
    "map.sp_area": ["highest", "weighted"],
    "sonar.marks": ["echo", "beam"],
    # "default" is the layout now named "corner_food" (the default field
    # before this calibration); the study's storage keeps the old name.
    "field.layout": ["default", "large_obstacles", "food_near_start", "food_behind_walls"],
    "collision.nearest": ["in_range", "any_distance"],
    "learning.col_rule": ["printed", "reversed"],
    "learning.fp_rule": ["three_band", "two_band"],
    "energy.ca_reward": ["band", "on_escape", "none"],
    "energy.sp_reward": ["per_step", "per_point"],
    "evolution.restart": ["in_place", "start_region", "anywhere"],
    # The far row of the lost Figure 3's rule table (degrees, + = left, for
    # a neighbour right / front / left / behind): none, turn toward it
    # (aggregation), or turn away weakly.
    "collision.far_row": ["zero", "attract", "avoid"],
}

# Readings that the search of issue 9 did not cover, added for issue 27's
# search (`suggest(trial, widened=True)`), each quoted from the text:
WIDENED = {
    # Section 3.4 names the fittest by eq (10), the rule before it "the
    # agent with the largest self-energy".
    "evolution.select": ["fitness", "energy"],
    # Eq (10): "weighting calculated average ... in last 10 times": the
    # weights are not given.
    "evolution.fitness_weights": ["linear", "uniform"],
    # Eq (1): "El_min: Sonar number detected the nearest object" (any
    # object) against the name ΔS_wall (walls only).
    "steering.wall_sense": ["walls", "objects"],
    # Eq (4)'s legend: "E_max: Initial self-energy (Maximum energy)"; Table
    # 1 has both "Energy" 100 and E_max 200. "table1" starts (and restarts)
    # at 100, "e_max" at E_max = 200.
    "agents.start_energy": ["table1", "e_max"],
}

START_ENERGY = {"table1": 100.0, "e_max": 200.0}

RENAMED = {"default": "corner_food"}

FAR_ROWS = {
    "zero": "[0.0, 0.0, 0.0, 0.0]",
    "attract": "[-20.0, 0.0, 20.0, 0.0]",
    "avoid": "[10.0, -15.0, -10.0, 0.0]",
}

# Continuous constants: key -> (low, high, log scale). Ranges are chosen
# around our defaults, wide enough to cross every regime seen in the grid
# sweeps (docs/calibration/README.md).
CONSTANTS = {
    "energy.loss_per_step": (0.05, 1.0, True),
    "energy.e_spmax": (0.5, 20.0, True),
    "energy.g_p": (0.001, 0.02, True),
    "food.e_reumax": (10.0, 200.0, True),
    "food.energy": (100.0, 5000.0, True),
    "sonar.range": (3.0, 20.0, False),
    "sonar.mark_fraction": (0.3, 1.0, False),
    "collision.danger_radius": (1.5, 5.0, False),
    "steering.g_s": (0.2, 2.0, False),
    "steering.wall_r": (0.5, 4.0, False),
    "field.scale": (1.0, 3.0, False),
    "map.spacing": (1.0, 4.0, False),
    "agents.speed": (0.5, 1.5, False),
}

# Constants that only matter under one reading.
CONDITIONAL = {
    "sonar.beam_deg": ("sonar.marks", "beam", (1.0, 7.5, False)),
    "map.sp_distance_scale": ("map.sp_area", "weighted", (0.25, 4.0, True)),
}


def to_sets(params):
    """The `--set` overrides for a dict of parameter values."""
    sets = []
    for key, value in sorted(params.items()):
        if key == "field.layout":
            sets.append(f"{key}={RENAMED.get(value, value)}")
        elif key == "agents.start_energy":
            sets.append(f"agents.initial_energy={START_ENERGY[value]!r}")
        elif key == "collision.far_row":
            sets.append(f"collision.rules[2]={FAR_ROWS[value]}")
        elif isinstance(value, str):
            sets.append(f"{key}={value}")
        else:
            sets.append(f"{key}={value!r}")
    # Eqs (5) and (9) act out to 2·D_c: the perception range must reach it.
    if "collision.danger_radius" in params:
        reach = max(10.0, 2.0 * params["collision.danger_radius"])
        sets.append(f"collision.perception_range={reach!r}")
    return sets


def suggest(trial, widened=False):
    """One candidate from `trial`, as a dict of parameter values; with
    `widened`, the readings of WIDENED too."""
    params = {}
    readings = {**READINGS, **WIDENED} if widened else READINGS
    for key, choices in readings.items():
        params[key] = trial.suggest_categorical(key, choices)
    for key, (lo, hi, log) in CONSTANTS.items():
        params[key] = trial.suggest_float(key, lo, hi, log=log)
    for key, (when, value, (lo, hi, log)) in CONDITIONAL.items():
        if params[when] == value:
            params[key] = trial.suggest_float(key, lo, hi, log=log)
    return params
