#!/usr/bin/python3
"""tune_methods.py pid end to end (48 ugv_sim runs of PID, a few seconds on two
cores): its table lists every candidate once, the defaults marked,
best.yaml names the candidate the keep-the-defaults rule picks from that
table, the defaults' score is the one docs/design.md quotes for PID
(10.48 cm), and a method it does not know exits 2.

    check_tune_methods.py WORK_DIR
"""
import re
import shutil
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from check_tracking_bound import REPO, expect, run, run_checks  # noqa: E402

TUNE = REPO / "deploy" / "experiments" / "tune_methods.py"
sys.path.insert(0, str(TUNE.parent))
import tune_methods  # noqa: E402

# docs/design.md, Baselines: "PID's gains ... kept (10.48 cm, next best 10.81)".
PID_DEFAULTS_CM = 10.48


def check_pid_tuning(work):
    out = work / "pid"
    shutil.rmtree(out, ignore_errors=True)  # the runs themselves are under test, not kept from an earlier call
    done = run([sys.executable, TUNE, "pid", "--out", out, "--jobs", "2"])
    print(done.stdout[-2000:], done.stderr[-2000:])
    expect(done.returncode == 0, "tune_methods.py pid exits 0 (%d)" % done.returncode)
    if done.returncode != 0:
        return
    rows = re.findall(r"^\| c(\d\d)( \(defaults\))? \| ([0-9.]+) \|", (out / "table.md").read_text(), re.M)
    scores = {int(index): float(score) for index, _, score in rows}
    expect(sorted(scores) == list(range(tune_methods.CANDIDATES)),
           "table.md lists candidates c00..c%02d once each" % (tune_methods.CANDIDATES - 1))
    expect([int(i) for i, marked, _ in rows if marked] == [0], "only c00 is marked as the defaults")
    expect(abs(scores.get(0, -1) - PID_DEFAULTS_CM) < 0.005,
           "the defaults score %.2f cm, as design.md says (%s)" % (PID_DEFAULTS_CM, scores.get(0)))
    best = yaml.safe_load((out / "best.yaml").read_text())
    others = min(s for i, s in scores.items() if i != 0)
    replaced = others <= (1 - tune_methods.KEEP_DEFAULTS_WITHIN) * scores[0]
    picked = min((s, i) for i, s in scores.items() if i != 0)[1] if replaced else 0
    expect(best["candidate"] == picked, "best.yaml picks c%02d by the 5 %% rule (%s)" % (picked, best["candidate"]))
    # table.md rounds to 0.01 cm, best.yaml to 0.001 cm.
    expect(abs(best["mean_position_error_cm"] - scores[picked]) <= 0.005, "best.yaml's score is its table row's")


def check_unknown_method(work):
    bad = run([sys.executable, TUNE, "no_such_method", "--out", work / "bad"])
    expect(bad.returncode == 2 and "no_such_method" in bad.stderr, "an unknown method exits 2 naming it")


def main():
    run_checks(__doc__, [check_pid_tuning, check_unknown_method])


if __name__ == "__main__":
    main()
