#!/usr/bin/python3
"""CTest driver for deploy/experiments/tracking_bound.py: three synthetic run
folders whose bound is derived by hand, bad input, and the nominal eight run.

  check_tracking_bound.py OUT

Prints one line per check; exits 1 if any failed.
"""
import csv
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import yaml
from PIL import Image
from checks import expect, finish  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "deploy" / "experiments" / "tracking_bound.py"
BUILD = Path(os.environ.get("UGV_BUILD_DIR", REPO / "build"))
# A computed reference value, not a measurement: the bound of the eight
# (seed 1; the bound does not depend on the seed) on the finest lattice of
# tracking_bound.py's convergence table, about 17 min and 3.7 GB:
#   build/ugv_sim --config deploy/scenarios/eight.yaml --seed 1 --out /tmp/e
#   deploy/experiments/tracking_bound.py /tmp/e --grid-m 0.003125 --step-s 0.2
CONVERGED_EIGHT_BOUND_M = 0.1307


def run(command):
    print("+ " + " ".join(str(c) for c in command), flush=True)
    return subprocess.run([str(c) for c in command], cwd=REPO, capture_output=True, text=True)


def write_run(folder, duration_s, reference, obstacles, run_error, velocity=(0.0, 0.0)):
    """A run folder of a robot that stays at the origin while the reference
    starts at `reference` and moves at `velocity`; slots of 10 ms."""
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    with open(folder / "trajectory.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["slot", "t_s", "x", "y", "theta", "ref_x", "ref_y"])
        for slot in range(int(round(duration_s / 0.01))):
            t = slot * 0.01
            writer.writerow([slot, t, 0, 0, 0, reference[0] + velocity[0] * t, reference[1] + velocity[1] * t])
    with open(folder / "obstacles.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["id", "x", "y", "heading", "speed", "radius"])
        writer.writerows([i] + list(o) for i, o in enumerate(obstacles))
    (folder / "metrics.yaml").write_text("tracking:\n  mean_position_error_m: %r\n" % run_error)


def bound(folder, *options):
    """bound.yaml and bound_path.csv rows of tracking_bound.py on folder, or None."""
    result = run([sys.executable, SCRIPT, folder, "--quiet"] + list(options))
    expect(result.returncode == 0, "tracking_bound.py %s exits 0 (%s)" % (folder.name, result.stderr.strip()))
    if result.returncode != 0:
        return None, None
    try:
        with open(folder / "bound.yaml") as f:
            summary = yaml.safe_load(f)
    except yaml.YAMLError as error:
        expect(False, "%s: bound.yaml parses (%s)" % (folder.name, error))
        return None, None
    with open(folder / "bound_path.csv", newline="") as f:
        path = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    return summary, path


def check_straight_approach(out):
    # Reference fixed at (D, 0) = (1, 0), so the lattice centred on it does
    # not move; start at the origin, no obstacles, v = 1 m/s, dt = 0.2 s,
    # h = 0.025 m: D = 40 cells = 5 steps of v dt (8 cells each). After k
    # steps the robot is at most v k dt from the origin, so by the triangle
    # inequality its error is at least max(D - v k dt, 0); running along the
    # x axis reaches exactly that, since every step is a whole number of
    # cells and the start is offset (-40, 0). The 4 s run (last slot
    # 3.99 s) has steps k = 0 .. 19, duration 20 dt = 4 s, so the bound is
    #   sum_k max(D - v k dt, 0) dt / 4 = 0.2 (1 + 0.8 + 0.6 + 0.4 + 0.2) / 4 = 0.15 m.
    D, v, dt, duration, steps = 1.0, 1.0, 0.2, 4.0, 20
    expected = sum(max(D - v * k * dt, 0.0) * dt for k in range(steps)) / duration
    folder = out / "straight"
    write_run(folder, duration, (D, 0.0), [], 1.0)
    summary, path = bound(folder, "--grid-m", "0.025", "--step-s", str(dt), "--max-speed", str(v))
    if summary is None:
        return
    got = summary["bound"]["mean_position_error_m"]
    expect(abs(got - expected) <= 1e-9, "straight approach: bound %.12f m = hand-derived %.12f m" % (got, expected))
    expect(abs(summary["bound"]["max_position_error_m"] - D) <= 1e-9, "straight approach: largest error is D = 1 m")
    expect(len(path) == steps and abs(path[-1]["x"] - D) <= 1e-9 and abs(path[-1]["y"]) <= 1e-9,
           "straight approach: %d path rows, ending on the reference" % len(path))
    expect(abs(summary["run"]["excess_m"] - (1.0 - expected)) <= 1e-9, "straight approach: excess = run - bound")


def check_obstacle_on_reference(out):
    # Reference fixed at (2, 0) on a static obstacle of radius 0.1, safety
    # radius 0.54: nodes closer than S + r = 0.64 m = 25.6 cells to it are
    # forbidden. The reference is fixed, so the lattice does not move and its
    # nodes are at offsets h (i, j) from the obstacle's centre; the nearest
    # free node is the least h sqrt(i^2 + j^2) with i^2 + j^2 >= 25.6^2 =
    # 655.36. The least integer there, 656, is a sum of two squares
    # (20^2 + 16^2), so the final error is 0.025 sqrt(656) = 0.64031 m,
    # within one cell (0.025 m) above S + r.
    # The robot needs 1.36 m / (1 m/s) < 2 s to get there; the run lasts 4 s.
    S, r, h = 0.54, 0.1, 0.025
    expected = h * math.sqrt(656)
    folder = out / "obstacle"
    write_run(folder, 4.0, (2.0, 0.0), [(2.0, 0.0, 0.0, 0.0, r)], 2.0)
    summary, path = bound(folder, "--safety-radius", str(S), "--grid-m", str(h))
    if summary is None:
        return
    final = path[-1]["error_m"]
    expect(abs(final - expected) <= 1e-9 and S + r <= final < S + r + h,
           "obstacle on the reference: final error %.6f m = 0.025 sqrt(656) = %.6f m, in [S + r, S + r + h)" % (
               final, expected))
    expect(min(p["error_m"] for p in path) >= S + r, "obstacle on the reference: the path never enters S + r")


def check_full_speed_reference(out):
    # Reference from the start (the origin) at exactly the top speed, 1 m/s,
    # at 30 deg: each step it moves (6.93, 4) cells of 0.025 m, off the
    # cells in x, on the rim of the 8-cell move disc. Following it is feasible
    # and has no error, so the bound is 0 exactly; on a lattice fixed to
    # the ground no path has zero error.
    heading = math.radians(30)
    folder = out / "full_speed"
    write_run(folder, 4.0, (0.0, 0.0), [], 1.0, velocity=(math.cos(heading), math.sin(heading)))
    summary, path = bound(folder, "--grid-m", "0.025", "--step-s", "0.2", "--max-speed", "1")
    if summary is None:
        return
    expect(summary["bound"]["mean_position_error_m"] == 0 and max(p["error_m"] for p in path) == 0,
           "full-speed reference: bound %g m and largest error %g m, both exactly 0" % (
               summary["bound"]["mean_position_error_m"], max(p["error_m"] for p in path)))
    expect(abs(path[-1]["x"] - 3.8 * math.cos(heading)) <= 1e-9 and abs(path[-1]["y"] - 1.9) <= 1e-9,
           "full-speed reference: the path ends on the reference at 3.8 s")


def check_bad_input(out):
    source = out / "straight"
    cases = []
    folder = out / "bad_no_obstacles"
    shutil.copytree(source, folder, dirs_exist_ok=True)
    (folder / "obstacles.csv").unlink()
    cases.append(("missing obstacles.csv", [folder], "obstacles.csv"))
    folder = out / "bad_column"
    shutil.copytree(source, folder, dirs_exist_ok=True)
    lines = (folder / "trajectory.csv").read_text().replace("ref_y", "ref_z")
    (folder / "trajectory.csv").write_text(lines)
    cases.append(("trajectory.csv without ref_y", [folder], "ref_y"))
    folder = out / "bad_metrics"
    shutil.copytree(source, folder, dirs_exist_ok=True)
    (folder / "metrics.yaml").write_text("tracking: {}\n")
    cases.append(("metrics.yaml without the run's error", [folder], "tracking.mean_position_error_m"))
    cases.append(("--grid-m 0", [source, "--grid-m", "0"], "--grid-m"))
    expect_rejected(SCRIPT, cases)


def expect_rejected(script, cases):
    """Each (what, arguments, named) makes script exit 2 naming `named`."""
    for what, arguments, named in cases:
        result = run([sys.executable, script] + arguments + ["--quiet"])
        expect(result.returncode == 2 and named in result.stderr and "Traceback" not in result.stderr,
               "%s: exit status 2 naming %s, no traceback (status %d: %s)" % (
                   what, named, result.returncode, result.stderr.strip()))


def simulate(folder, scenario, seed, *settings):
    """Whether ugv_sim ran the scenario (with --set settings) into folder."""
    command = [BUILD / "ugv_sim", "--config", REPO / "deploy" / "scenarios" / (scenario + ".yaml"),
               "--seed", str(seed), "--out", folder, "--log-level", "warn"]
    for setting in settings:
        command += ["--set", setting]
    result = run(command)
    expect(result.returncode == 0, "ugv_sim %s seed %d %s" % (scenario, seed, " ".join(settings)))
    return result.returncode == 0


def check_eight(out):
    folder = out / "eight"
    if not simulate(folder, "eight", 1):
        return
    summary, path = bound(folder)
    if summary is None:
        return
    value, run_error = summary["bound"]["mean_position_error_m"], summary["run"]["mean_position_error_m"]
    expect(0 < value < run_error, "eight: 0 < bound %.4f m < run's %.4f m" % (value, run_error))
    expect(abs(value - CONVERGED_EIGHT_BOUND_M) <= 0.005, "eight: bound %.4f m within 0.005 m of the converged "
           "estimate %.4f m" % (value, CONVERGED_EIGHT_BOUND_M))
    defaults = dict(safety_radius_m=0.54, max_speed_mps=1.0, grid_m=0.0125, step_s=0.2)
    expect({k: summary["parameters"].get(k) for k in defaults} == defaults,
           "eight: bound.yaml records the default parameters")
    expect(len(path) == 250, "eight: bound_path.csv has 250 steps (%d)" % len(path))
    try:
        with Image.open(folder / "bound.png") as image:
            image.verify()
        expect((folder / "bound.png").stat().st_size > 20000, "eight: bound.png is an image")
    except (OSError, SyntaxError) as error:
        expect(False, "eight: bound.png is an image (%s)" % error)


def run_checks(doc, checks):
    """main() of a check script: each check(OUT) in turn, OUT the one argument;
    exit 1 naming the failed checks."""
    if len(sys.argv) != 2:
        sys.exit(doc)
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    for check in checks:
        check(out)
    finish()


def main():
    run_checks(__doc__, [check_straight_approach, check_obstacle_on_reference, check_full_speed_reference,
                         check_bad_input, check_eight])


if __name__ == "__main__":
    main()
