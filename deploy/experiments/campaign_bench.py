#!/usr/bin/python3
"""The campaign runner's cost and throughput (docs/results.md, "Campaigns"):

  deploy/experiments/campaign_bench.py [--runs 40] [--set KEY=VALUE]... [--rounds 3] [--out DIR]

The same RUNS runs (the circle with the --set overrides, by default
controller.algorithm=lqr: the whole 50 s in about a second, so the
runner's share shows; seeds 1..RUNS), alternated
ROUNDS times: one by one with ugv_sim directly, then as a campaign on a
local cluster of one worker (a fresh --out each time). Per-run cost of the
campaign: the interval between consecutive runs landing in --out (each
folder's campaign_run.yaml is written when its run arrives; the first run,
which waits for the cluster to start, is left out); of ugv_sim: its wall
time. Overhead = median interval / median ugv_sim time - 1; the runner's
own share = the interval less that run's ugv_sim time on its worker
(campaign_run.yaml's seconds), median. Then the same
campaign on two workers: throughput (runs per minute between the first and
the last run landing) with 1 and 2 workers side by side. Writes
bench.yaml and prints a table; nothing is asserted (wall clock).
"""
import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import campaign  # noqa: E402
import campaign_store  # noqa: E402

SCENARIO = campaign.REPO / "deploy" / "scenarios" / "circle.yaml"


def direct(runs, sets, out):
    """ugv_sim's wall time for each run, each into a new folder, as in a
    campaign (rewriting the files of an earlier run costs ext4 about 12 %
    more: it flushes a truncated file's data when it is closed)."""
    times = []
    for seed in range(1, runs + 1):
        start = time.monotonic()
        subprocess.run([str(campaign.BUILD / "ugv_sim"), "--config", str(SCENARIO), "--seed", str(seed)] +
                       [a for s in sets for a in ("--set", s)] + ["--out", str(out / str(seed)), "--log-level", "warn"],
                       check=True)
        times.append(time.monotonic() - start)
    return times


def through_campaign(runs, sets, jobs, out):
    """([(landing time, ugv_sim's seconds on its worker)] sorted by landing;
    the client's wall time)."""
    path = out.parent / (out.name + ".yaml")
    grid = {s.split("=", 1)[0]: [yaml.safe_load(s.split("=", 1)[1])] for s in sets}
    path.write_text(yaml.safe_dump({"scenarios": [str(SCENARIO)], "set": grid, "seeds": {"first": 1, "count": runs}}))
    start = time.monotonic()
    subprocess.run([sys.executable, str(campaign.REPO / "deploy/experiments/campaign.py"), str(path), "--out",
                    str(out), "--jobs", str(jobs)], check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - start
    records = (out / "runs").glob("*/" + campaign_store.RECORD)
    return sorted((p.stat().st_mtime, yaml.safe_load(p.read_text())["seconds"]) for p in records), wall


def rate(landed):
    return 60 * (len(landed) - 1) / (landed[-1][0] - landed[0][0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--set", action="append", metavar="KEY=VALUE", help="default controller.algorithm=lqr")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--out", type=Path, default=Path(tempfile.mkdtemp(prefix="campaign_bench.")))
    args = parser.parse_args()
    sets = args.set or ["controller.algorithm=lqr"]
    if args.runs < 3 or args.rounds < 1 or any("=" not in s for s in sets):
        parser.error("--runs at least 3, --rounds at least 1, --set KEY=VALUE")
    sims, intervals, shares, one = [], [], [], []
    for round_ in range(args.rounds):
        sims += direct(args.runs, sets, args.out / ("direct_%d" % round_))
        landed, wall = through_campaign(args.runs, sets, 1, args.out / ("jobs1_%d" % round_))
        intervals += [b[0] - a[0] for a, b in zip(landed, landed[1:])]
        shares += [b[0] - a[0] - b[1] for a, b in zip(landed, landed[1:])]  # the interval less ugv_sim's own time
        one.append((rate(landed), wall))
        print("round %d: ugv_sim median %.3f s, campaign interval median %.3f s" % (
            round_ + 1, statistics.median(sims), statistics.median(intervals)), flush=True)
    landed, wall = through_campaign(args.runs, sets, 2, args.out / "jobs2")
    two = (rate(landed), wall)
    overhead = statistics.median(intervals) / statistics.median(sims) - 1
    result = {"runs": args.runs, "set": sets, "rounds": args.rounds,
              "ugv_sim_median_s": round(statistics.median(sims), 4),
              "campaign_interval_median_s": round(statistics.median(intervals), 4),
              "overhead": round(overhead, 4),
              "runner_share_median_ms": round(1000 * statistics.median(shares), 1),
              "one_worker": {"runs_per_min": [round(r, 2) for r, _ in one], "wall_s": [round(w, 1) for _, w in one]},
              "two_workers": {"runs_per_min": round(two[0], 2), "wall_s": round(two[1], 1)}}
    (args.out / "bench.yaml").write_text(yaml.safe_dump(result, sort_keys=False))
    print("| | per run, median (s) | runs/min | campaign wall (s) |\n| --- | --- | --- | --- |")
    print("| ugv_sim alone, one at a time | %.3f | %.1f | — |" % (statistics.median(sims),
                                                                  60 / statistics.median(sims)))
    print("| campaign, 1 worker | %.3f | %s | %s |" % (statistics.median(intervals),
                                                      " / ".join("%.1f" % r for r, _ in one),
                                                      " / ".join("%.0f" % w for _, w in one)))
    print("| campaign, 2 workers | — | %.1f | %.0f |" % two)
    print("overhead per run: %+.1f %% (median over %d x %d runs); the runner's own share of an interval (less "
          "ugv_sim's time on the worker): %.1f ms, median; %s" % (100 * overhead, args.rounds, args.runs,
                                                                   1000 * statistics.median(shares),
                                                                   args.out / "bench.yaml"))


if __name__ == "__main__":
    main()
