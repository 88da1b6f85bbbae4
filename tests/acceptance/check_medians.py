#!/usr/bin/python3
"""The issue's median targets over seeds 1-20, from the runs the acceptance
suite recorded (paper_figures_test.cpp writes one file per run).

  tests/acceptance/check_medians.py RUNS_DIR

Each file RUNS_DIR/<scenario>_seed<N>.yaml holds that run's
mean_position_error_m. The per-run tests hold every run to the targets'
worst; this holds the median to issue 13's targets: circle <= 9.0 cm,
eight <= 14.5 cm (docs/results.md). ctest runs
it after every acceptance test (a fixture's cleanup), on the runs of that
ctest invocation only (the fixture's setup clears RUNS_DIR first).

Exit status: 0 every median met, 1 one missed, 77 (skipped) when a
scenario's 20 runs were not all recorded (ctest -R on a subset),
2 a recorded file unreadable.
"""
import statistics
import sys
from pathlib import Path

import yaml

SEEDS = range(1, 21)
MEDIAN_TARGETS_M = {"circle": 0.090, "eight": 0.145}
SKIPPED = 77


def main():
    runs = Path(sys.argv[1])
    missing, failed = [], False
    for scenario, target in MEDIAN_TARGETS_M.items():
        errors = []
        for seed in SEEDS:
            path = runs / ("%s_seed%d.yaml" % (scenario, seed))
            if not path.exists():
                missing.append(path.name)
                continue
            try:
                errors.append(float(yaml.safe_load(path.read_text())["mean_position_error_m"]))
            except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as error:
                print("check_medians.py: error: %s: %s" % (path, error), file=sys.stderr)
                sys.exit(2)
        if len(errors) < len(SEEDS):
            continue
        median = statistics.median(errors)
        verdict = "met" if median <= target else "MISSED"
        failed |= median > target
        print("%s: median %.2f cm, worst %.2f cm over seeds 1-20 (median target %.1f cm: %s)" % (
            scenario, 100 * median, 100 * max(errors), 100 * target, verdict))
    if missing:
        print("check_medians.py: %d runs not recorded (%s ...): the medians are checked when all of seeds 1-20 "
              "run (the full tier, deploy/test.sh --full)" % (len(missing), ", ".join(missing[:3])))
        if not failed:
            sys.exit(SKIPPED)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
