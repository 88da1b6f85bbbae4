#!/usr/bin/env python3
"""Checks a merged real-time run in which the controller was killed and
restarted (netns_realtime_restart_test.sh):

  check_restart_run.py --run DIR --sim DIR --restart-slot K
      [--max-error-ratio 1.5] [--min-clearance 0.15] [--resume-within-s 1]
      [--heading-deg 10] [--heading-after-s 0.5]

Fails (exit 1, one line per failed check) unless: no collision; the least
true clearance is at least --min-clearance m; the restarted controller
steers again (its first slot neither held nor without a controller) within
--resume-within-s of the slot at which it was restarted; from
--heading-after-s after that on, for 2 s, its heading estimate is within
--heading-deg of the true heading (no heading transient); and the run's mean
position error is at most --max-error-ratio times that of ugv_sim's
uninterrupted run of the same scenario and seed. Prints every figure.
"""
import argparse
import csv
import math
import sys

import yaml


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--run", required=True)
    parser.add_argument("--sim", required=True)
    parser.add_argument("--restart-slot", type=int, required=True)
    parser.add_argument("--max-error-ratio", type=float, default=1.5)
    parser.add_argument("--min-clearance", type=float, default=0.15)
    parser.add_argument("--resume-within-s", type=float, default=1.0)
    parser.add_argument("--heading-deg", type=float, default=10.0)
    parser.add_argument("--heading-after-s", type=float, default=0.5)
    args = parser.parse_args()

    with open(f"{args.run}/metrics.yaml") as f:
        run = yaml.safe_load(f)
    with open(f"{args.sim}/metrics.yaml") as f:
        sim = yaml.safe_load(f)
    with open(f"{args.run}/trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    ts = float(rows[1]["t_s"]) - float(rows[0]["t_s"])
    failures = []

    collisions, clearance = run["safety"]["collisions"], run["safety"]["min_clearance_m"]
    error, sim_error = run["tracking"]["mean_position_error_m"], sim["tracking"]["mean_position_error_m"]
    print(f"collisions {collisions}, least true clearance {clearance:.3f} m, mean error {error:.4f} m "
          f"= {error / sim_error:.2f} x ugv_sim's {sim_error:.4f} m")
    if collisions != 0:
        failures.append(f"{collisions} collisions")
    if clearance < args.min_clearance:
        failures.append(f"least true clearance {clearance:.3f} m < {args.min_clearance} m")
    if error > args.max_error_ratio * sim_error:
        failures.append(f"mean error {error:.4f} m > {args.max_error_ratio} x {sim_error:.4f} m")

    steering = [int(r["slot"]) for r in rows[args.restart_slot:]
                if r["controller_status_name"] not in ("held", "no_controller")]
    if not steering:
        failures.append("the restarted controller never steered")
    else:
        resumed = steering[0]
        print(f"restarted at slot {args.restart_slot}, steering again from slot {resumed} "
              f"({(resumed - args.restart_slot) * ts:.2f} s later)")
        if (resumed - args.restart_slot) * ts > args.resume_within_s:
            failures.append(f"control resumed {(resumed - args.restart_slot) * ts:.2f} s after the restart")
        first = resumed + round(args.heading_after_s / ts)
        window = rows[first:first + round(2.0 / ts)]
        worst = max(abs(math.degrees(math.remainder(float(r["est_theta"]) - float(r["theta"]), 2 * math.pi)))
                    for r in window)
        at_resume = abs(math.degrees(math.remainder(float(rows[resumed]["est_theta"]) - float(rows[resumed]["theta"]),
                                                    2 * math.pi)))
        print(f"heading estimate error at the resume {at_resume:.1f} deg; from {args.heading_after_s} s after it, "
              f"for 2 s, at most {worst:.1f} deg")
        if worst > args.heading_deg:
            failures.append(f"heading estimate {worst:.1f} deg off after the resume (> {args.heading_deg})")

    for failure in failures:
        print(f"FAILED: {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
