"""Shared code of the experiment scripts (compare_methods, horizon_sweep,
channel_sweep, margin_sweep, tune_methods): the command line they have in
common, their runs as a campaign (campaign.py: Dask, a local cluster or
--scheduler's, runs already done in --out skipped), reading a run's
outputs, mean +- std aggregation, and table.csv / table.md.

A local cluster listens on loopback only; ugv_sim sends nothing, and the
distributed runs (--distributed) use run_scenario.sh's default loopback-only
DDS profile, with the environment variables that could point Fast DDS
elsewhere removed (campaign_worker.py).
"""
import argparse
import csv
import math
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path

import yaml

import campaign
import campaign_file
from campaign_store import metric  # the scripts read metrics as common.metric

REPO = campaign_file.REPO
SCENARIOS = REPO / "deploy" / "scenarios"
CHANNELS = REPO / "deploy" / "channels"


def parse_args(experiment, description, quick_help, extra=None):
    """The options every experiment script takes; `extra(parser)` adds a script's own."""
    parser = argparse.ArgumentParser(description=description)
    if extra:
        extra(parser)
    parser.add_argument("--seeds", type=int, help="seeds 1..N per configuration (default 5, --quick 2)")
    parser.add_argument("--quick", action="store_true", help=quick_help)
    parser.add_argument("--distributed", action="store_true",
                        help="run each configuration through deploy/run_scenario.sh (four DDS processes, "
                             "loopback only, a DDS domain of their own) instead of ugv_sim")
    parser.add_argument("--config", type=Path, action="append", default=[], metavar="LAYER.yaml",
                        help="a YAML file layered over every run's scenario (repeatable), e.g. "
                             "deploy/channels/gilbert_elliott.yaml")
    parser.add_argument("--out", type=Path, default=REPO / "results" / experiment,
                        help="output folder (default results/%s/); runs already done there are kept" % experiment)
    campaign.add_cluster_options(parser)
    args = parser.parse_args()
    campaign.check_cluster_options(parser, args)
    if args.seeds is None:
        args.seeds = 2 if args.quick else 5
    if args.seeds < 1:
        parser.error("--seeds must be at least 1")
    missing = [str(f) for f in args.config if not f.is_file()]
    if missing:
        parser.error("--config: no such file: %s" % ", ".join(missing))
    return args


@dataclass(frozen=True)
class Run:
    """One simulation: a scenario file, layers over it, its overrides and a seed."""
    label: str            # configuration, e.g. "circle mpc"
    scenario: str         # stem of deploy/scenarios/<scenario>.yaml
    seed: int
    overrides: tuple      # "key=value" strings passed as --set
    layers: tuple = ()    # YAML files layered over the scenario (--config), e.g. deploy/channels/*.yaml

    def spec(self, layers=()):
        """The campaign run; `layers` go over the scenario before the run's own."""
        return campaign_file.RunSpec(str(SCENARIOS / (self.scenario + ".yaml")),
                                     tuple(str(Path(f).resolve()) for f in tuple(layers) + self.layers),
                                     tuple(self.overrides), self.seed)


def run_all(runs, args):
    """Makes every Run as one campaign into args.out (runs/<run id>/ and
    index.csv); returns {run: folder}. Exits naming the failed runs if any
    failed (130 if interrupted: calling again goes on). Reads args.out,
    .scheduler, .jobs, .distributed and .config (the layers): a script with
    its own parser sets every one of them."""
    specs = [run.spec(args.config) for run in runs]
    try:
        rows, failed = campaign.run(specs, "lockstep" if args.distributed else "sim", args.out, args.scheduler,
                                    args.jobs)
    except campaign.Interrupted:
        sys.exit(130)
    if failed:
        campaign.summary(rows, args.out)
        sys.exit("%d of %d runs failed (exit codes and logs in %s)" % (failed, len(rows), args.out / "index.csv"))
    assert len(rows) == len(runs), "every run done has its index row"
    return {run: row["folder"] for run, row in zip(runs, rows)}


# --- reading a run -------------------------------------------------------

def read_metrics(folder):
    with open(Path(folder) / "metrics.yaml") as f:
        return yaml.safe_load(f)


def read_config(folder):
    """A run's effective configuration (config.yaml: every key, defaults included)."""
    with open(Path(folder) / "config.yaml") as f:
        return yaml.safe_load(f)


def read_csv(path):
    """A CSV file as {column: [values]}; numbers become floats, empty cells None."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        columns = {name: [] for name in header}
        for row in reader:
            for name, cell in zip(header, row):
                columns[name].append(_number(cell))
    return columns


def _number(cell):
    if cell == "":
        return None
    try:
        return float(cell)
    except ValueError:
        return cell


def position_errors_cm(folder):
    """Euclidean distance to the reference per slot, cm."""
    t = read_csv(Path(folder) / "trajectory.csv")
    return [100 * math.hypot(x - rx, y - ry) for x, y, rx, ry in zip(t["x"], t["y"], t["ref_x"], t["ref_y"])]


def compute_times_ms(folder):
    return read_csv(Path(folder) / "timing.csv")["compute_ms"]


# --- aggregation and tables ----------------------------------------------

def mean_std(values):
    """(mean, sample standard deviation); std is 0 for a single value."""
    values = list(values)
    return statistics.fmean(values), (statistics.stdev(values) if len(values) > 1 else 0.0)


def pm(values, digits):
    """'mean ± std' of values, to `digits` decimals."""
    mean, std = mean_std(values)
    return "%.*f ± %.*f" % (digits, mean, digits, std)


def median_worst(values, digits, worst=max):
    """'median (worst)' of values, to `digits` decimals, the worst by `worst`
    (max for an error, min for a clearance); — when empty."""
    if not values:
        return "—"
    return "%.*f (%.*f)" % (digits, statistics.median(values), digits, worst(values))


def check(collisions):
    """The paper's collision-avoidance mark from each run's collision slots:
    ✓ if no run has any."""
    hit = sum(c > 0 for c in collisions)
    if not hit:
        return "✓"
    return "✗ (%d slots, %d of %d runs)" % (sum(collisions), hit, len(collisions))


def write_tables(out, rows, markdown_title, markdown_header, markdown_rows, notes=(), stem="table"):
    """<stem>.csv from `rows` (dicts with the same keys, numbers unformatted)
    and <stem>.md from a header and formatted rows (ours beside the paper's)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / (stem + ".csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    write_markdown(out / (stem + ".md"), markdown_title, markdown_header, markdown_rows, notes)
    print("wrote %s and %s" % (out / (stem + ".csv"), out / (stem + ".md")), flush=True)


def write_markdown(path, title, header, rows, notes=()):
    """A Markdown table: '# title', the header, one line per row, then the notes."""
    lines = ["# " + title, "", "| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    lines += [""] + ["%s" % n for n in notes]
    Path(path).write_text("\n".join(lines).rstrip() + "\n")


def steady_state_figures(metrics):
    """Per run of `metrics`: steady-state position error (cm), heading error (deg), collision slots."""
    return {"position": [100 * metric(x, "tracking.steady_state_position_error_m") for x in metrics],
            "heading": [metric(x, "tracking.steady_state_heading_error_deg") for x in metrics],
            "collisions": [metric(x, "safety.collisions") for x in metrics]}
