#!/usr/bin/python3
"""The best mean position error any controller could reach in a run's
scenario, next to the error the run's controller reached.

  deploy/experiments/tracking_bound.py RUN_DIR [--out DIR] [--safety-radius 0.54]
      [--max-speed 1.0] [--grid-m 0.0125] [--step-s 0.2] [--lower] [--quiet]

Reads RUN_DIR/trajectory.csv (t_s, x, y, ref_x, ref_y), obstacles.csv (initial
states, constant-velocity motion) and metrics.yaml (tracking.mean_position_
error_m), and writes to --out (default RUN_DIR):

  bound.yaml      bound.{mean,max}_position_error_m, run.mean_position_error_m,
                  run.excess_m = run - bound, and the parameters used
  bound_path.csv  t_s,x,y,ref_x,ref_y,error_m of the best path, one row a step
  bound.png       map (reference, run, best path, obstacles) and error vs time

Method: time-expanded dynamic programming over a lattice that moves with the
reference. Time advances in steps t_k = k --step-s, k = 0 .. K-1, the last
step no later than the last slot, ref(t_k) interpolated linearly from
trajectory.csv. At t_0 the only node is the run's initial true position (the
start); at t_k, k >= 1, the nodes are ref(t_k) + h (i, j), h = --grid-m,
|i|, |j| <= N, N h the start's distance from ref(t_0) along either axis plus
a margin of 2 (safety radius + largest obstacle radius), room for a detour
around any obstacle near the reference. A node's error is its offset h |(i, j)|, so a
path that follows the reference has none. A move from offset a at t_{k-1} to
offset b at t_k is allowed iff |ref(t_k) + b - ref(t_{k-1}) - a| <=
--max-speed x --step-s: the allowed a - b are the cells of a disc of
R = max_speed dt / h cells around the reference's displacement, which changes
from step to step, so each step finds them by that distance test. A node is
forbidden at t_k if it lies closer than safety radius + obstacle radius to an
obstacle's centre at t_k (the start, which no controller chooses, is exempt).
The cost of a path is sum_k |p_k - ref(t_k)| dt; the bound is the least cost
over K dt, i.e. the mean over the steps of the error, the counterpart of the
run's mean over slots. A warning on stderr tells when the best path touches
the lattice's edge, where the margin may bind.

This is an estimate from a holonomic relaxation, not a proof. The robot is a
point with perfect knowledge of every obstacle's future, no noise and no
heading or yaw-rate limit, which can only lower the error; checking collisions
at the step times only lowers it too. The lattice raises it: a robot off the
reference stands on lattice offsets only, and a disc of R cells offers full
speed in few directions, so the estimate falls as --grid-m shrinks; at a
given --grid-m, halving the step (and so R) raised it. Eight scenario, all
obstacles, bound in m (wall time and peak memory, one core):

  grid m    step 0.2 s                  step 0.1 s
  0.025     0.1385 (2 s, 0.1 GB)
  0.0125    0.1335 (11 s, 0.2 GB) [1]   0.1371 (11 s, R = 8)
  0.01      0.1329 (25 s, 0.25 GB)
  0.00625   0.1315 (78 s, 0.7 GB)       0.1329 (91 s, 0.7 GB)
  0.003125  0.1307 (17 min, 3.7 GB)     0.1313 (16 min, 3.2 GB)

  [1] the default; without moving obstacle 4, 0.0750 (0.0738 at 0.00625).

Each halving of --grid-m shrinks the change by ~0.4, so both columns approach
about 0.130 m, and the default lies 0.003 to 0.004 m above the converged
figure.

--lower computes the provable lower side instead: every lattice node stands
for the cell of points within s = h / sqrt 2 of it, so a node is forbidden
only when it lies closer than safety radius + obstacle radius - s to an
obstacle, a move may span max_speed x dt + 2 s (the first, from the exact
start, + s), and a node costs max(0, h |(i, j)| - s). Any path of the
holonomic point robot that keeps the safety radius at the step times, moves
at most max_speed x dt per step and stays on the lattice's extent rounds to
a lattice path that meets these looser rules at no higher cost, so this
least cost is at most the least mean error sampled at the step times of
such a path (the quantity the default estimates): the optimum lies between
the two figures. Eight, all obstacles, step 0.2 s: see docs/design.md.

Exit status: 0 done, 1 no collision-free path on the lattice, 2 bad input.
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

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_run  # noqa: E402  (the run plots' obstacle and reference drawing)

TRAJECTORY_COLUMNS = ("t_s", "x", "y", "ref_x", "ref_y")
OBSTACLE_COLUMNS = ("x", "y", "heading", "speed", "radius")
RUN_ERROR_KEY = "tracking.mean_position_error_m"
# Tolerance of the move-disc test, so that a move of exactly max_speed x dt
# stays allowed despite rounding in v dt / h and the reference's displacement.
DISC_TOLERANCE = 1e-9


class InputError(Exception):
    """A run folder or option that cannot be used; exit status 2."""


class InfeasibleError(Exception):
    """Every reachable lattice node is forbidden at some step; exit status 1."""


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


def read_run(folder, columns=TRAJECTORY_COLUMNS):
    """(trajectory columns (TRAJECTORY_COLUMNS, or `columns`), obstacles as
    rows of OBSTACLE_COLUMNS, the run's mean error)."""
    folder = Path(folder)
    trajectory = read_columns(folder / "trajectory.csv", columns)
    t = trajectory["t_s"]
    if len(t) < 2 or np.any(np.diff(t) <= 0):
        raise InputError("%s: needs at least two rows with increasing t_s" % (folder / "trajectory.csv"))
    if t[0] != 0:
        raise InputError("%s: t_s must start at 0, the time obstacles.csv refers to" % (folder / "trajectory.csv"))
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


class Lattice:
    """Nodes centre_k + h (i, j), |i|, |j| <= N, the centre the reference at
    t_k, and which nodes are free at a step."""

    def __init__(self, trajectory, obstacles, safety_radius, grid_m, ref_x, ref_y, lower=False):
        self.h = grid_m
        # --lower: a node stands for every point within `slack` of it.
        self.slack = grid_m / math.sqrt(2) if lower else 0.0
        self.margin = 2 * (safety_radius + (obstacles[:, 4].max() if len(obstacles) else 0.0))
        self.start = (float(trajectory["x"][0]), float(trajectory["y"][0]))
        self.ref_x, self.ref_y = ref_x, ref_y
        # A robot that starts off the reference first has to close that gap.
        lead = max(abs(self.start[0] - ref_x[0]), abs(self.start[1] - ref_y[0]))
        self.N = int(math.ceil((self.margin + lead) / grid_m))
        self.offsets = grid_m * np.arange(-self.N, self.N + 1)
        self.error = np.maximum(np.hypot(self.offsets[:, None], self.offsets[None, :]) - self.slack, 0.0)
        self.obstacles = [(o[0], o[1], o[3] * math.cos(o[2]), o[3] * math.sin(o[2]),
                           safety_radius + o[4] - self.slack) for o in obstacles]

    def free(self, k, t):
        """Nodes at step k (time t) no closer than the reach to an obstacle's centre."""
        xs, ys = self.ref_x[k] + self.offsets, self.ref_y[k] + self.offsets
        free = np.ones((len(xs), len(ys)), bool)
        for x, y, vx, vy, r in self.obstacles:
            cx, cy = x + vx * t, y + vy * t
            # Only the obstacle's bounding square can be forbidden.
            i = slice(np.searchsorted(xs, cx - r), np.searchsorted(xs, cx + r, "right"))
            j = slice(np.searchsorted(ys, cy - r), np.searchsorted(ys, cy + r, "right"))
            free[i, j] &= (xs[i, None] - cx) ** 2 + (ys[None, j] - cy) ** 2 >= r * r
        return free


def move_rows(shift_x, shift_y, radius):
    """The predecessors of a node, (A, B) cells away on the lattice of the step
    before: rows (A, lo, hi) with lo <= B <= hi, exactly those with
    |(A, B) - shift| <= radius, shift the reference's displacement in cells."""
    limit = radius ** 2 * (1 + DISC_TOLERANCE)
    a = np.arange(math.floor(shift_x - radius), math.ceil(shift_x + radius) + 1)
    b = np.arange(math.floor(shift_y - radius), math.ceil(shift_y + radius) + 1)
    inside = (a[:, None] - shift_x) ** 2 + (b[None, :] - shift_y) ** 2 <= limit
    # A disc meets each row in one run of cells.
    return [(int(A), int(b[row][0]), int(b[row][-1])) for A, row in zip(a, inside) if row.any()]


def solve(lattice, times, max_speed, dt, progress):
    """Least-cost path: (lattice indices (i, j) for steps 1 .. K-1, least cost)."""
    n, h = len(lattice.offsets), lattice.h
    step = max_speed * dt + 2 * lattice.slack
    sx, sy = lattice.start
    # The start is the only node at t_0, so step 1 is the disc around it.
    first = max_speed * dt + lattice.slack
    reach = ((lattice.ref_x[1] + lattice.offsets[:, None] - sx) ** 2 +
             (lattice.ref_y[1] + lattice.offsets[None, :] - sy) ** 2 <= first ** 2 * (1 + DISC_TOLERANCE))
    start_cost = math.hypot(sx - lattice.ref_x[0], sy - lattice.ref_y[0]) * dt
    cost = np.where(reach & lattice.free(1, times[1]), start_cost + lattice.error * dt, np.inf)
    moves = [move_rows((lattice.ref_x[k] - lattice.ref_x[k - 1]) / h, (lattice.ref_y[k] - lattice.ref_y[k - 1]) / h,
                       step / h) for k in range(2, len(times))]
    P = max((max(abs(A), abs(lo), abs(hi)) for rows in moves for A, lo, hi in rows), default=0)
    padded = np.full((n + 2 * P, n + 2 * P), np.inf)
    back = []
    shown = -1
    for k in range(1, len(times)):
        if k > 1:
            rows = moves[k - 2]
            padded[P:P + n, P:P + n] = cost
            # window[w - 1][:, j]: the least cost in columns j .. j + w - 1,
            # at[w - 1] which of them; each row of the disc then costs one
            # look-up instead of a minimum over its width.
            window, at = [padded], [np.zeros(padded.shape, np.uint8)]
            for w in range(2, max(hi - lo for _, lo, hi in rows) + 2):
                better = padded[:, w - 1:] < window[-1][:, :-1]
                window.append(np.where(better, padded[:, w - 1:], window[-1][:, :-1]))
                at.append(np.where(better, np.uint8(w - 1), at[-1][:, :-1]))
            best = np.full((n, n), np.inf)
            # Kept for all K steps, so a byte for the disc's row and one for the cell in it.
            row_of, arg_of = np.zeros((n, n), np.uint8), np.zeros((n, n), np.uint8)
            for r, (A, lo, hi) in enumerate(rows):
                i, j = slice(P + A, P + A + n), slice(P + lo, P + lo + n)
                candidate = window[hi - lo][i, j]
                better = candidate < best
                np.copyto(best, candidate, where=better)
                np.copyto(row_of, r, where=better)
                np.copyto(arg_of, at[hi - lo][i, j], where=better)
            back.append((rows, row_of, arg_of))
            cost = np.where(lattice.free(k, times[k]), best + lattice.error * dt, np.inf)
        if not np.isfinite(cost).any():
            raise InfeasibleError("no collision-free lattice path: every node reachable at t = %.2f s is closer "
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
    for rows, row_of, arg_of in reversed(back):
        A, lo, _ = rows[row_of[node]]
        node = (node[0] + A, node[1] + lo + int(arg_of[node]))
        path.append(node)
    return path[::-1], float(cost.min())


def plot(path, run_dir, trajectory, obstacles, safety_radius, bound, times, run_error):
    run_name = Path(run_dir).resolve().name
    t, x, y = trajectory["t_s"], trajectory["x"], trajectory["y"]
    span_x = np.concatenate([x, trajectory["ref_x"], bound["x"], obstacles[:, 0]])
    span_y = np.concatenate([y, trajectory["ref_y"], bound["y"], obstacles[:, 1]])
    xlim, ylim = (span_x.min() - 1, span_x.max() + 1), (span_y.min() - 1, span_y.max() + 1)
    # The map keeps equal aspect, so its height follows its ~8 in width.
    map_height = min(max(8 * (ylim[1] - ylim[0]) / (xlim[1] - xlim[0]), 3.0), 10.0)
    fig, (ax, ax_error) = plt.subplots(2, 1, figsize=(11, map_height + 3.6), layout="constrained",
                                       gridspec_kw=dict(height_ratios=[map_height, 2.8]))
    data = plot_run.RunData(run_dir)
    plot_run.draw_reference(ax, data)
    ax.plot(x, y, color="tab:blue", lw=1.2, label="run (true)")
    ax.plot(bound["x"], bound["y"], color="tab:red", lw=1.2, label="bound path")
    k = int(np.argmax(bound["error"]))
    ax.plot(bound["x"][k], bound["y"][k], "x", color="tab:red", ms=8,
            label="bound's largest error: %.3f m, %.1f s" % (bound["error"][k], times[k]))
    plot_run.draw_obstacles(ax, data, 0.0)
    # The margin the bound keeps: what makes a static obstacle on the
    # reference cost error even to an ideal robot.
    static = [(ox, oy, radius) for ox, oy, _, speed, radius in obstacles if speed == 0]
    for ox, oy, radius in static:
        ax.add_patch(Circle((ox, oy), radius + safety_radius, fill=False, ls="--", color="0.3", lw=0.8))
    plot_run.legend_proxies(ax, data)
    if static:
        ax.plot([], [], "--", color="0.3", lw=0.8, label="+ safety radius %.2f m" % safety_radius)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    plot_run.finish_map(ax, "map")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.suptitle("%s: mean position error, run %.4f m; best achievable (bound) %.4f m" % (
        run_name, run_error, bound["mean"]))
    ax_error.plot(t, np.hypot(x - trajectory["ref_x"], y - trajectory["ref_y"]), color="tab:blue", lw=1,
                  label="run, mean %.4f m" % run_error)
    ax_error.plot(times, bound["error"], color="tab:red", lw=1, label="bound, mean %.4f m" % bound["mean"])
    ax_error.set_xlabel("t (s)")
    ax_error.set_ylabel("position error (m)")
    ax_error.set_xlim(0, t[-1])
    ax_error.set_ylim(bottom=0)
    ax_error.grid(alpha=0.3)
    ax_error.set_title("position error against time", fontsize=10)
    ax_error.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    plot_run.save(fig, path)  # bbox "tight" takes in the legends beside the axes


def run_parser(doc):
    """A parser with the options every script on one run folder takes: the
    folder, --out, and the robot's --safety-radius and --max-speed."""
    parser = argparse.ArgumentParser(description=doc.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run folder written by ugv_sim or ugv_merge")
    parser.add_argument("--out", type=Path, help="output folder (default RUN_DIR)")
    parser.add_argument("--safety-radius", type=float, default=0.54, help="m (default %(default)s)")
    parser.add_argument("--max-speed", type=float, default=1.0, help="m/s (default %(default)s)")
    return parser


def parse_args():
    parser = run_parser(__doc__)
    parser.add_argument("--grid-m", type=float, default=0.0125, help="lattice spacing, m (default %(default)s)")
    parser.add_argument("--step-s", type=float, default=0.2, help="time step, s (default %(default)s)")
    parser.add_argument("--lower", action="store_true",
                        help="the provable lower side of the bound instead of the lattice estimate")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args()
    for option in ("safety_radius", "max_speed", "grid_m", "step_s"):
        value = getattr(args, option)
        if not (math.isfinite(value) and value > 0):
            parser.error("--%s must be a positive number (got %s)" % (option.replace("_", "-"), value))
    # Back-pointers index the disc's rows and cells in a byte each (up to 2R + 1 of
    # them); below one cell a robot on a fixed reference could not move at all.
    # --lower widens the disc by sqrt 2 cells (the slack of both ends).
    cells = args.max_speed * args.step_s / args.grid_m + (math.sqrt(2) if args.lower else 0.0)
    if not 1 <= cells * (1 + DISC_TOLERANCE) < 128:
        parser.error("--max-speed x --step-s must be 1 to 127 grid cells (--grid-m); it is %g" % cells)
    return args


def main():
    args = parse_args()
    out = args.out or args.run_dir
    started = time.monotonic()
    try:
        trajectory, obstacles, run_error = read_run(args.run_dir)
        t = trajectory["t_s"]
        times = args.step_s * np.arange(int(math.floor(t[-1] / args.step_s + DISC_TOLERANCE)) + 1)
        if len(times) < 2:
            raise InputError("--step-s %g: the run (%.2f s) is shorter than one step" % (args.step_s, t[-1]))
        ref_x, ref_y = np.interp(times, t, trajectory["ref_x"]), np.interp(times, t, trajectory["ref_y"])
        lattice = Lattice(trajectory, obstacles, args.safety_radius, args.grid_m, ref_x, ref_y, args.lower)
        nodes, cost = solve(lattice, times, args.max_speed, args.step_s, not args.quiet)
    except InputError as error:
        print("tracking_bound.py: error: %s" % error, file=sys.stderr)
        sys.exit(2)
    except InfeasibleError as error:
        print("tracking_bound.py: %s" % error, file=sys.stderr)
        sys.exit(1)
    elapsed = time.monotonic() - started
    i, j = np.array(nodes).T
    x = np.append(lattice.start[0], ref_x[1:] + lattice.offsets[i])
    y = np.append(lattice.start[1], ref_y[1:] + lattice.offsets[j])
    errors = np.append(math.hypot(x[0] - ref_x[0], y[0] - ref_y[0]), lattice.error[i, j])
    if np.isin([0, len(lattice.offsets) - 1], np.concatenate([i, j])).any():
        print("tracking_bound.py: warning: the best path touches the lattice's edge (%.2f m from the reference), "
              "so a wider lattice might lower the bound" % (lattice.N * args.grid_m), file=sys.stderr)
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
                      "grid_nodes": [len(lattice.offsets)] * 2, "compute_s": round(elapsed, 2),
                      "kind": "lower" if args.lower else "estimate",
                      "note": ("provable lower side: the least error sampled at the step times of any holonomic "
                               "path at max_speed that keeps the safety radius then is at least this")
                      if args.lower else
                      ("estimate from a holonomic relaxation on a lattice moving with the reference, not "
                       "a proof; the lattice biases it upward, less as grid_m shrinks")},
            "run": {"mean_position_error_m": run_error, "excess_m": run_error - bound["mean"]},
            "parameters": {"safety_radius_m": args.safety_radius, "max_speed_mps": args.max_speed,
                           "grid_m": args.grid_m, "step_s": args.step_s, "margin_m": float(lattice.margin)},
        }
        with open(out / "bound.yaml", "w") as f:
            yaml.safe_dump(summary, f, sort_keys=False)
        plot(out / "bound.png", args.run_dir, trajectory, obstacles, args.safety_radius,
             bound, times, run_error)
    except OSError as error:
        print("tracking_bound.py: error: cannot write %s (%s)" % (error.filename, error.strerror), file=sys.stderr)
        sys.exit(2)
    print("mean position error: run %.4f m, bound %.4f m, excess %.4f m (%d x %d nodes, %d steps, %.1f s); "
          "%s" % (run_error, bound["mean"], run_error - bound["mean"], len(lattice.offsets), len(lattice.offsets),
                  len(times), elapsed, out / "bound.yaml"))


if __name__ == "__main__":
    main()
