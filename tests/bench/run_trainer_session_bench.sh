#!/usr/bin/env bash
# Real-time trainer sessions under load (issue 17): rotary_trainer_session_load flies
# SESSIONS sessions at 60 Hz for SECONDS_ s on a bench daemon, each sending control
# frames at CONTROL_HZ, and prints the state frames' arrival jitter and the control →
# state latency. Issue 17's targets (10 sessions, this 2-core machine, a run
# streaming): jitter p99 ≤ 2 ms, control → state p99 ≤ one frame period + 2 ms.
# Four cases, in this order:
#   idle-1, idle-N   1 and SESSIONS sessions, nothing else on the daemon
#   run-N, run-1     the same while a real run streams in: rotary-rig-sim at
#                    POINTS_PER_S points/s (as run_latency_bench.sh) into the GTM T2
#                    neutral table's configuration, so that every wind-on point joins
#                    a 4347-point dataset and sets off a prediction
# Around each case: the machine's CPU use (all of it: other work on the machine shows
# here), rotaryd's, the load tool's and the rig simulator's, and rotaryd's busiest
# threads with the time they spent runnable but waiting for a core (schedstat).
#   SESSIONS=10  SECONDS_=60  CONTROL_HZ=10  POINTS_PER_S=50  CASES="idle-1 idle-N run-N run-1"
#   ROTARYD_OPTS="--io-threads 2"  extra rotaryd options (io threads, …)
#   DUMP=DIR     each case's frames as DIR/CASE.csv (session, arrival_ms, frame, t_s, control_seq)
# Experiments on scheduling (diagnosis only; rotaryd's own code is unchanged). When gdb
# is installed the daemon's threads are named once at start from their stacks
# (stepper, io, http-handlers, ingest, …) and these apply to them:
#   CHRT_STEPPER="-f 10"  chrt policy for the session stepping thread (e.g. SCHED_FIFO 10)
#   CHRT_IO="-f 9"        the same for the io threads (the sockets that write the frames)
#   NICE_STEPPER=-10 NICE_IO=-10   renice them instead (SCHED_OTHER, a larger CPU share)
#   LOAD_TOOL_PREFIX="chrt -f 20"  run the load tool under this (keeps the client's own
#                                  scheduling out of the arrival figures)
#   PERF_SCHED=1  record the scheduler (perf sched, system-wide) during each case and
#                 print, for the stepper, the io threads and the load tool, the delay
#                 from being woken to running (p50, p99, max); PERF_KEEP=DIR keeps
#                 the recording as DIR/CASE.sched.data
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
sessions=${SESSIONS:-10}
secs=${SECONDS_:-60}
control_hz=${CONTROL_HZ:-10}
pps=${POINTS_PER_S:-50}
cases=${CASES:-idle-1 idle-N run-N run-1}
dump=${DUMP:-}
cmake --build "$build" --target rotaryd rotaryctl rotary-rig-sim rotary_trainer_session_load -- --no-print-directory >/dev/null
load_tool="$build/tests/bench/rotary_trainer_session_load"

. tests/bench/bench_daemon.sh
# shellcheck disable=SC2086  # ROTARYD_OPTS is a word list
start_bench_daemon ${ROTARYD_OPTS:-}
daemon_pid=${bench_pids[0]}

# The daemon's threads by their stacks: "tid name" lines in $tmp/threads. The three
# Asio thread pools cannot be told apart by their stacks; they are created in this
# order (server/net/http_session.hpp, then server/net/acquisition_server.cpp).
: > "$tmp/threads"
if command -v gdb >/dev/null; then
  timeout 60 gdb -p "$daemon_pid" -batch -ex "thread apply all bt" 2>/dev/null | python3 -c '
import re, sys
threads, cur = [], None
for line in sys.stdin:
    m = re.match(r"Thread \d+ \(Thread 0x[0-9a-f]+ \(LWP (\d+)\)", line)
    if m:
        cur = [int(m.group(1)), ""]
        threads.append(cur)
    elif cur is not None and not cur[1]:
        for pat, name in (("stepping_loop", "stepper"), ("SessionService::keeping_loop", "session-keeper"),
                          ("IoRuntime::run", "io"), ("PredictionService::keep_loop", "prediction-keeper"),
                          ("PredictionService::loop", "predictions"), ("Store::writer_loop", "store-writer"),
                          ("SimulationService::worker_loop", "simulations"), ("TrainerService::worker_loop", "trainer-jobs"),
                          ("RunManager", "run-manager"), ("PeriodicFlusher", "flusher"), ("thread_pool", "pool")):
            if pat in line:
                cur[1] = name
                break
pools = ["http-handlers", "http-streams", "ingest"]
n = 0
for tid, name in sorted(threads):
    if name == "pool":
        name = pools[min(n // 2, 2)]
        n += 1
    print(tid, name or "other")
' > "$tmp/threads" || true
fi
thread_ids() { awk -v n="$1" '$2 == n { print $1 }' "$tmp/threads"; }
set_policy() {  # thread-name "POLICY-FLAG PRIORITY"
  local flag prio t
  read -r flag prio <<< "$2"
  for t in $(thread_ids "$1"); do chrt "$flag" -p "$prio" "$t"; done
}
[ -n "${CHRT_STEPPER:-}" ] && set_policy stepper "$CHRT_STEPPER"
[ -n "${CHRT_IO:-}" ] && set_policy io "$CHRT_IO"
[ -n "${NICE_STEPPER:-}" ] && for t in $(thread_ids stepper); do renice -n "$NICE_STEPPER" -p "$t" >/dev/null; done
[ -n "${NICE_IO:-}" ] && for t in $(thread_ids io); do renice -n "$NICE_IO" -p "$t" >/dev/null; done
admin=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["admin"])' "$tmp/var/tokens.json")
trainer=$(curl -sf -X POST -H "Authorization: Bearer $admin" -H 'Content-Type: application/json' \
  --data-binary @data/trainers/ta4j.json "http://127.0.0.1:$port/api/v1/trainers" |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
"${ctl[@]}" load data/gtm-t2/aircraft.json data/gtm-t2/rb_neutral.csv >/dev/null
full_config=$("${ctl[@]}" --json datasets | python3 -c 'import json,sys; print(json.load(sys.stdin)["datasets"][0]["configuration_id"])')

# CPU snapshots from /proc: the machine's busy jiffies, each process's, and each of
# rotaryd's threads' (utime+stime, and schedstat's on-CPU and run-queue wait ns).
cat > "$tmp/cpu.py" <<'PY'
import json, os, sys
def proc_jiffies(pid):  # [utime + stime, major page faults]
    try:
        f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
        return [int(f[11]) + int(f[12]), int(f[9])]
    except (OSError, IndexError, ValueError):
        return None
def vmstat(key):
    for l in open("/proc/vmstat"):
        if l.startswith(key + " "):
            return int(l.split()[1])
    return 0
def snapshot(daemon, others):
    cpu = [int(x) for x in open("/proc/stat").readline().split()[1:]]
    threads = {}
    for tid in os.listdir(f"/proc/{daemon}/task"):
        try:
            f = open(f"/proc/{daemon}/task/{tid}/stat").read().rsplit(")", 1)[1].split()
            run, wait, slices = map(int, open(f"/proc/{daemon}/task/{tid}/schedstat").read().split())
            sw = {l.split(":")[0]: int(l.split(":")[1]) for l in open(f"/proc/{daemon}/task/{tid}/status") if "ctxt_switches" in l}
            threads[tid] = [int(f[11]) + int(f[12]), run, wait, slices, sw.get("voluntary_ctxt_switches", 0), sw.get("nonvoluntary_ctxt_switches", 0)]
        except (OSError, ValueError):
            pass
    return {"cpu": cpu, "majflt": vmstat("pgmajfault"), "procs": {k: proc_jiffies(v) for k, v in others.items()}, "threads": threads,
            "time": os.times().elapsed}
if sys.argv[1] == "snap":
    others = dict(a.split("=") for a in sys.argv[4:])
    json.dump(snapshot(sys.argv[3], others), open(sys.argv[2], "w"))
else:
    a, b = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
    names = {}
    try:
        names = {l.split()[0]: l.split()[1] for l in open(sys.argv[4]) if l.strip()}
    except OSError:
        pass
    hz = os.sysconf("SC_CLK_TCK")
    dt = b["time"] - a["time"]
    d = [y - x for x, y in zip(a["cpu"], b["cpu"])]
    total, idle = sum(d[:8]), d[3] + d[4]
    ncpu = os.cpu_count()
    parts = [f"machine {100 * (total - idle) / total * ncpu:.0f} % of {ncpu * 100} % (steal {100 * d[7] / total * ncpu:.0f} %)"]
    faults = [f"machine {b['majflt'] - a['majflt']}"]
    for k in b["procs"]:
        if a["procs"].get(k) is not None and b["procs"][k] is not None:
            parts.append(f"{k} {100 * (b['procs'][k][0] - a['procs'][k][0]) / hz / dt:.0f} %")
            faults.append(f"{k} {b['procs'][k][1] - a['procs'][k][1]}")
    load1 = open("/proc/loadavg").read().split()[0]
    print(f"  cpu over the case: {', '.join(parts)}; load average {load1}; major page faults: {', '.join(faults)}")
    rows = []
    for tid, v in b["threads"].items():
        u = a["threads"].get(tid, [0] * 6)
        rows.append((int(tid), *[y - x for x, y in zip(u, v)]))
    rows.sort(key=lambda r: -r[2])
    print("  rotaryd's threads (busiest, and the stepper and io threads): cpu %, time runnable but waiting for a core"
          " (ms per s, and per run), runs/s, involuntary switches/s")
    for i, (tid, jiffies, run, wait, slices, vol, nonvol) in enumerate(rows):
        name = names.get(str(tid), "?")
        if run <= 0 or (i >= 6 and name not in ("stepper", "io")):
            continue
        print(f"    {tid:>7} {name:<18} {100 * run / 1e9 / dt:5.1f} %  wait {wait / 1e6 / dt:6.1f} ms/s {wait / 1e3 / max(1, slices):7.1f} µs"
              f"  {slices / dt:6.0f}/s  {nonvol / dt:6.1f}/s")
PY

run_points() { "${ctl[@]}" --json runs show "$1" | python3 -c 'import json,sys; print(json.load(sys.stdin)["points_done"])'; }

run_case() {  # label sessions
  local label=$1 n=$2 rig_pid='' run_id='' points_before=0
  case "$label" in
    run-*)
      # Enough points to stream for the whole case and more: 9 β × 9 Ω̄ per α.
      local alphas step id
      alphas=$(( ( (secs + 30) * pps + 80 ) / 81 ))
      step=$(python3 -c "print(round(50 / ($alphas - 1), 4))")
      "${ctl[@]}" rigs register "trainer-$label" --secret-file "$tmp/$label.secret" >/dev/null
      id=$("${ctl[@]}" --json runs start --configuration "$full_config" --source external --rig "trainer-$label" \
        --alpha "0:50:$step" --beta -10:10:2.5 --rate -0.3,-0.2,-0.1,-0.05,0,0.05,0.1,0.2,0.3 --revolutions 2 \
        --sample-rate 2000 --pace fast | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
      run_id=$id
      "$build/tools/rig-sim/rotary-rig-sim" --data-dir "$tmp/var" --run "$id" --points-per-s "$pps" \
        --secret-file "$tmp/$label.secret" >/dev/null 2>&1 &
      rig_pid=$!
      bench_pids+=("$rig_pid")
      sleep 3  # streaming, and the predictions under way
      points_before=$(run_points "$id")
      [ "$points_before" -gt 0 ] || { echo "  the run is not streaming" >&2; exit 1; }
      ;;
  esac
  python3 "$tmp/cpu.py" snap "$tmp/cpu.a" "$daemon_pid" rotaryd="$daemon_pid" ${rig_pid:+rig-sim=$rig_pid}
  # shellcheck disable=SC2086  # LOAD_TOOL_PREFIX is a word list
  ${LOAD_TOOL_PREFIX:-} "$load_tool" --port "$port" --token "$admin" --trainer "$trainer" --sessions "$n" --seconds "$secs" \
    --control-hz "$control_hz" --label "$label" ${dump:+--dump "$dump/$label.csv"} > "$tmp/out" &
  local tool_pid=$! perf_pid=''
  bench_pids+=("$tool_pid")
  # The load tool's own CPU, read just before it ends.
  python3 - "$tool_pid" "$secs" > "$tmp/tool_cpu" <<'PY' &
import os, sys, time
pid, secs = int(sys.argv[1]), float(sys.argv[2])
hz = os.sysconf("SC_CLK_TCK")
def j():
    f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return int(f[11]) + int(f[12]), int(f[9])
try:
    t0, (j0, m0) = time.monotonic(), j()
    time.sleep(max(1.0, secs - 1.0))
    j1, m1 = j()
    print(f"{100 * (j1 - j0) / hz / (time.monotonic() - t0):.0f} %, {m1 - m0} major page faults")
except OSError:
    print("?")
PY
  local watcher=$!
  if [ -n "${PERF_SCHED:-}" ]; then
    sleep 1
    perf sched record -a -o "$tmp/sched.data" -- sleep "$(( secs > 4 ? secs - 3 : 1 ))" >/dev/null 2>&1 &
    perf_pid=$!
  fi
  wait "$tool_pid" || echo "  (the load tool exited with $?)"
  wait "$watcher" 2>/dev/null || true
  python3 "$tmp/cpu.py" snap "$tmp/cpu.b" "$daemon_pid" rotaryd="$daemon_pid" ${rig_pid:+rig-sim=$rig_pid}
  # The server's own account since the daemon started (all cases so far): frames
  # stepped late after they fell due, ticks that caught up, frames conflated.
  echo "  server (since start): $(curl -s -H "Authorization: Bearer $admin" "http://127.0.0.1:$port/metrics" |
    awk '/^rotary_trainer_/ { printf "%s %s; ", substr($1, 16), $2 }')" > "$tmp/server_stats"
  local done_=0
  if [ -n "$rig_pid" ]; then
    done_=$(run_points "$run_id")
    kill "$rig_pid" 2>/dev/null || true
    wait "$rig_pid" 2>/dev/null || true
  fi
  : > "$tmp/perf_out"
  if [ -n "$perf_pid" ]; then
    wait "$perf_pid" 2>/dev/null || true
    perf sched timehist -i "$tmp/sched.data" 2>/dev/null | python3 -c '
import re, sys
names = dict(l.split() for l in open(sys.argv[1]) if l.strip())
tool = sys.argv[2]
delays = {}
for line in sys.stdin:
    m = re.match(r"\s*[\d.]+\s+\[\d+\]\s+(\S.*?)\[(\d+)(?:/(\d+))?\]\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)", line)
    if not m:
        continue
    tid, pid = m.group(2), m.group(3) or m.group(2)
    if names.get(tid) in ("stepper", "io"):
        key = names[tid] + " " + tid
    elif pid == tool:
        key = "load tool"
    else:
        continue
    delays.setdefault(key, []).append(float(m.group(5)))
print("  perf sched, woken -> running (ms): " + "; ".join(
    f"{k} p50 {sorted(v)[len(v) // 2]:.3f} p99 {sorted(v)[min(len(v) - 1, int(0.99 * len(v)))]:.3f} max {max(v):.3f} (n {len(v)})"
    for k, v in sorted(delays.items())))
' "$tmp/threads" "$tool_pid" > "$tmp/perf_out"
    if [ -n "${PERF_KEEP:-}" ]; then mv "$tmp/sched.data" "$PERF_KEEP/$label.sched.data"; else rm -f "$tmp/sched.data"; fi
  fi
  [ -n "$rig_pid" ] && echo "  the run: $((done_ - points_before)) points done during the case (rig-sim at $pps points/s), $done_ in all"
  cat "$tmp/out"
  python3 "$tmp/cpu.py" diff "$tmp/cpu.a" "$tmp/cpu.b" "$tmp/threads"
  echo "  load tool cpu $(cat "$tmp/tool_cpu")"
  cat "$tmp/server_stats"
  cat "$tmp/perf_out"
}

echo "trainer sessions on rotaryd ${ROTARYD_OPTS:-(default options)}: $(nproc) cores, $secs s a case, control frames at $control_hz Hz" \
  "${CHRT_STEPPER:+; stepper chrt $CHRT_STEPPER}${CHRT_IO:+; io chrt $CHRT_IO}${NICE_STEPPER:+; stepper nice $NICE_STEPPER}${NICE_IO:+; io nice $NICE_IO}${LOAD_TOOL_PREFIX:+; load tool under $LOAD_TOOL_PREFIX}"
[ -s "$tmp/threads" ] && echo "rotaryd's threads: $(awk '{ printf "%s%s %s", sep, $1, $2; sep = ", " }' "$tmp/threads")"
for c in $cases; do
  case "$c" in
    idle-1) run_case idle-1 1 ;;
    idle-N) run_case "idle-$sessions" "$sessions" ;;
    run-N) run_case "run-$sessions" "$sessions" ;;
    run-1) run_case run-1 1 ;;
    *) echo "unknown case $c" >&2; exit 2 ;;
  esac
done
