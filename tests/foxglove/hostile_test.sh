#!/usr/bin/env bash
# Bad clients never hurt the run: hostile_clients.js (garbage frames,
# unknown ops, unknown channels, a thousand subscribe / unsubscribe pairs,
# ten clients at once, a client that stops reading) against ugv_monitor
# --foxglove (its send buffer limit cut to 256 KiB) during a lock-step run
# of the circle (15 s). Checked: the run's trajectory.csv equals ugv_sim's
# byte for byte; the monitor exits 0 and counts the bad requests, the
# refused handshake and the slow client's dropped messages; each of the ten
# got every message the monitor published, but those it counted dropped
# for that client in its log (a host stall, at most 2 %); to each client it
# dropped nothing for, on every channel the monitor published each slot's
# messages from the first slot it heard of each of
# the channel's sources (the plant and the controller both write /tf and
# /ugv/scene, and each is matched in its own time) to the run's last, with
# no gap, and it heard each source within the run's first 2 s
# (best effort loses the slots before the run's writers have matched the
# monitor's readers, up to a discovery announcement, 0.2 s, which the
# lock-step run may take far less than 2 s of its time to pass); the monitor's
# resident memory never grew by more than 12 MB over what it held before
# the clients came, although each client was sent more than twice that.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/test_support.sh"
claim_domain
scenario=$repo/deploy/scenarios/circle.yaml
short=(--set duration_s=${HOSTILE_S:-15})

start_monitor "$domain" --foxglove-buffer-kb 256 --log-level info  # info: what it dropped for each client
rss() { awk '/^VmRSS/ {print $2}' "/proc/$monitor/status"; }
baseline=$(rss)
( while kill -0 "$monitor" 2> /dev/null; do rss >> "$work/rss.txt" 2> /dev/null || true; sleep 0.25; done ) &
pids+=("$!")
node "$here/hostile_clients.js" "$url" "$work/hostile.json" &
clients=$!
pids+=("$clients")
for _ in $(seq 200); do [[ -e $work/hostile.json.ready ]] && break; sleep 0.1; done
[[ -e $work/hostile.json.ready ]] || fail "the clients did not connect"

"$repo/deploy/run_scenario.sh" "$scenario" "${short[@]}" --domain "$domain" --out "$work/run" --no-summary \
  > "$work/run.log" 2>&1 || { tail -n 20 "$work/run.log" >&2; fail "the lock-step run"; }
"$build/ugv_sim" --config "$scenario" "${short[@]}" --out "$work/sim" --log-level warn
cmp "$work/sim/trajectory.csv" "$work/run/trajectory.csv" || fail "the run's trajectory.csv differs from ugv_sim's"

kill -TERM "$monitor"
wait "$monitor" || { rc=$?; cat "$work/monitor.log" >&2; fail "the monitor exited $rc"; }
# The clients end by themselves once the monitor has closed every connection.
kill -TERM "$clients" 2> /dev/null || true
wait "$clients" || true
summary=$(grep '^foxglove:' "$work/monitor.log" | tail -n 1)
echo "$summary"
peak=$(sort -n "$work/rss.txt" | tail -n 1)
echo "monitor resident memory: $((baseline / 1024)) MB before the clients, at most $((peak / 1024)) MB during the run"
python3 - "$work/hostile.json" "$summary" "$baseline" "$peak" "$work/sim/trajectory.csv" "$work/monitor.log" <<'PY'
import csv, json, re, sys
got = json.load(open(sys.argv[1]))
summary, baseline, peak = sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
trajectory = list(csv.DictReader(open(sys.argv[5])))
# What the monitor dropped for each client, by the client's port.
dropped_for = {int(port): int(n) for port, n in re.findall(
    r"foxglove: client \S*:(\d+) left \((\d+) of its messages dropped\)", open(sys.argv[6]).read())}
slots = len(trajectory)
# A slot's log time is k * round(Ts in ns) (foxglove/encode.hpp); Ts is slot 1's t_s.
ts_ns = round(float(trajectory[1]["t_s"]) * 1e9)
last_ns = (slots - 1) * ts_ns
served, refused, published, sent, dropped, bad = map(int, re.search(
    r"(\d+) served, (\d+) refused; (\d+) messages published, (\d+) sent, (\d+) dropped \(slow clients\), "
    r"(\d+) bad requests", summary).groups())
per_slot = 11  # messages of one slot over the nine channels (foxglove/encode.hpp)


def judge(channels):
    """Per channel: its messages per slot at the end (one, or two on /tf and /ugv/scene,
    which the plant and the controller both write), its messages missing after each source's
    first (a slot missing, or with fewer messages than one before it: a source that was heard
    and then lost), and the channels whose every source was first heard after 2 s or that
    stop before the run's last slot."""
    full, missing, late = {}, {}, {}
    for c, per_slot_count in channels.items():
        times = sorted(int(t) for t in per_slot_count)
        counts = [per_slot_count[str(t)] for t in times]
        full[c] = counts[-1]
        heard = 0  # the most messages of one slot so far: the sources heard
        missing[c] = 0
        for t in range(times[0], times[-1] + 1, ts_ns):
            n = per_slot_count.get(str(t), 0)
            heard = max(heard, n)
            missing[c] += heard - n
        complete = next(t for t, n in zip(times, counts) if n == counts[-1])
        if complete >= 2_000_000_000 or times[-1] != last_ns:
            late[c] = (complete / 1e9, times[-1] / 1e9)
    return full, missing, late


# A host that stalls the clients' one node process can leave all ten behind
# the send buffer limit at once (seen in CI: the same 132 messages dropped
# for each): then the monitor drops for them too, and must count each such
# message for the client it dropped it for. So a client may miss a slot's
# message only where the monitor counted one dropped for it: one it dropped
# nothing for must have every slot of every channel.
# Telemetry is best effort: a stall can also lose samples before the
# monitor (seen in CI: 31 of 16,500, missing for all ten beside the 132 it
# dropped for each). Those it never published are missing for every client.
ten_dropped = [dropped_for.get(client["port"]) for client in got["ten"]]
unpublished = slots * per_slot - published
judged = [judge(client["channels"]) for client in got["ten"]]
full, _, _ = judged[0]
missing = [sum(m.values()) for _, m, _ in judged]
gaps = sorted({c for (_, m, _), d in zip(judged, ten_dropped) if not d and not unpublished
               for c, n in m.items() if n})
late = {c: v for _, _, l in judged for c, v in l.items()}
if any(ten_dropped):
    print(f"note: the monitor dropped messages for some of the ten (host stall): {ten_dropped}")
checks = [
    (got["refused"] and refused >= 1, f"the handshake without the subprotocol refused ({refused})"),
    (got["garbage_errors"] == 28, f"each of the 28 garbage frames answered with an error ({got['garbage_errors']})"),
    (got["oversized_closed"], "the oversized message closed its connection"),
    (got["unknown_op_errors"] == 4, f"each unknown op answered with an error ({got['unknown_op_errors']})"),
    (got["unknown_channel_errors"] == 7, f"each bad subscription and unsubscription answered ({got['unknown_channel_errors']})"),
    (got["churn_pairs"] == 1000 and got["churn_errors"] == 0, f"1000 subscribe / unsubscribe pairs, none refused ({got['churn_errors']})"),
    (all(len(client["channels"]) == 9 for client in got["ten"]) and not late,
     f"each of the ten heard every source of the nine channels within the first 2 s and to the last slot "
     f"(late: {late})"),
    (sorted(full.values()) == [1] * 7 + [2] * 2 and not gaps,
     f"no slot missing on any channel after each source's first, for a client the monitor dropped nothing for "
     f"when it published every message (messages per slot: {full}, gaps: {gaps})"),
    (all(m <= (d or 0) + unpublished for m, d in zip(missing, ten_dropped)),
     f"a slot's message missing only where the monitor counted it dropped or never had it "
     f"(missing {missing}, dropped {ten_dropped}, not published {unpublished})"),
    (published >= 0.9 * slots * per_slot, f"the monitor published {published} of the run's {slots * per_slot} messages"),
    (all(d is not None for d in ten_dropped), f"the monitor logged what it dropped for each of the ten ({ten_dropped})"),
    (all(c["messages"] + (d or 0) == published and (d or 0) <= 0.02 * published
         for c, d in zip(got["ten"], ten_dropped)),
     f"each of the ten got all {published} published but what the monitor counted dropped for it, at most 2 %: "
     f"{[c['messages'] for c in got['ten']]}, dropped {ten_dropped}"),
    (bad >= 28 + 4 + 7, f"the monitor counted the bad requests ({bad})"),
    (dropped > 0, f"the slow client's messages were dropped and counted ({dropped})"),
    (served >= 15, f"every client was served ({served})"),
    (peak - baseline < 12 * 1024, f"memory grew by {(peak - baseline) // 1024} MB (< 12)"),
    (got["ten"][0]["bytes"] > 24 * 1024 * 1024, f"more than 24 MB went to each client ({got['ten'][0]['bytes'] >> 20} MB)"),
]
for ok, what in checks:
    print(("ok    " if ok else "FAIL  ") + what)
sys.exit(0 if all(ok for ok, _ in checks) else 1)
PY
echo "PASS: bad clients did not hurt the run"
