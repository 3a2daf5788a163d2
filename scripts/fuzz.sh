#!/usr/bin/env bash
# Runs the loader fuzzer for SECONDS seconds, seeded with every diagram in the repository.
# Findings (crash-*, timeout-*, oom-* files) are written to BUILD/findings/ (build-asan/findings/).
# FUZZ_TIMEOUT (seconds of wall time per input, default 10) can be raised on a loaded machine.
set -euo pipefail
build=${1:-build-asan}
seconds=${2:-60}
root="$(cd "$(dirname "$0")/.." && pwd)"
corpus="$root/$build/corpus"
findings="$root/$build/findings"
mkdir -p "$corpus" "$findings"
find "$root/diagrams" "$root/tests" -name '*.yaml' -exec cp {} "$corpus/" \;
cd "$findings"
"$root/$build/tests/fuzz/loader_fuzz" -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
  -max_len=65536 -print_final_stats=1 "$corpus"
