#!/usr/bin/env bash
# A bounded soak, not part of CI (10 minutes by default): simulated runs streaming
# back to back, an external rig (rotary-rig-sim) killed and restarted every ~30 s
# in the middle of its run, 20 SSE clients, exports every 3 s, a simulation every
# 10 s, and every 20 s a token created, used for an event stream, and revoked (the
# stream must end within 2 s). rotaryd's RSS, descriptors, open database files and
# WAL size are sampled every second. It fails (exit 1) unless, after the first
# minute's warm-up, the last minute's medians are within the stated margins of the
# second minute's, the log has no error, every revoked token's stream ended, and
# every point announced as stored is there at the end.
#   SOAK_S=600 (seconds)   BUILD_DIR=build/default
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
cmake --build "$build" --target rotaryd rotaryctl rotary-rig-sim -- --no-print-directory >/dev/null
. tests/bench/bench_daemon.sh
start_bench_daemon
"${ctl[@]}" aircraft create data/gtm-t2/aircraft.json >/dev/null
"${ctl[@]}" import --aircraft 1 --config BWHV data/gtm-t2/rb_neutral.csv >/dev/null
"${ctl[@]}" rigs register soak-rig --secret-file "$tmp/soak-rig.secret" >/dev/null
python3 tests/soak/soak.py --port "$port" --data-dir "$tmp/var" --pid "${bench_pids[0]}" \
  --rig-sim "$build/tools/rig-sim/rotary-rig-sim" --secret-file "$tmp/soak-rig.secret" --seconds "${SOAK_S:-600}"
