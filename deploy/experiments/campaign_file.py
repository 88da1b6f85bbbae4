"""The campaign file of deploy/experiments/campaign.py: which runs a campaign
makes. Reads and checks the YAML, and expands it into RunSpecs (one a run).

  scenarios: [deploy/scenarios/circle.yaml, deploy/scenarios/eight.yaml]
  layers: [[], [deploy/channels/gilbert_elliott.yaml]]  # optional; each entry: one run's extra --config files
  set: {controller.mpc.horizon_slots: [50, 100]}       # optional; the cross product of the lists
  seeds: {first: 1, count: 20}                         # or a list: [3, 7, 11]
  mode: sim                                            # optional: sim | lockstep | realtime

Runs are every (scenario, layer entry, point of the --set grid, seed), in
that nesting order. Relative paths are taken from the repository's root.
A mistake raises CampaignError naming the file and the key, as the scenario
loader does; campaign.py turns it into exit status 2.
"""
import hashlib
import itertools
from dataclasses import dataclass
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
MODES = ("sim", "lockstep", "realtime")
KEYS = ("scenarios", "layers", "set", "seeds", "mode")


class CampaignError(Exception):
    """A campaign file or campaign mistake: `where` (file or flag), the key, what was expected."""

    def __init__(self, where, key, expected):
        super().__init__("%s: %s: %s" % (where, key, expected))
        self.key = key


@dataclass(frozen=True)
class RunSpec:
    """One run of a campaign: absolute scenario and layer paths, its --set
    overrides ("key=value", in order) and seed."""
    scenario: str
    layers: tuple
    sets: tuple
    seed: int

    def arguments(self):
        """The scenario part of ugv_sim's (and run_scenario.sh's) command line, less the scenario itself."""
        return [a for layer in self.layers for a in ("--config", layer)] + ["--seed", str(self.seed)] + \
            [a for s in self.sets for a in ("--set", s)]

    def files(self):
        return (self.scenario,) + self.layers

    def key(self, identity, mode):
        """What makes a run folder this spec's: the spec, the bytes of its files,
        the mode, and the binaries it was made with (a rebuilt controller's
        runs are new runs)."""
        digest = hashlib.sha256()
        for part in [mode, identity["build"], repr(self.sets),
                     str(self.seed)] + [f + "\0" + file_digest(f) for f in self.files()]:
            digest.update(part.encode() + b"\0")
        return digest.hexdigest()[:24]

    def describe(self):
        """(scenario, layers, set) as index.csv shows them: repository-relative paths."""
        return (relative(self.scenario), " ".join(relative(f) for f in self.layers), " ".join(self.sets))


def file_digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def relative(path):
    try:
        return str(Path(path).relative_to(REPO))
    except ValueError:
        return str(path)


def _path(where, key, text):
    if not isinstance(text, str) or not text:
        raise CampaignError(where, key, "a file path, got %r" % (text,))
    path = Path(text) if Path(text).is_absolute() else REPO / text
    if not path.is_file():
        raise CampaignError(where, key, "no such file: %s" % text)
    return str(path)


def _list(where, key, value):
    if not isinstance(value, list) or not value:
        raise CampaignError(where, key, "a non-empty list, got %r" % (value,))
    return value


def _integer(where, key, value):
    if isinstance(value, bool) or not isinstance(value, int):
        raise CampaignError(where, key, "an integer, got %r" % (value,))
    if value < 0:
        raise CampaignError(where, key, "a seed is at least 0, got %d" % value)
    return value


def _seeds(where, value):
    if isinstance(value, dict):
        unknown = sorted(set(value) - {"first", "count"})
        if unknown:
            raise CampaignError(where, "seeds." + str(unknown[0]), "not a key of seeds (first, count)")
        for name in ("first", "count"):
            if name not in value:
                raise CampaignError(where, "seeds." + name, "missing (seeds: {first: N, count: M})")
        first, count = _integer(where, "seeds.first", value["first"]), _integer(where, "seeds.count", value["count"])
        if count < 1:
            raise CampaignError(where, "seeds.count", "at least 1, got %d" % count)
        return list(range(first, first + count))
    seeds = [_integer(where, "seeds[%d]" % i, s) for i, s in enumerate(_list(where, "seeds", value))]
    if len(set(seeds)) != len(seeds):
        raise CampaignError(where, "seeds", "each seed once, got %s" % seeds)
    return seeds


def _scalar(value):
    """A --set value as the scenario loader reads it (YAML flow style)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float, str)):
        return str(value)
    return yaml.safe_dump(value, default_flow_style=True, width=1 << 20).strip()


def _grid(where, value):
    if not isinstance(value, dict) or not value:
        raise CampaignError(where, "set", "a mapping of key: [values], got %r" % (value,))
    axes = []
    for key, values in value.items():
        if not isinstance(key, str) or not key:
            raise CampaignError(where, "set", "keys are dotted scenario keys, got %r" % (key,))
        axes.append(["%s=%s" % (key, _scalar(v)) for v in _list(where, "set." + key, values)])
    return [tuple(point) for point in itertools.product(*axes)]


def parse(document, where):
    """RunSpecs and the mode of a campaign document (a dict read from `where`)."""
    if not isinstance(document, dict):
        raise CampaignError(where, "(top level)", "a mapping with the keys %s" % ", ".join(KEYS))
    unknown = [k for k in document if k not in KEYS]
    if unknown:
        raise CampaignError(where, str(unknown[0]), "not a campaign key (%s)" % ", ".join(KEYS))
    for key in ("scenarios", "seeds"):
        if key not in document:
            raise CampaignError(where, key, "missing")
    scenarios = [_path(where, "scenarios[%d]" % i, s) for i, s in enumerate(_list(where, "scenarios",
                                                                                   document["scenarios"]))]
    layers = [()]
    if "layers" in document:
        layers = []
        for i, entry in enumerate(_list(where, "layers", document["layers"])):
            if not isinstance(entry, list):
                raise CampaignError(where, "layers[%d]" % i, "a list of --config files ([] for none), got %r" %
                                    (entry,))
            layers.append(tuple(_path(where, "layers[%d][%d]" % (i, j), f) for j, f in enumerate(entry)))
    grid = _grid(where, document["set"]) if "set" in document else [()]
    seeds = _seeds(where, document["seeds"])
    mode = document.get("mode", "sim")
    if mode not in MODES:
        raise CampaignError(where, "mode", "one of %s, got %r" % (", ".join(MODES), mode))
    specs = [RunSpec(s, l, g, seed) for s, l, g, seed in itertools.product(scenarios, layers, grid, seeds)]
    return specs, mode


def load(path):
    """RunSpecs and mode of the campaign file at `path`."""
    where = str(path)
    try:
        with open(path) as f:
            document = yaml.safe_load(f)
    except OSError as error:
        raise CampaignError(where, "(file)", "cannot read it: %s" % error.strerror)
    except yaml.YAMLError as error:
        raise CampaignError(where, "(file)", "not YAML: %s" % str(error).replace("\n", " "))
    return parse(document, where)


if __name__ == "__main__":  # a module of campaign.py, not a command: say what it is
    print(__doc__)
