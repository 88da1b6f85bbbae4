#!/usr/bin/python3
"""A path the run's unicycle could have driven, with no noise and every
obstacle's future known, and its mean position error next to the run's.

  deploy/experiments/unicycle_path.py RUN_DIR [--out DIR] [--safety-radius 0.54]
      [--max-speed 1.0] [--max-yaw-rate-dps 140] [--block-slots 5]
      [--iterations 500] [--quiet]

Reads RUN_DIR/trajectory.csv (t_s, x, y, theta, ref_x, ref_y),
obstacles.csv and metrics.yaml, as tracking_bound.py does, and writes to
--out (default RUN_DIR):

  unicycle.yaml      path.mean_position_error_m, run.mean_position_error_m,
                     each window's share of both, the parameters
  unicycle_path.csv  t_s,x,y,theta,v,omega,ref_x,ref_y,error_m, one row a slot
                     (v, omega nan outside the windows, where the path is the run's)

Where tracking_bound.py relaxes the robot to a holonomic point, this keeps
it a unicycle: x' = v cos(theta), y' = v sin(theta), theta' = omega, the
plant's Euler step at the run's slot time, |v| <= --max-speed and |omega| <=
--max-yaw-rate-dps. The run is cut into windows where it leaves its
reference by more than 5 mm, widened by 0.5 s before and 1 s after and
merged where they overlap. In each window, from the run's true state at its
first slot, the inputs are held over blocks of --block-slots slots and
chosen by SLSQP (SciPy, single shooting with exact gradients) to minimise
the summed distance to the reference, subject to every slot keeping safety
radius + obstacle radius from each obstacle's centre and the window ending
in the run's own state at its last slot, 1 s after the run is back on its
reference, so that the path goes on as the run's; the search starts from
the inputs that reproduce the run's own path. Outside the windows the path
is the run's.

Every window's result is checked against every obstacle at every slot, so
the path is one a noise-free unicycle with the plant's limits can drive
keeping the safety radius: its error is an upper estimate of the least such
error (a local optimum, from the run's path, possibly stopped at
--iterations), and tracking_bound.py --lower a lower one.

Exit status: 0 done, 1 a window's result breaks a constraint (the figure
would not be an upper estimate), 2 bad input.
"""
import csv
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import minimize

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tracking_bound import InputError, read_run, run_parser  # noqa: E402

# The run counts as off its reference beyond this distance (m)...
OFF_REFERENCE_M = 0.005
# ...and a window starts this long before it leaves and ends this long after
# it is back (s): room to leave later and rejoin sooner than the run did.
LEAD_S, TRAIL_S = 0.5, 1.0
# A slot gets an obstacle's constraint where the run's path, the reference or
# the search's start comes within this distance (m) of its keep-out disc;
# where a result comes nearer elsewhere, those slots are added and the
# window solved again from that result, at most CONSTRAINT_ROUNDS times.
NEAR_M = 0.5
CONSTRAINT_ROUNDS = 4
# Smooths |error| at zero (m), so that the cost has a gradient on the reference.
SMOOTHING_M = 1e-4
# A result counts as feasible within these tolerances (m, rad).
FEASIBLE_TOLERANCE = 1e-6


def windows(error, slot_s):
    """[(first, last)] slot ranges, merged, around the slots off the reference."""
    lead, trail = int(round(LEAD_S / slot_s)), int(round(TRAIL_S / slot_s))
    spans = []
    for i in np.flatnonzero(error > OFF_REFERENCE_M):
        first, last = max(0, i - lead), min(len(error) - 1, i + trail)
        if spans and first <= spans[-1][1]:
            spans[-1][1] = max(spans[-1][1], last)
        else:
            spans.append([first, last])
    return [tuple(s) for s in spans]


def obstacle_centres(obstacles, t):
    """(len(obstacles), len(t)) arrays of the centres' x and y, and the radii."""
    x0, y0, heading, speed, radius = obstacles.T
    cx = x0[:, None] + (speed * np.cos(heading))[:, None] * t[None, :]
    cy = y0[:, None] + (speed * np.sin(heading))[:, None] * t[None, :]
    return cx, cy, radius


class Window:
    """Slots first..last of the run as a single-shooting problem."""

    def __init__(self, run, first, last, obstacles, args):
        self.first, self.last = first, last
        self.slot_s = run["t_s"][1] - run["t_s"][0]
        steps = last - first
        self.blocks = math.ceil(steps / args.block_slots)
        self.block_of_step = np.minimum(np.arange(steps) // args.block_slots, self.blocks - 1)
        # step_input[m, b] = 1 when step m applies block b's input.
        self.step_input = np.zeros((steps, self.blocks))
        self.step_input[np.arange(steps), self.block_of_step] = 1.0
        self.start = (run["x"][first], run["y"][first], run["theta"][first])
        self.ref_x, self.ref_y = run["ref_x"][first + 1:last + 1], run["ref_y"][first + 1:last + 1]
        self.end = (run["x"][last], run["y"][last], run["theta"][last])
        t = run["t_s"][first + 1:last + 1]
        cx, cy, radius = obstacle_centres(obstacles, t)
        self.obstacles = (cx, cy, args.safety_radius + radius)
        self.limits = (args.max_speed, math.radians(args.max_yaw_rate_dps))
        self.last_z = self.last_rollout = None
        self.initial = self.run_inputs(run)
        # (obstacle, slot) pairs with a constraint, as a boolean mask.
        self.constrained = np.zeros(cx.shape, bool)
        for x, y in ((run["x"][first + 1:last + 1], run["y"][first + 1:last + 1]), (self.ref_x, self.ref_y),
                     self.rollout(self.initial)[:2]):
            self.constrained |= self.outside_disc(x, y) < NEAR_M

    def run_inputs(self, run):
        """Block inputs that reproduce the run's own path, within the limits."""
        f, l = self.first, self.last
        theta = run["theta"][f:l]
        v = (np.diff(run["x"][f:l + 1]) * np.cos(theta) + np.diff(run["y"][f:l + 1]) * np.sin(theta)) / self.slot_s
        omega = np.angle(np.exp(1j * np.diff(run["theta"][f:l + 1]))) / self.slot_s
        counts = self.step_input.sum(axis=0)
        v_blocks, omega_blocks = (self.step_input.T @ v) / counts, (self.step_input.T @ omega) / counts
        return np.concatenate([np.clip(v_blocks, -self.limits[0], self.limits[0]),
                               np.clip(omega_blocks, -self.limits[1], self.limits[1])])

    def rollout(self, z):
        """States after each step and their Jacobians with respect to z. SLSQP
        asks for the cost, the constraints and their Jacobians at the same z
        in separate calls, so the last rollout is kept."""
        if self.last_z is None or not np.array_equal(z, self.last_z):
            self.last_z, self.last_rollout = np.array(z, copy=True), self.compute_rollout(z)
        return self.last_rollout

    def compute_rollout(self, z):
        v, omega = z[:self.blocks][self.block_of_step], z[self.blocks:][self.block_of_step]
        dt = self.slot_s
        x0, y0, theta0 = self.start
        theta_after = theta0 + np.cumsum(omega * dt)
        theta_at = np.concatenate([[theta0], theta_after[:-1]])  # heading each step starts from
        cos, sin = np.cos(theta_at), np.sin(theta_at)
        x, y = x0 + np.cumsum(v * cos * dt), y0 + np.cumsum(v * sin * dt)
        d_theta_after = np.cumsum(self.step_input, axis=0) * dt  # d theta_after[m] / d omega_b
        d_theta_at = np.vstack([np.zeros((1, self.blocks)), d_theta_after[:-1]])
        jx = np.hstack([np.cumsum(self.step_input * (cos * dt)[:, None], axis=0),
                        np.cumsum(d_theta_at * (-v * sin * dt)[:, None], axis=0)])
        jy = np.hstack([np.cumsum(self.step_input * (sin * dt)[:, None], axis=0),
                        np.cumsum(d_theta_at * (v * cos * dt)[:, None], axis=0)])
        jtheta = np.hstack([np.zeros_like(d_theta_after), d_theta_after])
        return x, y, theta_after, jx, jy, jtheta

    def cost(self, z):
        x, y, _, jx, jy, _ = self.rollout(z)
        ex, ey = x - self.ref_x, y - self.ref_y
        d = np.sqrt(ex * ex + ey * ey + SMOOTHING_M ** 2)
        return d.sum(), (ex / d) @ jx + (ey / d) @ jy

    def outside_disc(self, x, y):
        """(obstacle, slot) distances of the path beyond each keep-out disc (m)."""
        cx, cy, reach = self.obstacles
        return np.hypot(x[None, :] - cx, y[None, :] - cy) - reach[:, None]

    def clearance(self, z):
        """Squared distance beyond the keep-out radius at each constrained pair."""
        x, y, _, jx, jy, _ = self.rollout(z)
        cx, cy, reach = self.obstacles
        k, m = np.nonzero(self.constrained)
        dx, dy = x[m] - cx[k, m], y[m] - cy[k, m]
        return dx * dx + dy * dy - reach[k] ** 2, 2 * dx[:, None] * jx[m] + 2 * dy[:, None] * jy[m]

    def end_on_run(self, z):
        """The last state's offset from the run's, and its Jacobian."""
        x, y, theta, jx, jy, jtheta = self.rollout(z)
        end_x, end_y, end_theta = self.end
        heading = math.atan2(math.sin(theta[-1] - end_theta), math.cos(theta[-1] - end_theta))
        return np.array([x[-1] - end_x, y[-1] - end_y, heading]), np.vstack([jx[-1], jy[-1], jtheta[-1]])

    def solve(self, iterations):
        """SLSQP's result; more constrained slots while it comes near others."""
        bounds = [(-self.limits[0], self.limits[0])] * self.blocks + [(-self.limits[1], self.limits[1])] * self.blocks
        z = self.initial
        for _ in range(CONSTRAINT_ROUNDS):
            constraints = [dict(type="eq", fun=lambda z: self.end_on_run(z)[0], jac=lambda z: self.end_on_run(z)[1])]
            if self.constrained.any():
                constraints.append(dict(type="ineq", fun=lambda z: self.clearance(z)[0],
                                        jac=lambda z: self.clearance(z)[1]))
            result = minimize(lambda z: self.cost(z)[0], z, jac=lambda z: self.cost(z)[1], bounds=bounds,
                              constraints=constraints, method="SLSQP", options=dict(maxiter=iterations, ftol=1e-10))
            z = result.x
            near = self.outside_disc(*self.rollout(z)[:2]) < NEAR_M / 2
            if not (near & ~self.constrained).any():
                break
            self.constrained |= near
        return result

    def worst_violation(self, z):
        """The largest breach (m, rad) of any constraint at z, every obstacle and slot included."""
        inside = -self.outside_disc(*self.rollout(z)[:2]).min() if len(self.obstacles[2]) else -1.0
        return max(inside, np.abs(self.end_on_run(z)[0]).max())


def parse_args():
    parser = run_parser(__doc__)
    parser.add_argument("--max-yaw-rate-dps", type=float, default=140.0, help="deg/s (default %(default)s)")
    parser.add_argument("--block-slots", type=int, default=5, help="slots each input is held (default %(default)s)")
    parser.add_argument("--iterations", type=int, default=500, help="SLSQP iterations per window "
                        "(default %(default)s)")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args()
    for option in ("safety_radius", "max_speed", "max_yaw_rate_dps"):
        value = getattr(args, option)
        if not (math.isfinite(value) and value > 0):
            parser.error("--%s must be a positive number (got %s)" % (option.replace("_", "-"), value))
    for option in ("block_slots", "iterations"):
        if getattr(args, option) < 1:
            parser.error("--%s must be at least 1 (got %d)" % (option.replace("_", "-"), getattr(args, option)))
    return args


def main():
    args = parse_args()
    out = args.out or args.run_dir
    try:
        run, obstacles, run_error = read_run(args.run_dir, ("t_s", "x", "y", "theta", "ref_x", "ref_y"))
    except InputError as error:
        print("unicycle_path.py: error: %s" % error, file=sys.stderr)
        sys.exit(2)
    slot_s = run["t_s"][1] - run["t_s"][0]
    error = np.hypot(run["x"] - run["ref_x"], run["y"] - run["ref_y"])
    path = {k: run[k].copy() for k in ("x", "y", "theta")}
    path["v"], path["omega"] = np.full(len(error), np.nan), np.full(len(error), np.nan)
    spans, report, breached = windows(error, slot_s), [], False
    for n, (first, last) in enumerate(spans, start=1):
        started = time.monotonic()
        window = Window(run, first, last, obstacles, args)
        result = window.solve(args.iterations)
        x, y, theta, *_ = window.rollout(result.x)
        violation = window.worst_violation(result.x)
        breached |= violation > FEASIBLE_TOLERANCE
        path["x"][first + 1:last + 1], path["y"][first + 1:last + 1], path["theta"][first + 1:last + 1] = x, y, theta
        path["v"][first:last] = result.x[:window.blocks][window.block_of_step]
        path["omega"][first:last] = result.x[window.blocks:][window.block_of_step]
        window_error = np.hypot(x - window.ref_x, y - window.ref_y)
        report.append({"t_s": [float(run["t_s"][first]), float(run["t_s"][last])],
                       "run_share_m": float(error[first + 1:last + 1].sum() / len(error)),
                       "path_share_m": float(window_error.sum() / len(error)),
                       "iterations": int(result.nit), "solver": str(result.message),
                       "worst_violation": float(violation)})
        if not args.quiet:
            print("window %d/%d, %.2f-%.2f s: run %.4f m, path %.4f m of the mean (%d iterations, %s, %.0f s)" % (
                n, len(spans), run["t_s"][first], run["t_s"][last], report[-1]["run_share_m"],
                report[-1]["path_share_m"], result.nit, result.message, time.monotonic() - started),
                file=sys.stderr, flush=True)
    path_error = np.hypot(path["x"] - run["ref_x"], path["y"] - run["ref_y"])
    summary = {
        "path": {"mean_position_error_m": float(path_error.mean()), "feasible": not breached,
                 "note": "a noise-free unicycle path with full knowledge of the obstacles that keeps the safety "
                         "radius: an upper estimate of the least such error (local optimum from the run's path)"},
        "run": {"mean_position_error_m": run_error, "excess_m": run_error - float(path_error.mean())},
        "windows": report,
        "parameters": {"safety_radius_m": args.safety_radius, "max_speed_mps": args.max_speed,
                       "max_yaw_rate_dps": args.max_yaw_rate_dps, "block_slots": args.block_slots,
                       "iterations": args.iterations},
    }
    try:
        out.mkdir(parents=True, exist_ok=True)
        with open(out / "unicycle_path.csv", "w", newline="") as f:
            writer = csv.writer(f, lineterminator="\n")
            writer.writerow(["t_s", "x", "y", "theta", "v", "omega", "ref_x", "ref_y", "error_m"])
            writer.writerows(("%.10g" % v for v in row) for row in zip(
                run["t_s"], path["x"], path["y"], path["theta"], path["v"], path["omega"],
                run["ref_x"], run["ref_y"], path_error))
        with open(out / "unicycle.yaml", "w") as f:
            yaml.safe_dump(summary, f, sort_keys=False)
    except OSError as error:
        print("unicycle_path.py: error: cannot write %s (%s)" % (error.filename, error.strerror), file=sys.stderr)
        sys.exit(2)
    print("mean position error: run %.4f m, unicycle path %.4f m, excess %.4f m (%d windows); %s" % (
        run_error, path_error.mean(), run_error - path_error.mean(), len(spans), out / "unicycle.yaml"))
    if breached:
        print("unicycle_path.py: a window's result breaks a constraint by up to %.3g; the figure is not an upper "
              "estimate (raise --iterations)" % max(w["worst_violation"] for w in report), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
