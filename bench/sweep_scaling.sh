#!/usr/bin/env bash
# Sweep throughput and memory: RUNS runs (default 10,000) of 2 s of tlip_momentum.yaml
# (bench/sweeps/tlip_throughput.yaml) on 1 and 2 threads and on 1 and 2 MPI ranks, then the
# peak resident memory of a sweep of RUNS/10 runs against one of RUNS runs.
#   bash bench/sweep_scaling.sh BUILD_DIR [RUNS]
# Prints runs per second, the scaling efficiency at 2 (rate at 2 / twice the rate at 1;
# target >= 90 %), max RSS of each sweep and the memory ratio. Every sweep must write the same
# result file (checked). MPI ranks are counted as processes: `-np 2` is two simulating
# processes (rank 0 coordinates in its main thread and simulates in a second one).
# Wall time counts preemption by other processes: on a machine with fewer idle cores than
# workers the efficiency says more about the load than about rigflow, so the load is printed.
set -euo pipefail
build=${1:-build}
runs=${2:-10000}
root="$(cd "$(dirname "$0")/.." && pwd)"
case "$build" in /*) ;; *) build="$root/$build" ;; esac
rigflow="$build/rigflow"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The sweep with `samples` set and the diagram path made absolute.
make_sweep() {
  sed -e "s|^samples: .*|samples: $1|" -e "s|^diagram: .*|diagram: $root/diagrams/tlip_momentum.yaml|" \
    "$root/bench/sweeps/tlip_throughput.yaml" >"$2"
}
make_sweep "$runs" "$work/sweep.yaml"
make_sweep $((runs / 10)) "$work/small.yaml"

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# measure LABEL SWEEP COMMAND...: runs the command under /usr/bin/time; prints wall s and max RSS KiB.
measure() {
  local label=$1
  shift
  /usr/bin/time -f "%e %M" -o "$work/$label.time" "$@" >"$work/$label.log" 2>&1 ||
    { cat "$work/$label.log" >&2; echo "$label failed" >&2; exit 1; }
  cat "$work/$label.time"
}

declare -A wall rss
for config in threads1 threads2 mpi1 mpi2; do
  case $config in
    threads1) read -r w m < <(measure $config "$rigflow" sweep "$work/sweep.yaml" --threads 1 --out "$work/$config.csv") ;;
    threads2) read -r w m < <(measure $config "$rigflow" sweep "$work/sweep.yaml" --threads 2 --out "$work/$config.csv") ;;
    mpi1) read -r w m < <(measure $config mpirun --oversubscribe -np 1 "$rigflow" sweep "$work/sweep.yaml" --out "$work/$config.csv") ;;
    mpi2) read -r w m < <(measure $config mpirun --oversubscribe -np 2 "$rigflow" sweep "$work/sweep.yaml" --out "$work/$config.csv") ;;
  esac
  wall[$config]=$w
  rss[$config]=$m
  if [ "$config" != threads1 ] && ! cmp -s "$work/threads1.csv" "$work/$config.csv"; then
    echo "sweep scaling: $config wrote a different result file from threads1" >&2
    exit 1
  fi
done
read -r small_wall small_rss < <(measure small "$rigflow" sweep "$work/small.yaml" --threads 1 --out "$work/small.csv")

# The sweep's own timing line ("sweep: N runs in T s ..."): from the first run to the file written.
sweep_seconds() { sed -n 's/^sweep: [0-9]* runs in \([0-9.]*\) s.*/\1/p' "$work/$1.log"; }

python3 - "$runs" "${wall[threads1]}" "${wall[threads2]}" "${wall[mpi1]}" "${wall[mpi2]}" \
  "$small_rss" "${rss[threads1]}" "${rss[mpi1]}" "$small_wall" \
  "$(sweep_seconds threads1)" "$(sweep_seconds threads2)" "$(sweep_seconds mpi1)" "$(sweep_seconds mpi2)" <<'PY'
import sys
runs = int(sys.argv[1])
t1, t2, m1, m2 = (float(v) for v in sys.argv[2:6])
small_rss, big_rss, mpi_rss = (int(v) for v in sys.argv[6:9])
s_t1, s_t2, s_m1, s_m2 = (float(v) for v in sys.argv[10:14])
print(f"sweep throughput, {runs} runs of 2 s of tlip_momentum.yaml (identical result files):")
# Whole command (process start, and under mpirun the launch of the ranks, included), then the
# sweep itself as it reports it (first run to results written): the target is judged on both.
for label, one, two, s_one, s_two in (("threads", t1, t2, s_t1, s_t2), ("MPI ranks", m1, m2, s_m1, s_m2)):
    for what, a, b in (("whole command", one, two), ("sweep itself ", s_one, s_two)):
        r1, r2 = runs / a, runs / b
        efficiency = r2 / (2 * r1)
        print(f"  {label:9s}, {what}: 1 -> {r1:7.1f} runs/s, 2 -> {r2:7.1f} runs/s; scaling efficiency at 2: "
              f"{100 * efficiency:5.1f} % (target >= 90 %: {'ok' if efficiency >= 0.9 else 'MISSED'})")
print(f"peak memory (max RSS), 1 thread: {runs // 10} runs {small_rss / 1024:.1f} MiB, {runs} runs "
      f"{big_rss / 1024:.1f} MiB, ratio {big_rss / small_rss:.3f} (flat: {'ok' if big_rss < small_rss * 1.1 else 'MISSED'})")
print(f"peak memory (max RSS), mpirun -np 1 (mpirun's own RSS): {mpi_rss / 1024:.1f} MiB")
PY
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
