#!/usr/bin/python3
"""Tunes a method's gains or weights with the same budget for every method,
on scenarios and seeds that the comparison (compare_methods.py) never runs.

  deploy/experiments/tune_methods.py METHOD [--out DIR] [--scheduler ADDRESS] [--jobs N]

METHOD is pid, lqr or mpc. Budget, the same for each: CANDIDATES parameter
sets (the built-in defaults first, then sets drawn log-uniformly from the
ranges in SPACE by a generator seeded with RNG_SEED), each run on both
tuning scenarios with both TUNING_SEEDS: 12 x 2 x 2 = 48 runs. The tuning
scenarios are a circle of radius 3 m (35 s a lap) and an eight of radius
4 m (45 s), both without obstacles: another geometry and speed than the
evaluated circle and eight (5 m, 50 s), and seeds 101-102, disjoint from the
reported 1-20. Score: the mean position error over the four runs; obstacle
avoidance is not tuned (PID and LQR have none). A candidate replaces the
defaults only when it scores at least KEEP_DEFAULTS_WITHIN (5 %) better:
four runs cannot tell smaller differences from noise.

Writes --out (default results/tuning/METHOD/): table.md (every candidate
and its score) and best.yaml (its overrides, as controller.* keys), and
prints the best candidate's --set options. Its runs are a campaign
(campaign.py): runs/<run id>/ and index.csv in --out, runs already done
there kept.
"""
import argparse
import math
import random
import statistics
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import campaign  # noqa: E402
import common  # noqa: E402

CANDIDATES = 12
RNG_SEED = 13
TUNING_SEEDS = (101, 102)
KEEP_DEFAULTS_WITHIN = 0.05
DURATION_S = 35
NO_OBSTACLES = ("obstacles.static=[]", "obstacles.moving=[]")
TUNING_SCENARIOS = {
    "circle3": ("circle", ("reference.radius_m=3", "reference.period_s=35", "initial_pose.x=3") + NO_OBSTACLES),
    "eight4": ("eight", ("reference.radius_m=4", "reference.period_s=45") + NO_OBSTACLES),
}
# Per method: key -> list of (low, high) per element, drawn log-uniformly;
# equal ranges tied together with "same as" element 0 (x and y weights).
SPACE = {
    "pid": {"controller.pid.distance_gains": [(0.3, 30), (0.05, 10), (0.001, 1)],
            "controller.pid.heading_gains": [(0.3, 30), (0.05, 10), (0.001, 1)]},
    "lqr": {"controller.lqr.state_weights": [(0.1, 100), "x", (0.01, 10)],
            "controller.lqr.input_weights": [(0.01, 10), (0.01, 10)],
            "controller.lqr.terminal_weights": [(1, 1000), "x", (0.1, 100)]},
    "mpc": {"controller.mpc.state_weights": [(1, 100), "x", (0.005, 0.5)],
            "controller.mpc.input_weights": [(0.05, 5), (0.005, 0.5)],
            "controller.mpc.terminal_weights": [(5, 500), "x", (0.5, 50)]},
}


def draw(space, rng):
    """One parameter set: {key: [values]}."""
    chosen = {}
    for key, ranges in space.items():
        values = []
        for r in ranges:
            values.append(values[0] if r == "x" else
                          round(10 ** rng.uniform(math.log10(r[0]), math.log10(r[1])), 4))
        chosen[key] = values
    return chosen


def overrides(parameters):
    return tuple("%s=[%s]" % (k, ", ".join("%g" % v for v in values)) for k, values in parameters.items())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("method", choices=sorted(SPACE))
    parser.add_argument("--out", type=Path)
    campaign.add_cluster_options(parser)
    args = parser.parse_args()
    campaign.check_cluster_options(parser, args)
    args.out = args.out or common.REPO / "results" / "tuning" / args.method
    args.distributed = False
    args.config = []  # no layers: the tuning scenarios are fixed above
    rng = random.Random(RNG_SEED)
    candidates = [{}] + [draw(SPACE[args.method], rng) for _ in range(CANDIDATES - 1)]
    runs = []
    for index, parameters in enumerate(candidates):
        for name, (scenario, sets) in TUNING_SCENARIOS.items():
            for seed in TUNING_SEEDS:
                runs.append(common.Run("%s %s c%02d" % (args.method, name, index), scenario, seed,
                                       ("controller.algorithm=" + args.method, "duration_s=%d" % DURATION_S) +
                                       sets + overrides(parameters)))
    folders = common.run_all(runs, args)
    scores = []
    for index, parameters in enumerate(candidates):
        errors = [100 * common.metric(common.read_metrics(folders[r]), "tracking.mean_position_error_m")
                  for r in runs if r.label.endswith("c%02d" % index)]
        scores.append((statistics.fmean(errors), index))
    best_score, best = min(scores)
    defaults_score = dict((i, s) for s, i in scores)[0]
    if best_score > (1 - KEEP_DEFAULTS_WITHIN) * defaults_score:
        best_score, best = defaults_score, 0
    lines = ["# Tuning %s: %d candidates x %d scenarios x %d seeds" % (
                 args.method, CANDIDATES, len(TUNING_SCENARIOS), len(TUNING_SEEDS)), "",
             "| candidate | mean position error (cm) | overrides |", "| --- | --- | --- |"]
    for score, index in sorted(scores):
        lines.append("| c%02d%s | %.2f | %s |" % (index, " (defaults)" if index == 0 else "", score,
                                                  " ".join(overrides(candidates[index])) or "(none)"))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "table.md").write_text("\n".join(lines) + "\n")
    with open(args.out / "best.yaml", "w") as f:
        yaml.safe_dump({"method": args.method, "candidate": best, "mean_position_error_cm": round(best_score, 3),
                        "overrides": candidates[best]}, f, sort_keys=False)
    print("best of %s: c%02d, %.2f cm (defaults %.2f cm): %s" % (
        args.method, best, best_score, defaults_score,
        " ".join("--set " + o for o in overrides(candidates[best])) or "the defaults"))


if __name__ == "__main__":
    main()
