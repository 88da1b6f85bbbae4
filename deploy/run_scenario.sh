#!/usr/bin/env bash
# Runs one scenario as the four distributed processes on this host (Fast DDS,
# loopback profile), waits for them, merges their parts with ugv_merge into
# trajectory.csv, timing.csv, obstacles.csv and metrics.yaml, and prints a
# summary beside the paper's figures (deploy/experiments/summary.py, which
# also draws trajectory.png).
#
#   deploy/run_scenario.sh SCENARIO.yaml [--config LAYER.yaml]... [--mode lockstep|realtime]
#                          [--domain ID] [--set key=value]... [--seed N] [--out DIR]
#                          [--secure PKI] [--no-summary]
#
# --config adds a layer over SCENARIO.yaml (e.g. a channel file of
# deploy/channels/); later layers override earlier ones key by key. Every
# process writes the effective configuration to DIR/config.yaml, which
# ugv_merge reads. On a terminal a progress line shows the slots done.
# --out defaults to results/<scenario>-dds; each process's log is in
# DIR/logs/<role>.log, its parts and <role>.stats.yaml in DIR. A new run
# starts afresh: the parts, stats, logs and outputs an earlier run left in
# DIR are removed first (to restart one process of a run, use run_node.sh). --domain
# defaults to $UGV_DOMAIN or 0: concurrent runs need different domains.
# --secure PKI runs with DDS-Security, each process with its role's identity
# and permissions from PKI (made by deploy/security/make_pki.sh).
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}. Ctrl-C stops every
# process cleanly. Exit status: 0 if every process finished and the merge
# succeeded; 5 if a role was contested (the finished slots are merged,
# metrics.yaml has dds.role_contested: true); 6 if the real-time run was
# degraded (a process missed more than run.max_deadline_miss_fraction of its
# deadlines, or one had no rows for some slots: it joined late or was down;
# the reason is printed and in metrics.yaml, realtime.degraded_reason); 2 if a process refused its configuration or
# security material; otherwise 1, after naming each process that failed and
# why.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
build=${UGV_BUILD_DIR:-$repo/build}

usage() { sed -n '2,/^set -uo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
help() { sed -n '2,/^set -uo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0; }
case ${1:-} in -h|--help) help ;; esac
[[ $# -ge 1 && $1 != -* ]] || usage
scenario=$1
shift
domain=${UGV_DOMAIN:-0}
out=""
scenario_args=()  # what every process gets (ugv_merge reads config.yaml)
node_args=()      # what only the processes get
summary=1
while [[ $# -gt 0 ]]; do
  case $1 in
    --config) [[ $# -ge 2 ]] || usage; scenario_args+=(--config "$2"); shift 2 ;;
    --no-summary) summary=0; shift ;;
    --mode) [[ $# -ge 2 ]] || usage; scenario_args+=(--set "run.mode=$2"); shift 2 ;;
    --domain) [[ $# -ge 2 ]] || usage; domain=$2; shift 2 ;;
    --set) [[ $# -ge 2 ]] || usage; scenario_args+=(--set "$2"); shift 2 ;;
    --seed) [[ $# -ge 2 ]] || usage; scenario_args+=(--seed "$2"); shift 2 ;;
    --out) [[ $# -ge 2 ]] || usage; out=$2; shift 2 ;;
    --secure) [[ $# -ge 2 ]] || usage; node_args+=(--secure "$2"); shift 2 ;;
    -h|--help) help ;;
    *) echo "run_scenario.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
[[ -f $scenario ]] || { echo "run_scenario.sh: no scenario file '$scenario'" >&2; exit 2; }
[[ -n $out ]] || out=$repo/results/$(basename "$scenario" .yaml)-dds
roles=(sensor channel controller actuator)
for role in "${roles[@]}" merge; do
  [[ -x $build/ugv_$role ]] || { echo "run_scenario.sh: $build/ugv_$role is missing (build first, or set UGV_BUILD_DIR)" >&2; exit 1; }
done

rm -rf "$out/logs"
rm -f "$out"/*.csv "$out"/*.stats.yaml "$out/metrics.yaml"
mkdir -p "$out/logs"
declare -A pids
for role in "${roles[@]}"; do
  "$build/ugv_$role" --config "$scenario" "${scenario_args[@]}" "${node_args[@]}" --domain "$domain" --out "$out" \
    >"$out/logs/$role.log" 2>&1 &
  pids[$role]=$!
done
trap 'kill -TERM "${pids[@]}" 2>/dev/null' INT TERM

# On a terminal: slots the actuator finished, until every process is done.
if [[ -t 2 ]]; then
  total=""
  while :; do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    (( alive )) || break
    if [[ -z $total && -f $out/config.yaml ]]; then
      total=$(awk '/^duration_s:/ {d = $2} /^ts_ms:/ {t = $2} END {if (d && t) printf "%d", d * 1000 / t + 0.5}' \
        "$out/config.yaml")
    fi
    done_slots=0
    [[ -f $out/actuator.csv ]] && done_slots=$(( $(wc -l <"$out/actuator.csv") - 1 ))
    (( done_slots < 0 )) && done_slots=0
    printf '\rrun_scenario.sh: slot %d/%s\033[K' "$done_slots" "${total:-?}" >&2
    sleep 0.5
  done
  printf '\r\033[K' >&2
fi

meaning() {
  case $1 in
    0) echo "finished" ;;
    2) echo "configuration error" ;;
    3) echo "start-up timeout" ;;
    4) echo "lost a peer" ;;
    5) echo "role contested" ;;
    *) if (( $1 > 128 )); then echo "stopped by signal $(( $1 - 128 ))"; else echo "failed"; fi ;;
  esac
}

failed=0
contested=0
config_error=0
for role in "${roles[@]}"; do
  pid=${pids[$role]}
  while :; do
    wait "$pid"
    rc=$?
    kill -0 "$pid" 2>/dev/null || break  # a trapped signal interrupted wait: wait again
  done
  (( rc != 5 )) || contested=1
  (( rc != 2 )) || config_error=1
  if (( rc != 0 )); then
    failed=1
    reason=$(grep -E '\[(error|critical)\]' "$out/logs/$role.log" | tail -n 1 | sed 's/^.*\] //')
    echo "run_scenario.sh: ugv_$role exited $rc ($(meaning "$rc")): ${reason:-see $out/logs/$role.log}" >&2
  fi
done
if (( contested )); then
  echo "run_scenario.sh: a role was contested (someone else claimed it: only --secure authenticates); merging the finished slots" >&2
  "$build/ugv_merge" --run "$out" --log-level error
  exit 5
fi
if (( failed )); then
  echo "run_scenario.sh: run failed; parts and logs are in $out (ugv_merge can merge the finished slots)" >&2
  (( config_error )) && exit 2
  exit 1
fi

merged=0
"$here/merge_run.sh" "$out" --log-level warn || merged=$?
(( merged == 0 || merged == 6 )) || { echo "run_scenario.sh: ugv_merge failed" >&2; exit 1; }
if (( summary )); then
  /usr/bin/python3 "$here/experiments/summary.py" "$out" || {
    echo "run_scenario.sh: the run is merged, but its summary failed (see above)" >&2
    exit 1
  }
fi
echo "results in $out: trajectory.csv timing.csv obstacles.csv metrics.yaml config.yaml$( (( summary )) && echo " trajectory.png") (per-process parts, *.stats.yaml, logs/)"
exit "$merged"
