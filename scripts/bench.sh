#!/usr/bin/env bash
# Builds and runs the benchmarks in bench/ and prints a summary of their figures against the
# targets. Called by `make bench` as `bash scripts/bench.sh BUILD_DIR`.
set -euo pipefail
build=${1:-build}
root="$(cd "$(dirname "$0")/.." && pwd)"
case "$build" in /*) ;; *) build="$root/$build" ;; esac
jobs=${JOBS:-1}

if [ ! -f "$build/CMakeCache.txt" ]; then
  bash "$root/scripts/configure.sh" "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build "$build" -j "$jobs" --target evaluation_bench linear_plant_bench tlip_bench rigflow rigflow-mpi

out="$build/bench_results"
mkdir -p "$out"

echo "== evaluation_bench"
"$build/bench/evaluation_bench" --benchmark_out="$out/evaluation.json" --benchmark_out_format=json
echo
echo "== linear_plant_bench"
plant_status=0
"$build/bench/linear_plant_bench" --benchmark_out="$out/linear_plant.json" --benchmark_out_format=json \
  | tee "$out/linear_plant.txt" || plant_status=$?

echo
echo "== tlip_bench"
tlip_status=0
"$build/bench/tlip_bench" --problem_json="$out/tlip_problem.json" --benchmark_out="$out/tlip.json" \
  --benchmark_out_format=json | tee "$out/tlip.txt" || tlip_status=$?
echo
echo "== tlip_scipy.py (Debian's python3-scipy)"
scipy_status=0
/usr/bin/python3 "$root/bench/tlip_scipy.py" "$out/tlip_problem.json" | tee "$out/tlip_scipy.txt" || scipy_status=$?
echo
echo "== sweep_scaling.sh (${SWEEP_RUNS:-10000} runs)"
sweep_status=0
bash "$root/bench/sweep_scaling.sh" "$build" "${SWEEP_RUNS:-10000}" | tee "$out/sweep_scaling.txt" || sweep_status=$?

echo
echo "== sweep_reuse_bench (the region and throughput sweeps on one thread)"
reuse_status=0
cmake --build "$build" -j "$jobs" --target sweep_reuse_bench
"$build/bench/sweep_reuse_bench" | tee "$out/sweep_reuse.txt" || reuse_status=$?
# The throughput sweep's 2-s runs, where building weighs more: every 10th of its 10,000 points.
sed "s|^diagram: .*|diagram: $root/diagrams/tlip_momentum.yaml|" "$root/bench/sweeps/tlip_throughput.yaml" \
  >"$out/tlip_throughput.yaml"
"$build/bench/sweep_reuse_bench" "$out/tlip_throughput.yaml" 10 3 | tee -a "$out/sweep_reuse.txt" || reuse_status=$?

echo
echo "== sparse_chain_bench (issue 18: sparse Jacobians; docs/sparse.md)"
sparse_status=0
cmake --build "$build" -j "$jobs" --target sparse_chain_bench
"$build/bench/sparse_chain_bench" | tee "$out/sparse_chain.txt" || sparse_status=$?

echo
echo "== rt_latency_bench (${RT_SECONDS:-10} s per rate for each loop)"
cmake --build "$build" -j "$jobs" --target rt_latency_bench
"$build/bench/rt_latency_bench" --seconds "${RT_SECONDS:-10}" | tee "$out/rt_latency.txt"

echo
echo "== summary"
python3 - "$out/evaluation.json" <<'PY'
import json, sys
data = json.load(open(sys.argv[1]))
for b in data["benchmarks"]:
    name = b["name"]
    if name.startswith("BM_Derivatives/"):
        ns = b["ns_per_block"]
        print(f"derivative evaluation, {int(b['blocks']):6d} blocks: {ns:6.2f} ns per block "
              f"(target < 10: {'ok' if ns < 10 else 'MISSED'})")
    elif name.startswith("BM_Compile/"):
        ms = b["real_time"] if b["time_unit"] == "ms" else b["real_time"] / 1e6
        print(f"validate + compile, {int(b['blocks'])} blocks: {ms:.1f} ms "
              f"(target < 500: {'ok' if ms < 500 else 'MISSED'})")
    elif name.startswith("BM_BuildAndCompile/"):
        ms = b["real_time"] if b["time_unit"] == "ms" else b["real_time"] / 1e6
        print(f"build + validate + compile, {int(b['blocks'])} blocks: {ms:.1f} ms")
PY
grep -E "^(ratio|steps|wall time|final state)" "$out/linear_plant.txt" | sed 's/^/linear plant: /'
# Wall time counts preemption by other processes, which hits the longer run harder on a loaded
# machine; the CPU time ratio is the like-for-like figure there. Both are judged.
python3 - "$out/linear_plant.txt" <<'PY'
import re, sys
m = re.search(r"ratio rigflow/handwritten: ([0-9.]+) wall, ([0-9.]+) cpu", open(sys.argv[1]).read())
wall, cpu = float(m.group(1)), float(m.group(2))
for label, value in (("wall", wall), ("cpu", cpu)):
    print(f"linear plant {label} time ratio {value:.3f} (target <= 1.2: {'ok' if value <= 1.2 else 'MISSED'})")
PY
grep -E "^(steps|ratio)" "$out/tlip.txt" | sed 's/^/tlip_momentum: /'
grep -E "^ratio" "$out/tlip_scipy.txt" | sed 's/^/tlip_momentum: /'
grep -E "efficiency|memory" "$out/sweep_scaling.txt" || true
grep -E "worker / simulate only|rebuild / worker" "$out/sweep_reuse.txt" | sed 's/^ */sweep reuse: /'

grep -E "\(target" "$out/sparse_chain.txt" | sed 's/^ */sparse: /'
grep -E "^(== [0-9]+ Hz|p99 ratio|compute per tick|  per-block|highest rate)" "$out/rt_latency.txt" | sed 's/^/rt: /'
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
for check in "tlip_bench:$tlip_status" "tlip_scipy.py:$scipy_status" "sweep_scaling.sh:$sweep_status" "sweep_reuse_bench:$reuse_status" "sparse_chain_bench:$sparse_status"; do
  if [ "${check#*:}" -ne 0 ]; then
    echo "${check%%:*}: failed or results disagree (exit ${check#*:})" >&2
    plant_status=1
  fi
done
if [ "$plant_status" -ne 0 ]; then
  echo "linear_plant_bench: results disagree with the reference (exit $plant_status)" >&2
  exit "$plant_status"
fi
