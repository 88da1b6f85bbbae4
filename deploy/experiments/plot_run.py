#!/usr/bin/python3
"""Plots of one run folder (trajectory.csv, obstacles.csv, predictions.csv,
metrics.yaml), the counterparts of the paper's single-run figures:

  trajectory.png  path, reference, static obstacles, moving-obstacle tracks
  snapshots.png   the robot, its predicted horizon and the obstacles at the
                  moments of avoidance (closest approach to each obstacle it
                  passed) and at the end
  states.png      x, y, theta against time: actual, measured (x = r cos a,
                  y = r sin a, at the reading's generation time), estimated
  inputs.png      v and omega against time
  channel.png     delay and loss of both links, first 100 slots
  run.gif         animation: robot, predicted horizon, obstacles, reference

  deploy/experiments/plot_run.py RUN_DIR [--out DIR] [--no-gif]
"""
import argparse
import math
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402

DPI = 100
GIF_DPI = 80
ROBOT_RADIUS = 0.34    # robot.radius_m of the paper's scenarios
SAFETY_RADIUS = 0.54   # robot.safety_radius_m
AVOIDANCE_CLEARANCE_M = 0.5  # an obstacle passed closer than this was avoided
REF, TRUE, EST, MEAS, PRED = "0.55", "tab:blue", "tab:orange", "tab:green", "tab:red"


class RunData:
    """A run folder's per-slot data."""

    def __init__(self, folder):
        folder = Path(folder)
        self.name = folder.name
        self.metrics = common.read_metrics(folder)
        self.t = common.read_csv(folder / "trajectory.csv")
        self.time = self.t["t_s"]
        self.ts = self.time[1] - self.time[0]
        o = common.read_csv(folder / "obstacles.csv")
        self.obstacles = [dict(zip(o, values)) for values in zip(*o.values())]
        self.predictions = {}
        if (folder / "predictions.csv").exists():
            p = common.read_csv(folder / "predictions.csv")
            for slot, x, y in zip(p["slot"], p["x"], p["y"]):
                self.predictions.setdefault(int(slot), []).append((x, y))
        counts = {True: 0, False: 0}
        self.names = []  # the paper's SO n / MO n, in the scenario's order
        for o in self.obstacles:
            moving = o["speed"] > 0
            counts[moving] += 1
            self.names.append("%s%d" % ("MO" if moving else "SO", counts[moving]))

    @property
    def title(self):
        return "%s, %s, seed %s" % (self.metrics["run"]["scenario"], self.metrics["controller"]["algorithm"],
                                    self.metrics["run"]["seed"])

    def obstacles_at(self, time_s):
        """(x, y, radius, moving) of every obstacle at time_s."""
        return [(o["x"] + time_s * o["speed"] * math.cos(o["heading"]),
                 o["y"] + time_s * o["speed"] * math.sin(o["heading"]), o["radius"], o["speed"] > 0)
                for o in self.obstacles]

    def clearance(self, slot, index):
        x, y, r, _ = self.obstacles_at(self.time[slot])[index]
        return math.hypot(self.t["x"][slot] - x, self.t["y"][slot] - y) - ROBOT_RADIUS - r


def draw_obstacles(ax, data, time_s, tracks=True):
    """Obstacles at time_s (static grey, moving purple) and, with `tracks`, the
    moving ones' whole tracks over the run (dotted, arrow at the end)."""
    end = data.time[-1]
    for x, y, r, moving in data.obstacles_at(time_s):
        ax.add_patch(Circle((x, y), r, color="tab:purple" if moving else "0.3", alpha=0.8, zorder=3))
    if tracks:
        for o, name, (x0, y0, _, moving), (x1, y1, _, _) in zip(data.obstacles, data.names, data.obstacles_at(0),
                                                                 data.obstacles_at(end)):
            ax.annotate(name, (x0, y0), (4, 4), textcoords="offset points", fontsize=7)
            if moving:
                ax.plot([x0, x1], [y0, y1], ":", color="tab:purple", lw=1)
                ax.annotate("", (x1, y1), (x1 - 0.3 * math.cos(o["heading"]), y1 - 0.3 * math.sin(o["heading"])),
                            arrowprops=dict(arrowstyle="->", color="tab:purple"))


def draw_reference(ax, data):
    """The reference path, or its goal if it is a point."""
    if len(set(zip(data.t["ref_x"], data.t["ref_y"]))) == 1:
        ax.plot(data.t["ref_x"][0], data.t["ref_y"][0], "*", color="k", ms=10, label="goal")
    else:
        ax.plot(data.t["ref_x"], data.t["ref_y"], "--", color=REF, lw=1, label="reference")


def draw_robot(ax, data, slot):
    x, y, theta = data.t["x"][slot], data.t["y"][slot], data.t["theta"][slot]
    ax.add_patch(Circle((x, y), ROBOT_RADIUS, fill=False, color=TRUE, lw=1.5, zorder=4))
    ax.add_patch(Circle((x, y), SAFETY_RADIUS, fill=False, color=TRUE, ls="--", lw=0.8, zorder=4))
    ax.plot([x, x + ROBOT_RADIUS * math.cos(theta)], [y, y + ROBOT_RADIUS * math.sin(theta)], color=TRUE, lw=1.5)
    path = data.predictions.get(slot, [])
    if path:
        ax.plot([p[0] for p in path], [p[1] for p in path], ".-", color=PRED, lw=1, ms=4, zorder=5,
                label="predicted horizon")


def legend_proxies(ax, data):
    """Legend entries for the kinds of obstacle the run has."""
    kinds = {o["speed"] > 0 for o in data.obstacles}
    if False in kinds:
        ax.plot([], [], "o", color="0.3", label="static obstacle")
    if True in kinds:
        ax.plot([], [], "o", color="tab:purple", label="moving obstacle")


def plot_trajectory(data, path):
    fig, ax = plt.subplots(figsize=(8.6, 6.0))
    draw_reference(ax, data)
    ax.plot(data.t["est_x"], data.t["est_y"], color=EST, lw=0.8, label="UGV (estimated)")
    ax.plot(data.t["x"], data.t["y"], color=TRUE, lw=1.2, label="UGV (true)")
    draw_obstacles(ax, data, 0.0)
    for slot in avoidance_moments(data):
        ax.plot(data.t["x"][slot], data.t["y"][slot], "x", color="k", ms=7)
    ax.plot([], [], "x", color="k", label="moments of avoidance")
    legend_proxies(ax, data)
    ax.plot([], [], ":", color="tab:purple", label="moving obstacle's track")
    ax.plot(0, 0, "^", color="k", label="beacon (sensor)")
    set_map_limits(ax, data, obstacles=True)
    finish_map(ax, "Trajectory: " + data.title)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1))
    fig.tight_layout()
    save(fig, path)


def set_map_limits(ax, data, margin=1.0, obstacles=False):
    """Limits around the reference and the path and, with `obstacles`, the
    obstacles' start positions (the rest of their tracks is clipped)."""
    start = data.obstacles_at(0) if obstacles else []
    xs = data.t["x"] + data.t["ref_x"] + [o[0] for o in start]
    ys = data.t["y"] + data.t["ref_y"] + [o[1] for o in start]
    ax.set_xlim(min(xs) - margin, max(xs) + margin)
    ax.set_ylim(min(ys) - margin, max(ys) + margin)


def finish_map(ax, title):
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)


def avoidance_moments(data, limit=5):
    """Slots of the closest approaches to obstacles: for every stretch of time
    in which an obstacle is closer than AVOIDANCE_CLEARANCE_M, its slot of
    least clearance; the `limit` closest, in time order."""
    moments = []
    for i in range(len(data.obstacles)):
        best = None
        for k in range(len(data.time)):
            c = data.clearance(k, i)
            if c < AVOIDANCE_CLEARANCE_M and (best is None or c < best[0]):
                best = (c, k)
            elif c >= AVOIDANCE_CLEARANCE_M and best is not None:
                moments.append(best)
                best = None
        if best is not None:
            moments.append(best)
    return sorted(k for _, k in sorted(moments)[:limit])


def plot_snapshots(data, path):
    slots = avoidance_moments(data) + [len(data.time) - 1]
    if len(slots) < 3:
        slots = [0] + slots
    columns = 3
    rows = math.ceil(len(slots) / columns)
    height = 3.4 * rows + 0.9  # inches; the bottom 0.6 hold the legend
    fig, axes = plt.subplots(rows, columns, figsize=(10, height), squeeze=False)
    for ax, slot in zip(axes.flat, slots):
        x, y = data.t["x"][slot], data.t["y"][slot]
        draw_reference(ax, data)
        ax.plot(data.t["x"][:slot + 1], data.t["y"][:slot + 1], color=TRUE, lw=1.2, label="UGV path so far")
        draw_obstacles(ax, data, data.time[slot], tracks=False)
        draw_robot(ax, data, slot)
        near = min(range(len(data.obstacles)), key=lambda i: data.clearance(slot, i)) if data.obstacles else None
        label = " (%s, clearance %.2f m)" % (data.names[near], data.clearance(slot, near)) if near is not None else ""
        if slot == len(data.time) - 1:
            label = " (end)"
        ax.set_xlim(x - 2, x + 2)
        ax.set_ylim(y - 2, y + 2)
        finish_map(ax, "t = %.2f s%s" % (data.time[slot], label))
        ax.title.set_fontsize(8)
    for ax in list(axes.flat)[len(slots):]:
        ax.axis("off")
    ax = axes.flat[0]
    ax.plot([], [], "-", color=TRUE, label="robot body / safety radius (dashed)")
    legend_proxies(ax, data)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    fig.legend(unique.values(), unique.keys(), loc="lower center", ncol=3, fontsize=8)
    fig.suptitle("Snapshots: " + data.title, fontsize=10)
    fig.tight_layout(rect=(0, 0.6 / height, 1, 1 - 0.3 / height))
    save(fig, path)


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def unwrapped(values):
    """Continuous angle series (rad)."""
    out = values[:1]
    for a, b in zip(values, values[1:]):
        out.append(out[-1] + wrap(b - a))
    return out


def near(values, reference):
    """Angles (deg) within 180 deg of the (unwrapped) reference; the line is
    broken where the difference passes +-180 deg (the robot turned round)."""
    out = []
    for v, r in zip(values, reference):
        a = math.degrees(r + wrap(v - r))
        out.append(float("nan") if out and abs(a - out[-1]) > 180 else a)
    return out


def plot_states(data, path):
    t = data.t
    measured = [(k, r * math.cos(a), r * math.sin(a)) for k, r, a in
                zip(t["meas_slot"], t["meas_range"], t["meas_bearing"]) if k is not None]
    ref_theta = unwrapped(t["ref_theta"])
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    series = [("x (m)", t["ref_x"], t["x"], t["est_x"], [m[1] for m in measured]),
              ("y (m)", t["ref_y"], t["y"], t["est_y"], [m[2] for m in measured]),
              ("θ (deg)", [math.degrees(v) for v in ref_theta], near(t["theta"], ref_theta),
               near(t["est_theta"], ref_theta), None)]
    for ax, (label, ref, true, est, meas) in zip(axes, series):
        ax.plot(data.time, ref, "--", color=REF, lw=1, label="reference")
        if meas is not None:
            ax.plot([m[0] * data.ts for m in measured], meas, ".", color=MEAS, ms=2, alpha=0.5,
                    label="measured: r cos α, r sin α (at generation time)")
        ax.plot(data.time, true, color=TRUE, lw=1.2, label="actual")
        ax.plot(data.time, est, color=EST, lw=1, ls="-.", label="estimated (EKF)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[2].text(0.01, 0.04, "θ has no measurement; shown within ±180° of the reference", transform=axes[2].transAxes, fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Actual, measured and estimated states: " + data.title, fontsize=10)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="upper center", ncol=4, fontsize=8,
               bbox_to_anchor=(0.5, 0.965))
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    save(fig, path)


def plot_inputs(data, path):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    top.plot(data.time, data.t["v"], color=TRUE, lw=1)
    top.set_ylabel("v (m/s)")
    bottom.plot(data.time, [math.degrees(w) for w in data.t["omega"]], color=TRUE, lw=1)
    bottom.set_ylabel("ω (deg/s)")
    bottom.set_xlabel("time (s)")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    fig.suptitle("Applied longitudinal velocity and yaw rate: " + data.title, fontsize=10)
    fig.tight_layout()
    save(fig, path)


def plot_channel(data, path, slots=100):
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    links = [("S→C", "s2c", "sensor_to_controller"), ("C→A", "c2a", "controller_to_actuator")]
    for ax, (name, prefix, key) in zip(axes, links):
        dropped = data.t[prefix + "_dropped"][:slots]
        delay = data.t[prefix + "_delay"][:slots]
        k = range(len(dropped))
        ok = [i for i in k if not dropped[i]]
        lost = [i for i in k if dropped[i]]
        ax.vlines(ok, 0, [delay[i] for i in ok], color="tab:blue", lw=2, label="delivered: delay")
        ax.plot(ok, [delay[i] for i in ok], "o", color="tab:blue", ms=3)
        top = max(delay) + 1
        ax.vlines(lost, 0, top, color="tab:red", lw=2, label="lost (no delay)")
        ax.plot(lost, [top] * len(lost), "x", color="tab:red", ms=5)
        link = data.metrics["channel"][key]
        ax.set_title("%s: %d of %d lost in the first %d slots (whole run: PER %.3f, analytical %.3f)" % (
            name, len(lost), len(dropped), len(dropped), link["packet_error_rate"],
            link["analytical_packet_error_rate"]), fontsize=9)
        ax.set_ylabel("delay (slots of %g ms)" % (1000 * data.ts))
        ax.set_ylim(-0.3, top + 0.6)
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("slot (time step)")
    fig.suptitle("Delay and packet-loss sequences: " + data.title, fontsize=10)
    fig.tight_layout()
    save(fig, path)


def animate(data, path, frames=150, fps=10):
    """run.gif: every len/frames-th slot, robot, predicted horizon, obstacles,
    reference, path so far."""
    step = max(1, len(data.time) // frames)
    slots = list(range(0, len(data.time), step))
    fig, ax = plt.subplots(figsize=(5.5, 6.2))

    def frame(slot):
        ax.clear()
        draw_reference(ax, data)
        ax.plot(data.t["x"][:slot + 1], data.t["y"][:slot + 1], color=TRUE, lw=1, label="UGV path")
        draw_obstacles(ax, data, data.time[slot], tracks=False)
        draw_robot(ax, data, slot)
        legend_proxies(ax, data)
        set_map_limits(ax, data)
        finish_map(ax, "%s   t = %5.2f s" % (data.title, data.time[slot]))
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3)
        fig.subplots_adjust(bottom=0.2)

    animation = FuncAnimation(fig, frame, frames=slots)
    animation.save(path, writer=PillowWriter(fps=fps), dpi=GIF_DPI)
    plt.close(fig)
    print("wrote", path, flush=True)


def save(fig, path):
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    print("wrote", path, flush=True)


def make_plots(folder, out, gif=True):
    """Every single-run plot of `folder` into `out`; returns the files."""
    data = RunData(folder)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    plots = [("trajectory.png", plot_trajectory), ("snapshots.png", plot_snapshots), ("states.png", plot_states),
             ("inputs.png", plot_inputs), ("channel.png", plot_channel)]
    if gif:
        plots.append(("run.gif", animate))
    for name, plot in plots:
        plot(data, out / name)
    return [out / name for name, _ in plots]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path, help="a folder written by ugv_sim or run_scenario.sh")
    parser.add_argument("--out", type=Path, help="where the plots go (default RUN_DIR/plots)")
    parser.add_argument("--no-gif", action="store_true", help="skip the animation (the slowest plot)")
    args = parser.parse_args()
    make_plots(args.run_dir, args.out or args.run_dir / "plots", gif=not args.no_gif)


if __name__ == "__main__":
    main()
