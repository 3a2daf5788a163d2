# The `rigflow` command-line tool.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(rigflow ${CLI_SOURCES})
target_compile_options(rigflow PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(rigflow PRIVATE rigflow_blocks rigflow_plot rigflow_hwio rigflow_monitor CLI11::CLI11)
target_link_libraries(rigflow PRIVATE rigflow_draw)  # rigflow draw (Graphviz)
set_target_properties(rigflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# CLI11 2.1 (Debian's) is header-only and defines its validators and helpers in every file that
# includes it: about 9 s of CPU per file at -O2 even with the header precompiled, most of the
# build time of this target (docs/build.md). Compiled as a few unity batches instead of 26 files,
# that cost is paid a few times.
set_target_properties(rigflow PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 9)
add_subdirectory(mpi)

# `rigflow --version`: the project version and the git revision of the tree it was built from,
# refreshed at every build (the target always runs; the header changes only with the revision).
set(RIGFLOW_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.h)
add_custom_target(rigflow_git_revision
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${RIGFLOW_REVISION_HEADER}
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_revision.cmake
                  BYPRODUCTS ${RIGFLOW_REVISION_HEADER}
                  COMMENT "git revision for rigflow --version")
add_dependencies(rigflow rigflow_git_revision)
target_include_directories(rigflow PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(rigflow PRIVATE RIGFLOW_VERSION="${PROJECT_VERSION}")
