#!/usr/bin/env bash
# The Rotary demo on its embedded default: installs what is missing, builds, starts
# rotaryd on a SQLite file under ./var, loads the GTM T2 aircraft and its four
# rotary-balance tables through the public API, runs a test campaign on the
# simulated rig (tare, then neutral, pro-spin-right and recovery-right controls),
# a component build-up test of the analytic trainer (B, BW, BWH, BWHV) exported as
# CSV, a 6-DOF spin of the GTM (entry, developed, recovery) with its metrics and test
# card, and keeps serving until Ctrl-C.
#
#   ROTARY_HTTP=127.0.0.1:8080          where rotaryd listens (port 0: any free port)
#   ROTARY_ACQUISITION=127.0.0.1:9090   where rigs connect (port 0: any free port)
#   ROTARY_DATA_DIR=./var               its data directory
#   ROTARY_DEMO_PACE=fast               realtime: each point takes as long as in the tunnel
#   ROTARY_DEMO_ALPHA / _BETA / _RATE   the test matrix (12 α finer about the spin, 5 β, 9 rates)
#   ROTARY_DEMO_EXIT=1                  stop after the campaign instead of serving on
set -euo pipefail
cd "$(dirname "$0")/.."

data_dir=${ROTARY_DATA_DIR:-./var}
http=${ROTARY_HTTP:-127.0.0.1:8080}

tools/setup-deps.sh
echo "rotary: building (first time: a few minutes on 2 cores)"
cmake --preset default >/dev/null
cmake --build --preset default --target rotaryd rotaryctl rotary-rig-sim -- --no-print-directory >/dev/null
echo "rotary: bundling the dashboard (web/dist)"
(cd web && npm ci --no-audit --no-fund --silent && npm run build --silent >/dev/null)

rotaryd=build/default/server/daemon/rotaryd
ctl=(build/default/tools/rotaryctl/rotaryctl --data-dir "$data_dir")

mkdir -p -m 700 "$data_dir"  # its owner's alone: it holds the tokens and the data
rm -f "$data_dir/rotaryd.port"
# The console shows warnings only; everything is in $data_dir/log/rotaryd.log.
"$rotaryd" --data-dir "$data_dir" --http "$http" --acquisition "${ROTARY_ACQUISITION:-127.0.0.1:9090}" \
  --console-log-level warn &
pid=$!
stop() {
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  fi
}
trap stop EXIT
trap 'exit 130' INT TERM

for _ in $(seq 1 200); do
  [ -s "$data_dir/rotaryd.port" ] && break
  if ! kill -0 "$pid" 2>/dev/null; then
    echo "rotary: rotaryd did not start (see the message above)" >&2
    exit 1
  fi
  sleep 0.05
done
port=$(cat "$data_dir/rotaryd.port")
host=${http%:*}
url="http://$host:$port"

"${ctl[@]}" health
"${ctl[@]}" load data/gtm-t2/aircraft.json \
  data/gtm-t2/rb_neutral.csv data/gtm-t2/rb_prospin_right.csv \
  data/gtm-t2/rb_recovery_right.csv data/gtm-t2/rb_rudder_right.csv
"${ctl[@]}" datasets

# The campaign: a wind-off rotating tare run, then wind-on runs of the GTM T2 model
# at neutral, pro-spin-right and recovery-right controls, measured by rotaryd's own
# simulated rig through the full reduction. The points go to the datasets of the
# configuration "BWHV-rotary" (the imported tables stay in "BWHV").
pace=${ROTARY_DEMO_PACE:-fast}   # realtime: each point takes as long as in the tunnel
matrix=(--alpha "${ROTARY_DEMO_ALPHA:-0,10,20,25,30,35,40,45,50,60,70,80}" --beta "${ROTARY_DEMO_BETA:--10,-5,0,5,10}"
        --rate "${ROTARY_DEMO_RATE:--0.5,-0.3,-0.15,-0.05,0,0.05,0.15,0.3,0.5}" --revolutions 8 --pace "$pace")
aircraft_id=$("${ctl[@]}" --json aircraft list | python3 -c 'import json,sys; print(json.load(sys.stdin)["aircraft"][0]["id"])')
config_id=$("${ctl[@]}" --json get "/api/v1/aircraft/$aircraft_id" | python3 -c '
import json, sys
for c in json.load(sys.stdin)["configurations"]:
    if c["name"] == "BWHV-rotary": print(c["id"])')
if [ -z "$config_id" ]; then
  config_id=$("${ctl[@]}" --json configuration add --aircraft "$aircraft_id" --components B,W,H,V BWHV-rotary |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
fi
echo "rotary: campaign on configuration $config_id (BWHV-rotary), pace $pace"
# The runs this campaign makes come after those already stored (a data directory
# kept from an earlier demo has its own).
runs_before=$("${ctl[@]}" --json runs list | python3 -c 'import json,sys; print(max([r["id"] for r in json.load(sys.stdin)["runs"]], default=0))')
"${ctl[@]}" runs start --configuration "$config_id" --kind tare "${matrix[@]}" --seed 100 --watch
"${ctl[@]}" runs start --configuration "$config_id" "${matrix[@]}" --seed 101 --watch
"${ctl[@]}" runs start --configuration "$config_id" --de -20 --dr -30 "${matrix[@]}" --seed 102 --watch
"${ctl[@]}" runs start --configuration "$config_id" --de 20 --dr 30 "${matrix[@]}" --seed 103 --watch
"${ctl[@]}" runs list
"${ctl[@]}" datasets
# The campaign's wind-on runs: neutral, pro-spin, recovery.
read -r -a wind_runs < <("${ctl[@]}" --json runs list | python3 -c '
import json, sys
print(" ".join(str(r["id"]) for r in sorted(json.load(sys.stdin)["runs"], key=lambda r: r["id"])
               if r["id"] > int(sys.argv[1]) and r["kind"] == "wind_on"))' "$runs_before")
# What the rig measured against the table it was simulating, where the campaign's
# matrix meets the table's grid (β 0): each coefficient's (measured − table) / u. The
# rig's bridges drift (0.04 % of full scale per hour, over runs of a few hours on
# the rig's clock); each run is reduced against the zero interpolated between its
# opening and closing zero points, so the errors follow Student's t with
# revolutions − 1 = 7 degrees of freedom (rms 1.18, 2 % beyond 3) unless something
# is wrong.
echo "rotary: measured (neutral run ${wind_runs[0]}) against the GTM table it simulates, at the points both have"
neutral_measured=$("${ctl[@]}" --json runs show "${wind_runs[0]}" | python3 -c 'import json,sys; print(json.load(sys.stdin)["dataset_id"])')
neutral_table=$("${ctl[@]}" --json datasets --aircraft "$aircraft_id" | python3 -c '
import json, sys
print(next(d["id"] for d in json.load(sys.stdin)["datasets"]
           if d["configuration"] == "complete" and d["controls"] == {"de_deg": 0, "da_deg": 0, "dr_deg": 0}))')
"${ctl[@]}" --json get "/api/v1/datasets/$neutral_measured/points" >"$data_dir/measured.json"
"${ctl[@]}" --json get "/api/v1/datasets/$neutral_table/points" >"$data_dir/table.json"
python3 - "$data_dir/measured.json" "$data_dir/table.json" <<'PY'
import json, math, sys
measured = json.load(open(sys.argv[1]))["points"]
table = {(round(p["alpha_deg"], 2), round(p["beta_deg"], 2), round(p["omega_b_2v"], 4)): p
         for p in json.load(open(sys.argv[2]))["points"]}
print(f"  {'coef':>4} {'points':>6} {'rms z':>6} {'|z|>3':>6} {'worst':>6}")
for c in ("CX", "CY", "CZ", "Cl", "Cm", "Cn"):
    z = []
    for p in measured:
        t = table.get((round(p["alpha_deg"], 2), round(p["beta_deg"], 2), round(p["omega_b_2v"], 4)))
        u = (p.get("uncertainty") or {}).get(c)
        if t is not None and u:
            z.append((p[c] - t[c]) / u)
    if z:
        rms = math.sqrt(sum(v * v for v in z) / len(z))
        beyond = sum(abs(v) > 3 for v in z) / len(z)
        print(f"  {c:>4} {len(z):6d} {rms:6.2f} {100 * beyond:5.1f}% {max(abs(v) for v in z):6.1f}")
PY
# The steady spins predicted from what the rig measured (recomputed after every point).
for run in "${wind_runs[@]}"; do
  dataset=$("${ctl[@]}" --json runs show "$run" | python3 -c 'import json,sys; print(json.load(sys.stdin)["dataset_id"])')
  echo "rotary: predicted steady spins, run $run (dataset $dataset)"
  "${ctl[@]}" predictions --dataset "$dataset"
done

# A component build-up test: the trainer (rotaryd's analytic model, data/trainer/) as
# configurations B, BW, BWH and BWHV, a tare run and a wind-on run each, then the
# build-up exported: each configuration and what its added component brings.
trainer_id=$("${ctl[@]}" load data/trainer/aircraft.json | sed -n 's/^aircraft \([0-9]*\) .*/\1/p')
buildup_matrix=(--alpha 0,10,20,30,40,50 --beta 0,5 --rate=-0.3,0,0.3 --revolutions 8 --pace "$pace")
existing=$("${ctl[@]}" --json get "/api/v1/aircraft/$trainer_id")
seed=200
for cfg in B BW BWH BWHV; do
  cfg_id=$(echo "$existing" | python3 -c "
import json, sys
print(next((c['id'] for c in json.load(sys.stdin)['configurations'] if c['name'] == '$cfg'), ''))")
  if [ -n "$cfg_id" ]; then
    echo "rotary: trainer configuration $cfg exists ($cfg_id); build-up runs were made before"
    continue
  fi
  cfg_id=$("${ctl[@]}" --json configuration add --aircraft "$trainer_id" --components "$(echo "$cfg" | sed 's/./&,/g; s/,$//')" "$cfg" |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
  echo "rotary: build-up, trainer configuration $cfg ($cfg_id): tare and wind-on runs"
  "${ctl[@]}" runs start --configuration "$cfg_id" --kind tare "${buildup_matrix[@]}" --seed $((seed++)) --watch >/dev/null
  "${ctl[@]}" runs start --configuration "$cfg_id" --truth trainer "${buildup_matrix[@]}" --seed $((seed++)) --watch |
    tail -n 1
done
"${ctl[@]}" export buildup --aircraft "$trainer_id" -o "$data_dir/buildup-trainer.csv"
echo "rotary: what the vertical tail adds at beta 5 deg, spinning right (from $data_dir/buildup-trainer.csv):"
python3 - "$data_dir/buildup-trainer.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
print(f"  {'alpha':>6} {'dCY':>8} {'dCn':>8} {'u_dCn':>8}")
for r in rows:
    if r['adds'] == 'V' and r['beta_deg'] == '5' and r['omega_b_2v'] == '0.3':
        print(f"  {float(r['alpha_deg']):6.1f} {float(r['dCY']):8.4f} {float(r['dCn']):8.4f} {float(r['u_dCn']):8.4f}")
PY

# A 6-DOF spin of the GTM T2 (data/simulations/gtm-t2-spin-right.json): from a 40 m/s
# glide, stick full aft then full right rudder (entry), pro-spin controls held
# (developed), all controls neutral at 20 s (recovery); its metrics, then the test
# card written from it (data/cards/gtm-t2-spin-right.json).
gtm_id=$("${ctl[@]}" --json aircraft list | python3 -c 'import json,sys; print(json.load(sys.stdin)["aircraft"][0]["id"])')
sim_request=$(python3 -c '
import json, sys
r = json.load(open("data/simulations/gtm-t2-spin-right.json"))
r["aircraft_id"] = int(sys.argv[1])
print(json.dumps(r))' "$gtm_id")
echo "$sim_request" > "$data_dir/gtm-t2-spin-right.json"
echo "rotary: 6-DOF spin of the GTM T2: entry from a glide, developed, recovery by neutral controls at 20 s"
sim_id=$("${ctl[@]}" --json simulate --file "$data_dir/gtm-t2-spin-right.json" | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
for _ in $(seq 1 600); do
  state=$("${ctl[@]}" --json simulations show "$sim_id" | python3 -c 'import json,sys; print(json.load(sys.stdin)["state"])')
  [ "$state" = completed ] || [ "$state" = failed ] && break
  sleep 0.1
done
"${ctl[@]}" simulations show "$sim_id"
"${ctl[@]}" simulations card "$sim_id" data/cards/gtm-t2-spin-right.json || true
"${ctl[@]}" simulations history "$sim_id" -o "$data_dir/gtm-t2-spin-right.csv"

# The same aircraft flown on the tunnel's own data instead of GTM's database: the four
# imported rotary-balance tables (configuration "complete", one per control setting,
# blended between settings) plus GTM's forced-oscillation tables imported as such.
# Started on the predicted right spin of the pro-spin table, pro-spin held, recovery
# controls (the recovery-right table's) from 10 s; then the same on the database.
existing=$("${ctl[@]}" --json oscillation list --aircraft "$gtm_id")
for rate in roll pitch yaw; do
  if ! echo "$existing" | python3 -c 'import json,sys; sys.exit(0 if any(t["name"] == sys.argv[1] for t in json.load(sys.stdin)["oscillation_tables"]) else 1)' "$rate"; then
    "${ctl[@]}" oscillation import --aircraft "$gtm_id" --name "$rate" "data/gtm-t2/osc_${rate}_rate_increment.csv"
  fi
done
"${ctl[@]}" oscillation list --aircraft "$gtm_id"
read -r osc_ids prospin_dataset complete_cfg < <(python3 - "$gtm_id" "${ctl[@]}" <<'PY'
import json, subprocess, sys
gtm, ctl = sys.argv[1], sys.argv[2:]
run = lambda *a: json.loads(subprocess.check_output(ctl + ["--json", *a]))
tables = run("oscillation", "list", "--aircraft", gtm)["oscillation_tables"]
osc = ",".join(str(t["id"]) for t in tables if t["name"] in ("roll", "pitch", "yaw"))
datasets = [d for d in run("datasets", "--aircraft", gtm)["datasets"] if d["configuration"] == "complete"]
prospin = next(d["id"] for d in datasets if d["controls"] == {"de_deg": -20, "da_deg": 0, "dr_deg": -30})
print(osc, prospin, datasets[0]["configuration_id"])
PY
)
recovery_controls=0:-20:0:-30,10:-20:0:-30,10.5:20:0:30
for aero in datasets database; do
  aero_flags=()
  [ "$aero" = datasets ] && aero_flags=(--aero-configuration "$complete_cfg" --oscillation-tables "$osc_ids")
  echo "rotary: 6-DOF on the $aero: on the predicted right spin, pro-spin held, recovery controls at 10 s"
  "${ctl[@]}" simulate --aircraft "$gtm_id" --mode "$prospin_dataset" --duration 25 \
    --controls "$recovery_controls" --recovery-at 10 "${aero_flags[@]}" --wait
done

# The spin trainer (issue 16): the TA-4J's parameters from the paper's Tables A1-A3,
# flown through its Table A2 and A3 acceptance tests for 20 seeds; then a trainer
# generated from the GTM's own data through the 6-DOF, with its residuals.
ta4j_id=$("${ctl[@]}" --json trainer list | python3 -c '
import json, sys
print(next((t["id"] for t in json.load(sys.stdin)["trainers"] if t["name"].startswith("TA-4J")), ""))')
if [ -z "$ta4j_id" ]; then
  ta4j_id=$("${ctl[@]}" --json trainer load data/trainers/ta4j.json | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
fi
# The cards are kept with the trainer too, so the page's Trainer tab offers their
# items to practise in a real-time session (docs/TRAINER_SESSIONS.md).
kept_cards=$("${ctl[@]}" --json trainer cards --trainer "$ta4j_id" | python3 -c 'import json,sys; print(len(json.load(sys.stdin)["cards"]))')
for table in a2 a3; do
  echo "rotary: TA-4J trainer $ta4j_id: Table ${table^^} acceptance, 20 seeds"
  "${ctl[@]}" trainer acceptance --trainer "$ta4j_id" --card "data/cards/ta4j-table-$table.json" --seeds 20
  [ "$kept_cards" != 0 ] || "${ctl[@]}" trainer card --trainer "$ta4j_id" "data/cards/ta4j-table-$table.json"
done
echo "rotary: a trainer generated from the GTM T2's data (6-DOF flights, fit, residuals, its own card)"
"${ctl[@]}" trainer generate --aircraft "$gtm_id"

cat <<MSG

  Page     $url/   (the live dashboard: sign in with a token from the file below)
  API      $url/api/v1/   (OpenAPI: $url/api/v1/openapi.json, needs a token)
  Tokens   $data_dir/tokens.json  ({"admin":…, "operator":…, "engineer":…}, mode 0600)
  Log      $data_dir/log/rotaryd.log
  CLI      ${ctl[*]} aircraft show 1     (--help for more)

MSG

if [ "${ROTARY_DEMO_EXIT:-0}" = 1 ]; then
  exit 0
fi
echo "rotary: rotaryd is serving; Ctrl-C stops it"
wait "$pid"
