#!/usr/bin/python3
"""The uncertainty margin's price: mean position error against the least
*true* clearance for k = 0, 1, 2 (the default) and 3 standard deviations of
the estimate's position error (controller.uncertainty_margin.sigmas), on the
circle, the eight and point stabilisation, nominal channels.

k = 0 is the paper's constraint, the safety radius kept around the estimate
only. Each run's true clearance is the robot's own distance to the nearest
obstacle edge less its radius, per slot (metrics.yaml safety.min_clearance_m);
the safety band is the scenario's safety radius less the robot radius
(0.20 m), and 0.15 m is the least true clearance the acceptance allows.

Writes to --out (default results/margin_sweep/): table.csv, table.md (per
scenario and k: mean error and least true clearance, median and worst over the
seeds, runs below the band and below 0.15 m, collisions) and margin.png (each
run's mean error against its least true clearance). Runs are in
runs/<run id>/, one row each in index.csv (a campaign, campaign.py).
"""
import statistics
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
import plot_run  # noqa: E402

SCENARIOS = ("circle", "eight", "point_stabilization")
SIGMAS = (0, 1, 2, 3)
DEFAULT_SIGMAS = 2
ACCEPTED_CLEARANCE_M = 0.15
# --quick: the first detour of circle and eight (t = 1.5-7.5 s) and the point
# run's pass by its obstacle and arrival (within 5 cm by about 3 s).
QUICK_DURATION_S = {"circle": 10, "eight": 10, "point_stabilization": 5}


def label(scenario, sigmas):
    return "%s k%g" % (scenario, sigmas)


def runs_for(args):
    runs = []
    for scenario in SCENARIOS:
        duration = QUICK_DURATION_S[scenario] if args.quick else None
        extra = ("duration_s=%g" % duration,) if duration else ()
        runs += [common.Run(label(scenario, k), scenario, seed,
                            ("controller.uncertainty_margin.sigmas=%g" % k,) + extra)
                 for k in SIGMAS for seed in range(1, args.seeds + 1)]
    return runs


def band_m(folder):
    """The scenario's safety band: safety radius less the robot radius."""
    robot = common.read_config(folder)["robot"]
    return robot["safety_radius_m"] - robot["radius_m"]


def summary(runs, folders):
    """{(scenario, k): {"error": cm per seed, "clearance": m per seed, "collisions": slots per seed, "band": m}}"""
    out = {}
    for scenario in SCENARIOS:
        for k in SIGMAS:
            group = [r for r in runs if r.label == label(scenario, k)]
            m = [common.read_metrics(folders[r]) for r in group]
            out[(scenario, k)] = {
                "error": [100 * common.metric(x, "tracking.mean_position_error_m") for x in m],
                "clearance": [common.metric(x, "safety.min_clearance_m") for x in m],
                "collisions": [common.metric(x, "safety.collisions") for x in m],
                "band": band_m(folders[group[0]])}
    return out


def tables(args, values):
    rows, markdown = [], []
    for (scenario, k), v in values.items():
        below_band = sum(c < v["band"] for c in v["clearance"])
        below_accepted = sum(c < ACCEPTED_CLEARANCE_M for c in v["clearance"])
        hit = sum(c > 0 for c in v["collisions"])
        seeds = len(v["error"])
        row = {"scenario": scenario, "sigmas": k, "seeds": seeds}
        row["position_error_cm_mean"], row["position_error_cm_std"] = common.mean_std(v["error"])
        row["min_clearance_m_mean"], row["min_clearance_m_std"] = common.mean_std(v["clearance"])
        row.update({"position_error_cm_median": statistics.median(v["error"]),
                    "position_error_cm_worst": max(v["error"]),
                    "min_clearance_m_median": statistics.median(v["clearance"]),
                    "min_clearance_m_worst": min(v["clearance"]), "band_m": v["band"],
                    "runs_below_band": below_band, "runs_below_accepted": below_accepted,
                    "runs_with_collisions": hit})
        rows.append(row)
        markdown.append([scenario, "%g%s" % (k, " (default)" if k == DEFAULT_SIGMAS else ""),
                         common.median_worst(v["error"], 2), common.median_worst(v["clearance"], 3, worst=min),
                         "%d of %d" % (below_band, seeds), "%d of %d" % (below_accepted, seeds),
                         "%d of %d" % (hit, seeds)])
    header = ["scenario", "k (sigmas)", "mean error, median (worst) (cm)",
              "least true clearance, median (worst) (m)", "runs below the band", "runs below %.2f m" %
              ACCEPTED_CLEARANCE_M, "runs with a collision"]
    quick = ", shortened runs (--quick: %s)" % ", ".join(
        "%s %g s" % item for item in QUICK_DURATION_S.items()) if args.quick else ""
    notes = ["Ours: median and worst over seeds 1–%d%s; `ugv_sim`%s; nominal channels." % (
                 args.seeds, quick, " via deploy/run_scenario.sh" if args.distributed else ""),
             "k: controller.uncertainty_margin.sigmas, the standard deviations of the estimate's position error "
             "along each obstacle's direction added to the safety radius (capped at "
             "controller.uncertainty_margin.max_margin_m); k = 0 keeps the safety radius around the estimate only.",
             "True clearance: the robot's distance to the nearest obstacle edge less its radius, least over the run; "
             "the band is the safety radius less the robot radius (%.2f m)." % values[(SCENARIOS[0], 0)]["band"]]
    common.write_tables(args.out, rows, "The uncertainty margin: mean error against true clearance", header,
                        markdown, notes)


def plots(args, values):
    fig, axes = plt.subplots(1, len(SCENARIOS), figsize=(4.6 * len(SCENARIOS), 4.2))
    for ax, scenario in zip(axes, SCENARIOS):
        for k in SIGMAS:
            v = values[(scenario, k)]
            points = ax.plot(v["clearance"], v["error"], "o", alpha=0.45, ms=4)
            ax.plot(statistics.median(v["clearance"]), statistics.median(v["error"]), "D", ms=8,
                    color=points[0].get_color(), markeredgecolor="k",
                    label="k = %g%s" % (k, " (default)" if k == DEFAULT_SIGMAS else ""))
        band = values[(scenario, 0)]["band"]
        ax.axvline(band, color="0.4", ls="--", lw=1, label="safety band (%.2f m)" % band)
        ax.axvline(ACCEPTED_CLEARANCE_M, color="r", ls=":", lw=1, label="%.2f m" % ACCEPTED_CLEARANCE_M)
        ax.set_xlabel("least true clearance over the run (m)")
        ax.set_ylabel("mean position error (cm)")
        ax.set_title(scenario.replace("_", " "), fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("The uncertainty margin k: dots are seeds 1–%d, diamonds their medians" % args.seeds, fontsize=10)
    fig.tight_layout()
    plot_run.save(fig, args.out / "margin.png")


def main():
    args = common.parse_args("margin_sweep", __doc__.split("\n\n")[0], "2 seeds, shortened runs (CI)")
    runs = runs_for(args)
    folders = common.run_all(runs, args)
    values = summary(runs, folders)
    tables(args, values)
    plots(args, values)


if __name__ == "__main__":
    main()
