# agent/: what one vehicle's process does, split by concern.
#   fdir_agent       (no DDS) the vehicle laws (one per role and method, src/laws/),
#                    the fault monitors (estimator FDI, oracle), the step inbox and
#                    its lockstep barrier, the start-up gain design.
#   fdir_agent_node  the endpoints, handshake and step loop over the transport.
#   auv_agent        the process main.
find_package(fmt REQUIRED)
add_library(fdir_agent STATIC
  src/consensus_controller.cc
  src/gain_designer.cc
  src/neighbour_set_tracker.cc
  src/switched_controller.cc
  src/step_inbox.cc
  src/rejoin_state.cc
  src/fault_monitor.cc
  src/fdi_worker.cc
  src/vehicle_law.cc
  src/laws/leader_law.cc
  src/laws/ch3_follower_law.cc
  src/laws/ch4_follower_law.cc
  src/laws/ch4_leader_law.cc
  src/laws/ch5_follower_law.cc
  src/laws/ch6_regulation_law.cc
  src/laws/ch6_exo_law.cc)
target_include_directories(fdir_agent PUBLIC include)
target_link_libraries(fdir_agent PUBLIC Eigen3::Eigen fdir_messages fdir_scenario fdir_supervisor_free fdir_fdi fdir_wire
                      fdir_design_store PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

add_library(fdir_agent_node STATIC src/agent_node.cc src/exo_node.cc src/team_cert_session.cc)
target_link_libraries(fdir_agent_node PUBLIC fdir_agent fdir_runtime)

add_executable(auv_agent src/main.cc)
target_link_libraries(auv_agent PRIVATE fdir_agent_node)
install(TARGETS auv_agent)
