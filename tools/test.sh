#!/usr/bin/env bash
# Builds everything and runs every test: the RelWithDebInfo build (unit and
# integration tests against the real rotaryd), then the same tests under
# AddressSanitizer + UndefinedBehaviorSanitizer, then the libFuzzer targets for a
# minute. Set ROTARY_SKIP_ASAN=1 to skip the second pass on a slow machine.
set -euo pipefail
cd "$(dirname "$0")/.."

tools/setup-deps.sh clang-14 libclang-rt-14-dev

start=$(date +%s)
cmake --preset default
cmake --build --preset default
ctest --preset default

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
