# Benchmarks (Google Benchmark); run with `make bench` (scripts/bench.sh builds and runs them).
#   evaluation_bench:   cost per block of one derivative evaluation, and compile time, vs size
#   linear_plant_bench: rigflow against a hand-written SUNDIALS program on the same system
add_executable(evaluation_bench evaluation_bench.cc)
target_compile_options(evaluation_bench PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(evaluation_bench PRIVATE rigflow_blocks benchmark::benchmark)

add_executable(linear_plant_bench linear_plant_bench.cc)
target_compile_options(linear_plant_bench PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(linear_plant_bench PRIVATE rigflow_blocks benchmark::benchmark)

# tlip_bench: diagrams/tlip_momentum.yaml against a hand-written SUNDIALS program (tlip_handwritten.h)
add_executable(tlip_bench tlip_bench.cc)
target_compile_options(tlip_bench PRIVATE ${RIGFLOW_WARNINGS})
target_compile_definitions(tlip_bench PRIVATE RIGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tlip_bench PRIVATE rigflow_blocks benchmark::benchmark)

# rt_latency_bench: the real-time executor's wake-up lateness and compute per tick against a
# bare clock_nanosleep loop, and the highest rate each sustains (plain program, prints figures)
add_executable(rt_latency_bench rt_latency_bench.cc)
target_compile_options(rt_latency_bench PRIVATE ${RIGFLOW_WARNINGS})
target_compile_definitions(rt_latency_bench PRIVATE RIGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(rt_latency_bench PRIVATE rigflow_hwio rigflow_blocks)

# sweep_reuse_bench: a sweep worker's run against simulating the compiled diagram alone, and
# against rebuilding the diagram every run (plain program, prints figures)
add_executable(sweep_reuse_bench sweep_reuse_bench.cc)
target_compile_options(sweep_reuse_bench PRIVATE ${RIGFLOW_WARNINGS})
target_compile_definitions(sweep_reuse_bench PRIVATE RIGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sweep_reuse_bench PRIVATE rigflow_blocks)

# sparse_chain_bench: issue 18's targets (sparse Jacobians from the block graph) as ratios
# measured in one run: a chain of lags sparse vs dense and N = 10,000 vs 1,000, 100 pendulum
# loops in one diagram vs 100 runs (plain program, prints figures; docs/sparse.md)
add_executable(sparse_chain_bench sparse_chain_bench.cc)
target_compile_options(sparse_chain_bench PRIVATE ${RIGFLOW_WARNINGS})
target_compile_definitions(sparse_chain_bench PRIVATE RIGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sparse_chain_bench PRIVATE rigflow_blocks)
