# The graph_switcher: what it publishes is computed in fdir_graph_schedule (no DDS);
# the node and the process sit over it.
add_library(fdir_graph_schedule STATIC src/graph_schedule.cc)
target_include_directories(fdir_graph_schedule PUBLIC include)
target_link_libraries(fdir_graph_schedule PUBLIC fdir_scenario fdir_messages)

add_library(fdir_graph_switcher_node STATIC src/graph_switcher_node.cc)
target_link_libraries(fdir_graph_switcher_node PUBLIC fdir_graph_schedule fdir_runtime PRIVATE spdlog::spdlog)

add_executable(graph_switcher src/main.cc)
target_link_libraries(graph_switcher PRIVATE fdir_graph_switcher_node)
install(TARGETS graph_switcher)
