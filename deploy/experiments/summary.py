#!/usr/bin/python3
"""The short result of one run: mean position error, collisions, packet error
rate per link, solve time, each beside the paper's figure where the paper
reports one (paper.py), and trajectory.png in the run folder.

    deploy/experiments/summary.py RUN_DIR [--no-plot]

RUN_DIR is a folder written by ugv_sim or run_scenario.sh (metrics.yaml,
config.yaml, trajectory.csv, obstacles.csv). Exit status 0, or 2 if the
folder lacks a run's outputs.
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
import paper  # noqa: E402

LINKS = (("sensor_to_controller", "S→C"), ("controller_to_actuator", "C→A"))


def paper_per(link):
    """The paper's PER for a link configured as in its table, else None."""
    if link["loss_model"] != "paper" or link["block_length"] != 100 or link["code_rate"] != 1:
        return None
    if link.get("fading", {}).get("doppler_hz", 0) != 0:
        return None
    return paper.per_at(link["snr_db"])


def rows(metrics, config):
    """(figure, ours, paper) lines of the summary."""
    kind = config["reference"]["type"]
    algorithm = metrics["controller"]["algorithm"]
    s2c = config["channel"]["sensor_to_controller"]
    reported = paper.METHODS.get((kind, algorithm))
    point = paper.CHANNELS.get((s2c["snr_db"], s2c["max_delay_ms"])) if kind == "point" else None
    out = [("mean position error (cm)", "%.2f" % (100 * metrics["tracking"]["mean_position_error_m"]),
            "%g" % reported[1] if reported else "—")]
    if kind == "point":
        out.append(("steady-state position error (cm)",
                    "%.2f" % (100 * metrics["tracking"]["steady_state_position_error_m"]),
                    "%g" % point[1] if point else "—"))
    avoided = reported[3] if reported else ("✓" if point else "—")
    out.append(("collisions (slots)", str(metrics["safety"]["collisions"]), "avoidance " + avoided))
    for key, name in LINKS:
        link, figures = config["channel"][key], metrics["channel"][key]
        model = link["loss_model"]
        label = "%s PER (%g dB, %g ms, %s)" % (name, link["snr_db"], link["max_delay_ms"], model)
        reported_per = paper_per(link)
        out.append((label, "%.3f (model %.3f)" % (figures["packet_error_rate"],
                                                  figures["analytical_packet_error_rate"]),
                    "%g" % reported_per if reported_per is not None else "—"))
    solve = metrics["controller"]["solve_ms"]
    out.append(("solve time median / p99 (ms)", "%.2f / %.2f" % (solve["median"], solve["p99"]),
                "%g (multi-core)" % reported[0] if reported else "—"))
    return out


def summary_text(folder):
    metrics = common.read_metrics(folder)
    config = common.read_config(folder)
    run = metrics["run"]
    method = metrics["controller"]["algorithm"]
    if "compensation" in metrics["controller"]:  # the EKF's methods only
        method += " (%s compensation)" % metrics["controller"]["compensation"]
    title = "%s: %s, seed %s, %s slots" % (run["scenario"], method, run["seed"], run["slots"])
    lines = rows(metrics, config)
    width = max(len(r[0]) for r in lines)
    ours = max(len(r[1]) for r in lines + [("", "ours", "")])
    text = [title, "  %-*s  %-*s  %s" % (width, "", ours, "ours", "paper")]
    text += ["  %-*s  %-*s  %s" % (width, figure, ours, value, reported) for figure, value, reported in lines]
    dds = metrics.get("dds")
    if dds and not dds.get("complete", True):
        text.append("  INCOMPLETE: merged %s slots of the run" % dds["slots_merged"])
    return "\n".join(text)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path, help="a folder written by ugv_sim or run_scenario.sh")
    parser.add_argument("--no-plot", action="store_true", help="print the summary only")
    args = parser.parse_args()
    for name in ("metrics.yaml", "config.yaml", "trajectory.csv", "obstacles.csv"):
        if not (args.run_dir / name).is_file():
            print("summary.py: %s has no %s (not a finished run folder)" % (args.run_dir, name), file=sys.stderr)
            return 2
    print(summary_text(args.run_dir))
    if not args.no_plot:
        import plot_run  # matplotlib only when drawing
        plot_run.plot_trajectory(plot_run.RunData(args.run_dir), args.run_dir / "trajectory.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
