#!/usr/bin/python3
"""The best mean position error any controller could reach in a run's
scenario, next to the error the run's controller reached.

  deploy/experiments/tracking_bound.py RUN_DIR [--out DIR] [--safety-radius 0.54]
      [--max-speed 1.0] [--grid-m 0.025] [--step-s 0.2] [--quiet]

Reads RUN_DIR/trajectory.csv (t_s, x, y, ref_x, ref_y), obstacles.csv (initial
states, constant-velocity motion) and metrics.yaml (tracking.mean_position_
error_m), and writes to --out (default RUN_DIR):

  bound.yaml      bound.{mean,max}_position_error_m, run.mean_position_error_m,
                  run.excess_m = run - bound, and the parameters used
  bound_path.csv  t_s,x,y,ref_x,ref_y,error_m of the best path, one row a step
  bound.png       map (reference, run, best path, obstacles) and error vs time

Method: time-expanded dynamic programming. Positions are the nodes of a square
grid of spacing --grid-m, anchored at the run's initial true position and
covering the reference's bounding box plus a margin of 2 (safety radius +
largest obstacle radius), room for a detour around any obstacle near the
reference. Time advances in steps t_k = k --step-s, k = 0 .. K-1, the last
step no later than the last slot. Between steps the robot may jump to any
node within --max-speed x --step-s. A node is forbidden at t_k if it lies
closer than safety radius + obstacle radius to an obstacle's centre at t_k
(the start, which no controller chooses, is exempt at k = 0). The cost of a
path is sum_k |p_k - ref(t_k)| dt, the reference interpolated linearly from
trajectory.csv; the bound is the least cost over K dt, i.e. the mean over the
steps of the error, the counterpart of the run's mean over slots.

This is an estimate from a holonomic relaxation, not a proof. The robot is a
point with perfect knowledge of every obstacle's future, no noise and no
heading or yaw-rate limit, which can only lower the error. The grid raises it:
a node is on average ~0.38 h from a reference it tracks freely, and a move disc
of only R = max_speed dt / h cells lets the robot reach full speed in few
directions. Checking collisions at the step times only lowers it slightly. The
estimate converges as --grid-m shrinks with R growing, so refine the grid
faster than the step. Eight scenario, all obstacles (grid m / step s: bound m,
one core): 0.025/0.2: 0.1451 (default, 8 s); 0.025/0.1: 0.1511 (R = 4);
0.0125/0.2: 0.1369 (1 min); 0.00625/0.1: 0.1347 (8 min, 4 GB). A lattice that
moves with the reference, free of the free-tracking bias, gave 0.1315 at
0.00625/0.2: the limit is near 0.13 m, well below the default figure.

Exit status: 0 done, 1 no collision-free path on the grid, 2 bad input.
"""
import argparse
import csv
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

TRAJECTORY_COLUMNS = ("t_s", "x", "y", "ref_x", "ref_y")
OBSTACLE_COLUMNS = ("x", "y", "heading", "speed", "radius")
RUN_ERROR_KEY = "tracking.mean_position_error_m"
# Tolerance of the move-disc test, so that a move of exactly max_speed x dt
# (a whole number of cells) stays allowed despite rounding in v dt / h.
DISC_TOLERANCE = 1e-9


class InputError(Exception):
    """A run folder or option that cannot be used; exit status 2."""


class InfeasibleError(Exception):
    """Every reachable grid node is forbidden at some step; exit status 1."""


def read_columns(path, names):
    """{name: float array} of the named columns of a CSV file."""
    try:
        f = open(path, newline="")
    except OSError as error:
        raise InputError("%s: cannot read (%s)" % (path, error.strerror)) from None
    with f:
        reader = csv.reader(f)
        header = next(reader, None) or []
        missing = [name for name in names if name not in header]
        if missing:
            raise InputError("%s: missing column(s) %s" % (path, ", ".join(missing)))
        index = [header.index(name) for name in names]
        rows = []
        for line, row in enumerate(reader, start=2):
            try:
                values = [float(row[i]) for i in index]
            except (ValueError, IndexError):
                raise InputError("%s, line %d: %s must be numbers" % (path, line, ", ".join(names))) from None
            if not all(map(math.isfinite, values)):
                raise InputError("%s, line %d: %s must be finite" % (path, line, ", ".join(names)))
            rows.append(values)
    table = np.array(rows, dtype=float).reshape(-1, len(names))
    return {name: table[:, k] for k, name in enumerate(names)}


def read_run(folder):
    """(trajectory columns, obstacles as rows of OBSTACLE_COLUMNS, the run's mean error)."""
    folder = Path(folder)
    trajectory = read_columns(folder / "trajectory.csv", TRAJECTORY_COLUMNS)
    t = trajectory["t_s"]
    if len(t) < 2 or np.any(np.diff(t) <= 0):
        raise InputError("%s: needs at least two rows with increasing t_s" % (folder / "trajectory.csv"))
    obstacles = read_columns(folder / "obstacles.csv", OBSTACLE_COLUMNS)
    obstacles = np.column_stack([obstacles[name] for name in OBSTACLE_COLUMNS])
    if np.any(obstacles[:, 3] < 0) or np.any(obstacles[:, 4] < 0):
        raise InputError("%s: speed and radius must not be negative" % (folder / "obstacles.csv"))
    path = folder / "metrics.yaml"
    try:
        with open(path) as f:
            value = yaml.safe_load(f)
    except OSError as error:
        raise InputError("%s: cannot read (%s)" % (path, error.strerror)) from None
    except yaml.YAMLError as error:
        raise InputError("%s: not YAML (%s)" % (path, error)) from None
    for key in RUN_ERROR_KEY.split("."):
        value = value.get(key) if isinstance(value, dict) else None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError("%s: no number at %s" % (path, RUN_ERROR_KEY))
    return trajectory, obstacles, float(value)


class Grid:
    """Nodes xs[i], ys[j] around the reference, and which are free at a time."""

    def __init__(self, trajectory, obstacles, safety_radius, grid_m):
        self.h = grid_m
        self.margin = 2 * (safety_radius + (obstacles[:, 4].max() if len(obstacles) else 0.0))
        x0, y0 = trajectory["x"][0], trajectory["y"][0]
        self.xs = self._axis(x0, np.append(trajectory["ref_x"], x0))
        self.ys = self._axis(y0, np.append(trajectory["ref_y"], y0))
        self.start = (int(np.argmin(np.abs(self.xs - x0))), int(np.argmin(np.abs(self.ys - y0))))
        reach = safety_radius + obstacles[:, 4]
        self.moving = [(o[0], o[1], o[3] * math.cos(o[2]), o[3] * math.sin(o[2]), r)
                       for o, r in zip(obstacles, reach) if o[3] > 0]
        self.static_free = np.ones((len(self.xs), len(self.ys)), bool)
        for o, r in zip(obstacles, reach):
            if o[3] == 0:
                self._forbid(self.static_free, o[0], o[1], r)

    def _axis(self, origin, values):
        low = math.floor((values.min() - self.margin - origin) / self.h)
        high = math.ceil((values.max() + self.margin - origin) / self.h)
        return origin + self.h * np.arange(low, high + 1)

    def _forbid(self, free, cx, cy, r):
        """Clears the nodes closer than r to (cx, cy), looking only at its bounding square."""
        i = slice(np.searchsorted(self.xs, cx - r), np.searchsorted(self.xs, cx + r, "right"))
        j = slice(np.searchsorted(self.ys, cy - r), np.searchsorted(self.ys, cy + r, "right"))
        d2 = (self.xs[i, None] - cx) ** 2 + (self.ys[None, j] - cy) ** 2
        free[i, j] &= d2 >= r * r

    def free(self, t):
        free = self.static_free.copy()
        for x, y, vx, vy, r in self.moving:
            self._forbid(free, x + vx * t, y + vy * t, r)
        return free


def move_disc(radius_cells):
    """half[a]: the largest |b| with a^2 + b^2 <= radius^2, for a = 0 .. R."""
    limit = radius_cells ** 2 * (1 + DISC_TOLERANCE)
    half = []
    for a in range(int(math.floor(radius_cells * (1 + DISC_TOLERANCE))) + 1):
        half.append(int(math.floor(math.sqrt(max(limit - a * a, 0.0)))))
    return half


def solve(grid, times, ref_x, ref_y, max_speed, dt, progress):
    """Least-cost path over the steps: (list of node indices per step, least cost)."""
    half = move_disc(max_speed * dt / grid.h)
    R = len(half) - 1
    n0, n1 = len(grid.xs), len(grid.ys)
    # A move (a, b) is stored as one small code per node and step: the
    # back-pointers dominate the memory (K x cells), so a byte each when the
    # disc has at most 256 moves (R <= 9).
    moves = [(a, b) for a in range(-R, R + 1) for b in range(-half[abs(a)], half[abs(a)] + 1)]
    code = np.zeros((2 * R + 1, 2 * R + 1), np.uint8 if len(moves) <= 256 else np.uint16)
    for m, (a, b) in enumerate(moves):
        code[a + R, b + R] = m
    half_of = np.array(half)[np.abs(np.arange(-R, R + 1))]
    rows = np.arange(n0)[:, None] + R
    cols = np.broadcast_to(np.arange(n1)[None, :], (n0, n1))

    def error(k):
        return np.hypot(grid.xs[:, None] - ref_x[k], grid.ys[None, :] - ref_y[k])

    cost = np.full((n0, n1), np.inf)
    cost[grid.start] = error(0)[grid.start] * dt
    padded = np.full((n0 + 2 * R, n1 + 2 * R), np.inf)
    back = []
    shown = -1
    for k in range(1, len(times)):
        # The least cost within the disc, as a row-wise running minimum over
        # |b| <= w for each width w, then a minimum over the rows a with the
        # width the disc has there: ~4R array operations instead of ~3R^2.
        padded[R:R + n0, R:R + n1] = cost
        row_min, row_arg = [padded[:, R:R + n1].copy()], [np.zeros((n0 + 2 * R, n1), np.int8)]
        for w in range(1, R + 1):
            best, arg = row_min[-1].copy(), row_arg[-1].copy()
            for b in (w, -w):
                shifted = padded[:, R + b:R + b + n1]
                better = shifted < best
                np.copyto(best, shifted, where=better)
                arg[better] = b
            row_min.append(best)
            row_arg.append(arg)
        best = np.full((n0, n1), np.inf)
        step_a = np.zeros((n0, n1), np.int8)
        for a in range(-R, R + 1):
            shifted = row_min[half[abs(a)]][R + a:R + a + n0]
            better = shifted < best
            np.copyto(best, shifted, where=better)
            step_a[better] = a
        step_b = np.stack(row_arg)[half_of[step_a + R], rows + step_a, cols]
        back.append(code[step_a + R, step_b + R])
        cost = np.where(grid.free(times[k]), best + error(k) * dt, np.inf)
        if not np.isfinite(cost).any():
            raise InfeasibleError("no collision-free grid path: every node reachable at t = %.2f s is closer "
                                  "than the safety radius to an obstacle" % times[k])
        percent = 100 * k // (len(times) - 1)
        if progress and percent != shown:
            shown = percent
            print("\rtracking_bound: %3d %% of %d steps" % (percent, len(times) - 1), end="", file=sys.stderr,
                  flush=True)
    if progress:
        print(file=sys.stderr)
    node = np.unravel_index(int(np.argmin(cost)), cost.shape)
    path = [node]
    for pointers in reversed(back):
        a, b = moves[pointers[node]]
        node = (node[0] + a, node[1] + b)
        path.append(node)
    return path[::-1], float(cost.min())


def plot(path, run_name, trajectory, obstacles, safety_radius, bound, times, run_error):
    t, x, y = trajectory["t_s"], trajectory["x"], trajectory["y"]
    span_x = np.concatenate([x, trajectory["ref_x"], bound["x"], obstacles[:, 0]])
    span_y = np.concatenate([y, trajectory["ref_y"], bound["y"], obstacles[:, 1]])
    xlim, ylim = (span_x.min() - 1, span_x.max() + 1), (span_y.min() - 1, span_y.max() + 1)
    # The map keeps equal aspect, so its height follows its ~8 in width.
    map_height = min(max(8 * (ylim[1] - ylim[0]) / (xlim[1] - xlim[0]), 3.0), 10.0)
    fig, (ax, ax_error) = plt.subplots(2, 1, figsize=(11, map_height + 3.6), layout="constrained",
                                       gridspec_kw=dict(height_ratios=[map_height, 2.8]))
    if np.ptp(trajectory["ref_x"]) == 0 and np.ptp(trajectory["ref_y"]) == 0:
        ax.plot(trajectory["ref_x"][0], trajectory["ref_y"][0], "*", color="k", ms=10, zorder=4,
                label="reference (fixed)")
    else:
        ax.plot(trajectory["ref_x"], trajectory["ref_y"], "--", color="0.45", lw=1, label="reference")
    ax.plot(x, y, color="tab:blue", lw=1.2, label="run (true)")
    ax.plot(bound["x"], bound["y"], color="tab:red", lw=1.2, label="bound path")
    k = int(np.argmax(bound["error"]))
    ax.plot(bound["x"][k], bound["y"][k], "x", color="tab:red", ms=8,
            label="bound's largest error: %.3f m, %.1f s" % (bound["error"][k], times[k]))
    counts = {True: 0, False: 0}
    for ox, oy, heading, speed, radius in obstacles:
        moving = speed > 0
        counts[moving] += 1
        name = "%s%d" % ("MO" if moving else "SO", counts[moving])
        if moving:
            ex, ey = ox + speed * t[-1] * math.cos(heading), oy + speed * t[-1] * math.sin(heading)
            ax.plot([ox, ex], [oy, ey], color="tab:purple", lw=1, alpha=0.8)
            ax.plot(ox, oy, "o", color="tab:purple", ms=5)
        else:
            ax.add_patch(Circle((ox, oy), radius, color="0.3", alpha=0.8, zorder=3))
            ax.add_patch(Circle((ox, oy), radius + safety_radius, fill=False, ls="--", color="0.3", lw=0.8))
        ax.annotate(name, (ox, oy), (4, 4), textcoords="offset points", fontsize=8)
    if counts[False]:
        ax.plot([], [], "o", color="0.3", label="static obstacle")
        ax.plot([], [], "--", color="0.3", lw=0.8, label="+ safety radius %.2f m" % safety_radius)
    if counts[True]:
        ax.plot([], [], "o-", color="tab:purple", ms=5, lw=1, label="moving obstacle: start, track")
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.suptitle("%s: mean position error, run %.4f m; best achievable (bound) %.4f m" % (
        run_name, run_error, bound["mean"]))
    ax.set_title("map", fontsize=10)
    ax_error.plot(t, np.hypot(x - trajectory["ref_x"], y - trajectory["ref_y"]), color="tab:blue", lw=1,
                  label="run, mean %.4f m" % run_error)
    ax_error.plot(times, bound["error"], color="tab:red", lw=1, label="bound, mean %.4f m" % bound["mean"])
    ax_error.set_xlabel("t [s]")
    ax_error.set_ylabel("position error [m]")
    ax_error.set_xlim(0, t[-1])
    ax_error.set_ylim(bottom=0)
    ax_error.grid(alpha=0.3)
    ax_error.set_title("position error against time", fontsize=10)
    ax_error.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.savefig(path, dpi=100, bbox_inches="tight")  # takes in the legends beside the axes
    plt.close(fig)


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run folder written by ugv_sim or ugv_merge")
    parser.add_argument("--out", type=Path, help="output folder (default RUN_DIR)")
    parser.add_argument("--safety-radius", type=float, default=0.54, help="m (default %(default)s)")
    parser.add_argument("--max-speed", type=float, default=1.0, help="m/s (default %(default)s)")
    parser.add_argument("--grid-m", type=float, default=0.025, help="grid spacing, m (default %(default)s)")
    parser.add_argument("--step-s", type=float, default=0.2, help="time step, s (default %(default)s)")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args()
    for option in ("safety_radius", "max_speed", "grid_m", "step_s"):
        value = getattr(args, option)
        if not (math.isfinite(value) and value > 0):
            parser.error("--%s must be a positive number (got %s)" % (option.replace("_", "-"), value))
    # Moves are stored as int8 cell offsets; below one cell the robot could not move at all.
    if not 1 <= args.max_speed * args.step_s / args.grid_m * (1 + DISC_TOLERANCE) < 128:
        parser.error("--max-speed x --step-s must be 1 to 127 grid cells (--grid-m); it is %g" % (
            args.max_speed * args.step_s / args.grid_m))
    return args


def main():
    args = parse_args()
    out = args.out or args.run_dir
    started = time.monotonic()
    try:
        trajectory, obstacles, run_error = read_run(args.run_dir)
        t = trajectory["t_s"]
        if t[0] != 0:
            raise InputError("%s: t_s must start at 0, the time obstacles.csv refers to" % (
                args.run_dir / "trajectory.csv"))
        times = args.step_s * np.arange(int(math.floor(t[-1] / args.step_s + DISC_TOLERANCE)) + 1)
        if len(times) < 2:
            raise InputError("--step-s %g: the run (%.2f s) is shorter than one step" % (args.step_s, t[-1]))
        ref_x, ref_y = np.interp(times, t, trajectory["ref_x"]), np.interp(times, t, trajectory["ref_y"])
        grid = Grid(trajectory, obstacles, args.safety_radius, args.grid_m)
        nodes, cost = solve(grid, times, ref_x, ref_y, args.max_speed, args.step_s, not args.quiet)
    except InputError as error:
        print("tracking_bound.py: error: %s" % error, file=sys.stderr)
        sys.exit(2)
    except InfeasibleError as error:
        print("tracking_bound.py: %s" % error, file=sys.stderr)
        sys.exit(1)
    elapsed = time.monotonic() - started
    x, y = grid.xs[[i for i, _ in nodes]], grid.ys[[j for _, j in nodes]]
    errors = np.hypot(x - ref_x, y - ref_y)
    bound = dict(x=x, y=y, error=errors, mean=cost / (len(times) * args.step_s))
    try:
        out.mkdir(parents=True, exist_ok=True)
        with open(out / "bound_path.csv", "w", newline="") as f:
            writer = csv.writer(f, lineterminator="\n")
            writer.writerow(["t_s", "x", "y", "ref_x", "ref_y", "error_m"])
            writer.writerows(("%.10g" % v for v in row) for row in zip(times, x, y, ref_x, ref_y, errors))
        summary = {
            "bound": {"mean_position_error_m": bound["mean"], "max_position_error_m": float(errors.max()),
                      "duration_s": float(len(times) * args.step_s), "steps": len(times),
                      "grid_nodes": [len(grid.xs), len(grid.ys)], "compute_s": round(elapsed, 2),
                      "note": "estimate from a holonomic relaxation on a grid, not a proof; the grid biases it "
                              "upward, and it converges as grid_m shrinks faster than step_s"},
            "run": {"mean_position_error_m": run_error, "excess_m": run_error - bound["mean"]},
            "parameters": {"safety_radius_m": args.safety_radius, "max_speed_mps": args.max_speed,
                           "grid_m": args.grid_m, "step_s": args.step_s, "margin_m": float(grid.margin)},
        }
        with open(out / "bound.yaml", "w") as f:
            yaml.safe_dump(summary, f, sort_keys=False)
        plot(out / "bound.png", Path(args.run_dir).resolve().name, trajectory, obstacles, args.safety_radius,
             bound, times, run_error)
    except OSError as error:
        print("tracking_bound.py: error: cannot write %s (%s)" % (error.filename, error.strerror), file=sys.stderr)
        sys.exit(2)
    print("mean position error: run %.4f m, bound %.4f m, excess %.4f m (%d x %d nodes, %d steps, %.1f s); "
          "%s" % (run_error, bound["mean"], run_error - bound["mean"], len(grid.xs), len(grid.ys), len(times),
                  elapsed, out / "bound.yaml"))


if __name__ == "__main__":
    main()
