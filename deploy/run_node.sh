#!/usr/bin/env bash
# Starts one role of a distributed run, e.g. on each host of a multi-host run
# (give every host the same scenario, --set, --seed, --domain and a profile
# that reaches the others, e.g. a filled-in copy of deploy/profiles/multihost.xml):
#
#   deploy/run_node.sh sensor|channel|controller|actuator SCENARIO.yaml [--mode lockstep|realtime]
#                      [options of ugv_<role>]
#   deploy/run_node.sh ROLE --help     (the options of ugv_<role>)
#
# --mode M is --set run.mode=M (as in run_scenario.sh; give every host the
# same). Other options are passed through (see ugv_<role> --help; --config
# LAYER.yaml adds a layer over SCENARIO.yaml), --secure PKI included
# (DDS-Security with the role's identity from deploy/security/make_pki.sh);
# --out defaults to results/<scenario>-dds. Restarting a process with the
# same command keeps what it wrote before (a new incarnation,
# docs/distributed.md). Afterwards gather every host's parts and
# *.stats.yaml in one folder (with one host's config.yaml) and run
# deploy/merge_run.sh.
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
build=${UGV_BUILD_DIR:-$repo/build}

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
case ${1:-} in -h|--help) usage; exit 0 ;; esac
[[ $# -ge 1 ]] || { usage >&2; exit 2; }
role=$1
case $role in
  sensor|channel|controller|actuator) ;;
  *) echo "run_node.sh: unknown role '$role' (sensor, channel, controller, actuator)" >&2; exit 2 ;;
esac
case ${2:-} in -h|--help) exec "$build/ugv_$role" --help ;; esac
[[ $# -ge 2 && $2 != -* ]] || { echo "run_node.sh: no scenario file after the role" >&2; usage >&2; exit 2; }
scenario=$2
shift 2
out_args=(--out "$repo/results/$(basename "$scenario" .yaml)-dds")
args=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --mode)
      [[ $# -ge 2 ]] || { echo "run_node.sh: --mode needs lockstep or realtime" >&2; exit 2; }
      args+=(--set "run.mode=$2"); shift 2 ;;
    --mode=*) args+=(--set "run.mode=${1#--mode=}"); shift ;;
    *) [[ $1 == --out || $1 == --out=* ]] && out_args=(); args+=("$1"); shift ;;
  esac
done
exec "$build/ugv_$role" --config "$scenario" "${out_args[@]}" "${args[@]}"
