"""What a Dask worker does for deploy/experiments/campaign.py: one run of a
campaign in a scratch folder of its own, returned whole to the client (the
machines need not share a file system), and the commit and build it runs.
A worker that sees the client's output folder (a local cluster, or a shared
file system: it finds the client's probe file there) writes the run in
place under a temporary name instead, and returns only that name.

The client sends these functions by value (cloudpickle), so a worker needs
the project checked out and built at the client's path (the binaries may
instead be in the worker's $UGV_BUILD_DIR), not this module on its path.

A run's processes start in a session of their own (a Ctrl-C on the client's
terminal does not cut them short) and get SIGTERM if their worker dies, so
a killed worker leaves nothing running. Distributed runs (lockstep,
realtime) take the first free DDS domain of the host by a lock file, so
the runs of several workers of one host never share a domain.
"""
import contextlib
import fcntl
import hashlib
import math
import os
import shutil
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import yaml

from campaign_file import file_digest

BINARIES = {"sim": ("ugv_sim",),
            "lockstep": ("ugv_sensor", "ugv_channel", "ugv_controller", "ugv_actuator", "ugv_merge"),
            "realtime": ("ugv_sensor", "ugv_channel", "ugv_controller", "ugv_actuator", "ugv_merge")}
# Environment variables that can make Fast DDS load another profile or talk to
# a discovery server; a distributed run must only ever use loopback.xml.
DDS_ENVIRONMENT = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE",
                   "ROS_DISCOVERY_SERVER", "FASTDDS_ENVIRONMENT_FILE", "UGV_DOMAIN")
DOMAINS = range(10, 230)  # of the 0..232 Fast DDS allows; 0, the default, is left to runs by hand
DOMAIN_LOCK = "/tmp/ugv_test_domain_%d.lock"
LOG = "run.log"
EVENT = "ugv-campaign"  # the Dask event topic on which a worker says it refused a run
# SIGTERM to the run's process when the worker thread that started it ends
# (prctl PR_SET_PDEATHSIG, kept across exec). util-linux's setpriv, not a
# preexec_fn: that makes Python fork the whole worker, about 24 ms a run.
DIE_WITH_WORKER = ["setpriv", "--pdeathsig", "TERM", "--"]
_identities = {}  # (repo, build, mode, binaries' mtimes) -> identity, per worker process
_probes = {}      # (probe path, token) -> whether this worker sees the client's folder


def load_yaml(text):
    """yaml.safe_load with libyaml where PyYAML has it (ten times faster: a
    run's config.yaml and metrics.yaml are read for every run)."""
    return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def dump_yaml(data):
    """yaml.safe_dump, keys in their order, with libyaml where PyYAML has it."""
    return yaml.dump(data, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False)


def build_dir(client_build):
    """The worker's build folder: its $UGV_BUILD_DIR, else the client's path."""
    return Path(os.environ.get("UGV_BUILD_DIR") or client_build)


def identity(repo, client_build, mode):
    """{"commit", "changes", "build", "host", "build_dir"}: the checkout's HEAD,
    a digest of its uncommitted changes to tracked files ("none" if clean),
    and a digest of the mode's binaries; computed once per build."""
    build = build_dir(client_build)
    paths = [build / b for b in BINARIES[mode]]
    missing = [str(p) for p in paths if not p.is_file()]
    stamp = (str(repo), str(build), mode, tuple(p.stat().st_mtime_ns for p in paths if p.is_file()))
    if stamp not in _identities:
        git = lambda *a: subprocess.run(["git", "-C", str(repo)] + list(a), capture_output=True).stdout  # noqa: E731
        commit = git("rev-parse", "HEAD").decode().strip() or "(not a git checkout)"
        diff = git("diff", "HEAD", "--binary")
        digest = hashlib.sha256()
        for p in paths:
            if p.is_file():
                digest.update(p.name.encode() + b"\0" + p.read_bytes())
        _identities[stamp] = {"commit": commit, "changes": hashlib.sha256(diff).hexdigest()[:16] if diff else "none",
                              "build": "missing " + ", ".join(missing) if missing else digest.hexdigest()[:16],
                              "host": socket.gethostname(), "build_dir": str(build)}
    return _identities[stamp]


def mismatch(mine, client):
    """Why a worker of identity `mine` may not make the client's runs ('' if it may)."""
    why = ["%s %s (client %s)" % (k, mine[k], client[k]) for k in ("commit", "changes", "build")
           if mine[k] != client[k]]
    return "; ".join(why) and "%s, build %s: %s" % (mine["host"], mine["build_dir"], "; ".join(why))


def run_id(config_text, seed):
    """The project's run id of an effective configuration (config.yaml's text)
    and seed: common/dds/packet_header.cpp's runId(), 16 hex digits."""
    mask = (1 << 64) - 1

    def mix(z):  # common/random_streams.hpp mixSeed (splitmix64's finaliser)
        z = (z + 0x9E3779B97F4A7C15) & mask
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        return z ^ (z >> 31)

    h = 0xCBF29CE484222325  # hashPurpose: FNV-1a
    for byte in config_text.encode():
        h = ((h ^ byte) * 0x100000001B3) & mask
    return "%016x" % mix(h ^ mix(seed))


class _Domain:
    """The first DDS domain of this host that no other run holds: an flock on
    DOMAIN_LOCK, the lock files of the distributed tests' claimDomain()
    (tests/distributed/harness.hpp), so campaign runs and tests never share
    a domain either."""

    def __enter__(self):
        for domain in DOMAINS:
            handle = open(DOMAIN_LOCK % domain, "w")
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                handle.close()
                continue
            self.handle, self.domain = handle, domain
            return domain
        raise RuntimeError("every DDS domain %d-%d of this host is in use" % (DOMAINS[0], DOMAINS[-1]))

    def __exit__(self, *_):
        self.handle.close()


def _command(scenario, arguments, mode, repo, build, folder, domain):
    if mode == "sim":
        return [str(build / "ugv_sim"), "--config", scenario] + arguments + [
            "--out", str(folder), "--log-level", "warn"]
    return [str(Path(repo) / "deploy" / "run_scenario.sh"), scenario] + arguments + [
        "--mode", mode, "--domain", str(domain), "--out", str(folder), "--no-summary"]


def _read_files(folder):
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _outcome(folder, mode, exit_code):
    """(status, run id or '') of a finished run folder. A run that exited 0
    but stopped short (ugv_sim ends early, and still exits 0, on a SIGTERM
    sent to it) failed: run.log says so."""
    config = folder / "config.yaml"
    if not config.is_file():
        return "failed", ""
    text = config.read_text()
    effective = load_yaml(text)
    ident = run_id(text, int(effective["seed"]))
    if exit_code != 0 or not (folder / "metrics.yaml").is_file():
        return "failed", ident
    metrics = load_yaml((folder / "metrics.yaml").read_text())
    if mode != "sim" and metrics["dds"]["run_id"] != ident:
        raise RuntimeError("run id %s of ugv_merge is not campaign_worker.run_id's %s" % (metrics["dds"]["run_id"],
                                                                                       ident))
    expected = math.floor(effective["duration_s"] / (effective["ts_ms"] * 1e-3) + 0.5)  # ScenarioConfig::totalSlots
    if metrics["run"]["slots"] != expected:
        with open(folder / LOG, "a") as log:
            log.write("campaign: the run stopped after %d of its %d slots\n" % (metrics["run"]["slots"], expected))
        return "failed", ident
    return "done", ident


def new_folder(parent, prefix):
    """A new empty folder in `parent` (mkdtemp, then the umask's mode, not 0700)."""
    folder = tempfile.mkdtemp(prefix=prefix, dir=parent)
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(folder, 0o777 & ~mask)
    return Path(folder)


def _sees(probe):
    """Whether this worker sees the client's folder: the probe file (path,
    token) of campaign_store.Store.probe() is there with its token."""
    path, token = probe
    if probe not in _probes:
        try:
            with open(path) as f:
                _probes[probe] = f.read() == token
        except OSError:
            _probes[probe] = False
    return _probes[probe]


def execute(scenario, arguments, mode, repo, client_build, client_identity, digests, probe):
    """Makes one run (of RunSpec's scenario and arguments(): plain data, which
    needs no module of the client to unpickle) on this worker; returns
    {"status": "done" | "failed", "exit_code", "run_id", "seconds",
    "worker"} and either "files" ({relative path: bytes}, from a scratch
    folder of the worker's own) or, when the worker sees the client's folder
    (`probe`), "folder": the run written in place under a temporary name,
    for the client to rename. A worker of another commit or build closes
    itself and hands the run back to the scheduler (distributed.Reschedule)."""
    from distributed import Reschedule, get_worker

    worker = get_worker()
    mine = identity(repo, client_build, mode)
    refused = mismatch(mine, client_identity)
    if refused:
        worker.log_event(EVENT, {"refused": worker.address, "why": refused})
        worker.loop.add_callback(worker.close, nanny=True, reason="ugv campaign: other commit or build")
        raise Reschedule()
    build = build_dir(client_build)
    in_place = _sees(probe)
    if in_place:
        scratch = folder = new_folder(os.path.dirname(probe[0]), ".tmp-")
    else:
        scratch = Path(tempfile.mkdtemp(prefix="ugv-run-", dir=worker.local_directory))
        folder = scratch / "run"
        folder.mkdir()
    kept = False
    try:
        changed = [f for f, d in digests.items() if not os.path.isfile(f) or file_digest(f) != d]
        start = time.monotonic()
        if changed:
            (folder / LOG).write_text("%s: not the client's file (another content or missing): %s\n" % (
                worker.address, ", ".join(changed)))
            exit_code = 2
        else:
            environment = {k: v for k, v in os.environ.items() if k not in DDS_ENVIRONMENT}
            environment["UGV_BUILD_DIR"] = str(build)
            with (_Domain() if mode != "sim" else contextlib.nullcontext()) as domain, open(folder / LOG, "w") as log:
                command = _command(scenario, arguments, mode, repo, build, folder, domain)
                log.write(" ".join(command) + "\n")
                log.flush()
                exit_code = subprocess.run(DIE_WITH_WORKER + command, cwd=repo, env=environment, stdout=log,
                                           stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                           start_new_session=True).returncode
        seconds = time.monotonic() - start
        status, ident = _outcome(folder, mode, exit_code)
        result = {"status": status, "exit_code": exit_code, "run_id": ident, "seconds": seconds,
                  "worker": worker.address}
        if in_place:
            result["folder"] = str(folder)
        else:
            result["files"] = _read_files(folder)
        kept = in_place
        return result
    finally:
        if not kept:
            shutil.rmtree(scratch, ignore_errors=True)



if __name__ == "__main__":  # a module of campaign.py, not a command: say what it is
    print(__doc__)
