#!/usr/bin/env python3
"""Checks a merged real-time run against ugv_sim's run of the same scenario
and seed, and that its trajectory.csv tells the truth.

  check_realtime_run.py --run DIR --sim DIR --scenario FILE
      [--max-miss ROLE=FRACTION]... [--max-error-ratio R] [--expect-network-loss]
      [--expect-guide-windows] [--skip-unless-clean]

Fails (exit 1, one line per failed check) unless: the run is complete; each
named process missed at most FRACTION of its deadlines; no collision; the
mean position error is at most R times ugv_sim's; the network figures of both
links are reported (and, with --expect-network-loss, some packets were lost);
and the applied speeds integrate to the distance travelled; and, when the run
was clean (no deadline missed, no packet lost or late on any hop, no plan cut
short by the controller's time cap, no path-guide look taken late), its
trajectory.csv is byte for byte ugv_sim's: real time then made the same
decisions from the same inputs. With --expect-guide-windows it also fails
unless the path guide adopted a window; with --skip-unless-clean a run that
is not clean (so the identity cannot be checked) exits 77 (skipped) after
the other checks pass.

That last check: the plant steps p_{k+1} = p_k + Ts (v_k + d_k) (cos, sin)
theta_k with d_k ~ N(0, sigma_v^2) (sensor/plant.hpp), so the path length
L = Ts sum |v_k + d_k| and the applied speeds give S = Ts sum |v_k|. Where
|v_k| >= 6 sigma_v (d_k never flips the sign), L - S = Ts sum sign(v_k) d_k,
normal with standard deviation Ts sigma_v sqrt(n_big): within 5 of them
(failing with probability 6e-7). Where |v_k| < 6 sigma_v each term is at most
Ts |d_k|, whose sum over n_small slots stays below
Ts sigma_v (0.8 n_small + 5 sqrt(n_small)) (mean sqrt(2/pi) = 0.8 each).
A file that records inputs the plant never applied (the actuator's instead
of the plant's) is off by whole metres.
"""
import argparse
import csv
import math
import sys

import yaml


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def unclean_events(run):
    """What made the real-time run depart from lock-step, if anything."""
    realtime = run.get("realtime", {})
    events = []
    misses = sum(realtime.get("deadline_misses", {}).values())
    if misses:
        events.append(f"{misses} deadline misses")
    for hop, figures in realtime.get("hop_latency_ms", {}).items():
        for key in ("network_dropped", "late"):
            if figures.get(key, 0):
                events.append(f"{figures[key]} {key} on {hop}")
    late = run.get("controller", {}).get("path_guide", {}).get("looks_late", 0)
    if late:
        events.append(f"{late} path-guide looks taken late")
    for name, process in run["dds"]["processes"].items():
        capped = process.get("counters", {}).get("time_capped_plans", 0)
        if capped:
            events.append(f"{capped} time-capped plans in {name}")
    return events


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--run", required=True)
    parser.add_argument("--sim", required=True)
    parser.add_argument("--scenario", required=True)
    parser.add_argument("--max-miss", action="append", default=[], metavar="ROLE=FRACTION")
    parser.add_argument("--max-error-ratio", type=float, default=1.15)
    parser.add_argument("--expect-network-loss", action="store_true")
    parser.add_argument("--expect-guide-windows", action="store_true")
    parser.add_argument("--skip-unless-clean", action="store_true")
    args = parser.parse_args()

    failures = []
    run = yaml.safe_load(open(f"{args.run}/metrics.yaml"))
    sim = yaml.safe_load(open(f"{args.sim}/metrics.yaml"))
    scenario = yaml.safe_load(open(args.scenario))
    ts = scenario.get("ts_ms", 10) * 1e-3
    sigma_v = scenario.get("noise", {}).get("input_speed_std_mps", 0.005)

    if not run["dds"]["complete"]:
        failures.append("the run is incomplete")
    realtime = run.get("realtime", {})
    for bound in args.max_miss:
        role, fraction = bound.split("=")
        missed = realtime.get("deadline_miss_fraction", {}).get(role)
        if missed is None or missed > float(fraction):
            failures.append(f"{role} missed {missed} of its deadlines (at most {fraction})")
    if run["safety"]["collisions"] != 0:
        failures.append(f"{run['safety']['collisions']} slots in collision")
    error = run["tracking"]["mean_position_error_m"]
    sim_error = sim["tracking"]["mean_position_error_m"]
    if error > args.max_error_ratio * sim_error:
        failures.append(f"mean position error {error:.4f} m over {args.max_error_ratio} x ugv_sim's {sim_error:.4f} m")
    lost = 0
    for link in ("sensor_to_controller", "controller_to_actuator"):
        figures = run["channel"][link]
        if "network_dropped" not in figures or "network_late_slots" not in figures:
            failures.append(f"channel.{link} reports no network figures")
        else:
            lost += figures["network_dropped"]
    if args.expect_network_loss and lost == 0:
        failures.append("no packet reported lost on a lossy network")

    trajectory = rows(f"{args.run}/trajectory.csv")
    path = applied = 0.0
    n_big = n_small = 0
    for now, after in zip(trajectory, trajectory[1:]):
        path += math.hypot(float(after["x"]) - float(now["x"]), float(after["y"]) - float(now["y"]))
        v = float(now["v"])
        applied += ts * abs(v)
        if abs(v) >= 6 * sigma_v:
            n_big += 1
        else:
            n_small += 1
    bound = ts * sigma_v * (5 * math.sqrt(n_big) + 0.8 * n_small + 5 * math.sqrt(n_small))
    missing = sum(r["plant_input_missing"] == "1" for r in trajectory)
    print(f"distance travelled {path:.4f} m, applied speeds integrate to {applied:.4f} m (bound {bound:.4f} m); "
          f"{missing} slots without input; mean error {error:.4f} m (ugv_sim {sim_error:.4f} m); "
          f"misses {realtime.get('deadline_miss_fraction')}; network lost {lost}")
    if abs(path - applied) > bound:
        failures.append(f"applied speeds integrate to {applied:.4f} m, the robot travelled {path:.4f} m "
                        f"(allowed difference {bound:.4f} m)")
    guide = run["controller"].get("path_guide", {})
    print(f"path guide: {guide.get('windows_asked', 0)} looks, {guide.get('windows_adopted', 0)} windows adopted "
          f"({guide.get('windows_adopted_late', 0)} late; {guide.get('looks_late', 0)} looks late), {guide.get('windows_dropped', 0)} dropped, "
          f"{guide.get('windows_infeasible', 0)} infeasible; planner thread max "
          f"{guide.get('planner_ms', {}).get('max', 0):.0f} ms")
    if args.expect_guide_windows and guide.get("windows_adopted", 0) == 0:
        failures.append("the path guide adopted no window")
    unclean = unclean_events(run)
    skipped = False
    if unclean:
        print(f"not a clean run ({', '.join(unclean)}): identity with ugv_sim not expected")
        skipped = args.skip_unless_clean
    elif open(f"{args.run}/trajectory.csv", "rb").read() != open(f"{args.sim}/trajectory.csv", "rb").read():
        failures.append("a clean run (no miss, no late or lost packet, no time-capped plan) "
                        "whose trajectory.csv differs from ugv_sim's")
    else:
        print("a clean run: trajectory.csv is byte for byte ugv_sim's")
    for failure in failures:
        print(f"FAILED: {failure}", file=sys.stderr)
    if failures:
        return 1
    if skipped:
        print("SKIPPED: the identity with ugv_sim was not checked (not a clean run)")
        return 77
    return 0


if __name__ == "__main__":
    sys.exit(main())
