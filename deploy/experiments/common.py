"""Shared code of the experiment scripts (compare_methods, horizon_sweep,
channel_sweep): the command line they have in common, running ugv_sim or
deploy/run_scenario.sh for many (configuration, seed) pairs on a worker pool,
reading a run's outputs, mean +- std aggregation, and table.csv / table.md.

Every run stays on this machine: ugv_sim sends nothing, and the distributed
runs use run_scenario.sh's default loopback-only DDS profile, with the
environment variables that could point Fast DDS elsewhere removed.
"""
import argparse
import concurrent.futures
import csv
import math
import os
import shutil
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("UGV_BUILD_DIR", REPO / "build"))
SCENARIOS = REPO / "deploy" / "scenarios"
CHANNELS = REPO / "deploy" / "channels"
RUN_SCENARIO = REPO / "deploy" / "run_scenario.sh"
# Environment variables that can make Fast DDS load another profile or talk to
# a discovery server; a distributed run must only ever use loopback.xml.
DDS_ENVIRONMENT = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE",
                   "ROS_DISCOVERY_SERVER", "FASTDDS_ENVIRONMENT_FILE", "UGV_DOMAIN")
FIRST_DOMAIN = 10    # distributed run i uses DDS domain FIRST_DOMAIN + i (mod DOMAIN_COUNT)
DOMAIN_COUNT = 220   # domains 10..229; Fast DDS allows 0..232


def parse_args(experiment, description, quick_help, extra=None):
    """The options every experiment script takes; `extra(parser)` adds a script's own."""
    parser = argparse.ArgumentParser(description=description)
    if extra:
        extra(parser)
    parser.add_argument("--seeds", type=int, help="seeds 1..N per configuration (default 5, --quick 2)")
    parser.add_argument("--quick", action="store_true", help=quick_help)
    parser.add_argument("--distributed", action="store_true",
                        help="run each configuration through deploy/run_scenario.sh (four DDS processes, "
                             "loopback only, DDS domain 10 + run index) instead of ugv_sim")
    parser.add_argument("--config", type=Path, action="append", default=[], metavar="LAYER.yaml",
                        help="a YAML file layered over every run's scenario (repeatable), e.g. "
                             "deploy/channels/gilbert_elliott.yaml")
    parser.add_argument("--out", type=Path, default=REPO / "results" / experiment,
                        help="output folder (default results/%s/)" % experiment)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="runs at a time (default: the number of cores, %(default)s)")
    parser.add_argument("--reuse", action="store_true",
                        help="keep runs that already finished in --out (after a change to tables or plots only)")
    args = parser.parse_args()
    if args.seeds is None:
        args.seeds = 2 if args.quick else 5
    if args.seeds < 1 or args.jobs < 1:
        parser.error("--seeds and --jobs must be at least 1")
    return args


@dataclass(frozen=True)
class Run:
    """One simulation: a scenario file, layers over it, its overrides and a seed."""
    label: str            # configuration, e.g. "circle mpc"; also the folder name below runs/
    scenario: str         # stem of deploy/scenarios/<scenario>.yaml
    seed: int
    overrides: tuple      # "key=value" strings passed as --set
    slots: int            # expected number of slots (for --reuse)
    layers: tuple = ()    # YAML files layered over the scenario (--config), e.g. deploy/channels/*.yaml

    def folder(self, out):
        return Path(out) / "runs" / self.label.replace(" ", "_") / ("seed%d" % self.seed)


def _command(run, folder, distributed, domain, layers=()):
    """The command of `run`; `layers` go over the scenario before the run's own."""
    scenario = SCENARIOS / (run.scenario + ".yaml")
    sets = [a for o in run.overrides for a in ("--set", o)]
    layers = [a for layer in tuple(layers) + run.layers for a in ("--config", str(layer))]
    if distributed:
        return [str(RUN_SCENARIO), str(scenario)] + layers + ["--domain", str(domain), "--seed", str(run.seed)] + \
            sets + ["--out", str(folder), "--no-summary"]
    return [str(BUILD / "ugv_sim"), "--config", str(scenario)] + layers + ["--seed", str(run.seed)] + sets + [
        "--out", str(folder), "--log-level", "warn"]


def _finished(run, folder):
    return (folder / "metrics.yaml").exists() and read_metrics(folder)["run"]["slots"] == run.slots


def _execute(run, folder, distributed, domain, layers):
    shutil.rmtree(folder, ignore_errors=True)  # no file of an earlier run may survive
    folder.mkdir(parents=True)
    environment = {k: v for k, v in os.environ.items() if k not in DDS_ENVIRONMENT}
    environment["UGV_BUILD_DIR"] = str(BUILD)
    with open(folder / "run.log", "w") as log:
        command = _command(run, folder, distributed, domain, layers)
        log.write(" ".join(command) + "\n")
        log.flush()
        status = subprocess.run(command, cwd=REPO, env=environment, stdout=log, stderr=subprocess.STDOUT).returncode
    if status != 0:
        tail = (folder / "run.log").read_text().strip().splitlines()[-3:]
        raise RuntimeError("%s seed %d failed (exit %d): %s" % (run.label, run.seed, status, " | ".join(tail)))


def _timed(run, folder, distributed, domain, layers):
    start = time.monotonic()
    _execute(run, folder, distributed, domain, layers)
    return time.monotonic() - start


def run_all(runs, args):
    """Runs every Run (args.jobs at a time) into args.out/runs/...; prints a
    progress line per finished run; returns {run: folder}. Stops at the first
    failure, naming it and its log. Reads args.jobs, .out, .reuse,
    .distributed and .config (the layers): a script with its own parser
    sets every one of them."""
    binaries = ["ugv_sensor", "ugv_channel", "ugv_controller", "ugv_actuator", "ugv_merge"] if args.distributed \
        else ["ugv_sim"]
    missing = [b for b in binaries if not (BUILD / b).exists()]
    if missing:
        sys.exit("missing %s in %s: build first (cmake --build build) or set UGV_BUILD_DIR" %
                 (", ".join(missing), BUILD))
    folders = {run: run.folder(args.out) for run in runs}
    todo = [r for r in runs if not (args.reuse and _finished(r, folders[r]))]
    mode = "deploy/run_scenario.sh" if args.distributed else "ugv_sim"
    print("%d runs (%d kept from an earlier call), %d at a time, with %s" %
          (len(runs), len(runs) - len(todo), args.jobs, mode), flush=True)
    start = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {}
        for index, run in enumerate(todo):
            domain = FIRST_DOMAIN + index % DOMAIN_COUNT
            futures[pool.submit(_timed, run, folders[run], args.distributed, domain, args.config)] = run
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            run = futures[future]
            try:
                seconds = future.result()
            except RuntimeError as error:
                for f in futures:
                    f.cancel()
                sys.exit("%s\n  log: %s" % (error, folders[run] / "run.log"))
            elapsed = time.monotonic() - start
            eta = elapsed / done * (len(todo) - done)
            print("[%3d/%d] %-28s seed %d  %6.1f s   (elapsed %4.0f s, about %4.0f s left)" %
                  (done, len(todo), run.label, run.seed, seconds, elapsed, eta), flush=True)
    print("all runs done in %.0f s" % (time.monotonic() - start), flush=True)
    return folders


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


def metric(metrics, dotted):
    """metrics["a"]["b"] for "a.b"."""
    value = metrics
    for key in dotted.split("."):
        value = value[key]
    return value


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


def slot_count(scenario, duration_s=None):
    """Slots of a run of deploy/scenarios/<scenario>.yaml (its own duration_s
    unless one is given), for --reuse to tell a finished run from another."""
    with open(SCENARIOS / (scenario + ".yaml")) as f:
        config = yaml.safe_load(f)
    duration = float(config.get("duration_s", 50)) if duration_s is None else duration_s
    return int(round(duration / (float(config.get("ts_ms", 10)) / 1000.0)))


def steady_state_figures(metrics):
    """Per run of `metrics`: steady-state position error (cm), heading error (deg), collision slots."""
    return {"position": [100 * metric(x, "tracking.steady_state_position_error_m") for x in metrics],
            "heading": [metric(x, "tracking.steady_state_heading_error_deg") for x in metrics],
            "collisions": [metric(x, "safety.collisions") for x in metrics]}
