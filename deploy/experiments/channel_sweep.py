#!/usr/bin/python3
"""Experiment 3 of the paper, channel conditions: point stabilisation with the
S->C link's mean SNR in {5, 10, 15, 20, 100} dB and maximum latency in
{10, 30, 50} ms (the C->A link stays nominal).

Writes to --out (default results/channel_sweep/): table.csv, table.md (ours
beside the paper's Table "communication channel status comparison"),
per.png (empirical and analytical S->C packet error rate against SNR),
errors.png (steady-state errors per configuration), and snr5_50ms/ with the
single-run plots of the worst channel, seed 1. Runs are in runs/.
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
SNRS_DB = (5, 10, 15, 20, 100)
LATENCIES_MS = (10, 30, 50)
# Paper, Table "Experiment 3: communication channel status comparison":
# (SNR dB, S-C max latency ms) -> (S-C PER, steady-state position error cm,
# steady-state heading error deg); collision avoidance is ✓ in every row.
PAPER = {
    (5, 10): (0.696, 1.36, 0.3275), (5, 30): (0.696, 1.44, 0.0495), (5, 50): (0.696, 1.89, 0.7269),
    (10, 10): (0.312, 1.26, 0.172), (10, 30): (0.312, 1.70, 0.2181), (10, 50): (0.312, 1.09, 0.2619),
    (15, 10): (0.112, 1.65, 0.1151), (15, 30): (0.112, 1.38, 0.4905), (15, 50): (0.112, 1.82, 0.0475),
    (20, 10): (0.037, 1.26, 0.1688), (20, 30): (0.037, 1.60, 0.7086), (20, 50): (0.037, 1.18, 0.5819),
    (100, 10): (0.0, 1.60, 0.8037), (100, 30): (0.0, 1.37, 0.0411), (100, 50): (0.0, 1.24, 0.1117),
}
LINK = "channel.sensor_to_controller."  # prefix of the scenario keys and of the metrics


def label(snr, latency):
    return "snr%d_%dms" % (snr, latency)


def runs_for(args):
    # --quick keeps the whole 20 s: 2 seeds x 2000 packets give an empirical
    # PER within about 0.008 (one std) of the analytical one.
    return [common.Run(label(snr, latency), SCENARIO, seed,
                       (LINK + "snr_db=%g" % snr, LINK + "max_delay_ms=%g" % latency),
                       common.slot_count(SCENARIO))
            for snr in SNRS_DB for latency in LATENCIES_MS for seed in range(1, args.seeds + 1)]


def summary(runs, folders):
    out = {}
    for snr in SNRS_DB:
        for latency in LATENCIES_MS:
            m = [common.read_metrics(folders[r]) for r in runs if r.label == label(snr, latency)]
            out[(snr, latency)] = {
                "per": [common.metric(x, LINK + "packet_error_rate") for x in m],
                "analytical": common.metric(m[0], LINK + "analytical_packet_error_rate"),
                "position": [100 * common.metric(x, "tracking.steady_state_position_error_m") for x in m],
                "heading": [common.metric(x, "tracking.steady_state_heading_error_deg") for x in m],
                "collisions": [common.metric(x, "safety.collisions") for x in m]}
    return out


def tables(args, values):
    rows, markdown = [], []
    for (snr, latency), v in values.items():
        paper = PAPER[(snr, latency)]
        row = {"snr_db": snr, "max_latency_ms": latency, "seeds": len(v["per"])}
        for key, name in (("per", "per"), ("position", "steady_position_error_cm"),
                          ("heading", "steady_heading_error_deg")):
            row[name + "_mean"], row[name + "_std"] = common.mean_std(v[key])
        row.update({"analytical_per": v["analytical"], "collision_slots": int(sum(v["collisions"])),
                    "paper_per": paper[0], "paper_position_error_cm": paper[1], "paper_heading_error_deg": paper[2],
                    "paper_collision_avoidance": "✓"})
        rows.append(row)
        markdown.append([snr, latency, common.pm(v["per"], 3), "%.3f" % v["analytical"], "%g" % paper[0],
                         common.pm(v["position"], 2), "%g" % paper[1], common.pm(v["heading"], 3),
                         "%g" % paper[2], common.check(v["collisions"]), "✓"])
    header = ["SNR (dB)", "S→C max latency (ms)", "S→C PER, empirical", "analytical", "paper",
              "steady-state position error (cm)", "paper (cm)", "steady-state heading error (deg)", "paper (deg)",
              "collision avoidance", "paper"]
    notes = ["Ours: mean ± std over seeds 1–%d; `ugv_sim`%s; the C→A link stays at 20 dB, 10 ms." % (
                 args.seeds, " via deploy/run_scenario.sh" if args.distributed else ""),
             "Empirical PER: dropped / sent S→C packets of the run (one per slot). Analytical: the paper's "
             "P_e at the mean SNR (docs/design.md, Channel). A seed draws the same fading at every latency, so the "
             "empirical PER of one SNR is the same in its three rows.",
             "Steady state: mean over the last 2 s; collision avoidance ✓ = no slot with negative clearance "
             "on any seed."]
    common.write_tables(args.out, rows, "Experiment 3: S→C channel conditions", header, markdown, notes)


def plots(args, values):
    positions = range(len(SNRS_DB))
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    per = [common.mean_std(values[(snr, LATENCIES_MS[0])]["per"]) for snr in SNRS_DB]
    ax.errorbar(positions, [p[0] for p in per], yerr=[p[1] for p in per], fmt="o", capsize=4,
                label="ours: empirical (mean ± std over seeds)")
    ax.plot(positions, [values[(snr, LATENCIES_MS[0])]["analytical"] for snr in SNRS_DB], "s--", mfc="none",
            label="analytical P_e (our model)")
    ax.plot(positions, [PAPER[(snr, LATENCIES_MS[0])][0] for snr in SNRS_DB], "x", color="k", ms=9,
            label="paper")
    ax.set_xticks(list(positions))
    ax.set_xticklabels([str(s) for s in SNRS_DB])
    ax.set_xlabel("S→C mean SNR (dB)")
    ax.set_ylabel("S→C packet error rate")
    ax.set_title("S→C packet error rate, block length 100, code rate 1", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    plot_run.save(fig, args.out / "per.png")

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    width = 0.25
    for ax, (key, index, ylabel) in zip(axes, (("position", 1, "steady-state position error (cm)"),
                                               ("heading", 2, "steady-state heading error (deg)"))):
        for j, latency in enumerate(LATENCIES_MS):
            x = [p + (j - 1) * width for p in positions]
            stats = [common.mean_std(values[(snr, latency)][key]) for snr in SNRS_DB]
            ax.bar(x, [s[0] for s in stats], width, yerr=[s[1] for s in stats], capsize=3,
                   label="ours, τmax = %d ms" % latency)
            ax.plot(x, [PAPER[(snr, latency)][index] for snr in SNRS_DB], "x", color="k", ms=7,
                    label="paper" if j == 0 else None)
        ax.set_xticks(list(positions))
        ax.set_xticklabels([str(s) for s in SNRS_DB])
        ax.set_xlabel("S→C mean SNR (dB)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, axis="y")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=4, fontsize=8)
    fig.suptitle("Point stabilisation under S→C channel conditions (bars: mean ± std over seeds 1–%d)" %
                 args.seeds, fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    plot_run.save(fig, args.out / "errors.png")


def main():
    args = common.parse_args("channel_sweep", __doc__.split("\n\n")[0], "2 seeds (CI)")
    runs = runs_for(args)
    folders = common.run_all(runs, args)
    values = summary(runs, folders)
    tables(args, values)
    plots(args, values)
    worst = next(r for r in runs if r.label == label(SNRS_DB[0], LATENCIES_MS[-1]) and r.seed == 1)
    plot_run.make_plots(folders[worst], args.out / worst.label, gif=False)


if __name__ == "__main__":
    main()
