# libFuzzer target over the YAML loader and diagram builder: `make fuzz SECONDS=N`.
add_executable(loader_fuzz loader_fuzz.cc)
target_compile_options(loader_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(loader_fuzz PRIVATE -fsanitize=fuzzer)
target_link_libraries(loader_fuzz PRIVATE rigflow_blocks)
