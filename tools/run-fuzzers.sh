#!/usr/bin/env bash
# Runs each libFuzzer target for a bounded time on a copy of its committed seed
# corpus (tests/fuzz/corpus/<target>/). A crash leaves its input in build/fuzz/crashes.
#   tools/run-fuzzers.sh [seconds per target, default 60]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=build/fuzz/tests/fuzz
mkdir -p build/fuzz/crashes
for target in decoder; do
  work=$(mktemp -d)
  cp tests/fuzz/corpus/$target/* "$work/"
  echo "rotary: fuzzing $target for ${seconds}s"
  "$build/fuzz_$target" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
    -artifact_prefix=build/fuzz/crashes/ -print_final_stats=1 "$work" 2>&1 | tail -4
  rm -rf "$work"
done
