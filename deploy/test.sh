#!/usr/bin/env bash
# Sets up, builds, and runs every test (unit, end-to-end, distributed);
# the network-namespace tests need root and are skipped without it.
#
#   deploy/test.sh
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
case ${1:-} in
  -h|--help) usage; exit 0 ;;
  ?*) echo "test.sh: no arguments expected, got '$1'" >&2; usage >&2; exit 2 ;;
esac
build="${UGV_BUILD_DIR:-$repo/build}"
"$repo/deploy/setup.sh"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600
