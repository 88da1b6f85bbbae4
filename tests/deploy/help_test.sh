#!/usr/bin/env bash
# Every script of deploy/ answers --help with its usage (exit 0) and does
# nothing else: no build (UGV_BUILD_DIR points at a folder that must not
# appear), no results folder, no process left. The experiments (Python) too,
# where their imports are installed (deploy/setup.sh installs them).
set -uo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(mktemp -d /tmp/ugv_help_test.XXXXXX)
trap 'rm -rf "$work"' EXIT
export UGV_BUILD_DIR=$work/never_built
failed=0
check() {  # check NAME COMMAND...: exit 0, some usage text, no side effect
  local name=$1 out rc
  shift
  out=$(cd "$work" && timeout 20 "$@" 2>&1)
  rc=$?
  if (( rc != 0 )) || [[ $out != *[Uu]sage* && $out != *"deploy/"* ]]; then
    echo "FAILED: $name --help exited $rc:"; echo "$out" | head -5
    failed=1
  fi
  if [[ -e $UGV_BUILD_DIR || -e $work/results ]]; then
    echo "FAILED: $name --help had a side effect"; failed=1
  fi
}
for script in main run_scenario run_node merge_run setup test; do
  check "$script.sh" bash "$repo/deploy/$script.sh" --help
done
# The experiments run under the Debian interpreter ($UGV_SYSTEM_PYTHON, set
# by ctest), which has what deploy/setup.sh installs; every file with a main
# is a script (the others, common.py and paper.py, are modules).
python=${UGV_SYSTEM_PYTHON:-python3}
if "$python" -c 'import matplotlib, numpy, yaml' 2>/dev/null; then
  for script in "$repo"/deploy/experiments/*.py; do
    grep -q '__main__' "$script" || continue
    check "$(basename "$script")" "$python" "$script" --help
  done
else
  echo "FAILED: $python lacks matplotlib, numpy or yaml (deploy/setup.sh installs them)"; failed=1
fi
# Misuse is refused with exit 2 and the usage on stderr.
for script in run_scenario run_node merge_run; do
  (cd "$work" && bash "$repo/deploy/$script.sh" >/dev/null 2>&1)
  rc=$?
  (( rc == 2 )) || { echo "FAILED: $script.sh without arguments exited $rc, not 2"; failed=1; }
done
for script in main test; do
  (cd "$work" && bash "$repo/deploy/$script.sh" --bogus >/dev/null 2>&1)
  rc=$?
  (( rc == 2 )) || { echo "FAILED: $script.sh --bogus exited $rc, not 2"; failed=1; }
done
[[ ! -e $UGV_BUILD_DIR ]] || { echo "FAILED: a misuse started a build"; failed=1; }
(( failed == 0 )) && echo "PASSED: every deploy script answers --help without side effects"
exit $failed
