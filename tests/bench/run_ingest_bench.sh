#!/usr/bin/env bash
# Ingest end to end: rotary-rig-sim at full speed over loopback → rotaryd's decoder →
# reduction → SQLite with the raw blocks kept, in samples per second; against plain
# SQLite BLOB inserts of the same blocks (same pragmas, one transaction per point)
# measured by the same process right after. Then four rigs at once.
#   ROUNDS=3  SAMPLE_RATE=10000  REVOLUTIONS=10
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
rounds=${ROUNDS:-3}
rate=${SAMPLE_RATE:-10000}
revs=${REVOLUTIONS:-10}
cmake --build "$build" --target rotaryd rotaryctl rotary-rig-sim -- --no-print-directory >/dev/null

. tests/bench/bench_daemon.sh
start_bench_daemon
pid=${bench_pids[0]}
sim=("$build/tools/rig-sim/rotary-rig-sim" --data-dir "$tmp/var" --preload --report)
"${ctl[@]}" aircraft create data/gtm-t2/aircraft.json >/dev/null
config=$("${ctl[@]}" --json configuration add --aircraft 1 --components B,W,H,V BWHV-bench |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
start_run() {  # rig; registered first, its secret in $tmp/RIG.secret
  "${ctl[@]}" rigs register "$1" --secret-file "$tmp/$1.secret" >/dev/null
  "${ctl[@]}" --json runs start --configuration "$config" --source external --rig "$1" --alpha 0:50:10 \
    --beta 0,5 --rate 0,0.1,0.2,0.3 --revolutions "$revs" --sample-rate "$rate" --pace fast |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])'
}

echo "one rig: 49 points of $revs revolutions at $rate Hz (about 3.1 M samples, 100 MB) per round"
for r in $(seq 1 "$rounds"); do
  id=$(start_run "bench-$r")
  "${sim[@]}" --run "$id" --secret-file "$tmp/bench-$r.secret" --blob-baseline "$tmp/baseline.db" 2>/dev/null | python3 -c '
import json, sys
o = json.load(sys.stdin)
ours, base = o["samples_per_s"], o["baseline_samples_per_s"]
print(f"  ingest {ours / 1e6:5.2f} M samples/s   plain BLOB inserts {base / 1e6:5.2f} M/s   ratio {ours / base:.2f}")'
done

echo "four rigs at once"
for r in $(seq 1 "$rounds"); do
  rm -f "$tmp"/go "$tmp"/ready.* "$tmp"/report.*
  for k in 1 2 3 4; do
    id=$(start_run "four-$r-$k")
    "${sim[@]}" --run "$id" --secret-file "$tmp/four-$r-$k.secret" --ready-file "$tmp/ready.$k" --go-file "$tmp/go" > "$tmp/report.$k" 2>/dev/null &
  done
  while [ "$(ls "$tmp"/ready.* 2>/dev/null | wc -l)" -lt 4 ]; do sleep 0.05; done
  touch "$tmp/go"
  wait $(jobs -p | grep -v "^$pid\$") 2>/dev/null || true
  cat "$tmp"/report.* | python3 -c '
import json, sys
rs = [json.loads(l) for l in sys.stdin if l.strip()]
span = max(r["end_unix_s"] for r in rs) - min(r["start_unix_s"] for r in rs)
total = sum(r["samples"] for r in rs)
each = " ".join("%.2f" % (r["samples_per_s"] / 1e6) for r in rs)
print(f"  aggregate {total / span / 1e6:5.2f} M samples/s over {span:.2f} s   (each rig: {each} M/s)")'
done
