# Sourced by the Foxglove tests (after `here`, their own folder, is set).
#
# It sets repo and build (${UGV_BUILD_DIR:-<repo>/build}), fails unless
# `npm ci` has installed the clients (deploy/setup.sh), makes the test's
# folder $work (removed at exit) and, at exit, ends every process whose pid
# the test put in $pids. fail WHAT ends the test naming what failed.
repo=$(cd "$here/../.." && pwd)
build=${UGV_BUILD_DIR:-$repo/build}
[[ -d $here/node_modules/@foxglove/ws-protocol && -d $here/node_modules/@mcap/core ]] ||
  { echo "FAILED: $here/node_modules is missing: run deploy/setup.sh (npm ci)" >&2; exit 1; }
work=$(mktemp -d /tmp/ugv_foxglove_test.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAILED: $*" >&2
  exit 1
}
#
# claim_domain sets $domain to a DDS domain no other test process on this
# host holds, as the distributed tests' harness claims one
# (tests/distributed/harness.hpp: an flock on /tmp/ugv_test_domain_<id>.lock,
# ids 20..219), held until this shell exits.
claim_domain() {
  local start=$(( $$ % 200 )) i d
  for (( i = 0; i < 200; ++i )); do
    d=$(( 20 + (start + i) % 200 ))
    exec {domain_lock}> "/tmp/ugv_test_domain_$d.lock"
    if flock -n "$domain_lock"; then
      domain=$d
      return 0
    fi
    exec {domain_lock}>&-
  done
  echo "FAILED: no free DDS test domain" >&2
  exit 1
}

# start_monitor DOMAIN [ARG...] starts
# ugv_monitor --foxglove 127.0.0.1:0 (any free port) on DOMAIN, logging to
# $work/monitor.log, and sets $monitor (its pid, also added to $pids) and
# $url (ws://127.0.0.1:PORT, from the line it prints when it serves).
start_monitor() {
  local domain=$1
  shift
  "$build/ugv_monitor" --domain "$domain" --foxglove 127.0.0.1:0 "$@" > "$work/monitor.log" 2>&1 &
  monitor=$!
  pids+=("$monitor")
  url=
  for _ in $(seq 100); do
    url=$(sed -n 's/^foxglove: serving \(ws:[^ ]*\).*/\1/p' "$work/monitor.log")
    [[ -n $url ]] && return 0
    sleep 0.1
  done
  echo "FAILED: the monitor did not start its server" >&2
  cat "$work/monitor.log" >&2
  exit 1
}
