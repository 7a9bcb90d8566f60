#!/usr/bin/env bash
# Builds everything and runs every test: the RelWithDebInfo build (unit and
# integration tests against the real rotaryd), the dashboard (lint, unit tests, then
# browser tests in Debian's headless Chromium), then the C++ tests under
# AddressSanitizer + UndefinedBehaviorSanitizer, then the libFuzzer target for a
# minute. Prints how long each step took.
#   ROTARY_SKIP_ASAN=1     skip the sanitizer pass on a slow machine
#   ROTARY_FUZZ_SECONDS=N  fuzz for N seconds instead of 60
#   ROTARY_CCACHE=0        do not use ccache even if it is installed
# ccache, when installed, only speeds up a rebuild: nothing here needs it.
set -euo pipefail
cd "$(dirname "$0")/.."

# Chromium (Debian's, never a downloaded one) runs the dashboard's browser tests.
tools/setup-deps.sh clang-14 libclang-rt-14-dev chromium

launcher=-DCMAKE_CXX_COMPILER_LAUNCHER=
if [ "${ROTARY_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  launcher=-DCMAKE_CXX_COMPILER_LAUNCHER=ccache
  # Paths under the clone are hashed relative to it and the working directory is not
  # hashed, so a clone elsewhere shares the files compiled alone (a hit may carry the
  # other clone's compilation directory in its debug info). The unity batches
  # include their sources by absolute path: those hit for a clone in the same folder.
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
fi

tools/check-function-size.sh

start=$(date +%s)
step_start=$start
step() {  # the step just finished
  local now
  now=$(date +%s)
  echo "rotary: $1 in $((now - step_start)) s"
  step_start=$now
}

cmake --preset default "$launcher"
cmake --build --preset default
step "default build"
ctest --preset default
step "default tests"

# The dashboard: its lint, bundle and the unit tests of its modules, then the
# browser tests in headless Chromium against the rotaryd just built (web/README.md).
(cd web && npm ci --no-audit --no-fund && npm run lint && npm run build && npm test && npm run test:browser)
step "dashboard tests"

if [ "${ROTARY_SKIP_ASAN:-0}" != 1 ]; then
  cmake --preset asan "$launcher"
  cmake --build --preset asan
  step "ASan+UBSan build"
  ctest --preset asan
  step "ASan+UBSan tests"
fi

# The stream decoder under libFuzzer (clang), about a minute.
cmake --preset fuzz "$launcher"
cmake --build --preset fuzz
tools/run-fuzzers.sh "${ROTARY_FUZZ_SECONDS:-60}"
step "fuzzing"
echo "rotary: all tests passed in $(($(date +%s) - start)) s"
