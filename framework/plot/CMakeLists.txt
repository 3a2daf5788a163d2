# rigflow_plot: line plots drawn headless with Qt (PNG and SVG), result-file reading for them.
# Only the CLI and the plot tests link it: rigflow_framework and rigflow_blocks stay free of Qt.
file(GLOB PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(rigflow_plot STATIC ${PLOT_SOURCES})
target_compile_options(rigflow_plot PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(rigflow_plot PUBLIC rigflow_framework PRIVATE Qt6::Gui Qt6::Svg)
