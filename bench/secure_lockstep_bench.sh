#!/usr/bin/env bash
# Lock-step throughput, plain against --secure, in one session: RUNS rounds
# of deploy/run_scenario.sh runs of the circle (controller.algorithm=pid, so
# the solver does not dominate), each round one plain run and one secure run
# per PKI, alternated so that all see the same host load. A run's figure is
# its slots divided by the time from "all peers ready" to "finished" in the
# controller's log (start-up and authentication excluded); beside it, the
# CPU time (user + system) of the whole run, its four processes included,
# which a loaded host changes far less than the wall-clock rate. Prints every
# run, then the medians of each kind, their ratios to plain and the load
# average.
#
#   bench/secure_lockstep_bench.sh PKI... [--runs N] [--duration S] [--domain ID] [--out DIR]
#
# PKI: a folder made by deploy/security/make_pki.sh (several: e.g. the same
# PKI with other governance settings). Defaults: --runs 5, --duration 10
# (1000 slots), --domain 57, --out /tmp/ugv_secure_bench.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
case ${1:-} in
  -h|--help) usage; exit 0 ;;
  ''|-*) echo "secure_lockstep_bench.sh: the PKI folders come first" >&2; usage >&2; exit 2 ;;
esac
pkis=()
while (($#)) && [[ $1 != -* ]]; do
  [[ -f $1/governance.p7s ]] || { echo "secure_lockstep_bench.sh: $1: not a PKI (no governance.p7s)" >&2; exit 2; }
  pkis+=("$1"); shift
done
runs=5 duration=10 domain=57 out=/tmp/ugv_secure_bench
while (($#)); do
  [[ $# -ge 2 ]] || { echo "secure_lockstep_bench.sh: $1 needs a value" >&2; exit 2; }
  case $1 in
    --runs) runs=$2 ;;
    --duration) duration=$2 ;;
    --domain) domain=$2 ;;
    --out) out=$2 ;;
    *) echo "secure_lockstep_bench.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
  shift 2
done

# Slots per second of the run in $1 (its controller's log).
rate() {
  awk '/all peers ready/ { split($2, t, ":"); start = t[1] * 3600 + t[2] * 60 + t[3] }
       /finished [0-9]+ slots/ { split($2, t, ":"); stop = t[1] * 3600 + t[2] * 60 + t[3];
                                 for (i = 1; i <= NF; ++i) if ($i == "finished") slots = $(i + 1) }
       END { if (stop < start) stop += 86400;  # past midnight
             if (stop > start) printf "%.0f\n", slots / (stop - start); else print "nan" }' "$1/logs/controller.log"
}

median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

mkdir -p "$out"
kinds=(plain)
for ((p = 1; p <= ${#pkis[@]}; ++p)); do kinds+=("secure$p"); done
for kind in "${kinds[@]}"; do : > "$out/$kind.txt"; : > "$out/$kind.cpu"; done
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 1; i <= runs; ++i)); do
  for kind in "${kinds[@]}"; do
    dir=$out/$kind-$i
    flags=()
    [[ $kind == secure* ]] && flags=(--secure "${pkis[${kind#secure} - 1]}")
    # bash's time: user and system time of run_scenario.sh and every
    # process it waited for.
    TIMEFORMAT='%U %S'
    { time "$repo/deploy/run_scenario.sh" "$repo/deploy/scenarios/circle.yaml" --domain "$domain" --out "$dir" \
        --set "duration_s=$duration" --set controller.algorithm=pid --no-summary "${flags[@]}" > "$dir.log" 2>&1 ||
        { echo "secure_lockstep_bench.sh: the $kind run $i failed (see $dir.log)" >&2; exit 1; }; } 2> "$dir.time"
    r=$(rate "$dir")
    cpu=$(awk '{ printf "%.2f", $1 + $2 }' "$dir.time")
    echo "$r" >> "$out/$kind.txt"
    echo "$cpu" >> "$out/$kind.cpu"
    echo "run $i $kind${flags[1]:+ (${flags[1]})}: $r slots/s, $cpu s CPU"
  done
done
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
plain=$(median < "$out/plain.txt")
plain_cpu=$(median < "$out/plain.cpu")
echo "median plain: $plain slots/s, $plain_cpu s CPU ($runs runs)"
for ((p = 1; p <= ${#pkis[@]}; ++p)); do
  secure=$(median < "$out/secure$p.txt")
  secure_cpu=$(median < "$out/secure$p.cpu")
  echo "median secure ${pkis[p - 1]}: $secure slots/s (ratio to plain $(ratio "$secure" "$plain")), $secure_cpu s CPU ($(ratio "$secure_cpu" "$plain_cpu") x plain)"
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
