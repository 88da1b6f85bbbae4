"""The output folder of a campaign (deploy/experiments/campaign.py):

  DIR/runs/<run id>/   one run: what ugv_sim (or the merge) wrote, run.log, and
                       campaign_run.yaml (the campaign runs it answers, how it ended)
  DIR/index.csv        one row a campaign run, in the campaign's order
  DIR/campaign.lock    held by the campaign writing DIR (a second one exits 1)

A run folder appears only whole: it is written under a temporary name
(DIR/runs/.tmp-*: by the client from the files a worker returned, or by a
worker that sees DIR itself, on a shared file system) and renamed, so a client killed at any moment leaves no
half-written folder where a run is looked for. The folders are the record:
the next invocation reads their campaign_run.yaml to skip every run already
done (index.csv is rewritten from them). A failed run's folder (named by
its run id, or failed-<spec key> when it failed before its configuration
was read) is made again by the next invocation.
"""
import csv
import fcntl
import io
import shutil
import uuid
from pathlib import Path

from campaign_worker import LOG, dump_yaml, load_yaml, new_folder  # LOG: each run's log, in its folder

RECORD = "campaign_run.yaml"
# index.csv's headline metrics: column -> metrics.yaml key.
HEADLINE = {
    "mean_position_error_m": "tracking.mean_position_error_m",
    "mean_heading_error_deg": "tracking.mean_heading_error_deg",
    "steady_state_position_error_m": "tracking.steady_state_position_error_m",
    "steady_state_heading_error_deg": "tracking.steady_state_heading_error_deg",
    "min_clearance_m": "safety.min_clearance_m",
    "collisions": "safety.collisions",
    "position_rmse_m": "estimation.position_rmse_m",
    "solve_median_ms": "controller.solve_ms.median",
    "s2c_packet_error_rate": "channel.sensor_to_controller.packet_error_rate",
    "slots": "run.slots",
}
COLUMNS = ["run_id", "scenario", "layers", "set", "seed", "status", "exit_code", "log", "seconds", "worker"] + \
    list(HEADLINE)


def metric(metrics, dotted):
    """metrics["a"]["b"] for "a.b"."""
    value = metrics
    for key in dotted.split("."):
        value = value[key]
    return value


class Busy(Exception):
    pass


class Store:
    """DIR/runs and DIR/index.csv of one campaign output folder."""

    def __init__(self, out):
        """Takes DIR for this process (DIR/campaign.lock): two campaigns
        writing one folder at once would undo each other's temporary folders."""
        self.out = Path(out)
        self.runs = self.out / "runs"
        self.runs.mkdir(parents=True, exist_ok=True)
        self.lock = open(self.out / "campaign.lock", "w")
        try:
            fcntl.flock(self.lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise Busy("%s: another campaign is writing this folder (campaign.lock)" % self.out)
        for leftover in self.runs.glob(".*"):  # a killed client's temporary folders
            shutil.rmtree(leftover, ignore_errors=True)

    def records(self):
        """{spec key: (folder, its entry, status)} of every run folder."""
        found = {}
        for record_path in self.runs.glob("*/" + RECORD):
            record = load_yaml(record_path.read_text())
            for entry in record["runs"]:
                found[entry["key"]] = (record_path.parent, entry, record["status"])
        return found

    def done(self):
        """{spec key: folder} of the runs made and complete."""
        return {key: folder for key, (folder, _, status) in self.records().items() if status == "done"}

    def temporary(self):
        """A new empty folder DIR/runs/.tmp-*, never taken for a run."""
        return new_folder(self.runs, ".tmp-")

    def probe(self):
        """(path, token) of a file a worker reads to tell whether it sees DIR
        (then it writes its runs into DIR/runs itself, see campaign_worker)."""
        token = uuid.uuid4().hex
        path = self.runs / (".probe-" + token)
        path.write_text(token)
        return str(path), token

    def close(self):
        """Removes the probe files and lets DIR go (campaign.lock)."""
        for probe in self.runs.glob(".probe-*"):
            probe.unlink(missing_ok=True)
        self.lock.close()

    def store(self, spec, key, result, failure_log=None):
        """Writes a worker's result for `spec` as its run folder; returns it.
        A folder already done for another spec of the same run id (the same
        effective configuration) is kept, and names this spec too."""
        name = result.get("run_id") or "failed-" + key
        target = self.runs / name
        entry = {"key": key, "scenario": spec.describe()[0], "layers": spec.describe()[1],
                 "set": spec.describe()[2], "seed": spec.seed}
        record = {"status": result["status"], "exit_code": result["exit_code"], "seconds": result.get("seconds"),
                  "worker": result.get("worker", ""), "runs": [entry]}
        existing = target / RECORD
        if existing.is_file() and result["status"] == "done":
            old = load_yaml(existing.read_text())
            if old["status"] == "done":
                old["runs"] = [e for e in old["runs"] if e["key"] != key] + [entry]
                _write_atomically(existing, dump_yaml(old))
                if "folder" in result:
                    shutil.rmtree(result["folder"], ignore_errors=True)
                return target
        if "folder" in result:  # written by a worker that sees DIR, under a temporary name
            temporary = Path(result["folder"])
            if temporary.parent != self.runs or not temporary.name.startswith(".tmp-"):
                raise ValueError("a worker's run folder outside %s: %s" % (self.runs, temporary))
        else:
            temporary = self.temporary()
            for relative, data in result["files"].items():
                path = temporary / relative
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(data)
        if failure_log:
            with open(temporary / LOG, "a") as log:
                log.write(failure_log)
        (temporary / RECORD).write_text(dump_yaml(record))
        if target.exists():  # a failed run made again, or a run made with another build
            retired = self.runs / (".old-%s-%s" % (name, uuid.uuid4().hex[:8]))
            target.rename(retired)
            temporary.rename(target)
            shutil.rmtree(retired, ignore_errors=True)
        else:
            temporary.rename(target)
        if target.name != "failed-" + key:  # an earlier failure of this spec before its configuration was read
            shutil.rmtree(self.runs / ("failed-" + key), ignore_errors=True)
        return target

    def write_index(self, specs, keys):
        """DIR/index.csv: a row per spec that has a run folder, in `specs`'
        order; returns the rows (dicts with COLUMNS and "folder")."""
        records = self.records()
        rows = []
        for spec, key in zip(specs, keys):
            if key not in records:
                continue
            folder, _, status = records[key]
            record = load_yaml((folder / RECORD).read_text())
            scenario, layers, sets = spec.describe()
            row = {"run_id": "" if folder.name.startswith("failed-") else folder.name, "scenario": scenario,
                   "layers": layers, "set": sets, "seed": spec.seed, "status": status,
                   "exit_code": record["exit_code"], "log": str(folder.relative_to(self.out) / LOG),
                   "seconds": "%.3f" % record["seconds"] if record.get("seconds") is not None else "",
                   "worker": record.get("worker", "")}
            metrics = load_yaml((folder / "metrics.yaml").read_text()) if status == "done" else None
            for column, dotted in HEADLINE.items():
                row[column] = metric(metrics, dotted) if metrics else ""
            rows.append(dict(row, folder=folder))
        text = _csv([{k: r[k] for k in COLUMNS} for r in rows])
        _write_atomically(self.out / "index.csv", text)
        return rows


def _csv(rows):
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def _write_atomically(path, text):
    temporary = path.with_name("." + path.name + ".tmp")
    with open(temporary, "w") as f:
        f.write(text)
    temporary.replace(path)


if __name__ == "__main__":  # a module of campaign.py, not a command: say what it is
    print(__doc__)
