#!/usr/bin/python3
"""deploy/experiments/campaign.py end to end on real runs (short PID and LQR
runs of ugv_sim, a few tenths of a second each):

- interrupted: a 16-run campaign on the local cluster (--jobs 2) gets
  SIGINT once its first run is in; it exits 130 with only whole run
  folders and no ugv_sim left running; started again it makes exactly the
  runs not yet made, leaves the others untouched, and every trajectory.csv
  equals ugv_sim's run alone; every port the cluster opened is on loopback;
- a failed run: a grid with an unknown controller records that run as
  failed with ugv_sim's exit code 2 and its log naming the key, and the
  campaign exits 1 saying 1 of 2 runs failed; started again, it retries
  only that run;
- lock-step: a run in mode lockstep (four DDS processes, loopback) lands
  in the folder named by the merge's own run id, the C++ one, and its
  trajectory.csv equals ugv_sim's;
- another build: on a loopback `dask scheduler` with two `dask worker`s,
  one of them with a ugv_sim that differs by one byte, the campaign names
  and refuses that worker and the other makes every run.

    check_campaign_runs.py WORK_DIR
"""
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from check_tracking_bound import BUILD, REPO, expect, run_checks  # noqa: E402

CAMPAIGN = REPO / "deploy" / "experiments" / "campaign.py"
DASK = shutil.which("dask") or "/usr/bin/dask"
RESUME_SEEDS = (701, 16)  # first, count: seeds no other test uses, to find this test's ugv_sim processes


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def index(out):
    with open(out / "index.csv", newline="") as f:
        return list(csv.DictReader(f))


def campaign(path, out, *options):
    command = [sys.executable, str(CAMPAIGN), str(path), "--out", str(out)] + list(options)
    print("+ " + " ".join(command), flush=True)
    return subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=300)


def folders(out):
    """{name: (inode, mtime_ns) of its campaign_run.yaml} of the run folders (not the temporary ones)."""
    found = {}
    for record in (out / "runs").glob("[!.]*/campaign_run.yaml"):
        stat = record.stat()
        found[record.parent.name] = (stat.st_ino, stat.st_mtime_ns)
    return found


def alone(row, work):
    """ugv_sim run alone with a row's arguments; its trajectory.csv's bytes."""
    out = work / "alone"
    sets = [a for s in row["set"].split() for a in ("--set", s)]
    subprocess.run([str(BUILD / "ugv_sim"), "--config", str(REPO / row["scenario"]), "--seed", row["seed"]] + sets +
                   ["--out", str(out), "--log-level", "warn"], check=True)
    return (out / "trajectory.csv").read_bytes()


def our_ugv_sims():
    """PIDs of ugv_sim processes with a seed of RESUME_SEEDS."""
    seeds = {str(s) for s in range(RESUME_SEEDS[0], sum(RESUME_SEEDS))}
    found = []
    for entry in Path("/proc").iterdir():
        try:
            words = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        words = [w.decode(errors="replace") for w in words]
        if words and words[0].endswith("ugv_sim") and "--seed" in words and \
                words[words.index("--seed") + 1] in seeds:
            found.append(entry.name)
    return found


def listening_ports(root):
    """Local addresses of the TCP sockets listened on by `root` and its descendants."""
    children = {}
    for entry in Path("/proc").glob("[0-9]*"):
        try:
            parent = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(parent, []).append(int(entry.name))
    tree, todo = set(), [root]
    while todo:
        pid = todo.pop()
        tree.add(pid)
        todo += children.get(pid, [])
    listing = subprocess.run(["ss", "-ltnpH"], capture_output=True, text=True).stdout
    return [line.split()[3] for line in listing.splitlines()
            if any("pid=%d," % pid in line for pid in tree)]


def check_interrupt_and_resume(work):
    out = work / "resume"
    shutil.rmtree(out, ignore_errors=True)
    path = write(work / "resume.yaml", "scenarios: [deploy/scenarios/circle.yaml]\n"
                 "set: {controller.algorithm: [pid, lqr], duration_s: [20]}\n"
                 "seeds: {first: %d, count: %d}\n" % (RESUME_SEEDS[0], RESUME_SEEDS[1] // 2))
    command = [sys.executable, str(CAMPAIGN), str(path), "--out", str(out), "--jobs", "2"]
    print("+ " + " ".join(command), flush=True)
    client = subprocess.Popen(command, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ports = []
    deadline = time.monotonic() + 240
    while not folders(out) and client.poll() is None and time.monotonic() < deadline:
        ports = listening_ports(client.pid) or ports
        time.sleep(0.05)
    client.send_signal(signal.SIGINT)
    output = client.communicate(timeout=60)[0]
    print(output[-1500:])
    expect(client.returncode == 130, "SIGINT: exit 130 (%s)" % client.returncode)
    expect(bool(ports) and all(p.startswith("127.") for p in ports),
           "the local cluster listens on loopback only (%s)" % " ".join(ports))
    first = folders(out)
    expect(0 < len(first) < 16, "interrupted with %d of 16 runs made" % len(first))
    rows = index(out)
    expect(sorted(r["run_id"] for r in rows) == sorted(first) and all(r["status"] == "done" for r in rows),
           "index.csv lists the %d runs made, all done (%d rows)" % (len(first), len(rows)))
    whole = all((out / "runs" / name / f).is_file() for name in first
                for f in ("trajectory.csv", "metrics.yaml", "config.yaml", "run.log"))
    expect(whole, "every run folder is whole")
    time.sleep(1)
    expect(not our_ugv_sims(), "no ugv_sim of the campaign left running (%s)" % our_ugv_sims())

    again = campaign(path, out, "--jobs", "2")
    print(again.stdout[-1500:], again.stderr[-1500:])
    expect(again.returncode == 0, "started again: exit 0 (%d)" % again.returncode)
    expect(re.search(r"16 runs, %d already done in .*, %d to make" % (len(first), 16 - len(first)), again.stdout),
           "started again: %d already done, %d to make" % (len(first), 16 - len(first)))
    second = folders(out)
    expect(len(second) == 16 and all(second[name] == stamp for name, stamp in first.items()),
           "16 run folders; the %d made before untouched" % len(first))
    rows = index(out)
    expect(len(rows) == 16 and all(r["status"] == "done" for r in rows), "index.csv: 16 rows, all done")
    same = [alone(r, work) == (out / "runs" / r["run_id"] / "trajectory.csv").read_bytes() for r in rows]
    expect(all(same), "every trajectory.csv equals ugv_sim's run alone (%d of 16)" % sum(same))


def check_failed_run(work):
    out = work / "failed"
    shutil.rmtree(out, ignore_errors=True)
    path = write(work / "failed.yaml", "scenarios: [deploy/scenarios/circle.yaml]\n"
                 "set: {controller.algorithm: [pid, no_such_method], duration_s: [1]}\nseeds: [1]\n")
    for attempt in ("first", "again"):
        done = campaign(path, out, "--jobs", "1")
        print(done.stdout[-800:], done.stderr[-800:])
        expect(done.returncode == 1 and "1 of 2 runs failed" in done.stderr,
               "%s: exit 1 saying 1 of 2 runs failed (%d)" % (attempt, done.returncode))
        rows = {r["set"].split()[0]: r for r in index(out)}
        bad = rows.get("controller.algorithm=no_such_method", {})
        log = out / bad.get("log", "missing")
        expect(bad.get("status") == "failed" and bad.get("exit_code") == "2" and log.is_file() and
               "controller.algorithm" in log.read_text(),
               "%s: the failed run in index.csv with exit code 2 and its log naming the key (%s)" % (attempt, bad))
        expect(rows.get("controller.algorithm=pid", {}).get("status") == "done", "%s: the other run done" % attempt)
    expect("1 already done in" in done.stdout and "1 to make" in done.stdout, "again: only the failed run retried")


def check_lockstep_run_id(work):
    # The run id is computed in Python (campaign_worker.run_id) from the run's
    # config.yaml; in lock-step mode the merge writes the C++ one beside it.
    out = work / "lockstep"
    shutil.rmtree(out, ignore_errors=True)
    path = write(work / "lockstep.yaml", "scenarios: [deploy/scenarios/circle.yaml]\n"
                 "set: {controller.algorithm: [pid], duration_s: [1]}\nseeds: [5]\nmode: lockstep\n")
    done = campaign(path, out, "--jobs", "1")
    print(done.stdout[-800:], done.stderr[-800:])
    rows = index(out) if done.returncode == 0 else []
    expect(len(rows) == 1 and rows[0]["status"] == "done", "a lock-step run through the campaign is done")
    if rows:
        folder = out / "runs" / rows[0]["run_id"]
        merged = (folder / "metrics.yaml").read_text()
        expect('run_id: "%s"' % rows[0]["run_id"] in merged,
               "its folder is named by the merge's own dds.run_id (%s)" % rows[0]["run_id"])
        expect(alone(rows[0], work) == (folder / "trajectory.csv").read_bytes(),
               "its trajectory.csv equals ugv_sim's run alone")


def check_other_build(work):
    out = work / "refused"
    shutil.rmtree(out, ignore_errors=True)
    other = work / "other_build"
    other.mkdir(exist_ok=True)
    shutil.copy2(BUILD / "ugv_sim", other / "ugv_sim")
    with open(other / "ugv_sim", "ab") as f:
        f.write(b"\0")
    address_file = work / "scheduler.json"
    address_file.unlink(missing_ok=True)
    processes = []
    try:
        processes.append(subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                           "--dashboard-address", "127.0.0.1:0", "--scheduler-file",
                                           str(address_file)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for _ in range(600):
            if address_file.exists() and address_file.stat().st_size:
                break
            time.sleep(0.05)
        scheduler = json.loads(address_file.read_text())["address"]
        for name, build in (("same", BUILD), ("other", other)):
            environment = dict(os.environ, UGV_BUILD_DIR=str(build))
            processes.append(subprocess.Popen([DASK, "worker", scheduler, "--host", "127.0.0.1", "--no-nanny",
                                               "--dashboard-address", "127.0.0.1:0", "--nthreads", "1", "--name",
                                               name, "--local-directory", str(work / ("worker_" + name))],
                                              env=environment, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        path = write(work / "refused.yaml", "scenarios: [deploy/scenarios/circle.yaml]\n"
                     "set: {controller.algorithm: [pid], duration_s: [2]}\nseeds: {first: 1, count: 4}\n")
        time.sleep(3)  # both workers joined (the refusal is checked for late joiners too, but then races the runs)
        done = campaign(path, out, "--scheduler", scheduler)
        print(done.stdout[-1500:], done.stderr[-1500:])
        expect(done.returncode == 0, "exit 0 with one worker refused (%d)" % done.returncode)
        refused = re.findall(r"refused worker (\S+): .*build \S+ \(client", done.stderr)
        expect(len(refused) == 1 and str(other) in done.stderr,
               "the other build's worker named and refused, its build folder and binaries said (%s)" % refused)
        rows = index(out)
        expect(len(rows) == 4 and all(r["status"] == "done" for r in rows), "4 runs done")
        expect(refused and not any(r["worker"] == refused[0] for r in rows), "none of them on the refused worker")
    finally:
        for process in processes:
            process.kill()
            process.wait()


def main():
    run_checks(__doc__, [check_interrupt_and_resume, check_failed_run, check_lockstep_run_id, check_other_build])


if __name__ == "__main__":
    main()
