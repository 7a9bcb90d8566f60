#!/usr/bin/env bash
# Benchmarks of the foundation, with the figures as ratios to baselines measured in
# the same run on the same machine:
#  1. HTTP: wrk against GET /api/v1/datasets/{id} on rotaryd (token checked, SQLite
#     read, JSON, access log) and against a bare Beast coroutine server answering the
#     same bytes; goal ratio >= 0.7.
#  2. Import: rows/s of the GTM neutral table through HTTP vs plain SQLite inserts.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
duration=${WRK_DURATION:-10s}
connections=${WRK_CONNECTIONS:-32}
rounds=${ROUNDS:-3}

command -v wrk >/dev/null || tools/setup-deps.sh wrk
cmake --build "$build" --target rotaryd rotaryctl bare_beast_server rotary_bench_import -- --no-print-directory >/dev/null

tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT

"$build/server/daemon/rotaryd" --data-dir "$tmp/var" --http 127.0.0.1:0 --console-log-level off >/dev/null &
pids+=($!)
for _ in $(seq 1 200); do [ -s "$tmp/var/rotaryd.port" ] && break; sleep 0.05; done
ctl=("$build/tools/rotaryctl/rotaryctl" --data-dir "$tmp/var")
"${ctl[@]}" load data/gtm-t2/aircraft.json data/gtm-t2/rb_neutral.csv >/dev/null
port=$(cat "$tmp/var/rotaryd.port")
token=$(sed -n 's/.*"engineer":"\([^"]*\)".*/\1/p' "$tmp/var/tokens.json")
"${ctl[@]}" get /api/v1/datasets/1 | tr -d '\n' > "$tmp/body.json"

"$build/tests/bench/bare_beast_server" 0 "$tmp/body.json" 2 > "$tmp/bare.out" &
pids+=($!)
for _ in $(seq 1 100); do grep -q "bare server on" "$tmp/bare.out" 2>/dev/null && break; sleep 0.05; done
bare_port=$(sed -n 's/.*127.0.0.1:\([0-9]*\).*/\1/p' "$tmp/bare.out")

rate() { sed -n 's/^Requests\/sec: *\([0-9.]*\).*/\1/p'; }
echo "HTTP: wrk -t2 -c$connections -d$duration, GET /api/v1/datasets/1 ($(wc -c < "$tmp/body.json") bytes)"
for r in $(seq 1 "$rounds"); do
  ours=$(wrk -t2 -c"$connections" -d"$duration" -H "Authorization: Bearer $token" "http://127.0.0.1:$port/api/v1/datasets/1" | rate)
  bare=$(wrk -t2 -c"$connections" -d"$duration" "http://127.0.0.1:$bare_port/api/v1/datasets/1" | rate)
  ratio=$(awk -v a="$ours" -v b="$bare" 'BEGIN { printf "%.2f", a / b }')
  echo "  round $r: rotaryd $ours req/s, bare Beast $bare req/s, ratio $ratio"
done

echo
echo "Import:"
"$build/tests/bench/rotary_bench_import" --benchmark_min_time=2 --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true
