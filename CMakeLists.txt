cmake_minimum_required(VERSION 3.22)
project(rigflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Full -g made every test binary ~100 MB of DWARF (Eigen's templates): the build plus the
# sanitizer build took 23 GB and once filled CI's disk. Line tables (-g1) keep file:line in
# backtraces and sanitizer reports at a ninth of the size, and compile 30 % faster.
option(RIGFLOW_LINE_TABLES_ONLY "Limit debug information to line tables (-g1)" ON)
if(RIGFLOW_LINE_TABLES_ONLY)
  add_compile_options($<$<CONFIG:RelWithDebInfo,Debug>:-g1>)
endif()

option(RIGFLOW_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIGFLOW_FUZZ "Also build the libFuzzer target, in the sanitized build (needs clang)" OFF)
if(RIGFLOW_SANITIZE OR RIGFLOW_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # ccache caches compiles that use the tests' precompiled header only with this sloppiness.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_SLOPPINESS=pch_defines,time_macros
                                  ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Qt6 REQUIRED COMPONENTS Gui Svg)  # rigflow_plot (framework/plot) only

set(RIGFLOW_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# framework, blocks and hwio are shared libraries (their CMakeLists): linked statically they
# were copied into each of the 100 test binaries, 14.8 MB and 0.9 s of linking each instead of
# 1.3 MB and 0.4 s (allocation_test, docs/build.md).
# -fno-semantic-interposition lets a library still inline calls between its own functions,
# which -fPIC alone would forbid (the real-time path). An edit inside a library relinks only
# that library, not every program that loads it (a changed header still rebuilds its users).
set(CMAKE_LINK_DEPENDS_NO_SHARED ON)
add_subdirectory(framework)
add_subdirectory(blocks)
add_subdirectory(hwio)
foreach(library rigflow_framework rigflow_blocks rigflow_hwio)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()
# The fuzzer and the sanitized suite share one build (make test-asan, docs/hardening.md), so the
# libraries the fuzzer exercises carry its coverage guidance, edge counters and their table,
# for which the suite pays a few per cent. Not the comparison tracing that
# -fsanitize=fuzzer-no-link adds as well: a call at every comparison, a cost the suite's
# real-time tests would feel. The tests and the command are not instrumented.
if(RIGFLOW_FUZZ)
  foreach(library rigflow_framework rigflow_blocks rigflow_hwio)
    target_compile_options(${library} PRIVATE -fsanitize-coverage=inline-8bit-counters,pc-table)
  endforeach()
endif()
# Eigen, yaml-cpp and the standard headers nearly every file includes, parsed once per target
# instead of once per file (docs/build.md). The tests have a header of their own
# (tests/CMakeLists.txt); the Qt libraries parse their headers themselves. eigen_instances.h
# declares Eigen's decompositions compiled once, in rigflow_framework, instead of in every file
# that calls them.
set(RIGFLOW_EIGEN_INSTANCES_HEADER ${PROJECT_SOURCE_DIR}/framework/eigen_instances.h)
foreach(target rigflow_framework rigflow_blocks rigflow_hwio rigflow)
  target_precompile_headers(${target} PRIVATE <Eigen/Core> ${RIGFLOW_EIGEN_INSTANCES_HEADER}
                            <yaml-cpp/yaml.h> <algorithm> <cmath> <functional> <map> <memory>
                            <stdexcept> <string> <vector>)
endforeach()
# The libraries compile in unity batches of up to RIGFLOW_LIBRARY_BATCH files, as the tests and
# the command do: each file repeats the instantiations of Eigen and yaml-cpp it uses, and a batch
# makes them once (docs/build.md). Files whose names clash inside a batch are renamed, not split.
set(RIGFLOW_LIBRARY_BATCH 8)
foreach(target rigflow_framework rigflow_blocks rigflow_hwio)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${RIGFLOW_LIBRARY_BATCH})
endforeach()
add_subdirectory(examples)
# The benchmarks are timed, not tested: a sanitized build leaves them out (make test-asan).
if(NOT RIGFLOW_SANITIZE)
  add_subdirectory(bench)
endif()

enable_testing()
add_subdirectory(tests)
if(RIGFLOW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
