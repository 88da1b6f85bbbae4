#!/usr/bin/python3
"""The campaign file of deploy/experiments/campaign.py: a grid expands to
the hand-counted runs in the documented order, and each bad file (an
unknown key, an empty grid, a seed that is not an integer, a scenario that
does not exist, and more) exits 2 naming the key. Each bad file is checked
with `distributed` and `dask` made unimportable, so the refusal provably
comes before the Dask cluster is started (the acceptance's "within 2 s";
the times are printed, not asserted).

    check_campaign_file.py WORK_DIR
"""
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from check_tracking_bound import REPO, expect, run_checks  # noqa: E402

CAMPAIGN = REPO / "deploy" / "experiments" / "campaign.py"
sys.path.insert(0, str(CAMPAIGN.parent))
import campaign_file  # noqa: E402

SCENARIOS = "scenarios: [deploy/scenarios/circle.yaml]\n"
SEEDS = "seeds: [1]\n"
# file text -> the key the error must name
BAD = {
    "unknown key": (SCENARIOS + SEEDS + "seed: 3\n", "seed:"),
    "empty grid": (SCENARIOS + SEEDS + "set: {duration_s: []}\n", "set.duration_s:"),
    "empty set": (SCENARIOS + SEEDS + "set: {}\n", "set:"),
    "seed not an integer": (SCENARIOS + "seeds: [1, two]\n", "seeds[1]:"),
    "seed a float": (SCENARIOS + "seeds: {first: 1.5, count: 2}\n", "seeds.first:"),
    "seed count 0": (SCENARIOS + "seeds: {first: 1, count: 0}\n", "seeds.count:"),
    "seed range key": (SCENARIOS + "seeds: {first: 1, n: 2}\n", "seeds.n:"),
    "seed twice": (SCENARIOS + "seeds: [4, 4]\n", "seeds:"),
    "negative seed": (SCENARIOS + "seeds: [-1]\n", "seeds[0]:"),
    "no seeds": (SCENARIOS, "seeds:"),
    "missing scenario": ("scenarios: [deploy/scenarios/circle.yaml, deploy/scenarios/nope.yaml]\n" + SEEDS,
                         "scenarios[1]:"),
    "no scenarios": (SEEDS, "scenarios:"),
    "layer not a list": (SCENARIOS + SEEDS + "layers: [deploy/channels/doppler.yaml]\n", "layers[0]:"),
    "missing layer": (SCENARIOS + SEEDS + "layers: [[], [deploy/channels/nope.yaml]]\n", "layers[1][0]:"),
    "bad mode": (SCENARIOS + SEEDS + "mode: fast\n", "mode:"),
    "not a mapping": ("- 1\n- 2\n", "(top level):"),
    "not YAML": ("scenarios: [a\n", "(file):"),
}


def check_expansion(work):
    # 2 scenarios x 2 layer entries x (2 x 2) grid points x 3 seeds = 48 runs,
    # scenario outermost, seed innermost.
    document = {"scenarios": ["deploy/scenarios/circle.yaml", "deploy/scenarios/eight.yaml"],
                "layers": [[], ["deploy/channels/doppler.yaml"]],
                "set": {"controller.algorithm": ["pid", "lqr"], "controller.mpc.interval_slots": [[5, 5], [10]]},
                "seeds": {"first": 3, "count": 3}}
    specs, mode = campaign_file.parse(document, "test")
    expect(len(specs) == 48 and mode == "sim", "the grid expands to 48 runs in mode sim (%d, %s)" % (len(specs),
                                                                                                  mode))
    first, second, last = specs[0], specs[1], specs[-1]
    expect(first.scenario == str(REPO / "deploy/scenarios/circle.yaml") and first.layers == () and
           first.sets == ("controller.algorithm=pid", "controller.mpc.interval_slots=[5, 5]") and first.seed == 3,
           "run 1: circle, no layer, pid, [5, 5], seed 3 (%s)" % (first,))
    expect(second.seed == 4 and second.sets == first.sets, "run 2: the next seed (%s)" % second.seed)
    expect(last.scenario.endswith("eight.yaml") and last.layers == (str(REPO / "deploy/channels/doppler.yaml"),)
           and last.sets == ("controller.algorithm=lqr", "controller.mpc.interval_slots=[10]") and last.seed == 5,
           "run 48: eight, doppler, lqr, [10], seed 5 (%s)" % (last,))
    expect(first.arguments() == ["--seed", "3", "--set", "controller.algorithm=pid",
                                 "--set", "controller.mpc.interval_slots=[5, 5]"],
           "ugv_sim's arguments of run 1 (%s)" % first.arguments())
    listed, _ = campaign_file.parse({"scenarios": ["deploy/scenarios/circle.yaml"], "seeds": [11, 3, 7],
                                     "mode": "lockstep"}, "test")
    expect([s.seed for s in listed] == [11, 3, 7], "a seed list is kept in its order")


def check_bad_files(work):
    # Stand-ins that fail on import: the refusal must come before Dask.
    blocker = work / "no_dask"
    blocker.mkdir(exist_ok=True)
    for module in ("distributed", "dask"):
        (blocker / (module + ".py")).write_text("raise ImportError('the campaign file check imported %s')\n" % module)
    environment = dict(os.environ, PYTHONPATH=str(blocker))
    for name, (text, key) in BAD.items():
        path = work / (name.replace(" ", "_") + ".yaml")
        path.write_text(text)
        start = time.monotonic()
        done = subprocess.run([sys.executable, str(CAMPAIGN), str(path), "--out", str(work / "out")], cwd=REPO,
                              env=environment, capture_output=True, text=True, timeout=60)
        seconds = time.monotonic() - start
        expect(done.returncode == 2 and key in done.stderr and str(path) in done.stderr,
               "%s: exit 2 naming %s and the file, in %.2f s (exit %d: %s)" % (
                   name, key.rstrip(":"), seconds, done.returncode, done.stderr.strip()[-300:]))
    expect(not (work / "out").exists(), "no output folder made for a bad campaign file")


def main():
    run_checks(__doc__, [check_expansion, check_bad_files])


if __name__ == "__main__":
    main()
