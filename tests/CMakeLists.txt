# GoogleTest suites mirroring the source tree. The *_test.cc files of one folder are one test
# binary, named after the folder (tests/blocks/math -> blocks_math_tests), compiled as unity
# batches of up to RIGFLOW_TEST_BATCH files: a test file's own code is small, and most of its
# compile time went to what every test file repeats (GoogleTest's and Eigen's templates). The 19
# files of blocks/math took 87 s of CPU one by one and 18 s as one batch (docs/build.md).
include(GoogleTest)
add_library(rigflow_test_support STATIC support/test_support.cc support/block_fixtures.cc)
target_link_libraries(rigflow_test_support PUBLIC rigflow_blocks rigflow_hwio GTest::gtest)
target_compile_definitions(rigflow_test_support PUBLIC RIGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       RIGFLOW_BINARY="$<TARGET_FILE:rigflow>")
add_dependencies(rigflow_test_support rigflow)
if(TARGET rigflow-mpi)
  add_dependencies(rigflow_test_support rigflow-mpi)  # the MPI sweep test runs it
endif()
set(RIGFLOW_TEST_BATCH 10)

file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(RIGFLOW_SANITIZE)
  # It replaces malloc and free with glibc's own to count them, which AddressSanitizer (owning
  # malloc itself) cannot share; the ordinary build runs it.
  list(FILTER TEST_SOURCES EXCLUDE REGEX "/framework/allocation_test\\.cc$")
endif()

# One precompiled header of GoogleTest, Eigen and yaml-cpp for all test binaries: it halves the
# time of compiling a small test file (docs/build.md). It is built once, in an object library with
# the tests' own flags, and reused by every test whose flags match. The tests below that link
# Qt get Qt's definitions, which a shared header must not differ in (clang refuses it), so they
# parse the headers themselves.
set(TEST_PCH_OWNER_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/test_pch_owner.cc)
file(CONFIGURE OUTPUT ${TEST_PCH_OWNER_SOURCE} CONTENT "// Owns the tests' precompiled header.\n")
add_library(rigflow_test_pch OBJECT ${TEST_PCH_OWNER_SOURCE})
# In the sanitized build the test files are compiled at -O0 (the libraries they test stay at
# -O1): they are half of that build's compile time, and -O0 halves it (care_test 65 s -> 29 s
# with clang; docs/build.md). The header must be compiled with the same level as its users.
set(RIGFLOW_TEST_OPTIONS ${RIGFLOW_WARNINGS})
if(RIGFLOW_SANITIZE)
  list(APPEND RIGFLOW_TEST_OPTIONS -O0)
endif()
target_compile_options(rigflow_test_pch PRIVATE ${RIGFLOW_TEST_OPTIONS})
target_link_libraries(rigflow_test_pch PRIVATE rigflow_test_support GTest::gtest_main)
target_precompile_headers(rigflow_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core>
                          ${RIGFLOW_EIGEN_INSTANCES_HEADER} <yaml-cpp/yaml.h> <functional> <map>
                          <memory> <string> <vector>)

# A few test files are binaries of their own: the allocation test replaces malloc for its whole
# process, the hostile-input test races wall-clock time (it carries the `timing` label, which
# belongs to a binary), the two that link Qt outside the Qt folders, and the estimated pendulum
# in the loop, which runs alone (below).
set(TESTS_ALONE "/framework/(allocation|hostile_yaml)_test\\.cc$|/cli/draw_test\\.cc$|/examples/figures_test\\.cc$|/hwio/rig_(estimated_pendulum|fit_loop)_test\\.cc$")
set(TESTS_ON_WALL_CLOCK_TIME "^(realtime|hwio|monitor)_tests$|^hostile_yaml_test$|^rig_(estimated_pendulum|fit_loop)_test$")
# 30 s of a 1 kHz discrete filter and dlqr balancing the emulated pendulum: every period the
# machine makes either process skip is a step its design does not take, and beside a compile
# (load 2.5 on the 2 cores) it fell within seconds. So nothing runs beside it (docs/pendulum.md).
# The fit through HIL (issue 17) likewise: a late command is a model error its fit does not carry.
set(TESTS_RUN_SERIAL "^rig_(estimated_pendulum|fit_loop)_test$")
set(TESTS_LINKING_QT "^(plot|monitor)_tests$|^(draw|figures)_test$")

set(TEST_BINARIES)
foreach(source ${TEST_SOURCES})
  if(source MATCHES "${TESTS_ALONE}")
    get_filename_component(name ${source} NAME_WE)
  else()
    get_filename_component(folder ${source} DIRECTORY)
    file(RELATIVE_PATH folder ${CMAKE_CURRENT_SOURCE_DIR} ${folder})
    string(REPLACE "/" "_" name "${folder}_tests")
  endif()
  list(APPEND TEST_BINARIES ${name})
  list(APPEND SOURCES_OF_${name} ${source})
endforeach()
list(REMOVE_DUPLICATES TEST_BINARIES)

foreach(name ${TEST_BINARIES})
  add_executable(${name} ${SOURCES_OF_${name}})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${RIGFLOW_TEST_BATCH})
  target_compile_options(${name} PRIVATE ${RIGFLOW_TEST_OPTIONS})
  target_link_libraries(${name} PRIVATE rigflow_test_support GTest::gtest_main)
  if(name MATCHES "${TESTS_LINKING_QT}")
    target_link_libraries(${name} PRIVATE Qt6::Core Qt6::Gui)
    target_compile_definitions(${name} PRIVATE QT_NO_KEYWORDS)  # Qt's `signals` macro clashes with ours
  else()
    target_precompile_headers(${name} REUSE_FROM rigflow_test_pch)
  endif()
  # The tests that race real time (docs/hardening.md, "Tests that depend on wall-clock time")
  # carry the label `timing`: the sanitized suite runs them one at a time, the others two at
  # a time (make test-asan).
  # They also share the lock `wall_clock`, so that `ctest -j2` runs one of them at a time beside
  # the other tests: two real-time pairs (rt and an emulator each) on two cores overran each
  # other's periods.
  if(name MATCHES "${TESTS_RUN_SERIAL}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES LABELS timing RUN_SERIAL TRUE)
  elseif(name MATCHES "${TESTS_ON_WALL_CLOCK_TIME}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES LABELS timing RESOURCE_LOCK wall_clock)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endforeach()

find_package(Qt6 REQUIRED COMPONENTS Core Gui)
# Diagram pictures: the picture model is tested on rigflow_draw itself; the command's SVG is read
# back with Qt's XML reader and its PNG decoded with QImage.
target_link_libraries(framework_tests PRIVATE rigflow_draw)
# The papers' figures (examples/figures, `make figures`): the test decodes the PNGs with Qt and
# takes the series colours from the plot library's palette.
target_link_libraries(plot_tests PRIVATE rigflow_plot)
target_link_libraries(figures_test PRIVATE rigflow_plot)
# The live monitor's protocol test drives the server with a Qt WebSocket client of its own.
if(TARGET monitor_tests)
  target_link_libraries(monitor_tests PRIVATE rigflow_monitor)
endif()

# The fault-injected soak of the rig path, 30 s (scripts/soak.py; `make soak` runs it longer).
add_test(NAME rig_soak_30s COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/soak.py --seconds 30
                                   --build ${CMAKE_BINARY_DIR} --out ${CMAKE_BINARY_DIR}/soak-ctest)
set_tests_properties(rig_soak_30s PROPERTIES LABELS "rig;soak;timing" RESOURCE_LOCK wall_clock TIMEOUT 120)  # ~35 s unloaded

# The JSON Schemas of docs/schema/ against every diagram, rig and sweep file in the repository and
# the malformed catalogue, with python3-jsonschema (scripts/validate_schema.py); and the script's
# own mode for named files, on one that must be refused (an unknown block type). They run
# Debian's python3, for which scripts/install-deps.sh installs python3-jsonschema and
# python3-yaml, not whichever python3 comes first on PATH (a pyenv one may lack them).
find_program(RIGFLOW_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RIGFLOW_SYSTEM_PYTHON3)
  find_program(RIGFLOW_SYSTEM_PYTHON3 python3 REQUIRED)
endif()
add_test(NAME schema_validates_repository COMMAND ${RIGFLOW_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/validate_schema.py)
add_test(NAME schema_refuses_a_malformed_file
         COMMAND ${RIGFLOW_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/validate_schema.py --expect-invalid
                 ${PROJECT_SOURCE_DIR}/tests/diagrams/malformed/unknown_block_type.yaml)
# The keys the schemas allow, wherever a reader refuses unknown ones, against the readers' own
# lists (scripts/schema_keys.py): what keeps the hand-written rig and sweep schemas honest.
add_test(NAME schema_keys_match_readers COMMAND ${RIGFLOW_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/schema_keys.py
                                               $<TARGET_FILE:rigflow>)


