# rigflow_hwio: hardware I/O blocks, transports (serial, UDP), the rig wire protocol.
file(GLOB HWIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(rigflow_hwio SHARED ${HWIO_SOURCES})
target_compile_options(rigflow_hwio PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(rigflow_hwio PUBLIC rigflow_framework rigflow_blocks)
