#!/usr/bin/python3
"""CTest driver for deploy/experiments/host_probe.py: cyclictest's --spike
lines become stalls (hand-read from a captured sample); which misses a stall
explains, and how many slots stalls touch, on a hand-laid run of 10 ms
slots; the probe itself, run for 3 s, records what cyclictest reported and
the standalone command prints its summary; a probe that sees no stall past
its threshold succeeds with none; bad arguments exit 2.

  check_host_probe.py

Prints one line per check; exits 1 if any failed.
"""
import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "deploy" / "experiments" / "host_probe.py"
sys.path.insert(0, str(SCRIPT.parent))
import host_probe  # noqa: E402
from host_probe import Stall  # noqa: E402
from checks import expect, finish  # noqa: E402



def parsing():
    # As cyclictest 2.4 prints them (-c 1 --spike=1000 -q), out of order
    # across threads.
    text = ("T: 1 Spike:    2464: TS: 1798183423367699\n"
            "T: 0 Spike:    3077: TS: 1798183409163657\n"
            "spikes = 2\n")
    stalls = host_probe.parse_cyclictest(text)
    expect(stalls == [Stall(0, 1798183409160580000, 1798183409163657000),
                      Stall(1, 1798183423365235000, 1798183423367699000)],
           "spike lines are stalls from due to actual wake-up, in ns, in time order")
    expect(abs(host_probe.stall_ms(stalls[0]) - 3.077) < 1e-9, "a stall's length is the spike's latency")
    # As cyclictest 2.4 ends a run in which no wake-up passed the threshold:
    # the threads' summaries, no spike line and no "spikes =" line.
    quiet = ("# /dev/cpu_dma_latency set to 0us\n"
             "T: 0 ( 1610) P:99 I:1000 C:   5930 Min:      7 Act:   31 Avg:   31 Max:     715\n"
             "T: 1 ( 1611) P:99 I:1500 C:   3952 Min:     12 Act:   40 Avg:   33 Max:     476\n")
    expect(host_probe.parse_cyclictest(quiet) == [] and host_probe.measured_wakeups(quiet) == 9882,
           "a run with no stall: no stalls, and the wake-ups the threads measured")
    expect(host_probe.measured_wakeups("# /dev/cpu_dma_latency set to 0us\n") == 0,
           "no thread summary: nothing was measured")


def explaining():
    epoch, ms = 10**18, 10**6
    # Slot k spans [epoch + 10k ms, epoch + 10(k+1) ms), widened by the 1 ms
    # probe interval either side.
    stalls = [Stall(0, epoch + 100 * ms + 5 * ms, epoch + 100 * ms + 7 * ms),  # inside slot 10
              Stall(1, epoch + 300 * ms - 45 * ms, epoch + 300 * ms - 0 * ms),  # slots 25..29, and 30's margin
              Stall(0, epoch + 700 * ms + 9 * ms + ms // 2, epoch + 700 * ms + 10 * ms + ms // 2),  # 70 and 71
              Stall(1, epoch - 50 * ms, epoch - 40 * ms),  # before the run
              Stall(0, epoch + 1000 * ms, epoch + 1010 * ms)]  # after it (100 slots)
    metrics = {"run": {"slots": 100},
               "realtime": {"epoch_ns": epoch,
                            "missed_slots": {"sensor": [10, 27, 30, 31, 71],
                                             "controller": [],
                                             "actuator": [50]}}}
    found = host_probe.explain(metrics, stalls, 0.010)
    sensor = found["processes"]["sensor"]
    expect(sensor["missed"] == 5 and sensor["unexplained_slots"] == [31],
           "slot 31 is the sensor's one miss no stall overlaps (got %s)" % sensor["unexplained_slots"])
    expect(abs(sensor["unexplained_fraction"] - 0.01) < 1e-12, "its fraction is of the run's 100 slots")
    expect(found["processes"]["controller"]["unexplained"] == 0, "a process that missed nothing")
    expect(found["processes"]["actuator"]["unexplained_slots"] == [50], "a miss with no stall near it")
    expect(found["stalls"] == 3, "the stalls before and after the run are not the run's (got %d)" % found["stalls"])
    expect(abs(found["longest_stall_ms"] - 45.0) < 1e-9, "the longest stall of the run")
    # Touched: slot 10 alone (its stall is 3 ms from either edge, past the
    # 1 ms margins of 9 and 11); 25..29 and 30 (the stall ends at 30's start,
    # inside its margin; 24's window ends at 251 ms, before the stall); 70
    # and 71: 1 + 6 + 2.
    expect(abs(found["touched_slot_share"] - 0.09) < 1e-12,
           "9 of the 100 slots are touched (got %.2f)" % found["touched_slot_share"])


def probing():
    if os.geteuid() != 0:
        expect(False, "root, to run cyclictest at SCHED_FIFO 99")
        return
    done = subprocess.run([sys.executable, str(SCRIPT), "--seconds", "3", "--threshold-ms", "0.02"],
                          capture_output=True, text=True)
    # 0.02 ms is below an idle wake-up's latency, so nearly every wake-up
    # (2 CPUs x 1000 a second) is a recorded stall.
    lines = done.stdout.splitlines()
    expect(done.returncode == 0 and any(">=   0.0 ms:" in line for line in lines),
           "the standalone probe prints its summary (%s)" % (done.stdout + done.stderr).strip()[-300:])
    count = int(next(line for line in lines if ">=   0.0 ms:" in line).split(":")[1].split()[0]) if lines else 0
    expect(count > 1000, "with a threshold below any wake-up's latency it records most wake-ups (%d in 3 s)" % count)
    # A threshold no wake-up reaches on a running host (10 s): no stall, and
    # no error (cyclictest then prints no spike count at all).
    with host_probe.HostProbe(threshold_ms=10000) as probe:
        time.sleep(1)
    expect(probe.stalls == [], "a probe that saw no stall past its threshold records none and succeeds")
    for bad in (["--seconds", "0"], ["--threshold-ms", "-1"], ["--ts-ms", "x"]):
        done = subprocess.run([sys.executable, str(SCRIPT)] + bad, capture_output=True, text=True)
        expect(done.returncode == 2 and bad[0] in done.stderr, "%s exits 2 naming the flag" % " ".join(bad))


def main():
    parsing()
    explaining()
    probing()
    finish()


if __name__ == "__main__":
    main()
