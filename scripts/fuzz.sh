#!/bin/sh
# Builds the libFuzzer harnesses with clang (build-fuzz/) and runs each for a bounded
# time on a copy of its seed corpus in tests/fuzz/corpus/. Fails on any crash, leak,
# sanitizer report or timeout. Usage: scripts/fuzz.sh [SECONDS_PER_HARNESS] (default 30:
# eight harnesses, under five minutes of CI)
set -eu
cd "$(dirname "$0")/.."
SECONDS_PER=${1:-30}
FUZZ_DIR=${TIPPICK_FUZZ_BUILD_DIR:-build-fuzz}
cmake -S . -B "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTIPPICK_FUZZ=ON \
  -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
cmake --build "$FUZZ_DIR" -j2
for harness in fuzz_mesh fuzz_object fuzz_plan fuzz_scene fuzz_arm fuzz_cell fuzz_suite fuzz_iquart; do
  corpus=$(mktemp -d)
  seeds="tests/fuzz/corpus/${harness#fuzz_}"
  cp -r "$seeds"/. "$corpus"/
  echo "fuzz: $harness for ${SECONDS_PER}s on $(ls "$seeds" | wc -l) seeds" >&2
  ( cd "$corpus" && "$OLDPWD/$FUZZ_DIR/$harness" -max_total_time="$SECONDS_PER" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -seed=1 -print_final_stats=1 "$corpus" ) \
      >"$FUZZ_DIR/$harness.log" 2>&1 || { tail -40 "$FUZZ_DIR/$harness.log"; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$FUZZ_DIR/$harness.log" >&2 || true
  rm -rf "$corpus"
done
