# Control laws and start-up design (no DDS), the agent node and the auv_agent process.
add_library(fdir_agent STATIC src/consensus_controller.cc src/gain_designer.cc src/neighbour_set_tracker.cc)
# The message structs only (plain C++, no DDS): the tracker is fed transport::NeighbourSet.
target_include_directories(fdir_agent PUBLIC include $<TARGET_PROPERTY:fdir_transport,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(fdir_agent PUBLIC Eigen3::Eigen fdir_scenario fdir_supervisor_free fdir_fdi)
target_sources(fdir_agent PRIVATE src/switched_controller.cc)

add_library(fdir_agent_node STATIC src/agent_node.cc)
target_link_libraries(fdir_agent_node PUBLIC fdir_agent fdir_runtime fdir_design_store)

add_executable(auv_agent src/main.cc)
target_link_libraries(auv_agent PRIVATE fdir_agent_node)
install(TARGETS auv_agent)
