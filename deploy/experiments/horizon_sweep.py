#!/usr/bin/python3
"""Experiment 3 of the paper, prediction horizon: point stabilisation under the
nominal channel for N = 10, 15, 20, 50, 100 slots (controller.mpc.horizon_slots,
with a growing shooting grid summing to N).

Writes to --out (default results/horizon_sweep/): table.csv, table.md (ours
beside the paper's Table "single core and multi-core MPC time comparison"),
horizon.png (solve time and steady-state errors against N), trajectories.png
(seed 1 for every N), and N100/ with the single-run plots of N = 100, seed 1
(the paper's point-stabilisation snapshots, states and inputs figures). Runs
are in runs/<run id>/, one row each in index.csv (a campaign,
campaign.py).
"""
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
import plot_run  # noqa: E402

SCENARIO = "point_stabilization"
# Shooting intervals (slots) per horizon: fine near, coarse far, like the
# scenario's default 5, 5, 10, 20, 20, 20, 20 for N = 100.
GRIDS = {10: [5, 5], 15: [5, 5, 5], 20: [5, 5, 10], 50: [5, 5, 10, 15, 15], 100: [5, 5, 10, 20, 20, 20, 20]}
# Paper, Table "Experiment 3: single core and multi-core MPC time comparison":
# single-core ms, multi-core ms, steady-state position error cm, heading error deg.
PAPER = {10: (12.0, 9.7, 29.37, 35.02), 15: (11.3, 9.2, 5.33, 21.45), 20: (10.6, 8.4, 16.4, 7.341),
         50: (10.8, 8.7, 16.5, 0.5910), 100: (14.4, 11.6, 14.7, 0.3617)}


def runs_for(args):
    # --quick keeps the whole 20 s: shorter runs judge the short horizons, which
    # may take long to leave the start, before they have parked.
    return [common.Run("N%d" % n, SCENARIO, seed,
                       ("controller.mpc.horizon_slots=%d" % n,
                        "controller.mpc.interval_slots=[%s]" % ",".join(map(str, grid))))
            for n, grid in GRIDS.items() for seed in range(1, args.seeds + 1)]


def summary(runs, folders):
    """{N: {column: values over seeds}}"""
    out = {}
    for n in GRIDS:
        m = [common.read_metrics(folders[r]) for r in runs if r.label == "N%d" % n]
        out[n] = {"median": [common.metric(x, "controller.solve_ms.median") for x in m],
                  "mean": [common.metric(x, "controller.solve_ms.mean") for x in m],
                  **common.steady_state_figures(m)}
    return out


def tables(args, values):
    rows, markdown = [], []
    for n, v in values.items():
        paper = PAPER[n]
        row = {"horizon_slots": n, "intervals": " ".join(map(str, GRIDS[n])), "seeds": len(v["median"])}
        for key in ("median", "mean", "position", "heading"):
            name = {"median": "solve_median_ms", "mean": "solve_mean_ms", "position": "steady_position_error_cm",
                    "heading": "steady_heading_error_deg"}[key]
            row[name + "_mean"], row[name + "_std"] = common.mean_std(v[key])
        row.update({"collision_slots": int(sum(v["collisions"])), "paper_single_core_ms": paper[0],
                    "paper_multi_core_ms": paper[1], "paper_position_error_cm": paper[2],
                    "paper_heading_error_deg": paper[3]})
        rows.append(row)
        markdown.append([n, ", ".join(map(str, GRIDS[n])), common.pm(v["median"], 3), common.pm(v["mean"], 3),
                         "%g / %g" % paper[:2], common.pm(v["position"], 2), "%g" % paper[2],
                         common.pm(v["heading"], 3), "%g" % paper[3], common.check(v["collisions"])])
    header = ["N (slots)", "shooting intervals", "solve median (ms)", "solve mean (ms)",
              "paper single / multi-core (ms)", "steady-state position error (cm)", "paper (cm)",
              "steady-state heading error (deg)", "paper (deg)", "collision avoidance"]
    notes = ["Ours: mean ± std over seeds 1–%d; `ugv_sim`%s; one thread." % (
                 args.seeds, " via deploy/run_scenario.sh" if args.distributed else ""),
             "Steady state: mean over the last 2 s of the run; heading error = |wrap(θ − θ_goal)|."]
    common.write_tables(args.out, rows, "Experiment 3: prediction horizon", header, markdown, notes)


def plots(args, values, runs, folders):
    horizons = list(values)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    panels = [(axes[0], [("median", "ours: median", "o-"), ("mean", "ours: mean", "s-")],
               [(0, "paper: single core"), (1, "paper: multi-core")], "solve time per step (ms)"),
              (axes[1], [("position", "ours", "o-")], [(2, "paper")], "steady-state position error (cm)"),
              (axes[2], [("heading", "ours", "o-")], [(3, "paper")], "steady-state heading error (deg)")]
    for ax, ours, paper, label in panels:
        for key, name, style in ours:
            stats = [common.mean_std(values[n][key]) for n in horizons]
            line = ax.errorbar(horizons, [s[0] for s in stats], yerr=[s[1] for s in stats], fmt=style, capsize=3,
                               label=name + " (mean ± std; dots: seeds)")
            ax.plot([n for n in horizons for _ in values[n][key]], [v for n in horizons for v in values[n][key]],
                    ".", color=line[0].get_color(), alpha=0.35)
        for index, name in paper:
            ax.plot(horizons, [PAPER[n][index] for n in horizons], "x--", color="k" if index != 1 else "0.5",
                    label=name)
        ax.set_xscale("log")
        ax.set_xticks(horizons)
        ax.set_xticklabels([str(n) for n in horizons])
        ax.set_yscale("log")
        ax.set_xlabel("prediction horizon N (slots of 10 ms)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle("Point stabilisation against the prediction horizon (seeds 1–%d)" % args.seeds, fontsize=10)
    fig.tight_layout()
    plot_run.save(fig, args.out / "horizon.png")

    fig, ax = plt.subplots(figsize=(7.5, 6))
    data = None
    for n in horizons:
        data = plot_run.RunData(folders[next(r for r in runs if r.label == "N%d" % n and r.seed == 1)])
        ax.plot(data.t["x"], data.t["y"], lw=1.2, label="N = %d" % n)
    plot_run.draw_obstacles(ax, data, 0.0)
    plot_run.draw_reference(ax, data)
    ax.plot(0, 0, "^", color="k", label="start, beacon")
    plot_run.set_map_limits(ax, data, margin=0.5)
    plot_run.finish_map(ax, "Point stabilisation, seed 1, every horizon")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1))
    plot_run.save(fig, args.out / "trajectories.png")


def main():
    args = common.parse_args("horizon_sweep", __doc__.split("\n\n")[0], "2 seeds (CI)")
    runs = runs_for(args)
    folders = common.run_all(runs, args)
    values = summary(runs, folders)
    tables(args, values)
    plots(args, values, runs, folders)
    plot_run.make_plots(folders[next(r for r in runs if r.label == "N100" and r.seed == 1)], args.out / "N100",
                        gif=False)


if __name__ == "__main__":
    main()
