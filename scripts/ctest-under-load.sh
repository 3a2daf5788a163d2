#!/usr/bin/env bash
# Runs `ctest -j2` RUNS times in the build folder BUILD, each beside `yes > /dev/null`, which
# keeps one core busy (issue 21; docs/hardening.md, "Repeated runs"). Prints a line per run and
# stops at the first failure, whose log stays in BUILD/ctest-under-load-N.log.
#   bash scripts/ctest-under-load.sh [BUILD] [RUNS]     (defaults: build 10)
set -euo pipefail
build=${1:-build}
runs=${2:-10}
cd "$build"
for i in $(seq 1 "$runs"); do
  yes > /dev/null &
  busy=$!
  start=$(date +%s)
  status=passed
  ctest -j2 --output-on-failure > "ctest-under-load-$i.log" 2>&1 || status=FAILED
  kill "$busy"
  wait "$busy" 2> /dev/null || true
  echo "run $i: $status in $(( $(date +%s) - start )) s ($(grep -E 'tests passed' "ctest-under-load-$i.log" || echo 'no summary'))"
  [ "$status" = passed ] || exit 1
done
