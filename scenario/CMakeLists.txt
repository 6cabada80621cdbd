# Scenario files: parsing and validation (reads files; no DDS).
add_library(fdir_scenario STATIC src/scenario.cc src/scenario_loader.cc src/ch4_inputs.cc src/graph_checks.cc src/ch6_problem.cc)
target_include_directories(fdir_scenario PUBLIC include)
target_link_libraries(fdir_scenario PUBLIC Eigen3::Eigen fdir_supervisor_free PRIVATE yaml-cpp)

add_executable(scenario_check apps/scenario_check.cc)
target_link_libraries(scenario_check PRIVATE fdir_scenario fdir_cli nlohmann_json::nlohmann_json)
install(TARGETS scenario_check)
