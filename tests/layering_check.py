#!/usr/bin/env python3
"""Dependencies point down: fails on any project #include that points up or sideways.

The layers, bottom up (README "Architecture"):

    common/                      ground floor: types, models and checks several roles share, DDS glue
    sensor/ channel/ controller/ actuator/
                                 the roles: each includes common/ and itself only
    foxglove/                    beside the roles: Foxglove channels, JSON, MCAP (common/ and itself)
    scenario/                    YAML -> every role's options, the controller factory
    sim/core/  node/             the one-process loop (and foxglove/) / the distributed process shell
    monitor/                     live inspection of a distributed run (over node/: its profile look-up; foxglove/)
    <role>/app/ sim/*.cpp bench/ tests/
                                 executables and tests: anything below them

A project include is a quoted include whose first path component is one of
the project's top-level source folders. Usage: layering_check.py REPO_ROOT.
It first checks itself on a small tree with known violations, so a checker
that stopped seeing them fails too.
"""
import pathlib
import re
import sys
import tempfile

ROLES = ("sensor", "channel", "controller", "actuator")
TOP = ("common", "foxglove", "scenario", "sim", "node", "monitor") + ROLES
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer_of(rel: str):
    """The layer a source file (path relative to the root) belongs to, or None if unrestricted."""
    parts = rel.split("/")
    if "app" in parts[:-1]:
        return None
    if parts[0] == "common":
        return "common"
    if parts[0] in ROLES or parts[0] == "foxglove":
        return parts[0]
    if parts[0] == "scenario":
        return "scenario"
    if parts[:2] == ["sim", "core"]:
        return "sim/core"
    if parts[0] == "node":
        return "node"
    if parts[0] == "monitor":
        return "monitor"
    return None  # sim/*.cpp, bench/, tests/: executables and tests


def allowed(layer: str, target: str) -> bool:
    """May a file of `layer` include the project header `target`?"""
    head = target.split("/")[0]
    if head == "common":
        return True
    if layer == "common":
        return False
    if layer in ROLES or layer == "foxglove":
        return head == layer
    if layer == "scenario":
        return head in ROLES or head == "scenario"
    if layer == "sim/core":
        return head in ROLES or head in ("scenario", "foxglove") or target.startswith("sim/core/")
    if layer == "node":
        return head in ROLES or head in ("scenario", "node")
    if layer == "monitor":
        return head in ROLES or head in ("scenario", "node", "monitor", "foxglove")
    return True


def violations(root: pathlib.Path):
    found = []
    for path in sorted(root.rglob("*")):
        if path.suffix not in (".cpp", ".hpp", ".h") or "build" in path.relative_to(root).parts[:1]:
            continue
        rel = path.relative_to(root).as_posix()
        layer = layer_of(rel)
        if layer is None:
            continue
        text = path.read_text(errors="replace")
        for m in INCLUDE.finditer(text):
            target = m.group(1)
            if target.split("/")[0] not in TOP:
                continue  # a sibling or generated header
            if "app/" in target or not allowed(layer, target):
                line = text.count("\n", 0, m.start()) + 1
                found.append(f"{rel}:{line}: {layer} must not include \"{target}\"")
    return found


def self_test():
    cases = {
        "common/a.hpp": ('#include "sensor/plant.hpp"\n', True),
        "common/dds/b.cpp": ('#include "common/types.hpp"\n#include "ugv_packets.h"\n', False),
        "controller/mpc/c.cpp": ('#include "actuator/actuator_logic.hpp"\n', True),
        "controller/d.cpp": ('#include "controller/mpc/mpc_planner.hpp"\n', False),
        "sensor/e.cpp": ('#include "scenario/scenario_config.hpp"\n', True),
        "scenario/f.cpp": ('#include "node/node.hpp"\n', True),
        "sim/core/g.cpp": ('#include "node/csv_part.hpp"\n', True),
        "node/h.cpp": ('#include "sim/core/metrics.hpp"\n', True),
        "node/i.cpp": ('#include "scenario/scenario_config.hpp"\n', False),
        "sensor/app/j.cpp": ('#include "node/node.hpp"\n', False),
        "sim/k.cpp": ('#include "node/node.hpp"\n', False),
        "monitor/l.cpp": ('#include "node/node_options.hpp"\n#include "monitor/run_watch.hpp"\n', False),
        "monitor/m.cpp": ('#include "sim/core/metrics.hpp"\n', True),
        "node/n.cpp": ('#include "monitor/topic_rate.hpp"\n', True),
        "monitor/app/o.cpp": ('#include "monitor/run_watch.hpp"\n', False),
        "foxglove/p.cpp": ('#include "common/slot_record.hpp"\n#include "foxglove/encode.hpp"\n', False),
        "foxglove/q.cpp": ('#include "scenario/scenario_config.hpp"\n', True),
        "node/r.cpp": ('#include "foxglove/channels.hpp"\n', True),
        "sim/core/s.cpp": ('#include "foxglove/run_recording.hpp"\n', False),
    }
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for rel, (text, _) in cases.items():
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            (root / rel).write_text(text)
        flagged = {v.split(":")[0] for v in violations(root)}
    expected = {rel for rel, (_, bad) in cases.items() if bad}
    if flagged != expected:
        print(f"layering_check self-test failed: flagged {sorted(flagged)}, expected {sorted(expected)}")
        return False
    return True


def main():
    if len(sys.argv) != 2:
        print("usage: layering_check.py REPO_ROOT", file=sys.stderr)
        return 2
    if not self_test():
        return 1
    found = violations(pathlib.Path(sys.argv[1]))
    for v in found:
        print(v)
    print(f"layering: {len(found)} include(s) pointing up or sideways")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
