# graph_switch: the operator's CLI that publishes one GraphSwitchCommand.
add_library(fdir_graph_switch_request STATIC graph_switch_request.cc)
target_include_directories(fdir_graph_switch_request PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdir_graph_switch_request PUBLIC fdir_runtime)

add_executable(graph_switch main.cc)
target_link_libraries(graph_switch PRIVATE fdir_graph_switch_request)
install(TARGETS graph_switch)
