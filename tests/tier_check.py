#!/usr/bin/env python3
"""Every ctest test carries exactly one tier label: quick or full.

`deploy/test.sh` runs the quick tier (`ctest -L quick`), `deploy/test.sh
--full` everything; a test with no tier would run only in the full suite by
accident, and one with both would be counted twice in the plan. The tiers
are given in tests/CMakeLists.txt (ugv_test_area's FULL regex, LABELS of
add_test).

Usage: tier_check.py BUILD_DIR. It lists the tests with `ctest -N
--show-only=json-v1` (as ctest itself sees them, discovered gtest names
included) and fails, naming each offender, on a test without exactly one
tier, and on a test executable that was not built (gtest's placeholder
test <target>_NOT_BUILT: its tests were never discovered, so never tiered).
It first checks itself on a small listing with known violations, so a
checker that stopped seeing them fails too.
"""
import json
import subprocess
import sys

TIERS = ("quick", "full")


def labels_of(test):
    for prop in test.get("properties", []):
        if prop.get("name") == "LABELS":
            return list(prop.get("value", []))
    return []


def violations(listing):
    """Lines naming every test of a ctest json-v1 listing that breaks the rule."""
    found = []
    for test in listing.get("tests", []):
        name = test.get("name", "?")
        if name.endswith("_NOT_BUILT"):
            found.append(f"{name}: its test executable was not built, so its tests have no tier")
            continue
        tiers = [label for label in labels_of(test) if label in TIERS]
        if len(tiers) != 1:
            found.append(f"{name}: tier labels {tiers or 'none'} (expected exactly one of {', '.join(TIERS)})")
    return found


def self_check():
    def test(name, *labels):
        props = [{"name": "LABELS", "value": list(labels)}] if labels else []
        return {"name": name, "properties": props}

    listing = {"tests": [test("a.ok", "quick"), test("b.ok", "full", "serial"), test("c.none"),
                         test("d.both", "quick", "full"), test("e.other", "serial"), test("test_x_NOT_BUILT")]}
    named = [line.split(":")[0] for line in violations(listing)]
    expected = ["c.none", "d.both", "e.other", "test_x_NOT_BUILT"]
    if named != expected:
        sys.exit(f"tier_check.py: self-check found {named}, expected {expected}")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: tier_check.py BUILD_DIR")
    self_check()
    listed = subprocess.run(["ctest", "--test-dir", sys.argv[1], "-N", "--show-only=json-v1"],
                            capture_output=True, text=True)
    if listed.returncode != 0:
        sys.exit(f"tier_check.py: ctest -N failed ({listed.returncode}): {listed.stderr.strip()}")
    listing = json.loads(listed.stdout)
    found = violations(listing)
    for line in found:
        print(line)
    counts = {tier: sum(tier in labels_of(t) for t in listing.get("tests", [])) for tier in TIERS}
    print(f"{len(listing.get('tests', []))} tests: " + ", ".join(f"{n} {tier}" for tier, n in counts.items()))
    if found:
        sys.exit(f"{len(found)} tests without exactly one tier")


if __name__ == "__main__":
    main()
