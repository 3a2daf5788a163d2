# Small programs showing the C++ API (see examples/README.md).

# custom_block: a user-defined block type registered from C++ and used from YAML.
add_executable(custom_block_example custom_block/main.cc)
target_compile_options(custom_block_example PRIVATE ${RIGFLOW_WARNINGS})
target_compile_definitions(custom_block_example PRIVATE CUSTOM_BLOCK_DIR="${CMAKE_CURRENT_SOURCE_DIR}/custom_block")
target_link_libraries(custom_block_example PRIVATE rigflow_blocks)
set_target_properties(custom_block_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)

# tests/examples/ runs the example binaries, so building the tests builds them first. The test
# targets are defined after this directory, hence the deferred call at the end of the top level.
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR}
               CALL add_dependencies rigflow_test_support custom_block_example)

# figures: the papers' figures drawn from what the rigflow commands write (`make figures`,
# examples/figures/README.md). Guarded: the plot library is what draws them.
if(TARGET rigflow_plot)
  add_executable(figure_maker figures/figure_maker.cc figures/figure_data.cc)
  target_compile_options(figure_maker PRIVATE ${RIGFLOW_WARNINGS})
  target_link_libraries(figure_maker PRIVATE rigflow_plot)
  set_target_properties(figure_maker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR}
                 CALL add_dependencies rigflow_test_support figure_maker)
endif()
