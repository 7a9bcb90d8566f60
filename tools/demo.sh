#!/usr/bin/env bash
# The Rotary demo on its embedded default: installs what is missing, builds, starts
# rotaryd on a SQLite file under ./var, loads the GTM T2 aircraft and its four
# rotary-balance tables through the public API, and keeps serving until Ctrl-C.
#
#   ROTARY_HTTP=127.0.0.1:8080   where rotaryd listens (port 0: any free port)
#   ROTARY_DATA_DIR=./var        its data directory
#   ROTARY_DEMO_EXIT=1           stop after loading instead of serving on
set -euo pipefail
cd "$(dirname "$0")/.."

data_dir=${ROTARY_DATA_DIR:-./var}
http=${ROTARY_HTTP:-127.0.0.1:8080}

tools/setup-deps.sh
echo "rotary: building (first time: a few minutes on 2 cores)"
cmake --preset default >/dev/null
cmake --build --preset default --target rotaryd rotaryctl -- --no-print-directory >/dev/null

rotaryd=build/default/server/daemon/rotaryd
ctl=(build/default/tools/rotaryctl/rotaryctl --data-dir "$data_dir")

mkdir -p "$data_dir"
rm -f "$data_dir/rotaryd.port"
# The console shows warnings only; everything is in $data_dir/log/rotaryd.log.
"$rotaryd" --data-dir "$data_dir" --http "$http" --console-log-level warn &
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

cat <<MSG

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
