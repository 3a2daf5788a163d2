# rigflow_draw: pictures of diagrams laid out by the Graphviz library. Linked only into the
# rigflow command (and its tests), so the framework itself does not depend on Graphviz.
pkg_check_modules(GRAPHVIZ REQUIRED IMPORTED_TARGET libgvc libcgraph)
add_library(rigflow_draw STATIC picture.cc render.cc)
target_compile_options(rigflow_draw PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(rigflow_draw PUBLIC rigflow_framework PRIVATE PkgConfig::GRAPHVIZ)
