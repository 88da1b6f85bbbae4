#!/usr/bin/python3
"""CTest driver for deploy/experiments/realtime_table.py on one short pair
(the circle's first 3 s, seed 9301, loopback): the script's table.csv row
must be what the two runs' own files say (both mean errors, their ratio, the
worst process's miss fraction, the windows, whether trajectory.csv is
identical, whether the real-time run was degraded: kept and marked, not
dropped, and the host probe's columns, recomputed from host_stalls.csv),
its table.md must summarise that row, and bad arguments must
exit 2 naming the flag.

  check_realtime_table.py OUT

Prints one line per check; exits 1 if any failed.
"""
import csv
import filecmp
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "deploy" / "experiments" / "realtime_table.py"
sys.path.insert(0, str(SCRIPT.parent))
from realtime_table import DEGRADED  # noqa: E402  (run_scenario.sh's exit for a degraded run)
from checks import expect, finish  # noqa: E402


def host_figures(row, rt, folder):
    """The host columns, recomputed here from host_stalls.csv and the merged
    metrics: a miss of slot k is explained by a stall overlapping
    [epoch + k Ts - 1 ms, epoch + (k + 1) Ts + 1 ms]."""
    with open(folder / "host_stalls.csv", newline="") as f:
        stalls = [(int(r["start_ns"]), int(r["end_ns"])) for r in csv.DictReader(f)]
    config = yaml.safe_load(open(folder / "config.yaml"))
    epoch, slots, ts = rt["realtime"]["epoch_ns"], rt["run"]["slots"], config["ts_ms"] * 10 ** 6
    end = epoch + slots * ts
    during = [(a, b) for a, b in stalls if b > epoch and a < end]
    expect(int(row["host_stalls"]) == len(during), "host_stalls is the stalls of the run's span (%s of %d recorded)"
           % (row["host_stalls"], len(stalls)))

    def touched(k):
        lo, hi = epoch + k * ts - 10 ** 6, epoch + (k + 1) * ts + 10 ** 6
        return any(a < hi and b > lo for a, b in during)

    worst = max(sum(not touched(k) for k in missed) / slots for missed in rt["realtime"]["missed_slots"].values())
    expect(abs(float(row["worst_unexplained_miss_fraction"]) - worst) < 1e-12,
           "the worst unexplained miss fraction (%s, recomputed %g)" % (row["worst_unexplained_miss_fraction"], worst))
    share = sum(touched(k) for k in range(slots)) / slots
    expect(abs(float(row["slots_touched_by_stalls"]) - share) < 1e-12, "the share of slots a stall touched")
    misses = sum(len(m) for m in rt["realtime"]["missed_slots"].values())
    expect(misses == sum(rt["realtime"]["deadline_misses"].values()),
           "every process's missed slots are listed (%d)" % misses)


def main():
    out = Path(sys.argv[1])
    shutil.rmtree(out, ignore_errors=True)
    # The last domain, away from the gtest ones (20..219) and the shell tests'
    # (220..231); the test runs serially besides.
    domain = "232"
    done = subprocess.run([sys.executable, str(SCRIPT), "--scenarios", "circle", "--seeds", "9301", "--set",
                           "duration_s=3", "--domain", domain, "--out", str(out)], capture_output=True, text=True)
    expect(done.returncode == 0, "the script exits 0 (got %d: %s)" % (done.returncode,
                                                                     (done.stdout + done.stderr).strip()[-300:]))
    rows = list(csv.DictReader(open(out / "table.csv")))
    expect(len(rows) == 1, "table.csv has the one pair")
    row = rows[0]
    if not row["error_ratio"]:
        # Nothing to compare: say why, rather than fail on an empty field.
        expect(False, "the pair was measured (ugv_sim exit %s, real time exit %s)"
               % (row["ugv_sim_exit"], row["realtime_exit"]))
        sys.exit(1)
    ls = yaml.safe_load(open(out / "lockstep" / "circle_seed9301" / "metrics.yaml"))
    rt = yaml.safe_load(open(out / "realtime" / "circle_seed9301" / "metrics.yaml"))
    expect(rt["realtime"] is not None and ls.get("realtime") is None, "one run in real time, one in lock-step")
    ls_cm = 100 * ls["tracking"]["mean_position_error_m"]
    rt_cm = 100 * rt["tracking"]["mean_position_error_m"]
    expect(abs(float(row["lockstep_error_cm"]) - ls_cm) < 1e-9, "the lock-step error is ugv_sim's")
    expect(abs(float(row["realtime_error_cm"]) - rt_cm) < 1e-9, "the real-time error is the merged run's")
    expect(abs(float(row["error_ratio"]) - rt_cm / ls_cm) < 1e-9, "the ratio is theirs")
    misses = rt["realtime"]["deadline_miss_fraction"]
    expect(float(row["worst_deadline_miss_fraction"]) == max(misses.values()) and
           misses[row["worst_process"]] == max(misses.values()), "the worst process and its miss fraction")
    guide = rt["controller"]["path_guide"]
    expect(int(row["windows_adopted"]) == guide["windows_adopted"] and
           int(row["windows_adopted_late"]) == guide["windows_adopted_late"], "the windows adopted, and late")
    identical = filecmp.cmp(out / "lockstep" / "circle_seed9301" / "trajectory.csv",
                            out / "realtime" / "circle_seed9301" / "trajectory.csv", shallow=False)
    expect(row["identical_to_ugv_sim"] == str(identical), "identical_to_ugv_sim is the files' comparison")
    # 300 slots: one host stall of 30 ms misses 1 % and degrades the run,
    # which the table must keep and mark, not drop.
    expect(row["degraded"] == str(bool(rt["realtime"]["degraded"])) and
           (row["realtime_exit"] == str(DEGRADED)) == bool(rt["realtime"]["degraded"]),
           "degraded is the merged run's verdict (%s), and its exit says so (%s)"
           % (rt["realtime"]["degraded"], row["realtime_exit"]))
    table = (out / "table.md").read_text()
    summary = [line for line in table.splitlines() if line.startswith("| circle |")]
    expect(len(summary) == 1 and ("%.2f (%.2f)" % (rt_cm, rt_cm)) in summary[0] and
           ("of %d" % guide["windows_adopted"]) in summary[0], "table.md summarises the pair")

    host_figures(row, rt, out / "realtime" / "circle_seed9301")

    for bad, flag in ((["--seeds", "9-3"], "--seeds"), (["--scenarios", "square"], "--scenarios"),
                      (["--layout", "sky"], "--layout")):
        refused = subprocess.run([sys.executable, str(SCRIPT)] + bad + ["--out", str(out / "bad")],
                                 capture_output=True, text=True)
        expect(refused.returncode == 2 and flag in refused.stderr, "%s is refused with exit 2" % " ".join(bad))
    finish()


main()
