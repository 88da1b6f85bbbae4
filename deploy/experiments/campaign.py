#!/usr/bin/python3
"""Runs a campaign, a grid of scenarios, layers, settings and seeds, on Dask.

  deploy/experiments/campaign.py CAMPAIGN.yaml --out DIR [--scheduler ADDRESS] [--jobs N]

CAMPAIGN.yaml's keys are campaign_file.py's. Without --scheduler the runs go
to a local Dask cluster of --jobs worker processes (default: the cores),
listening on loopback only; with --scheduler tcp://HOST:8786 to the cluster
of `dask scheduler` and `dask worker` on other machines, each with the
project checked out and built at this path (or its binaries in the
worker's $UGV_BUILD_DIR). A worker of another commit, other uncommitted
changes or other binaries is named and refused. Every run comes back to
DIR/runs/<run id>/ whole (campaign_store.py), whether or not the machines
share a file system; DIR/index.csv has a row a run. Runs already done in
DIR (the same spec, files and binaries) are skipped, so an interrupted
campaign goes on where it stopped; a worker that dies hands its runs to
another (Dask retries each up to three worker deaths).

On a terminal a progress line shows the runs done, failed, per minute and
the time left; the Dask dashboard's address is printed when it has one.
Exit status: 0 every run done; 1 some failed (their exit code and log in
index.csv; the count is printed) or no worker could run them; 2 a bad
campaign file or command line (naming the key); 130 interrupted (SIGINT or
SIGTERM: run it again to finish).
"""
import argparse
import logging
import os
import signal
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import campaign_file  # noqa: E402
import campaign_store  # noqa: E402
import campaign_worker  # noqa: E402
from campaign_file import CampaignError  # noqa: E402

REPO = campaign_file.REPO
BUILD = Path(os.environ.get("UGV_BUILD_DIR", REPO / "build"))
POLL_S = 0.5            # how often the client looks at the cluster and redraws the progress line
LOG_EVERY_S = 15.0      # progress lines when stderr is not a terminal
WORKER_WAIT_S = 60.0    # how long the client waits for a worker that may make the runs


class Interrupted(BaseException):
    """SIGINT or SIGTERM: like KeyboardInterrupt, never taken for a run's own error."""


def _interrupt(signum, frame):
    raise Interrupted(signal.Signals(signum).name)


class Progress:
    """The progress line: runs done, failed, per minute, time left."""

    def __init__(self, total, stream=sys.stderr):
        self.total, self.stream, self.start = total, stream, time.monotonic()
        self.done = self.failed = 0
        self.terminal = stream.isatty()
        self.last, self.printed = 0.0, None  # when and at which counts the last line was written

    def line(self):
        finished = self.done + self.failed
        minutes = (time.monotonic() - self.start) / 60
        rate = finished / minutes if minutes > 0 else 0.0
        left = "about %.1f min left" % ((self.total - finished) / rate) if rate > 0 else "time left unknown"
        return "[%d/%d] %d done, %d failed, %.1f runs/min, %s" % (finished, self.total, self.done, self.failed, rate,
                                                                    left)

    def show(self, force=False):
        if self.terminal:
            self.stream.write("\r\033[K" + self.line())
            self.stream.flush()
        elif (force and (self.done, self.failed) != self.printed) or time.monotonic() - self.last >= LOG_EVERY_S:
            self.printed = (self.done, self.failed)
            self.stream.write(self.line() + "\n")
            self.stream.flush()
            self.last = time.monotonic()

    def finish(self):
        self.show(force=True)
        if self.terminal:
            self.stream.write("\n")


def _cluster(scheduler, jobs):
    """(client, local cluster or None)."""
    import dask
    from distributed import Client, LocalCluster
    if scheduler:
        client = Client(scheduler, timeout="20s")
        client.wait_for_workers(1, timeout=WORKER_WAIT_S)
        return client, None
    # Dask's sampling profiler wakes every 10 ms in each worker: CPU taken
    # from the runs, for a task that only waits for its process.
    dask.config.set({"distributed.worker.profile.enabled": False})
    cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0",
                           silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


class Workers:
    """Checks every worker's commit and build against the client's, once each."""

    def __init__(self, client, mode, identity):
        self.client, self.mode, self.identity = client, mode, identity
        self.checked, self.refused = set(), set()
        # A worker that got a run before it was checked refuses it itself (campaign_worker.execute).
        client.subscribe_topic(campaign_worker.EVENT, self._refused_itself)

    def _refused_itself(self, event):
        _, message = event
        if message["refused"] not in self.refused:
            self.refused.add(message["refused"])
            print("refused worker %s: %s" % (message["refused"], message["why"]), file=sys.stderr, flush=True)

    def check(self):
        """Retires the workers that joined since the last call and run another
        build; returns how many usable workers there are."""
        addresses = set(self.client.scheduler_info()["workers"])
        new = sorted(addresses - self.checked - self.refused)
        if new:
            found = self.client.run(campaign_worker.identity, str(REPO), str(BUILD), self.mode, workers=new,
                                    on_error="return")
            bad = {}
            for address, theirs in found.items():
                why = repr(theirs) if isinstance(theirs, Exception) else campaign_worker.mismatch(theirs,
                                                                                                  self.identity)
                if why:
                    bad[address] = why
                else:
                    self.checked.add(address)
            for address, why in bad.items():
                print("refused worker %s: %s" % (address, why), file=sys.stderr, flush=True)
            if bad:
                self.refused |= set(bad)
                self.client.retire_workers(workers=list(bad), close_workers=True)
        return len(self.checked & addresses)


def _submit(client, todo, mode, identity, probe):
    futures = {}
    for spec, key in todo:
        digests = {f: campaign_file.file_digest(f) for f in spec.files()}
        future = client.submit(campaign_worker.execute, spec.scenario, spec.arguments(), mode, str(REPO), str(BUILD),
                               identity, digests, probe, key="ugv-run-" + key, pure=False)
        futures[future] = (spec, key)
    return futures


def _result(future):
    """A finished future's result, or a failed run's description of its error."""
    try:
        return future.result(), None
    except Exception as error:  # noqa: BLE001  (KilledWorker, a worker-side error: recorded, not raised)
        text = "%s: %s\n" % (type(error).__name__, error)
        return {"status": "failed", "exit_code": -1, "run_id": "", "files": {}, "worker": ""}, text


def run(specs, mode, out, scheduler=None, jobs=None):
    """Makes every spec not yet done in `out`; returns (index rows in spec
    order, count failed). Raises Interrupted on SIGINT / SIGTERM after
    writing index.csv for what was done."""
    import cloudpickle
    cloudpickle.register_pickle_by_value(campaign_worker)
    cloudpickle.register_pickle_by_value(campaign_file)
    identity = campaign_worker.identity(str(REPO), str(BUILD), mode)
    if identity["build"].startswith("missing"):
        sys.exit("%s in %s: build first (cmake --build build) or set UGV_BUILD_DIR" % (identity["build"], BUILD))
    try:
        store = campaign_store.Store(out)
    except campaign_store.Busy as error:
        sys.exit("campaign: %s" % error)
    keys = [spec.key(identity, mode) for spec in specs]
    done = store.done()
    todo = list({key: (spec, key) for spec, key in zip(specs, keys) if key not in done}.values())
    print("campaign: %d runs, %d already done in %s, %d to make (%s, commit %s%s)" % (
        len(set(keys)), len(set(keys)) - len(todo), out, len(todo), mode, identity["commit"][:12],
        "" if identity["changes"] == "none" else " with changes " + identity["changes"]), flush=True)
    previous = {s: signal.signal(s, _interrupt) for s in (signal.SIGINT, signal.SIGTERM)}
    client = cluster = progress = None
    try:
        if todo:
            client, cluster = _cluster(scheduler, jobs)
            if "dashboard" in client.scheduler_info().get("services", {}):
                print("Dask dashboard: %s" % client.dashboard_link, flush=True)
            workers = Workers(client, mode, identity)
            if workers.check() == 0:
                sys.exit("campaign: no worker runs this commit and build")
            print("campaign: %d workers, scheduler %s" % (len(workers.checked), client.scheduler.address), flush=True)
            futures = _submit(client, todo, mode, identity, store.probe())
            progress, checked = Progress(len(todo)), time.monotonic()
            usable = checked  # when a worker that may make the runs was last seen
            ready = threading.Event()  # set by Dask's thread as each run finishes
            for future in futures:
                future.add_done_callback(lambda _: ready.set())
            while futures:
                ready.wait(POLL_S)  # a run finished, or time to look at the cluster
                ready.clear()
                finished = [f for f in futures if f.done()]
                for future in finished:
                    spec, key = futures.pop(future)
                    result, error = _result(future)
                    store.store(spec, key, result, error)
                    progress.done += result["status"] == "done"
                    progress.failed += result["status"] != "done"
                    future.release()
                if time.monotonic() - checked >= POLL_S:
                    checked = time.monotonic()
                    if workers.check():
                        usable = checked
                    elif checked - usable > WORKER_WAIT_S:
                        sys.exit("campaign: no worker of this commit and build for %.0f s" % WORKER_WAIT_S)
                progress.show()
            progress.finish()
    except Interrupted as stop:
        made = progress.done + progress.failed if progress else 0
        print("\ncampaign: %s: stopped with %d of %d runs not made; run it again to make them" % (
            stop, len(todo) - made, len(todo)), file=sys.stderr, flush=True)
        raise
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if client is not None:
            _close(client, cluster)
        rows = store.write_index(specs, keys)
        store.close()
    return rows, sum(r["status"] == "failed" for r in rows)


def _close(client, cluster):
    """Closes the client (and the local cluster): queued runs are cancelled."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        client.close(timeout=10)
        if cluster is not None:
            cluster.close(timeout=10)
    except Exception as error:  # noqa: BLE001  (closing after a fault must not hide the run's outcome)
        print("campaign: closing the cluster: %s" % error, file=sys.stderr)
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def summary(rows, out):
    """The closing lines: runs done and failed, the failed ones' logs."""
    failed = [r for r in rows if r["status"] == "failed"]
    print("campaign: %d runs in %s/index.csv: %d done, %d failed" % (len(rows), out, len(rows) - len(failed),
                                                                    len(failed)), flush=True)
    for row in failed[:10]:
        print("  failed (exit %s): %s %s %s seed %s, log %s" % (row["exit_code"], row["scenario"], row["layers"],
                                                               row["set"], row["seed"], Path(out) / row["log"]))


def parse_args(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("campaign", type=Path, help="the campaign file (YAML)")
    parser.add_argument("--out", type=Path, required=True, help="output folder: runs/ and index.csv")
    add_cluster_options(parser)
    args = parser.parse_args(argv)
    check_cluster_options(parser, args)
    return args


def add_cluster_options(parser):
    """--scheduler and --jobs (every experiment script takes them)."""
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a running Dask scheduler, e.g. tcp://HOST:8786 (default: a local cluster)")
    parser.add_argument("--jobs", type=int,
                        help="worker processes of the local cluster (default: the cores, %d)" % (os.cpu_count() or 1))


def check_cluster_options(parser, args):
    if args.scheduler and args.jobs is not None:
        parser.error("--jobs sets the local cluster's workers; with --scheduler the cluster has its own")
    if args.jobs is None:
        args.jobs = os.cpu_count() or 1
    if args.jobs < 1:
        parser.error("--jobs must be at least 1")


def main():
    args = parse_args()
    try:
        specs, mode = campaign_file.load(args.campaign)
    except CampaignError as error:
        print("campaign: %s" % error, file=sys.stderr)
        sys.exit(2)
    try:
        rows, failed = run(specs, mode, args.out, args.scheduler, args.jobs)
    except Interrupted:
        sys.exit(130)
    summary(rows, args.out)
    if failed:
        sys.exit("campaign: %d of %d runs failed" % (failed, len(rows)))


if __name__ == "__main__":
    main()
