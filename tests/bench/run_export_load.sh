#!/usr/bin/env bash
# Exports under load: N build-up and N dataset exports at once against a daemon with
# the GTM neutral table in two configurations, while a client polls GET
# /api/v1/health every 50 ms. Prints the answers (200 / 503 beyond --max-exports),
# health's latency (p50, p95, max) and rotaryd's RSS, descriptors and SQLite
# reader connections before, at the peak and 5 s after.
#   N=150  (issue 15 measured 50 + 50 and 150 + 150 before the limit)  MAX_EXPORTS=8  NOFILE=
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
n=${N:-150}
cmake --build "$build" --target rotaryd rotaryctl -- --no-print-directory >/dev/null
. tests/bench/bench_daemon.sh
start_bench_daemon --max-exports "${MAX_EXPORTS:-8}"
pid=${bench_pids[0]}
# NOFILE=256: rotaryd's descriptor limit lowered (as `ulimit -n 256` did in issue 15's probe)
if [ -n "${NOFILE:-}" ]; then prlimit --pid "$pid" --nofile="$NOFILE:$NOFILE"; fi
"${ctl[@]}" aircraft create data/gtm-t2/aircraft.json >/dev/null
"${ctl[@]}" import --aircraft 1 --config BWHV data/gtm-t2/rb_neutral.csv >/dev/null
"${ctl[@]}" import --aircraft 1 --config BWHV-2 data/gtm-t2/rb_neutral.csv >/dev/null
token=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["engineer"])' "$tmp/var/tokens.json")
python3 - "$port" "$token" "$pid" "$n" "$tmp/var/rotary.db" <<'PY'
import http.client, os, statistics, sys, threading, time
port, token, pid, n, db = int(sys.argv[1]), sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
def sample():
    rss = int([l for l in open(f"/proc/{pid}/status") if l.startswith("VmRSS")][0].split()[1]) / 1024
    fds = os.listdir(f"/proc/{pid}/fd")
    conns = sum(1 for f in fds if os.path.realpath(f"/proc/{pid}/fd/{f}") == os.path.realpath(db))
    return rss, len(fds), conns
def get(path, auth=True):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
    c.request("GET", path, headers={"Authorization": f"Bearer {token}"} if auth else {})
    r = c.getresponse(); body = r.read(); c.close()
    return r.status, len(body)
before = sample()
statuses, lat, peak, stop = {}, [], [before], False
lock = threading.Lock()
def export(path):
    s, _ = get(path)
    with lock: statuses[s] = statuses.get(s, 0) + 1
def health():
    while not stop:
        t0 = time.perf_counter(); get("/api/v1/health", auth=False); lat.append(time.perf_counter() - t0)
        peak.append(sample()); time.sleep(0.05)
h = threading.Thread(target=health); h.start()
threads = [threading.Thread(target=export, args=(p,)) for p in
           ["/api/v1/aircraft/1/buildup?format=csv"] * n + ["/api/v1/datasets/1/points?format=csv"] * n]
t0 = time.perf_counter()
for t in threads: t.start()
for t in threads: t.join()
wall = time.perf_counter() - t0
stop = True; h.join()
time.sleep(5)
after = sample()
lat.sort()
q = lambda p: lat[min(len(lat) - 1, int(p * len(lat)))] * 1e3
print(f"{2*n} exports in {wall:.1f} s: " + ", ".join(f"{k}: {v}" for k, v in sorted(statuses.items())))
print(f"health during them: {len(lat)} requests, p50 {q(0.5):.1f} ms, p95 {q(0.95):.1f} ms, max {lat[-1]*1e3:.1f} ms")
pk = max(peak, key=lambda s: s[0])
print(f"rotaryd RSS {before[0]:.0f} MB before, {pk[0]:.0f} MB at the peak, {after[0]:.0f} MB 5 s after; "
      f"fds {before[1]} / {max(p[1] for p in peak)} / {after[1]}; database connections {before[2]} / {max(p[2] for p in peak)} / {after[2]}")
PY
