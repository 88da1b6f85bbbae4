#!/usr/bin/python3
"""Experiments 1 and 2 of the paper: circle and eight tracking with static and
moving obstacles under the nominal channel, for the paper's MPC (mpc) and the
baselines mpc_basic [mao2020robust], pid [8104807] and lqr [nguyen2015packet],
plus mpc_basic_guided (mpc_basic with this project's route planner, detour
guide and motion primitives) and the ablation pid_ekf / lqr_ekf (pid and lqr
localised by the paper's compensator + EKF instead of raw readings). Each
configuration also runs on the same references without any obstacle, where
no method has to leave the reference and the ranking is one of tracking alone.
PID's and LQR's gains come from tune_methods.py (other scenarios and seeds,
the same budget as the MPC's weights).

Writes to --out (default results/compare_methods/): table.csv (every
configuration, with and without obstacles), table.md (ours beside the
paper's Tables "Experiment 1/2", with the collision-aware figures: runs with
a collision, collision slots per run, the mean error over the collision-free
runs), table_no_obstacles.md, table_summary.md (the README's table: per
method, the error with and without obstacles, the runs with a collision and
the error over the collision-free ones), boxplots.png (per-slot Euclidean
error and processing time per method, the paper's Fig. "box plots"),
trajectories_<scenario>.png (seed 1 of every method, the paper's "comparing
of the performance of different methods"), and <scenario>_mpc/ with the
single-run plots of mpc, seed 1 (plot_run.py). Runs are in runs/<run id>/,
one row each in index.csv (a campaign, campaign.py).
"""
import itertools
import statistics
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
import paper  # noqa: E402
import plot_run  # noqa: E402

SCENARIOS = ("circle", "eight")
# configuration -> --set overrides
CONFIGS = {
    "mpc": ("controller.algorithm=mpc",),
    "mpc_basic": ("controller.algorithm=mpc_basic",),
    "mpc_basic_guided": ("controller.algorithm=mpc_basic_guided",),
    "pid": ("controller.algorithm=pid",),
    "lqr": ("controller.algorithm=lqr",),
    "pid_ekf": ("controller.algorithm=pid", "controller.baseline_estimator=ekf"),
    "lqr_ekf": ("controller.algorithm=lqr", "controller.baseline_estimator=ekf"),
}
METHODS = tuple(CONFIGS)
PLOTTED = ("mpc", "mpc_basic", "pid", "lqr")  # the paper's four, in the box plots and trajectory maps
PAPER_NAME = {"mpc": "This paper", "mpc_basic": "MPC [mao2020robust]", "pid": "PID [8104807]",
              "lqr": "LQR [nguyen2015packet]", "mpc_basic_guided": "mpc_basic + our guidance",
              "pid_ekf": "PID + our EKF", "lqr_ekf": "LQR + our EKF"}
NO_OBSTACLES = ("obstacles.static=[]", "obstacles.moving=[]")
OBSTACLE_SETTINGS = {"": (), " free": NO_OBSTACLES}  # label suffix -> overrides
PAPER = paper.METHODS
QUICK_DURATION_S = 30  # the reference keeps its 50 s period: the first 60 % of the path


def runs_for(args):
    duration = QUICK_DURATION_S if args.quick else None
    extra = ("duration_s=%g" % duration,) if duration else ()
    return [common.Run("%s %s%s" % (scenario, method, suffix), scenario, seed,
                       CONFIGS[method] + extra + obstacles)
            for suffix, obstacles in OBSTACLE_SETTINGS.items()
            for scenario in SCENARIOS for method in METHODS for seed in range(1, args.seeds + 1)]


def tables(args, runs, folders):
    rows, markdown, free_markdown = [], [], []
    summary = {}  # (scenario, method) -> the summary row's cells, with obstacles first
    for suffix, scenario, method in itertools.product(OBSTACLE_SETTINGS, SCENARIOS, METHODS):
        group = [r for r in runs if r.label == "%s %s%s" % (scenario, method, suffix)]
        m = [common.read_metrics(folders[r]) for r in group]
        value = lambda key, scale=1.0: [scale * common.metric(x, key) for x in m]  # noqa: E731
        collisions = value("safety.collisions")
        clearance = value("safety.min_clearance_m", 100)
        errors = value("tracking.mean_position_error_m", 100)
        clean = [e for e, c in zip(errors, collisions) if c == 0]
        paper = PAPER.get((scenario, method), ("—", "—", "—", "—"))
        row = {"scenario": scenario, "obstacles": "none" if suffix else "all", "method": method,
               "seeds": len(group)}
        for name, key, scale in [("solve_median_ms", "controller.solve_ms.median", 1),
                                 ("solve_mean_ms", "controller.solve_ms.mean", 1),
                                 ("position_error_cm", "tracking.mean_position_error_m", 100),
                                 ("heading_error_deg", "tracking.mean_heading_error_deg", 1),
                                 ("heading_increment_error_deg", "tracking.mean_heading_increment_error_deg", 1)]:
            row[name + "_mean"], row[name + "_std"] = common.mean_std(value(key, scale))
        row.update({"position_error_cm_median": statistics.median(errors),
                    "position_error_cm_worst": max(errors),
                    "collision_free_runs": len(clean),
                    "collision_free_error_cm_median": statistics.median(clean) if clean else "",
                    "collision_slots": int(sum(collisions)), "runs_with_collisions": sum(c > 0 for c in collisions),
                    "collision_slots_per_run": sum(collisions) / len(collisions),
                    "min_clearance_cm": min(clearance), "paper_time_ms": paper[0], "paper_error_cm": paper[1],
                    "paper_heading_deg": paper[2], "paper_collision_avoidance": paper[3]})
        rows.append(row)
        name, error_cell = "`%s` (%s)" % (method, PAPER_NAME[method]), common.median_worst(errors, 2)
        cells = summary.setdefault((scenario, method), [scenario, name])
        if suffix:
            cells.append(error_cell)
            free_markdown.append([scenario, name, error_cell, common.pm(errors, 2),
                                  common.pm(value("tracking.mean_heading_error_deg"), 2),
                                  common.pm(value("estimation.position_rmse_m", 100), 2)])
            continue
        collided = "%d of %d" % (sum(c > 0 for c in collisions), len(collisions))
        clean_cell, rmse_cell = common.median_worst(clean, 2), common.pm(value("estimation.position_rmse_m", 100), 2)
        cells += [error_cell, collided, clean_cell, rmse_cell]
        markdown.append([scenario, name,
                         common.pm(value("controller.solve_ms.median"), 4),
                         common.pm(value("controller.solve_ms.mean"), 4), "%s" % paper[0],
                         error_cell, "%s" % paper[1], collided,
                         "%.0f" % (sum(collisions) / len(collisions)), clean_cell,
                         common.pm(value("tracking.mean_heading_error_deg"), 2),
                         common.pm(value("tracking.mean_heading_increment_error_deg"), 3), "%s" % paper[2],
                         paper[3], "%.1f" % min(clearance), rmse_cell])
    header = ["scenario", "method", "time/step median (ms)", "time/step mean (ms)", "paper multi-core time (ms)",
              "mean Euclidean error, median (worst) (cm)", "paper (cm)", "runs with a collision",
              "collision slots per run", "error over collision-free runs, median (worst) (cm)",
              "mean abs heading error (deg)", "mean heading-increment error (deg)", "paper step heading error (deg)",
              "paper collision avoidance", "min clearance, worst seed (cm)", "estimate RMSE (cm)"]
    free_header = ["scenario", "method", "mean Euclidean error, median (worst) (cm)", "mean ± std (cm)",
                   "mean abs heading error (deg)", "estimate RMSE (cm)"]
    notes = ["Ours: median and worst (mean ± std where so marked) over seeds 1–%d%s; `ugv_sim`%s." % (
                 args.seeds, ", %g s runs (--quick)" % QUICK_DURATION_S if args.quick else "",
                 " via deploy/run_scenario.sh" if args.distributed else ""),
             "Time per step: the controller's compute per slot (one thread, wall clock) — per-run median and mean.",
             "Heading: the paper's 'step heading error' compares with the mean absolute wrapped heading error "
             "(see docs/results.md); the heading-increment error |Δθ − Δθ_ref| is bounded by ω_max·Ts ≈ 1.4° "
             "per step and cannot reach the paper's 2–4.8°.",
             "A collision is a slot with negative clearance; PID and LQR do not avoid obstacles (paper: NA). "
             "The error over collision-free runs leaves out every run that touched an obstacle (— if none is left).",
             "Estimate RMSE: the controller's position estimate against the truth (the baselines' raw localisation, "
             "or the EKF for mpc and the *_ekf ablation)."]
    common.write_tables(args.out, rows, "Experiments 1 and 2: methods compared", header, markdown, notes)
    common.write_markdown(args.out / "table_no_obstacles.md", "The same references without any obstacle",
                          free_header, free_markdown, notes[:1])
    summary_header = ["scenario", "method", "mean error, median (worst) (cm)", "runs with a collision",
                      "error over collision-free runs, median (worst) (cm)", "estimate RMSE (cm)",
                      "without obstacles: mean error, median (worst) (cm)"]
    common.write_markdown(args.out / "table_summary.md", "Methods compared: with and without obstacles",
                          summary_header, [summary[key] for key in itertools.product(SCENARIOS, METHODS)],
                          [notes[0], notes[3]])


def boxplots(args, runs, folders):
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    for column, scenario in enumerate(SCENARIOS):
        errors, times = [], []
        for method in PLOTTED:
            group = [folders[r] for r in runs if r.label == "%s %s" % (scenario, method)]
            errors.append([e for f in group for e in common.position_errors_cm(f)])
            times.append([max(t, 1e-4) for f in group for t in common.compute_times_ms(f)])
        for row, (data, label, log) in enumerate([(errors, "Euclidean distance error (cm)", False),
                                                  (times, "processing time per step (ms)", True)]):
            ax = axes[row][column]
            ax.boxplot(data, labels=PLOTTED, showfliers=True, flierprops=dict(markersize=1.5, alpha=0.3))
            if log:
                ax.set_yscale("log")
            ax.set_ylabel(label)
            ax.set_xlabel("method")
            ax.set_title("(%s) %s: %s" % ("abcd"[2 * row + column], scenario, label.split(" (")[0]), fontsize=10)
            ax.grid(alpha=0.3, axis="y")
    fig.suptitle("Per-slot distributions, seeds 1–%d pooled (times below 1e-4 ms shown at 1e-4)" % args.seeds,
                 fontsize=10)
    fig.tight_layout()
    plot_run.save(fig, args.out / "boxplots.png")


def trajectories(args, runs, folders):
    for scenario in SCENARIOS:
        fig, ax = plt.subplots(figsize=(8.6, 6))
        data = None
        for method, colour in zip(PLOTTED, ("tab:blue", "tab:orange", "tab:green", "tab:red")):
            run = next(r for r in runs if r.label == "%s %s" % (scenario, method) and r.seed == 1)
            data = plot_run.RunData(folders[run])
            if method == PLOTTED[0]:
                plot_run.draw_reference(ax, data)
                plot_run.draw_obstacles(ax, data, 0.0)
            ax.plot(data.t["x"], data.t["y"], color=colour, lw=1, label="%s (%s)" % (method, PAPER_NAME[method]))
        plot_run.legend_proxies(ax, data)
        ax.plot([], [], ":", color="tab:purple", label="moving obstacle's track")
        plot_run.set_map_limits(ax, data, obstacles=True)
        plot_run.finish_map(ax, "%s, seed 1: every method (obstacles at t = 0)" % scenario)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1))
        plot_run.save(fig, args.out / ("trajectories_%s.png" % scenario))


def main():
    args = common.parse_args("compare_methods", __doc__.split("\n\n")[0],
                             "2 seeds, %g s runs (CI)" % QUICK_DURATION_S)
    runs = runs_for(args)
    folders = common.run_all(runs, args)
    tables(args, runs, folders)
    boxplots(args, runs, folders)
    trajectories(args, runs, folders)
    for scenario in SCENARIOS:
        run = next(r for r in runs if r.label == scenario + " mpc" and r.seed == 1)
        plot_run.make_plots(folders[run], args.out / (scenario + "_mpc"), gif=False)


if __name__ == "__main__":
    main()
