# rigflow_blocks: the standard block library, one .h/.cc pair per block.
file(GLOB_RECURSE BLOCK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(rigflow_blocks SHARED ${BLOCK_SOURCES})
target_compile_options(rigflow_blocks PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(rigflow_blocks PUBLIC rigflow_framework)
