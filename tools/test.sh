#!/usr/bin/env bash
# Builds everything and runs every test: the RelWithDebInfo build (unit and
# integration tests against the real rotaryd), the dashboard (its unit tests, then
# browser tests in Debian's headless Chromium), then the C++ tests under
# AddressSanitizer + UndefinedBehaviorSanitizer, then the libFuzzer targets for a
# minute. Set ROTARY_SKIP_ASAN=1 to skip the second pass on a slow machine.
set -euo pipefail
cd "$(dirname "$0")/.."

# Chromium (Debian's, never a downloaded one) runs the dashboard's browser tests.
tools/setup-deps.sh clang-14 libclang-rt-14-dev chromium

start=$(date +%s)
cmake --preset default
cmake --build --preset default
ctest --preset default

# The dashboard: its bundle, the unit tests of its data transforms, then the browser
# tests in headless Chromium against the rotaryd just built (web/README.md).
(cd web && npm ci --no-audit --no-fund && npm run build && npm test && npm run test:browser)

if [ "${ROTARY_SKIP_ASAN:-0}" != 1 ]; then
  cmake --preset asan
  cmake --build --preset asan
  ctest --preset asan
fi

# The stream decoder under libFuzzer (clang), about a minute.
cmake --preset fuzz
cmake --build --preset fuzz
tools/run-fuzzers.sh "${ROTARY_FUZZ_SECONDS:-60}"
echo "rotary: all tests passed in $(( $(date +%s) - start )) s"
