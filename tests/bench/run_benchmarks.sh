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

. tests/bench/bench_daemon.sh
# shellcheck disable=SC2086  # ROTARYD_ARGS is a list of options
start_bench_daemon ${ROTARYD_ARGS:-}
"${ctl[@]}" load data/gtm-t2/aircraft.json data/gtm-t2/rb_neutral.csv >/dev/null
token=$(sed -n 's/.*"engineer":"\([^"]*\)".*/\1/p' "$tmp/var/tokens.json")
"${ctl[@]}" get /api/v1/datasets/1 | tr -d '\n' > "$tmp/body.json"

"$build/tests/bench/bare_beast_server" 0 "$tmp/body.json" 2 > "$tmp/bare.out" &
bench_pids+=($!)
for _ in $(seq 1 100); do grep -q "bare server on" "$tmp/bare.out" 2>/dev/null && break; sleep 0.05; done
bare_port=$(sed -n 's/.*127.0.0.1:\([0-9]*\).*/\1/p' "$tmp/bare.out")
bare_pid=${bench_pids[1]}
hz=$(getconf CLK_TCK)

rate() { sed -n 's/^Requests\/sec: *\([0-9.]*\).*/\1/p'; }
total() { sed -n 's/^ *\([0-9]*\) requests in.*/\1/p'; }
# CPU time of a process in clock ticks (user + system), from /proc: the cost per
# request is steadier than requests per second on a machine whose other load varies.
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat"; }
rotaryd_pid=${bench_pids[0]}
echo "HTTP: wrk -t2 -c$connections -d$duration, GET /api/v1/datasets/1 ($(wc -c < "$tmp/body.json") bytes)"
for r in $(seq 1 "$rounds"); do
  c0=$(cpu_ticks "$rotaryd_pid")
  out=$(wrk -t2 -c"$connections" -d"$duration" -H "Authorization: Bearer $token" "http://127.0.0.1:$port/api/v1/datasets/1")
  c1=$(cpu_ticks "$rotaryd_pid")
  ours=$(echo "$out" | rate)
  ours_us=$(awk -v t=$((c1 - c0)) -v n="$(echo "$out" | total)" -v hz="$hz" 'BEGIN { printf "%.1f", t / hz * 1e6 / n }')
  c0=$(cpu_ticks "$bare_pid")
  out=$(wrk -t2 -c"$connections" -d"$duration" "http://127.0.0.1:$bare_port/api/v1/datasets/1")
  c1=$(cpu_ticks "$bare_pid")
  bare=$(echo "$out" | rate)
  bare_us=$(awk -v t=$((c1 - c0)) -v n="$(echo "$out" | total)" -v hz="$hz" 'BEGIN { printf "%.1f", t / hz * 1e6 / n }')
  ratio=$(awk -v a="$ours" -v b="$bare" 'BEGIN { printf "%.2f", a / b }')
  cpu_ratio=$(awk -v a="$ours_us" -v b="$bare_us" 'BEGIN { printf "%.2f", b / a }')
  echo "  round $r: rotaryd $ours req/s ($ours_us us CPU/req), bare Beast $bare req/s ($bare_us us CPU/req);" \
       "ratio $ratio by rate, $cpu_ratio by CPU per request"
done

echo
echo "Import:"
"$build/tests/bench/rotary_bench_import" --benchmark_min_time=2 --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true
