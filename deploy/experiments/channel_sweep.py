#!/usr/bin/python3
"""Experiment 3 of the paper, channel conditions: point stabilisation with the
S->C link's mean SNR in {5, 10, 15, 20, 100} dB and maximum latency in
{10, 30, 50} ms (the C->A link stays nominal).

Writes to --out (default results/channel_sweep/): table.csv, table.md (ours
beside the paper's Table "communication channel status comparison"),
per.png (empirical and analytical S->C packet error rate against SNR),
errors.png (steady-state errors per configuration), and snr5_50ms/ with the
single-run plots of the worst channel, seed 1. Runs are in runs/<run id>/,
one row each in index.csv (a campaign, campaign.py).

With --models it compares the channel models instead, on the same point run:
each file of deploy/channels/ layered over the scenario (the paper's nominal
and worst rows, Gilbert-Elliott bursts, 2 Hz Doppler fading, a replayed
trace), into models.csv, models.md and models.png (S->C packet error rate,
mean length of S->C loss bursts, steady-state and mean position error).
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

SCENARIO = "point_stabilization"
SNRS_DB = (5, 10, 15, 20, 100)
LATENCIES_MS = (10, 30, 50)
PAPER = paper.CHANNELS
LINK = "channel.sensor_to_controller."  # prefix of the scenario keys and of the metrics


def label(snr, latency):
    return "snr%d_%dms" % (snr, latency)


def runs_for(args):
    # --quick keeps the whole 20 s: 2 seeds x 2000 packets give an empirical
    # PER within about 0.008 (one std) of the analytical one.
    return [common.Run(label(snr, latency), SCENARIO, seed,
                       (LINK + "snr_db=%g" % snr, LINK + "max_delay_ms=%g" % latency))
            for snr in SNRS_DB for latency in LATENCIES_MS for seed in range(1, args.seeds + 1)]


def summary(runs, folders):
    out = {}
    for snr in SNRS_DB:
        for latency in LATENCIES_MS:
            m = [common.read_metrics(folders[r]) for r in runs if r.label == label(snr, latency)]
            out[(snr, latency)] = {
                "per": [common.metric(x, LINK + "packet_error_rate") for x in m],
                "analytical": common.metric(m[0], LINK + "analytical_packet_error_rate"),
                **common.steady_state_figures(m)}
    return out


def tables(args, values):
    rows, markdown = [], []
    for (snr, latency), v in values.items():
        reported = PAPER[(snr, latency)]
        row = {"snr_db": snr, "max_latency_ms": latency, "seeds": len(v["per"])}
        for key, name in (("per", "per"), ("position", "steady_position_error_cm"),
                          ("heading", "steady_heading_error_deg")):
            row[name + "_mean"], row[name + "_std"] = common.mean_std(v[key])
        row.update({"analytical_per": v["analytical"], "collision_slots": int(sum(v["collisions"])),
                    "paper_per": reported[0], "paper_position_error_cm": reported[1], "paper_heading_error_deg": reported[2],
                    "paper_collision_avoidance": "✓"})
        rows.append(row)
        markdown.append([snr, latency, common.pm(v["per"], 3), "%.3f" % v["analytical"], "%g" % reported[0],
                         common.pm(v["position"], 2), "%g" % reported[1], common.pm(v["heading"], 3),
                         "%g" % reported[2], common.check(v["collisions"]), "✓"])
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


MODELS = ("paper_nominal", "gilbert_elliott", "doppler", "trace", "paper_worst")


def model_runs(args):
    return [common.Run("model " + model, SCENARIO, seed, (), (common.CHANNELS / (model + ".yaml"),))
            for model in MODELS for seed in range(1, args.seeds + 1)]


def mean_burst(folder):
    """Mean length of the runs of consecutive S->C losses in trajectory.csv."""
    dropped = common.read_csv(folder / "trajectory.csv")["s2c_dropped"]
    bursts = sum(1 for k, d in enumerate(dropped) if d and (k == 0 or not dropped[k - 1]))
    return sum(dropped) / bursts if bursts else 0.0


def compare_models(args, runs, folders):
    values = {}
    for model in MODELS:
        mine = [folders[r] for r in runs if r.label == "model " + model]
        m = [common.read_metrics(f) for f in mine]
        values[model] = {"per": [common.metric(x, LINK + "packet_error_rate") for x in m],
                         "burst": [mean_burst(f) for f in mine],
                         "steady": [100 * common.metric(x, "tracking.steady_state_position_error_m") for x in m],
                         "mean": [100 * common.metric(x, "tracking.mean_position_error_m") for x in m],
                         "collisions": [common.metric(x, "safety.collisions") for x in m]}
    rows, markdown = [], []
    for model, v in values.items():
        row = {"model": model, "seeds": len(v["per"]), "collision_slots": int(sum(v["collisions"]))}
        for key in ("per", "burst", "steady", "mean"):
            row[key + "_mean"], row[key + "_std"] = common.mean_std(v[key])
        rows.append(row)
        markdown.append([model, common.pm(v["per"], 3), common.pm(v["burst"], 2), common.pm(v["steady"], 2),
                         common.pm(v["mean"], 2), common.check(v["collisions"])])
    common.write_tables(args.out, rows, "Point stabilisation under the channel models (deploy/channels/)",
                        ["channel file", "S→C PER", "S→C loss burst (packets)", "steady-state error (cm)",
                         "mean error (cm)", "collision avoidance"], markdown, stem="models")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    positions = range(len(MODELS))
    for ax, (key, ylabel) in zip(axes, (("per", "S→C packet error rate"), ("burst", "mean S→C loss burst (packets)"),
                                        ("steady", "steady-state position error (cm)"))):
        stats = [common.mean_std(values[m][key]) for m in MODELS]
        ax.bar(positions, [s[0] for s in stats], 0.6, yerr=[s[1] for s in stats], capsize=3, color="tab:blue")
        ax.set_xticks(list(positions))
        ax.set_xticklabels([m.replace("_", "\n") for m in MODELS], fontsize=8)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("Point stabilisation under each channel file layered on the scenario "
                 "(bars: mean ± std over seeds 1–%d)" % args.seeds, fontsize=10)
    fig.tight_layout()
    plot_run.save(fig, args.out / "models.png")


def main():
    args = common.parse_args("channel_sweep", __doc__.split("\n\n")[0], "2 seeds (CI)",
                             extra=lambda p: p.add_argument("--models", action="store_true",
                                                            help="compare the channel models of deploy/channels/"))
    if args.models:
        runs = model_runs(args)
        compare_models(args, runs, common.run_all(runs, args))
        return
    runs = runs_for(args)
    folders = common.run_all(runs, args)
    values = summary(runs, folders)
    tables(args, values)
    plots(args, values)
    worst = next(r for r in runs if r.label == label(SNRS_DB[0], LATENCIES_MS[-1]) and r.seed == 1)
    plot_run.make_plots(folders[worst], args.out / worst.label, gif=False)


if __name__ == "__main__":
    main()
