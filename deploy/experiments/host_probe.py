#!/usr/bin/python3
"""How long the host stalls the real-time processes, and which deadline
misses a stall explains.

A real-time run misses a deadline when some process of it did not run in
time. On a shared or virtual host that can be the host: a vCPU descheduled
for 10-70 ms stops whatever runs on it, whatever its priority. This module
runs cyclictest (Debian's rt-tests) beside a run, a thread per CPU at
SCHED_FIFO 99 (above the run's processes, run.realtime_priority) waking
every millisecond on the system clock, and records every wake-up later than
the threshold: the CPU was unavailable from the wake-up's due time to its
actual time. The run's metrics.yaml says which slots each process missed
(realtime.missed_slots, realtime.epoch_ns); a miss is explained when a stall
overlaps its slot, widened by one probe interval either side (the stall may
have begun up to an interval before the probe's due wake-up). How often
that happens by chance is the share of the run's slots such a window covers,
reported beside it.

  deploy/experiments/host_probe.py [--seconds 60] [--threshold-ms 1] [--ts-ms 10]

measures the host alone (run it before a campaign to see what real time can
expect of it) and prints the stalls by length, per minute, and the share of
slots of --ts-ms they touch. realtime_table.py uses HostProbe and explain()
for each real-time run and writes host_stalls.csv into its folder.
Needs root (SCHED_FIFO 99, mlockall). Exit status: 0, 1 if cyclictest
failed, 2 on bad arguments or if cyclictest is missing.
"""
import argparse
import csv
import re
import shutil
import signal
import subprocess
import tempfile
import time
from collections import namedtuple
from pathlib import Path

# Above run.realtime_priority (default 10) and anything a run's processes
# may be given: the probe must see the host, not the run's own load.
PROBE_PRIORITY = 99
PROBE_INTERVAL_US = 1000
DEFAULT_THRESHOLD_MS = 1.0

# One stall: `cpu` was unavailable from start_ns to end_ns (system clock).
Stall = namedtuple("Stall", "cpu start_ns end_ns")
_SPIKE = re.compile(r"T:\s*(\d+)\s+Spike:\s*(\d+):\s*TS:\s*(\d+)")
# A thread's summary, printed when cyclictest ends, with the wake-ups it
# measured (C:).
_THREAD_SUMMARY = re.compile(r"^T:\s*\d+\s+\(\s*\d+\)\s+P:\s*\d+\s+I:\s*\d+\s+C:\s*(\d+)", re.MULTILINE)


class ProbeError(Exception):
    pass


def stall_ms(stall):
    return (stall.end_ns - stall.start_ns) * 1e-6


def measured_wakeups(text):
    """The wake-ups cyclictest says its threads measured (the summary lines
    it prints when it ends), or 0 if it printed none. "spikes = N" is no
    sign: cyclictest leaves it out when no wake-up passed the threshold."""
    return sum(int(count) for count in _THREAD_SUMMARY.findall(text))


def parse_cyclictest(text):
    """The stalls in cyclictest --spike output (-c 1: latency and time in us,
    the time being the actual wake-up on the system clock)."""
    stalls = []
    for match in _SPIKE.finditer(text):
        cpu, latency_us, woke_us = (int(g) for g in match.groups())
        stalls.append(Stall(cpu, (woke_us - latency_us) * 1000, woke_us * 1000))
    return sorted(stalls, key=lambda s: s.start_ns)


class HostProbe:
    """cyclictest for the duration of a `with` block; .stalls after it.

    `threshold_ms`: the shortest late wake-up recorded (a wake-up is 0.05 ms
    late on an idle host)."""

    def __init__(self, threshold_ms=DEFAULT_THRESHOLD_MS):
        if shutil.which("cyclictest") is None:
            raise ProbeError("cyclictest not found: install Debian's rt-tests (deploy/setup.sh does)")
        self.threshold_ms = threshold_ms
        self.stalls = []
        self._process = None
        self._output = None

    def __enter__(self):
        self._output = tempfile.TemporaryFile(mode="w+")
        self._process = subprocess.Popen(
            ["cyclictest", "--smp", "--mlockall", "--quiet", "--priority", str(PROBE_PRIORITY),
             "--interval", str(PROBE_INTERVAL_US), "--clock", "1",
             "--spike", str(int(self.threshold_ms * 1000)), "--spike-nodes", "1000000"],
            stdout=self._output, stderr=subprocess.STDOUT, text=True)
        return self

    def __exit__(self, *exc):
        early = self._process.poll() is not None
        if not early:
            self._process.send_signal(signal.SIGINT)
        code = self._process.wait(timeout=30)
        self._output.seek(0)
        text = self._output.read()
        self._output.close()
        # cyclictest prints each thread's summary when it ends as asked;
        # without one (no root, bad options) it measured nothing. A host that
        # never stalled past the threshold leaves no spike line, and that is
        # a measurement too.
        if early or code != 0 or measured_wakeups(text) == 0:
            raise ProbeError("cyclictest failed (exit %s): %s" % (code, text.strip()[-300:]))
        self.stalls = parse_cyclictest(text)
        return False


def write_stalls(path, stalls):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["cpu", "start_ns", "end_ns", "length_ms"])
        for s in stalls:
            out.writerow([s.cpu, s.start_ns, s.end_ns, "%.3f" % stall_ms(s)])


def read_stalls(path):
    with open(path, newline="") as f:
        return [Stall(int(r["cpu"]), int(r["start_ns"]), int(r["end_ns"])) for r in csv.DictReader(f)]


def _slot_window(k, epoch_ns, ts_ns):
    margin = PROBE_INTERVAL_US * 1000
    return epoch_ns + k * ts_ns - margin, epoch_ns + (k + 1) * ts_ns + margin


def _touched_slots(stalls, epoch_ns, ts_ns, slots):
    """The slots of [0, slots) whose window a stall overlaps."""
    touched = set()
    margin = PROBE_INTERVAL_US * 1000
    for s in stalls:
        first = max(0, (s.start_ns - margin - epoch_ns) // ts_ns)
        last = min(slots - 1, (s.end_ns + margin - epoch_ns) // ts_ns)
        for k in range(first, last + 1):
            lo, hi = _slot_window(k, epoch_ns, ts_ns)
            if s.start_ns < hi and s.end_ns > lo:
                touched.add(k)
    return touched


def explain(metrics, stalls, ts_s):
    """For a merged real-time run's metrics: per process, its missed slots
    and those no stall explains; and the stalls of the run, their longest
    and the share of the run's slots a stall touches (the chance that a slot
    is explained by coincidence)."""
    realtime = metrics["realtime"]
    epoch_ns, slots = int(realtime["epoch_ns"]), int(metrics["run"]["slots"])
    ts_ns = round(ts_s * 1e9)
    during = [s for s in stalls if s.end_ns > epoch_ns and s.start_ns < epoch_ns + slots * ts_ns]
    touched = _touched_slots(during, epoch_ns, ts_ns, slots)
    processes = {}
    for process, missed in (realtime.get("missed_slots") or {}).items():
        unexplained = [k for k in missed or [] if k not in touched]
        processes[process] = {"missed": len(missed or []), "unexplained": len(unexplained),
                              "unexplained_fraction": len(unexplained) / slots if slots else 0.0,
                              "unexplained_slots": unexplained}
    return {"processes": processes, "stalls": len(during),
            "longest_stall_ms": max((stall_ms(s) for s in during), default=0.0),
            "touched_slot_share": len(touched) / slots if slots else 0.0}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=60.0, help="how long to measure (default 60)")
    parser.add_argument("--threshold-ms", type=float, default=DEFAULT_THRESHOLD_MS,
                        help="the shortest stall recorded (default %g)" % DEFAULT_THRESHOLD_MS)
    parser.add_argument("--ts-ms", type=float, default=10.0, help="the slot the share is of (default 10)")
    parser.add_argument("--csv", type=Path, help="also write the stalls here")
    args = parser.parse_args()
    if args.seconds <= 0 or args.threshold_ms <= 0 or args.ts_ms <= 0:
        parser.error("--seconds, --threshold-ms and --ts-ms must be positive")
    try:
        probe = HostProbe(args.threshold_ms)
    except ProbeError as e:
        parser.exit(2, "host_probe.py: %s\n" % e)
    try:
        with probe:
            start_ns = time.time_ns()
            time.sleep(args.seconds)
            end_ns = time.time_ns()
    except ProbeError as e:
        parser.exit(1, "host_probe.py: %s\n" % e)
    stalls = [s for s in probe.stalls if start_ns <= s.end_ns <= end_ns]
    if args.csv:
        write_stalls(args.csv, stalls)
    minutes = args.seconds / 60.0
    ts_ns = round(args.ts_ms * 1e6)
    slots = int((end_ns - start_ns) // ts_ns)
    touched = _touched_slots(stalls, start_ns, ts_ns, slots)
    print("host stalls over %.0f s (cyclictest, a thread per CPU at SCHED_FIFO %d, every %d us):"
          % (args.seconds, PROBE_PRIORITY, PROBE_INTERVAL_US))
    for bound in (args.threshold_ms, 5.0, 10.0, 50.0):
        if bound < args.threshold_ms:
            continue
        n = sum(stall_ms(s) >= bound for s in stalls)
        print("  >= %5.1f ms: %5d (%.1f a minute)" % (bound, n, n / minutes))
    print("  longest: %.1f ms" % max((stall_ms(s) for s in stalls), default=0.0))
    print("  %d of %d slots of %g ms touched by a stall (%.2f %%)"
          % (len(touched), slots, args.ts_ms, 100.0 * len(touched) / max(slots, 1)))


if __name__ == "__main__":
    main()
