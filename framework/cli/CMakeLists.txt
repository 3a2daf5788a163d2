# The `rigflow` command-line tool.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(rigflow ${CLI_SOURCES})
target_compile_options(rigflow PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(rigflow PRIVATE rigflow_blocks rigflow_plot rigflow_hwio rigflow_monitor CLI11::CLI11)
target_link_libraries(rigflow PRIVATE rigflow_draw)  # rigflow draw (Graphviz)
set_target_properties(rigflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_subdirectory(mpi)
