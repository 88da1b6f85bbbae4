#!/usr/bin/python3
"""CTest driver for deploy/experiments/unicycle_path.py: a synthetic run
whose best path is known by hand, a real point-stabilisation run checked
against its own rules and tracking_bound.py's lower side, and bad input.

  check_unicycle_path.py OUT

Prints one line per check; exits 1 if any failed.
"""
import csv
import math
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from check_tracking_bound import REPO, expect, expect_rejected, run, run_checks, simulate  # noqa: E402

SCRIPT = REPO / "deploy" / "experiments" / "unicycle_path.py"
BOUND = REPO / "deploy" / "experiments" / "tracking_bound.py"
SLOT_S = 0.01


def unicycle(folder):
    """unicycle.yaml and unicycle_path.csv columns of unicycle_path.py on folder, or None."""
    result = run([sys.executable, SCRIPT, folder, "--quiet", "--block-slots", "10", "--iterations", "200"])
    expect(result.returncode == 0, "unicycle_path.py %s exits 0 (%s)" % (folder.name, result.stderr.strip()))
    if result.returncode != 0:
        return None, None
    with open(folder / "unicycle.yaml") as f:
        summary = yaml.safe_load(f)
    with open(folder / "unicycle_path.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return summary, {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def check_bump(out):
    # The reference runs along x at 0.5 m/s. The run follows it for 1 s, then
    # swerves: yaw rate +w for n slots, -w for 2n, +w for n (heading up to
    # n w dt = 20 deg and back through -20 deg to 0), then follows it again.
    # The headings of the swerve's Euler steps are antisymmetric about its
    # middle, so their sines sum to 0 and the run ends the swerve on the
    # reference's line, heading 0; its speed during the swerve, 0.5 x 4n /
    # (sum of the cosines), brings it back level with the reference. So
    # following the reference at 0.5 m/s, yaw rate 0, is feasible, meets the
    # window's end state and has no error: the best path's error is 0, the
    # run's the swerve's.
    n, v_ref = 25, 0.5
    w = math.radians(20) / (n * SLOT_S)
    omegas = [w] * n + [-w] * (2 * n) + [w] * n
    headings = np.concatenate([[0.0], np.cumsum(np.array(omegas) * SLOT_S)[:-1]])
    v_swerve = v_ref * len(omegas) / np.cos(headings).sum()
    inputs = [(v_ref, 0.0)] * 100 + [(v_swerve, o) for o in omegas] + [(v_ref, 0.0)] * 150
    folder = out / "bump"
    folder.mkdir(parents=True, exist_ok=True)
    x = y = theta = 0.0
    errors = []
    with open(folder / "trajectory.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["slot", "t_s", "x", "y", "theta", "ref_x", "ref_y"])
        for slot in range(len(inputs) + 1):
            ref_x = v_ref * slot * SLOT_S
            writer.writerow([slot, slot * SLOT_S, repr(x), repr(y), repr(theta), repr(ref_x), 0])
            errors.append(math.hypot(x - ref_x, y))
            if slot < len(inputs):
                v, omega = inputs[slot]
                x, y, theta = x + v * math.cos(theta) * SLOT_S, y + v * math.sin(theta) * SLOT_S, theta + omega * SLOT_S
    (folder / "obstacles.csv").write_text("id,x,y,heading,speed,radius\n")
    run_error = float(np.mean(errors))
    (folder / "metrics.yaml").write_text("tracking:\n  mean_position_error_m: %r\n" % run_error)
    expect(errors[-1] < 1e-9 and max(errors) > 0.02, "swerve: the run ends on the reference (%.2g m off) after "
           "leaving it by %.3f m" % (errors[-1], max(errors)))
    summary, path = unicycle(folder)
    if summary is None:
        return
    got = summary["path"]["mean_position_error_m"]
    expect(got < 1e-4 < run_error, "swerve: best path %.2g m (hand-derived 0), run %.4f m" % (got, run_error))
    expect(summary["path"]["feasible"] and len(summary["windows"]) == 1, "swerve: one window, feasible")


def check_point(out):
    folder = out / "point"
    if not simulate(folder, "point_stabilization", 1, "duration_s=5"):
        return
    summary, path = unicycle(folder)
    if summary is None:
        return
    run_error, got = summary["run"]["mean_position_error_m"], summary["path"]["mean_position_error_m"]
    expect(got <= run_error, "point: path %.4f m <= the run's %.4f m (the search starts from the run)" % (
        got, run_error))
    # Recomputed here from the CSV files: the limits, the Euler step and the
    # safety radius at every slot.
    with open(folder / "obstacles.csv", newline="") as f:
        obstacles = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    planned = ~np.isnan(path["v"])
    # 1e-9: the CSV's ten significant digits round 140 deg/s up by 2e-10.
    expect(np.all(np.abs(path["v"][planned]) <= 1.0 + 1e-9)
           and np.all(np.abs(path["omega"][planned]) <= math.radians(140) + 1e-9),
           "point: |v| <= 1 m/s and |omega| <= 140 deg/s in every planned slot")
    m = np.flatnonzero(planned)
    step_x = path["x"][m] + path["v"][m] * np.cos(path["theta"][m]) * SLOT_S
    step_theta = path["theta"][m] + path["omega"][m] * SLOT_S
    expect(np.abs(step_x - path["x"][m + 1]).max() < 1e-9 and np.abs(step_theta - path["theta"][m + 1]).max() < 1e-9,
           "point: each planned slot is the plant's Euler step")
    t = path["t_s"]
    least = min(np.hypot(path["x"] - (o["x"] + o["speed"] * math.cos(o["heading"]) * t),
                         path["y"] - (o["y"] + o["speed"] * math.sin(o["heading"]) * t)).min() - o["radius"]
                for o in obstacles)
    expect(least >= 0.54 - 1e-6, "point: the path keeps the 0.54 m safety radius at every slot (%.4f m)" % least)
    # The path is a holonomic one at <= 1 m/s too, so tracking_bound's
    # provable lower side lies below its error sampled at the bound's steps.
    result = run([sys.executable, BOUND, folder, "--quiet", "--lower", "--grid-m", "0.025", "--out", folder / "lower"])
    expect(result.returncode == 0, "tracking_bound.py --lower on the point run (%s)" % result.stderr.strip())
    if result.returncode == 0:
        with open(folder / "lower" / "bound.yaml") as f:
            lower = yaml.safe_load(f)["bound"]
        sampled = path["error_m"][:: int(round(0.2 / SLOT_S))][:lower["steps"]].mean()
        expect(lower["mean_position_error_m"] <= sampled, "point: lower side %.4f m <= the path's %.4f m at the "
               "bound's steps" % (lower["mean_position_error_m"], sampled))


def check_bad_input(out):
    source = out / "bump"
    cases = [("no run folder", [out / "missing"], "trajectory.csv"),
             ("--block-slots 0", [source, "--block-slots", "0"], "--block-slots"),
             ("--max-yaw-rate-dps -1", [source, "--max-yaw-rate-dps", "-1"], "--max-yaw-rate-dps")]
    expect_rejected(SCRIPT, cases)


def main():
    run_checks(__doc__, [check_bump, check_point, check_bad_input])


if __name__ == "__main__":
    main()
