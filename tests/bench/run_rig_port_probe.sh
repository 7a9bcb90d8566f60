#!/usr/bin/env bash
# The rig port under the issue-15 probe: while 500 connections sit idle and 64 more
# trickle a hello one byte a second (none knows a secret), a registered rig streams
# a run with rotary-rig-sim. Prints the rig's time against the same run with no
# probe, what became of the probe's connections, and rotaryd's RSS and descriptors.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
cmake --build "$build" --target rotaryd rotaryctl rotary-rig-sim -- --no-print-directory >/dev/null
. tests/bench/bench_daemon.sh
start_bench_daemon
pid=${bench_pids[0]}
acq=$(cat "$tmp/var/rotaryd.acquisition-port")
"${ctl[@]}" aircraft create data/gtm-t2/aircraft.json >/dev/null
config=$("${ctl[@]}" --json configuration add --aircraft 1 --components B,W,H,V BWHV |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
"${ctl[@]}" rigs register probe-rig --secret-file "$tmp/probe-rig.secret" >/dev/null
stream() {  # label
  local id t0
  id=$("${ctl[@]}" --json runs start --configuration "$config" --source external --rig probe-rig --alpha 0:60:10 \
    --beta 0 --rate -0.2,0,0.2 --revolutions 6 --pace fast | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
  t0=$(date +%s.%N)
  "$build/tools/rig-sim/rotary-rig-sim" --data-dir "$tmp/var" --run "$id" --secret-file "$tmp/probe-rig.secret" \
    --retry-s 60 2>/dev/null
  echo "$1: run $id streamed in $(python3 -c "import time; print(f'{time.time() - $t0:.2f}')") s"
}
stream "no probe"
python3 - "$acq" "$pid" <<'PY' &
import socket, sys, threading, time
port, pid = int(sys.argv[1]), int(sys.argv[2])
hello = bytes.fromhex("5254525901010000130000000900") + b"probe-rig" + b"\x06\x00forger"  # no CRC: it never ends
closed = {"idle": 0, "trickle": 0}
def idle():
    while True:
        try:
            s = socket.create_connection(("127.0.0.1", port)); s.recv(1)  # returns when the daemon closes it
        except OSError:
            pass
        closed["idle"] += 1
def trickle():
    while True:
        try:
            s = socket.create_connection(("127.0.0.1", port))
            for b in hello:
                s.send(bytes([b])); time.sleep(1)
        except OSError:
            closed["trickle"] += 1
for _ in range(500): threading.Thread(target=idle, daemon=True).start()
for _ in range(64): threading.Thread(target=trickle, daemon=True).start()
while True:
    time.sleep(5)
    rss = int([l for l in open(f"/proc/{pid}/status") if l.startswith("VmRSS")][0].split()[1]) // 1024
    import os
    print(f"  probe: {closed['idle']} idle and {closed['trickle']} trickling connections closed by rotaryd so far; "
          f"RSS {rss} MB, {len(os.listdir(f'/proc/{pid}/fd'))} fds", flush=True)
PY
probe=$!
bench_pids+=("$probe")
sleep 6
stream "with the probe"
sleep 1
