#!/bin/sh
# Runs every libFuzzer target of a -DMULTINAV_BUILD_FUZZ=ON build for a bounded time each, seeded
# from the shipped scenes and networks and the committed findings. Fails on any crash, sanitizer
# report, leak or per-input timeout; the crashing input is left in BUILD_DIR/fuzz-artifacts/ (add
# it to tests/fuzz/regressions/<target>/ with the fix). Prints executions per second.
#
# usage: tests/fuzz/run_fuzz.sh BUILD_DIR SECONDS
set -eu
if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
build=$1
seconds=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
status=0
for target in scene network report checkpoint curve; do
  exe="$build/tests/fuzz/fuzz_$target"
  if [ ! -x "$exe" ]; then
    echo "run_fuzz: $exe not found (configure with -DCMAKE_CXX_COMPILER=clang++ -DMULTINAV_BUILD_FUZZ=ON and build fuzz_$target)" >&2
    exit 2
  fi
  case $target in
    scene) seeds="$src/scenes/library" ;;
    network) seeds="$src/planners/networks" ;;
    *) seeds="$src/tests/fuzz/seeds/$target" ;;
  esac
  # New inputs go into a corpus of the build's own; the seed folders are only read.
  corpus="$build/fuzz-corpus/$target"
  artifacts="$build/fuzz-artifacts"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz-$target.log"
  echo "fuzz_$target: $seconds s"
  if "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -dict="$src/tests/fuzz/json.dict" -print_final_stats=1 \
      -artifact_prefix="$artifacts/$target-" \
      "$corpus" "$seeds" "$src/tests/fuzz/regressions/$target" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
    echo "fuzz_$target: ok, $runs executions, $rate per second, corpus $(ls "$corpus" | wc -l) inputs"
  else
    echo "fuzz_$target: FAILED; last lines of $log:" >&2
    tail -n 40 "$log" >&2
    status=1
  fi
done
exit $status
