# rigflow_monitor: the live monitor of `rigflow rt --monitor` (Qt WebSockets + Qt HTTP server).
find_package(Qt6 REQUIRED COMPONENTS Core Network WebSockets HttpServer)
add_library(rigflow_monitor STATIC monitor_channel.cc monitor_server.cc monitor_session.cc)
# The page is an ordinary HTML file compiled in as a Qt resource (:/rigflow/monitor_page.html);
# for a static library Qt links the resource's object file into whatever links rigflow_monitor.
qt_add_resources(rigflow_monitor monitor_page PREFIX /rigflow FILES monitor_page.html)
target_compile_options(rigflow_monitor PRIVATE ${RIGFLOW_WARNINGS})
target_compile_definitions(rigflow_monitor PRIVATE QT_NO_KEYWORDS)  # Frame::signals is not a Qt keyword
target_link_libraries(rigflow_monitor PUBLIC rigflow_framework rigflow_blocks
                      Qt6::Core Qt6::Network Qt6::WebSockets Qt6::HttpServer)
