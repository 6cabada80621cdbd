add_executable(agent_test consensus_controller_test.cc neighbour_set_tracker_test.cc)
target_link_libraries(agent_test PRIVATE fdir_agent fdir_plant GTest::gtest_main)
target_compile_definitions(agent_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(agent_test)
