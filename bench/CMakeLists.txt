# Benchmarks (Google Benchmark); run with `make bench`.
