#!/usr/bin/env bash
# Point-to-prediction latency: a rig streams at an even 50 points/s over TCP
# (rotary-rig-sim --points-per-s), and for every acknowledged point the time until
# the prediction event computed from it (or from a later point, when computations
# were coalesced) arrives on /api/v1/events. Both times are read from the same
# steady clock (CLOCK_MONOTONIC) in two processes. Two cases: the run's points join
# the full GTM T2 neutral table (4347 points, so each prediction covers 4347+), and
# a fresh dataset that grows from nothing.
#   POINTS_PER_S=50  SAMPLE_RATE=2000  REVOLUTIONS=2
#   DETAIL=prediction  the listener asks for predictions with their curves, as the
#                      dashboard does (the worker then also writes ~50 kB per event)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
pps=${POINTS_PER_S:-50}
rate=${SAMPLE_RATE:-2000}
revs=${REVOLUTIONS:-2}
detail=${DETAIL:-}
cmake --build "$build" --target rotaryd rotaryctl rotary-rig-sim -- --no-print-directory >/dev/null

. tests/bench/bench_daemon.sh
start_bench_daemon
"${ctl[@]}" load data/gtm-t2/aircraft.json data/gtm-t2/rb_neutral.csv >/dev/null
aircraft=$("${ctl[@]}" --json aircraft list | python3 -c 'import json,sys; print(json.load(sys.stdin)["aircraft"][0]["id"])')
full_config=$("${ctl[@]}" --json datasets | python3 -c 'import json,sys; print(json.load(sys.stdin)["datasets"][0]["configuration_id"])')
fresh_config=$("${ctl[@]}" --json configuration add --aircraft "$aircraft" --components B,W,H,V BWHV-latency |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')

# The SSE listener: one line per prediction event, "steady_ns dataset_id point_count".
cat > "$tmp/listen.py" <<'PY'
import http.client, json, sys, time
port, token, out = int(sys.argv[1]), sys.argv[2], open(sys.argv[3], "w", buffering=1)
c = http.client.HTTPConnection("127.0.0.1", port)
c.request("GET", "/api/v1/events" + (f"?detail={sys.argv[5]}" if sys.argv[5] else ""), headers={"Authorization": "Bearer " + token, "Accept": "text/event-stream"})
r = c.getresponse()
assert r.status == 200, r.status
event = None
open(sys.argv[4], "w").close()  # connected
while True:
    line = r.readline()
    if not line:
        break
    now = time.monotonic_ns()
    line = line.decode().rstrip("\n")
    if line.startswith("event: "):
        event = line[7:]
    elif line.startswith("data: ") and event == "prediction":
        d = json.loads(line[6:])
        out.write(f"{now} {d['dataset_id']} {d['point_count']}\n")
    elif line == "":
        event = None
PY
token=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["engineer"])' "$tmp/var/tokens.json")

measure() {  # label configuration
  local label=$1 config=$2
  rm -f "$tmp/acks" "$tmp/events" "$tmp/connected"
  python3 "$tmp/listen.py" "$port" "$token" "$tmp/events" "$tmp/connected" "$detail" &
  listener=$!
  bench_pids+=("$listener")
  while [ ! -e "$tmp/connected" ]; do sleep 0.02; done
  local id
  "${ctl[@]}" rigs register "latency-$label" --secret-file "$tmp/latency-$label.secret" >/dev/null
  id=$("${ctl[@]}" --json runs start --configuration "$config" --source external --rig "latency-$label" \
    --alpha 0:50:5 --beta -10,-5,0,5,10 --rate -0.3,-0.2,-0.1,-0.05,0,0.05,0.1,0.2,0.3 --revolutions "$revs" \
    --sample-rate "$rate" --pace fast | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
  local dataset before
  dataset=$("${ctl[@]}" --json runs show "$id" | python3 -c 'import json,sys; print(json.load(sys.stdin)["dataset_id"])')
  before=$("${ctl[@]}" --json get "/api/v1/datasets/$dataset" | python3 -c 'import json,sys; print(json.load(sys.stdin)["points"])')
  local t0=$SECONDS
  "$build/tools/rig-sim/rotary-rig-sim" --data-dir "$tmp/var" --run "$id" --points-per-s "$pps" \
    --secret-file "$tmp/latency-$label.secret" --ack-log "$tmp/acks" 2>/dev/null
  local wall=$((SECONDS - t0))
  "${ctl[@]}" --json get "/api/v1/runs/$id/points" |
    python3 -c 'import json,sys; [print(p["seq"], p["kind"]) for p in json.load(sys.stdin)["points"]]' > "$tmp/kinds"
  sleep 1
  kill "$listener" 2>/dev/null || true
  wait "$listener" 2>/dev/null || true
  listener=
  python3 - "$tmp/acks" "$tmp/events" "$dataset" "$before" "$label" "$wall" "$tmp/kinds" ${LATENCY_DUMP:+"$LATENCY_DUMP.$label"} <<'PY'
import sys
acks = [tuple(map(int, l.split())) for l in open(sys.argv[1])]
dataset, before, label, wall = int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6]
events = [tuple(map(int, l.split())) for l in open(sys.argv[2])]
events = [(t, n) for t, d, n in events if d == dataset]
# Which run points join the dataset (wind-on), and how many points it has once each is in.
kinds = dict(l.split() for l in open(sys.argv[7]))
count, after = before, {}
for seq in sorted(kinds, key=int):
    if kinds[seq] == "wind_on":
        count += 1
        after[int(seq)] = count
lat, own, missing = [], 0, 0
for point, t_ack in sorted(acks):
    if point not in after:
        continue  # the zero point: no dataset point, no prediction
    need = after[point]
    first = next(((t, n) for t, n in events if n >= need), None)
    if first is None:
        missing += 1
        continue
    lat.append((first[0] - t_ack) / 1e6)
    own += first[1] == need
if len(sys.argv) > 8:
    open(sys.argv[8], "w").write("\n".join(f"{x:.3f}" for x in lat) + "\n")
lat.sort()
q = lambda p: lat[min(len(lat) - 1, int(p * len(lat)))]
print(f"  {label:>5}: {len(lat)} wind-on points in {wall} s, {len(events)} prediction events ({own} points with their own), "
      f"ack -> event median {q(0.5):.2f} ms, p90 {q(0.9):.2f} ms, p99 {q(0.99):.2f} ms, max {lat[-1]:.2f} ms"
      + (f", {missing} points without an event" if missing else ""))
PY
}

echo "$pps points/s, each $revs revolutions at $rate Hz; latency from a point's ack to its prediction event"
measure full "$full_config"
measure fresh "$fresh_config"
