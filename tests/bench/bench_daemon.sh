# Sourced by the benchmark scripts (with $build set): a temporary directory removed
# on exit with every process listed in bench_pids, and start_bench_daemon, which
# starts the build's rotaryd on a fresh data directory there with any free ports and
# sets $port and $ctl (rotaryctl on that data directory) once it listens.
tmp=$(mktemp -d)
bench_pids=()
bench_cleanup() {
  for p in "${bench_pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
}
trap bench_cleanup EXIT

start_bench_daemon() {  # [rotaryd options...]
  "$build/server/daemon/rotaryd" --data-dir "$tmp/var" --http 127.0.0.1:0 --acquisition 127.0.0.1:0 \
    --console-log-level off "$@" >/dev/null &
  bench_pids+=($!)
  for _ in $(seq 1 200); do [ -s "$tmp/var/rotaryd.port" ] && break; sleep 0.05; done
  port=$(cat "$tmp/var/rotaryd.port")
  ctl=("$build/tools/rotaryctl/rotaryctl" --data-dir "$tmp/var")
}
