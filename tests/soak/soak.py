"""The soak's load and its verdict (run by run_soak.sh, which starts rotaryd)."""
import argparse, http.client, json, os, random, signal, statistics, subprocess, sys, threading, time

ap = argparse.ArgumentParser()
for a in ("--port", "--pid", "--seconds"):
    ap.add_argument(a, type=int, required=True)
for a in ("--data-dir", "--rig-sim", "--secret-file"):
    ap.add_argument(a, required=True)
o = ap.parse_args()
tokens = json.load(open(os.path.join(o.data_dir, "tokens.json")))
db = os.path.realpath(os.path.join(o.data_dir, "rotary.db"))
stop = threading.Event()
lock = threading.Lock()
stats = {"runs": 0, "external_runs": 0, "rig_kills": 0, "exports": 0, "export_503": 0, "simulations": 0,
         "revocations": 0, "revoked_streams_ended": 0, "sse_events": 0, "errors": []}
announced = {}  # run id -> set of point seqs announced as stored


def call(method, path, body=None, token=tokens["admin"], ctype="application/json", timeout=120):
    c = http.client.HTTPConnection("127.0.0.1", o.port, timeout=timeout)
    h = {"Authorization": f"Bearer {token}"}
    if body is not None:
        h["Content-Type"] = ctype
    c.request(method, path, body=body, headers=h)
    r = c.getresponse()
    data = r.read()
    c.close()
    return r.status, data


def jcall(*a, **k):
    s, d = call(*a, **k)
    return s, (json.loads(d) if d else None)


def note_error(what):
    with lock:
        stats["errors"].append(what)


def sse(token, on_event, until):
    c = http.client.HTTPConnection("127.0.0.1", o.port, timeout=30)
    c.request("GET", "/api/v1/events", headers={"Authorization": f"Bearer {token}"})
    r = c.getresponse()
    if r.status != 200:
        return False
    etype = None
    while not until():
        line = r.fp.readline()
        if not line:
            return True  # the server ended the stream
        line = line.decode().rstrip("\n")
        if line.startswith("event: "):
            etype = line[7:]
        elif line.startswith("data: "):
            on_event(etype, line[6:])
    c.close()
    return False


def watcher():
    def on(t, data):
        with lock:
            stats["sse_events"] += 1
        if t == "point":
            d = json.loads(data)
            with lock:
                announced.setdefault(d["run_id"], set()).add(d["seq"])
    try:
        sse(tokens["engineer"], on, stop.is_set)
    except Exception as e:  # noqa: BLE001
        if not stop.is_set():
            note_error(f"sse: {e}")


# The runs' configurations belong to an aircraft of their own, so that the build-up
# export of aircraft 1 stays the same size all along (it would grow with every run).
runs_aircraft = jcall("POST", "/api/v1/aircraft", open("data/gtm-t2/aircraft.json").read().replace('"GTM', '"GTM soak', 1),
                      token=tokens["operator"])[1]["id"]
config = jcall("POST", f"/api/v1/aircraft/{runs_aircraft}/configurations", json.dumps({"name": "soak", "components": ["B", "W", "H", "V"]}),
               token=tokens["operator"])[1]["id"]
matrix = {"alpha_deg": [0, 20, 40, 60], "beta_deg": [0], "omega_b_2v": [-0.2, 0, 0.2]}


def wait_run(rid, states=("completed", "aborted", "failed")):
    while not stop.is_set():
        s, r = jcall("GET", f"/api/v1/runs/{rid}", token=tokens["engineer"])
        if r["state"] in states:
            return r
        time.sleep(0.2)


def simulated_runs():
    # Each run into a configuration of its own: the daemon's caches hold the datasets
    # being predicted (16 at most), so one dataset growing by every run would make
    # RSS grow with the data, hiding a leak or looking like one.
    seed = 1
    while not stop.is_set():
        s, c = jcall("POST", f"/api/v1/aircraft/{runs_aircraft}/configurations",
                     json.dumps({"name": f"soak-{seed}", "components": ["B", "W", "H", "V"]}), token=tokens["operator"])
        s, r = jcall("POST", "/api/v1/runs", json.dumps({"configuration_id": c["id"], "matrix": matrix, "revolutions": 6,
                                                          "pace": "fast", "seed": seed}), token=tokens["operator"])
        seed += 1
        if s != 202:
            note_error(f"run: {s} {r}")
            time.sleep(1)
            continue
        wait_run(r["id"])
        with lock:
            stats["runs"] += 1


def external_rig():
    while not stop.is_set():
        s, r = jcall("POST", "/api/v1/runs", json.dumps({"configuration_id": config, "matrix": matrix, "revolutions": 6,
                                                          "pace": "realtime", "source": "external", "rig": "soak-rig"}),
                     token=tokens["operator"])
        rid = r["id"]
        while not stop.is_set():
            p = subprocess.Popen([o.rig_sim, "--data-dir", o.data_dir, "--run", str(rid), "--secret-file", o.secret_file,
                                  "--retry-s", "10"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            try:
                p.wait(timeout=random.uniform(20, 40))
                break  # the run is done
            except subprocess.TimeoutExpired:
                p.send_signal(signal.SIGKILL)  # cut off in the middle of a point
                p.wait()
                with lock:
                    stats["rig_kills"] += 1
        if stop.is_set():
            jcall("POST", f"/api/v1/runs/{rid}/abort", token=tokens["operator"])
            return
        run = wait_run(rid)
        if run and run["state"] == "completed":
            with lock:
                stats["external_runs"] += 1
        elif run:
            note_error(f"external run {rid} {run['state']}: {run.get('message')}")


def exports():
    while not stop.wait(3):
        for path in ("/api/v1/datasets/1/points?format=csv", "/api/v1/aircraft/1/buildup?format=csv"):
            s, _ = call("GET", path, token=tokens["engineer"])
            with lock:
                stats["exports"] += 1
                stats["export_503"] += s == 503
            if s not in (200, 503):
                note_error(f"export {path}: {s}")


def simulations():
    while not stop.wait(10):
        s, r = jcall("POST", "/api/v1/simulations", json.dumps({"aircraft_id": 1, "duration_s": 20,
                                                                 "initial": {"kind": "trim", "velocity_m_s": 30}}),
                     token=tokens["engineer"])
        if s == 202 or s == 201:
            with lock:
                stats["simulations"] += 1
        else:
            note_error(f"simulation: {s} {r}")


def revocations():
    while not stop.wait(20):
        s, t = jcall("POST", "/api/v1/tokens", json.dumps({"role": "engineer", "name": "soak"}))
        ended = threading.Event()
        started = time.monotonic()

        def follow():
            if sse(t["token"], lambda *_: None, lambda: stop.is_set() or time.monotonic() - started > 10):
                ended.set()
        th = threading.Thread(target=follow, daemon=True)
        th.start()
        time.sleep(0.5)
        call("DELETE", f"/api/v1/tokens/{t['id']}")
        with lock:
            stats["revocations"] += 1
        if ended.wait(2.0):
            with lock:
                stats["revoked_streams_ended"] += 1
        else:
            note_error(f"token {t['id']}: its stream went on after the revocation")


samples = []


def sampler():
    while not stop.wait(1):
        st = open(f"/proc/{o.pid}/status").read()
        rss = int(st.split("VmRSS:")[1].split()[0]) / 1024
        fds = os.listdir(f"/proc/{o.pid}/fd")
        dbf = 0
        for f in fds:
            try:
                dbf += os.path.realpath(f"/proc/{o.pid}/fd/{f}") == db
            except OSError:
                pass
        try:
            wal = os.path.getsize(db + "-wal") / 2**20
        except OSError:
            wal = 0.0
        samples.append((time.monotonic(), rss, len(fds), dbf, wal))


threads = [threading.Thread(target=f, daemon=True) for f in
           [simulated_runs, external_rig, exports, simulations, revocations, sampler] + [watcher] * 20]
t0 = time.monotonic()
for t in threads:
    t.start()
while time.monotonic() - t0 < o.seconds:
    time.sleep(1)
    el = int(time.monotonic() - t0)
    if el % 60 == 0 and samples:
        s = samples[-1]
        print(f"  {el:4d} s: RSS {s[1]:.0f} MB, {s[2]} fds, {s[3]} database files, WAL {s[4]:.1f} MiB; {stats['runs']} runs, "
              f"{stats['external_runs']} external ({stats['rig_kills']} rig kills), {stats['exports']} exports, "
              f"{stats['sse_events']} events", flush=True)
stop.set()
time.sleep(3)

# The verdict.
ok = True
def window(lo, hi):
    return [s for s in samples if lo <= s[0] - t0 < hi]
base, end = window(60, 120), window(o.seconds - 60, o.seconds)
# The margins: SQLite's page caches (2 MiB a connection at most, a few connections)
# fill as the database grows, and glibc keeps some freed memory: RSS may end 10 MB
# or 15 % higher. A few descriptors and database files come and go with the load
# of the moment; the WAL restarts after each checkpoint, bounded by the store's
# 4000-page threshold (16 MiB) plus what a long read holds back.
margins = {"RSS MB": (1, 10.0, 0.15), "fds": (2, 8, 0.0), "database files": (3, 4, 0.0), "WAL MiB": (4, 32.0, 0.0)}
for name, (i, absolute, relative) in margins.items():
    b, e = statistics.median(s[i] for s in base), statistics.median(s[i] for s in end)
    allowed = absolute + relative * b
    verdict = "ok" if e - b <= allowed else "GREW"
    ok &= verdict == "ok"
    print(f"{name}: {b:.1f} in minute 2, {e:.1f} in the last minute (allowed +{allowed:.1f}): {verdict}; "
          f"max {max(s[i] for s in samples):.1f}")
missing = 0
for rid, seqs in announced.items():
    s, pts = jcall("GET", f"/api/v1/runs/{rid}/points", token=tokens["engineer"])
    stored = {p["seq"] for p in pts["points"]}
    missing += len(seqs - stored)
print(f"points announced as stored: {sum(len(v) for v in announced.values())} in {len(announced)} runs; missing {missing}")
ok &= missing == 0
log = open(os.path.join(o.data_dir, "log", "rotaryd.log")).read()
errors = [l for l in log.splitlines() if "[error]" in l or "[critical]" in l]
print(f"log lines at error or critical: {len(errors)}")
for l in errors[:5]:
    print("   ", l)
ok &= not errors and not stats["errors"]
print(json.dumps({k: v for k, v in stats.items() if k != "errors"}))
for e in stats["errors"][:10]:
    print("  error:", e)
print("soak:", "PASSED" if ok else "FAILED")
sys.exit(0 if ok else 1)
