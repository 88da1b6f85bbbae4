#!/usr/bin/env bash
# Sets up, builds, and runs the tests; the network-namespace tests need root
# and are skipped without it.
#
#   deploy/test.sh           the quick tier (ctest -L quick): every unit test
#                            and one end-to-end run of each kind (ugv_sim on
#                            each scenario, lock-step and real-time four-process
#                            runs, network namespaces, --secure, the foreign
#                            vendor, layering and config errors); about 4 min
#                            of tests on 2 cores
#   deploy/test.sh --full    every test (what CI runs): the quick tier plus the
#                            acceptance statistics over seeds 1-20, the long
#                            fault drills and the experiments; about 21 min
#
# Extra arguments after -- go to ctest (e.g. -- -R Lockstep).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
tier=(-L '^quick$')
while (($#)); do
  case $1 in
    -h|--help) usage; exit 0 ;;
    --full) tier=(); shift ;;
    --) shift; break ;;
    *) echo "test.sh: unknown argument '$1' (expected --full, --help or -- CTEST_ARGS)" >&2; usage >&2; exit 2 ;;
  esac
done
build="${UGV_BUILD_DIR:-$repo/build}"
"$repo/deploy/setup.sh"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600 "${tier[@]}" "$@"
