#!/usr/bin/python3
"""The guided controller in real time against its lock-step twin: for each
scenario and seed, one `ugv_sim` run (the lock-step figure: a lock-step run
equals it byte for byte, `ctest -R distributed.lockstep`) and one real-time
run of the four processes, one after the other, never two at once (real
time needs the cores). --layout loopback (the default) runs them on this
host (deploy/run_scenario.sh --mode realtime); --layout netns as a vehicle
and a ground station in network namespaces, 2 ms and 5 % loss each way
(tests/netns/netns_realtime_test.sh; root).

  deploy/experiments/realtime_table.py [--layout loopback|netns] [--scenarios circle eight]
                                       [--seeds 9301-9310] [--domain 61]
                                       [--out results/realtime_table] [--set key=value ...]
                                       [--no-host-probe]

Writes to --out: table.csv (a row per run pair: both mean errors and their
ratio, the worst process's deadline-miss fraction, collisions, least true
clearance, the path guide's windows adopted and adopted late, whether the two
trajectory.csv files are identical, whether the real-time run was degraded,
and what the host probe saw: the host's stalls during the real-time run and
the misses none of them explains, host_probe.py),
table.md (the same, and per scenario the median and worst), and each run's
folder under lockstep/ and realtime/. A degraded real-time run (more misses
than run.max_deadline_miss_fraction, or a process absent for some slots) is
measured and counted like any other. Each real-time folder gets
host_stalls.csv. Exit status: 0 when every run finished,
degraded or not, 1 when one failed (its row says which), 2 on bad arguments. Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
"""
import argparse
import contextlib
import filecmp
import os
import shutil
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
import host_probe  # noqa: E402
from campaign_store import metric  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("UGV_BUILD_DIR", REPO / "build"))
# The per-process deadline-miss fraction issue 28 asks for at most.
MISS_TARGET = 0.001
# deploy/run_scenario.sh's exit for a real-time run it merged but judged degraded.
DEGRADED = 6


def seed_range(text):
    first, _, last = text.partition("-")
    try:
        seeds = list(range(int(first), int(last or first) + 1))
    except ValueError:
        raise argparse.ArgumentTypeError("expected N or N-M, got '%s'" % text)
    if not seeds:
        raise argparse.ArgumentTypeError("expected N-M with N <= M, got '%s'" % text)
    return seeds


def run(command, log):
    with open(log, "w") as f:
        return subprocess.run(command, stdout=f, stderr=subprocess.STDOUT).returncode


def pair(scenario, seed, args):
    config = REPO / "deploy" / "scenarios" / (scenario + ".yaml")
    sets = [x for s in args.set for x in ("--set", s)]
    lockstep = args.out / "lockstep" / ("%s_seed%d" % (scenario, seed))
    realtime = args.out / "realtime" / ("%s_seed%d" % (scenario, seed))
    for folder in (lockstep, realtime):
        folder.parent.mkdir(parents=True, exist_ok=True)
    sim_rc = run([str(BUILD / "ugv_sim"), "--config", str(config), "--seed", str(seed), "--out", str(lockstep),
                  "--log-level", "warn"] + sets, str(lockstep) + ".log")
    probe = host_probe.HostProbe() if args.host_probe else None
    probe_error = None
    try:
        with probe or contextlib.nullcontext():
            rt_rc = realtime_run(config, seed, realtime, sets, args)
    except host_probe.ProbeError as e:
        rt_rc, probe_error = 1, str(e)
    row = {"scenario": scenario, "seed": seed, "ugv_sim_exit": sim_rc, "realtime_exit": rt_rc}
    if probe_error:
        # A run without the probe's record is not one of this table's.
        print("host probe: %s" % probe_error, file=sys.stderr)
        return row
    # A degraded run (too many misses, or a part absent for some slots) is
    # still a measured run, and the table counts it: leaving it out would
    # leave out the runs the host treated worst.
    if sim_rc != 0 or rt_rc not in (0, DEGRADED):
        return row
    ls, rt = common.read_metrics(lockstep), common.read_metrics(realtime)
    misses = metric(rt, "realtime.deadline_miss_fraction")
    row.update({
        "lockstep_error_cm": 100 * metric(ls, "tracking.mean_position_error_m"),
        "realtime_error_cm": 100 * metric(rt, "tracking.mean_position_error_m"),
        "worst_deadline_miss_fraction": max(misses.values()),
        "worst_process": max(misses, key=misses.get),
        "collisions": metric(rt, "safety.collisions"),
        "min_true_clearance_m": metric(rt, "safety.min_clearance_m"),
        "windows_adopted": metric(rt, "controller.path_guide.windows_adopted"),
        "windows_adopted_late": metric(rt, "controller.path_guide.windows_adopted_late"),
        "identical_to_ugv_sim": filecmp.cmp(lockstep / "trajectory.csv", realtime / "trajectory.csv", shallow=False),
        "degraded": bool(metric(rt, "realtime.degraded")),
    })
    row["error_ratio"] = row["realtime_error_cm"] / row["lockstep_error_cm"]
    if probe:
        row.update(host_figures(rt, realtime, probe.stalls))
    return row


def host_figures(rt, realtime, stalls):
    """What the host probe saw during the real-time run (written to its
    folder as host_stalls.csv) and the misses no stall explains."""
    host_probe.write_stalls(realtime / "host_stalls.csv", stalls)
    found = host_probe.explain(rt, stalls, common.read_config(realtime)["ts_ms"] * 1e-3)
    unexplained = {p: f["unexplained_fraction"] for p, f in found["processes"].items()}
    return {"host_stalls": found["stalls"], "longest_host_stall_ms": found["longest_stall_ms"],
            "slots_touched_by_stalls": found["touched_slot_share"],
            "worst_unexplained_miss_fraction": max(unexplained.values()),
            # No process, when no miss is left unexplained.
            "worst_unexplained_process": max(unexplained, key=unexplained.get) if any(unexplained.values()) else ""}


def realtime_run(config, seed, realtime, sets, args):
    """The real-time run of a pair, merged into `realtime`; its exit status
    (run_scenario.sh's: 0, DEGRADED, or a failure)."""
    if args.layout == "loopback":
        return run([str(REPO / "deploy" / "run_scenario.sh"), str(config), "--mode", "realtime", "--domain",
                    str(args.domain), "--seed", str(seed), "--out", str(realtime)] + sets, str(realtime) + ".log")
    kept = Path(str(realtime) + ".netns")
    env = dict(os.environ, UGV_BUILD_DIR=str(BUILD), UGV_NETNS_SEED=str(seed),
               UGV_NETNS_SCENARIO=str(config), UGV_NETNS_KEEP_DIR=str(kept))
    with open(str(realtime) + ".log", "w") as f:
        # Its exit is its own check's (2.5 x ugv_sim's error, 5 % misses);
        # the table judges the run by its metrics, so a merged run counts.
        subprocess.run(["bash", str(REPO / "tests" / "netns" / "netns_realtime_test.sh")], env=env,
                       stdout=f, stderr=subprocess.STDOUT)
    if not (kept / "merged" / "metrics.yaml").exists():
        return 1
    shutil.rmtree(realtime, ignore_errors=True)
    shutil.move(str(kept / "merged"), str(realtime))
    return 0


def summary(rows, scenario):
    done = [r for r in rows if r["scenario"] == scenario and "error_ratio" in r]
    if not done:
        return [scenario, "—", "—", "—", "—", "—", "—", "—", "0 of %d" % sum(r["scenario"] == scenario for r in rows),
                "—", "—", "—", "—"]
    return [scenario,
            common.median_worst([r["lockstep_error_cm"] for r in done], 2),
            common.median_worst([r["realtime_error_cm"] for r in done], 2),
            common.median_worst([r["error_ratio"] for r in done], 3),
            "%s %%, at most %.1f %% on %d of %d" % (
                common.median_worst([100 * r["worst_deadline_miss_fraction"] for r in done], 2),
                100 * MISS_TARGET, sum(r["worst_deadline_miss_fraction"] <= MISS_TARGET for r in done), len(done)),
            sum(r["collisions"] for r in done),
            "%.3f" % min(r["min_true_clearance_m"] for r in done),
            "%d of %d" % (sum(r["windows_adopted_late"] for r in done), sum(r["windows_adopted"] for r in done)),
            "%d of %d" % (sum(r["identical_to_ugv_sim"] for r in done), len(done)),
            "%d of %d" % (sum(r["degraded"] for r in done), len(done))] + host_summary(done)


def host_summary(done):
    """The host columns of a scenario's summary: the misses no host stall
    explains (worst process of a run), the stalls per run and the longest,
    and the share of slots a stall touched. Dashes without the probe."""
    probed = [r for r in done if "host_stalls" in r]
    if len(probed) < len(done):
        return ["—", "—", "—"]
    return ["%s %%, at most %.1f %% on %d of %d" % (
                common.median_worst([100 * r["worst_unexplained_miss_fraction"] for r in probed], 2),
                100 * MISS_TARGET, sum(r["worst_unexplained_miss_fraction"] <= MISS_TARGET for r in probed),
                len(probed)),
            "%s, longest %.1f ms" % (common.median_worst([r["host_stalls"] for r in probed], 0),
                                     max(r["longest_host_stall_ms"] for r in probed)),
            "%s %%" % common.median_worst([100 * r["slots_touched_by_stalls"] for r in probed], 2)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--layout", choices=["loopback", "netns"], default="loopback")
    parser.add_argument("--scenarios", nargs="+", default=["circle", "eight"], choices=["circle", "eight"])
    parser.add_argument("--seeds", type=seed_range, default=seed_range("9301-9310"),
                        help="N or N-M (default 9301-9310, seeds no option was tuned on)")
    parser.add_argument("--domain", type=int, default=61, help="DDS domain of the real-time runs (default 61)")
    parser.add_argument("--out", type=Path, default=REPO / "results" / "realtime_table")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a key for both runs of every pair (repeatable)")
    parser.add_argument("--no-host-probe", dest="host_probe", action="store_false",
                        help="run no host probe beside the real-time runs (host_probe.py; needs root)")
    args = parser.parse_args()
    if args.host_probe:
        try:
            host_probe.HostProbe()
        except host_probe.ProbeError as e:
            parser.error("%s; or --no-host-probe" % e)
        if os.geteuid() != 0:
            parser.error("the host probe runs at SCHED_FIFO %d: run as root, or --no-host-probe"
                         % host_probe.PROBE_PRIORITY)
    if not (BUILD / "ugv_sim").exists():
        parser.error("%s/ugv_sim not found: build first (deploy/setup.sh), or set UGV_BUILD_DIR" % BUILD)
    if args.layout == "netns" and args.set:
        parser.error("--set: the netns layout runs the scenario as it is")
    if args.layout == "netns" and os.geteuid() != 0:
        parser.error("--layout netns: network namespaces need root")
    rows, total = [], len(args.scenarios) * len(args.seeds)
    for scenario in args.scenarios:
        for seed in args.seeds:
            rows.append(pair(scenario, seed, args))
            r = rows[-1]
            print("[%d/%d] %s seed %d: %s" % (len(rows), total, scenario, seed,
                                             "lock-step %.2f cm, real time %.2f cm (x %.3f), worst miss %.2f %%"
                                             % (r["lockstep_error_cm"], r["realtime_error_cm"], r["error_ratio"],
                                                100 * r["worst_deadline_miss_fraction"])
                                             if "error_ratio" in r else
                                             "FAILED (ugv_sim exit %d, real time exit %d)"
                                             % (r["ugv_sim_exit"], r["realtime_exit"])), flush=True)
    columns = ["scenario", "seed", "ugv_sim_exit", "realtime_exit", "lockstep_error_cm", "realtime_error_cm",
               "error_ratio", "worst_deadline_miss_fraction", "worst_process", "collisions", "min_true_clearance_m",
               "windows_adopted", "windows_adopted_late", "identical_to_ugv_sim", "degraded", "host_stalls",
               "longest_host_stall_ms", "slots_touched_by_stalls", "worst_unexplained_miss_fraction",
               "worst_unexplained_process"]
    table_rows = [{c: r.get(c, "") for c in columns} for r in rows]
    header = ["scenario", "lock-step error, cm", "real-time error, cm", "real time / lock-step",
              "deadline misses, the worst process of a run", "collisions", "least true clearance, m",
              "windows adopted late", "real time identical to ugv_sim", "real time degraded",
              "deadline misses no host stall explains, the worst process of a run",
              "host stalls of >= %g ms a run" % host_probe.DEFAULT_THRESHOLD_MS, "slots a host stall touched"]
    seeds = "%d-%d" % (args.seeds[0], args.seeds[-1])
    where = "on loopback" if args.layout == "loopback" else "vehicle / ground station, 2 ms and 5 % loss each way"
    common.write_tables(args.out, table_rows, "Guided MPC, real time %s, against lock-step (seeds %s)" % (where, seeds),
                        header, [summary(rows, s) for s in args.scenarios],
                        notes=["Median (worst) over the seeds; lock-step is ugv_sim, which a lock-step run equals.",
                               "A miss is explained when a host stall of >= %g ms (cyclictest at SCHED_FIFO %d "
                               "beside the run, host_probe.py) overlaps its slot, widened by 1 ms either side; "
                               "'slots a host stall touched' is how often that happens by chance."
                               % (host_probe.DEFAULT_THRESHOLD_MS, host_probe.PROBE_PRIORITY),
                               "Command: deploy/experiments/realtime_table.py --layout %s --seeds %s" % (args.layout, seeds)])
    sys.exit(0 if all("error_ratio" in r for r in rows) else 1)


if __name__ == "__main__":
    main()
