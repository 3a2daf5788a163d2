# GoogleTest suites mirroring the source tree; every *_test.cc under tests/ is one test binary.
include(GoogleTest)
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${RIGFLOW_WARNINGS})
  target_link_libraries(${name} PRIVATE rigflow_blocks GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RIGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             RIGFLOW_BINARY="$<TARGET_FILE:rigflow>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
