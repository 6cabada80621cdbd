add_executable(scenario_test scenario_test.cc switching_topology_test.cc input_limits_test.cc)
target_link_libraries(scenario_test PRIVATE fdir_scenario GTest::gtest_main)
target_compile_definitions(scenario_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(scenario_test)

# The graph_switcher's pure part (schedule, seqs, switch validation): it reads scenarios only.
add_executable(graph_schedule_test graph_schedule_test.cc)
target_link_libraries(graph_schedule_test PRIVATE fdir_graph_schedule GTest::gtest_main)
target_compile_definitions(graph_schedule_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(graph_schedule_test)

# Chapter-4 scenarios (design.method ch4_hinf).
add_executable(ch4_scenario_test ch4_scenario_test.cc)
target_link_libraries(ch4_scenario_test PRIVATE fdir_scenario GTest::gtest_main)
target_compile_definitions(ch4_scenario_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(ch4_scenario_test)
# Chapter-6 scenarios (exo-system, heterogeneous vehicles, design.ch6).
add_executable(ch6_scenario_test ch6_scenario_test.cc)
target_link_libraries(ch6_scenario_test PRIVATE fdir_scenario GTest::gtest_main)
target_compile_definitions(ch6_scenario_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(ch6_scenario_test)
