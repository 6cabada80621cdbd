# Run recording and results (figures are pure; the writer does the I/O), and the team_monitor process.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the scenario in summary.json
add_library(fdir_monitor STATIC src/run_record.cc src/team_verification.cc src/results_writer.cc src/run_stream.cc)
target_include_directories(fdir_monitor PUBLIC include)
target_link_libraries(fdir_monitor PUBLIC fdir_scenario fdir_messages fdir_supervisor_free fdir_wire nlohmann_json::nlohmann_json
                      PRIVATE OpenSSL::Crypto)

add_library(fdir_monitor_node STATIC src/monitor_node.cc)
target_link_libraries(fdir_monitor_node PUBLIC fdir_monitor fdir_runtime)

# The commit of the build, for summary.json (regenerated at every build, rewritten only when it changes).
set(_git_commit_h ${CMAKE_CURRENT_BINARY_DIR}/generated/fdir/git_commit.h)
add_custom_target(fdir_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_git_commit_h} -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
  BYPRODUCTS ${_git_commit_h}
  COMMENT "git commit for summary.json")

add_executable(team_monitor src/main.cc)
target_include_directories(team_monitor PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(team_monitor fdir_git_commit)
target_link_libraries(team_monitor PRIVATE fdir_monitor_node)
install(TARGETS team_monitor)
