#!/usr/bin/python3
"""summary.py on a real ugv_sim run: the figures it prints are the run's
metrics.yaml values beside the paper's (paper.py), it draws trajectory.png,
and a folder that is not a run exits 2 naming what is missing.

    check_summary.py WORK_DIR
"""
import os
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("UGV_BUILD_DIR", REPO / "build"))
SUMMARY = REPO / "deploy" / "experiments" / "summary.py"
sys.path.insert(0, str(SUMMARY.parent))
import paper  # noqa: E402


def fail(message):
    print("check_summary: " + message)
    sys.exit(1)


def main():
    work = Path(sys.argv[1])
    run = work / "point"
    subprocess.run([str(BUILD / "ugv_sim"), "--config", str(REPO / "deploy/scenarios/point_stabilization.yaml"),
                    "--set", "duration_s=3", "--seed", "2", "--out", str(run), "--log-level", "warn"], check=True)
    (run / "trajectory.png").unlink(missing_ok=True)
    done = subprocess.run([sys.executable, str(SUMMARY), str(run)], capture_output=True, text=True)
    if done.returncode != 0:
        fail("exit %d: %s" % (done.returncode, done.stderr))
    out = done.stdout
    print(out)
    metrics = yaml.safe_load((run / "metrics.yaml").read_text())
    lines = {line.split("  ")[1].strip(): line for line in out.splitlines()[2:] if line.startswith("  ")}

    def row(prefix):
        found = [line for key, line in lines.items() if key.startswith(prefix)]
        if len(found) != 1:
            fail("no single line '%s' in:\n%s" % (prefix, out))
        return found[0]

    mean_cm = "%.2f" % (100 * metrics["tracking"]["mean_position_error_m"])
    steady_cm = "%.2f" % (100 * metrics["tracking"]["steady_state_position_error_m"])
    if mean_cm not in row("mean position error"):
        fail("mean position error %s cm missing" % mean_cm)
    steady = row("steady-state position error")
    if steady_cm not in steady or ("%g" % paper.CHANNELS[paper.NOMINAL][1]) not in steady:
        fail("steady-state line lacks ours (%s) or the paper's: %s" % (steady_cm, steady))
    if str(metrics["safety"]["collisions"]) not in row("collisions"):
        fail("collisions missing")
    for link, snr in (("sensor_to_controller", 15), ("controller_to_actuator", 20)):
        label = {"sensor_to_controller": "S→C", "controller_to_actuator": "C→A"}[link]
        line = row(label + " PER")
        ours = "%.3f" % metrics["channel"][link]["packet_error_rate"]
        if ours not in line or line.split()[-1] != "%g" % paper.per_at(snr):
            fail("%s line lacks ours (%s) or the paper's (%g): %s" % (label, ours, paper.per_at(snr), line))
    solve = metrics["controller"]["solve_ms"]
    if "%.2f / %.2f" % (solve["median"], solve["p99"]) not in row("solve time"):
        fail("solve time missing")
    png = run / "trajectory.png"
    if not png.is_file() or png.read_bytes()[:8] != b"\x89PNG\r\n\x1a\n":
        fail("no trajectory.png")
    # A layer that leaves the paper's table: no paper PER beside ours.
    ge = work / "point_ge"
    subprocess.run([str(BUILD / "ugv_sim"), "--config", str(REPO / "deploy/scenarios/point_stabilization.yaml"),
                    "--config", str(REPO / "deploy/channels/gilbert_elliott.yaml"), "--set", "duration_s=1",
                    "--out", str(ge), "--log-level", "warn"], check=True)
    done = subprocess.run([sys.executable, str(SUMMARY), str(ge), "--no-plot"], capture_output=True, text=True)
    line = [l for l in done.stdout.splitlines() if "S→C PER" in l]
    if done.returncode != 0 or len(line) != 1 or "gilbert_elliott" not in line[0] or line[0].split()[-1] != "—":
        fail("Gilbert-Elliott run: %s" % done.stdout)
    # A baseline has no EKF and no compensation: its title names the method
    # alone (the summary once failed on the missing key).
    pid = work / "point_pid"
    subprocess.run([str(BUILD / "ugv_sim"), "--config", str(REPO / "deploy/scenarios/point_stabilization.yaml"),
                    "--set", "duration_s=1", "--set", "controller.algorithm=pid", "--out", str(pid),
                    "--log-level", "warn"], check=True)
    done = subprocess.run([sys.executable, str(SUMMARY), str(pid), "--no-plot"], capture_output=True, text=True)
    if done.returncode != 0 or not done.stdout.startswith("point_stabilization: pid, seed"):
        fail("PID run: exit %d: %s%s" % (done.returncode, done.stdout, done.stderr))
    empty = work / "empty"
    empty.mkdir(parents=True, exist_ok=True)
    done = subprocess.run([sys.executable, str(SUMMARY), str(empty)], capture_output=True, text=True)
    if done.returncode != 2 or "metrics.yaml" not in done.stderr:
        fail("a folder without a run: exit %d, %s" % (done.returncode, done.stderr))
    print("check_summary: ok")


if __name__ == "__main__":
    main()
