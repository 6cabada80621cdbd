# Run recording and results (figures are pure; the writer does the I/O), and the team_monitor process.
add_library(fdir_monitor STATIC src/run_record.cc src/team_verification.cc src/results_writer.cc)
target_include_directories(fdir_monitor PUBLIC include)
target_link_libraries(fdir_monitor PUBLIC fdir_scenario fdir_messages fdir_supervisor_free fdir_wire PRIVATE nlohmann_json::nlohmann_json)

add_library(fdir_monitor_node STATIC src/monitor_node.cc)
target_link_libraries(fdir_monitor_node PUBLIC fdir_monitor fdir_runtime)

add_executable(team_monitor src/main.cc)
target_link_libraries(team_monitor PRIVATE fdir_monitor_node)
install(TARGETS team_monitor)
