# Sourced by the Foxglove tests: start_monitor DOMAIN [ARG...] starts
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
