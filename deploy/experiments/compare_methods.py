#!/usr/bin/python3
"""Experiments 1 and 2 of the paper: circle and eight tracking with static and
moving obstacles under the nominal channel, for the paper's MPC (mpc) and the
baselines mpc_basic [mao2020robust], pid [8104807] and lqr [nguyen2015packet].

Writes to --out (default results/compare_methods/): table.csv, table.md (ours
beside the paper's Tables "Experiment 1/2"), boxplots.png (per-slot Euclidean
error and processing time per method, the paper's Fig. "box plots"),
trajectories_<scenario>.png (seed 1 of every method, the paper's "comparing
of the performance of different methods"), and <scenario>_mpc/ with the
single-run plots of mpc, seed 1 (plot_run.py). Runs are in runs/.
"""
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
METHODS = ("mpc", "mpc_basic", "pid", "lqr")
PAPER_NAME = {"mpc": "This paper", "mpc_basic": "MPC [mao2020robust]", "pid": "PID [8104807]",
              "lqr": "LQR [nguyen2015packet]"}
PAPER = paper.METHODS
QUICK_DURATION_S = 30  # the reference keeps its 50 s period: the first 60 % of the path


def runs_for(args):
    duration = QUICK_DURATION_S if args.quick else None
    extra = ("duration_s=%g" % duration,) if duration else ()
    return [common.Run("%s %s" % (scenario, method), scenario, seed,
                       ("controller.algorithm=" + method,) + extra, common.slot_count(scenario, duration))
            for scenario in SCENARIOS for method in METHODS for seed in range(1, args.seeds + 1)]


def tables(args, runs, folders):
    rows, markdown = [], []
    for scenario in SCENARIOS:
        for method in METHODS:
            group = [r for r in runs if r.label == "%s %s" % (scenario, method)]
            m = [common.read_metrics(folders[r]) for r in group]
            value = lambda key, scale=1.0: [scale * common.metric(x, key) for x in m]  # noqa: E731
            collisions = value("safety.collisions")
            clearance = value("safety.min_clearance_m", 100)
            reported = PAPER[(scenario, method)]
            row = {"scenario": scenario, "method": method, "seeds": len(group)}
            for name, key, scale in [("solve_median_ms", "controller.solve_ms.median", 1),
                                     ("solve_mean_ms", "controller.solve_ms.mean", 1),
                                     ("position_error_cm", "tracking.mean_position_error_m", 100),
                                     ("heading_error_deg", "tracking.mean_heading_error_deg", 1),
                                     ("heading_increment_error_deg", "tracking.mean_heading_increment_error_deg", 1)]:
                row[name + "_mean"], row[name + "_std"] = common.mean_std(value(key, scale))
            row.update({"collision_slots": int(sum(collisions)), "runs_with_collisions": sum(c > 0 for c in collisions),
                        "min_clearance_cm": min(clearance), "paper_time_ms": reported[0], "paper_error_cm": reported[1],
                        "paper_heading_deg": reported[2], "paper_collision_avoidance": reported[3]})
            rows.append(row)
            markdown.append([scenario, "`%s` (%s)" % (method, PAPER_NAME[method]),
                             common.pm(value("controller.solve_ms.median"), 4),
                             common.pm(value("controller.solve_ms.mean"), 4), "%g" % reported[0],
                             common.pm(value("tracking.mean_position_error_m", 100), 2), "%g" % reported[1],
                             common.pm(value("tracking.mean_heading_error_deg"), 2),
                             common.pm(value("tracking.mean_heading_increment_error_deg"), 3), "%g" % reported[2],
                             common.check(collisions),
                             reported[3], "%.1f" % min(clearance)])
    header = ["scenario", "method", "time/step median (ms)", "time/step mean (ms)", "paper multi-core time (ms)",
              "mean Euclidean error (cm)", "paper (cm)", "mean abs heading error (deg)",
              "mean heading-increment error (deg)", "paper step heading error (deg)", "collision avoidance",
              "paper", "min clearance, worst seed (cm)"]
    notes = ["Ours: mean ± std over seeds 1–%d%s; `ugv_sim`%s." % (
                 args.seeds, ", %g s runs (--quick)" % QUICK_DURATION_S if args.quick else "",
                 " via deploy/run_scenario.sh" if args.distributed else ""),
             "Time per step: the controller's compute per slot (one thread, wall clock) — per-run median and mean.",
             "Heading: the paper's 'step heading error' compares with the mean absolute wrapped heading error "
             "(see docs/results.md); the heading-increment error |Δθ − Δθ_ref| is bounded by ω_max·Ts ≈ 1.4° "
             "per step and cannot reach the paper's 2–4.8°.",
             "Collision avoidance: ✓ = no slot with negative clearance on any seed; PID and LQR do not avoid "
             "obstacles (paper: NA)."]
    common.write_tables(args.out, rows, "Experiments 1 and 2: methods compared", header, markdown, notes)


def boxplots(args, runs, folders):
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    for column, scenario in enumerate(SCENARIOS):
        errors, times = [], []
        for method in METHODS:
            group = [folders[r] for r in runs if r.label == "%s %s" % (scenario, method)]
            errors.append([e for f in group for e in common.position_errors_cm(f)])
            times.append([max(t, 1e-4) for f in group for t in common.compute_times_ms(f)])
        for row, (data, label, log) in enumerate([(errors, "Euclidean distance error (cm)", False),
                                                  (times, "processing time per step (ms)", True)]):
            ax = axes[row][column]
            ax.boxplot(data, labels=METHODS, showfliers=True, flierprops=dict(markersize=1.5, alpha=0.3))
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
        for method, colour in zip(METHODS, ("tab:blue", "tab:orange", "tab:green", "tab:red")):
            run = next(r for r in runs if r.label == "%s %s" % (scenario, method) and r.seed == 1)
            data = plot_run.RunData(folders[run])
            if method == METHODS[0]:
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
