add_executable(agent_test consensus_controller_test.cc neighbour_set_tracker_test.cc step_inbox_test.cc)
target_link_libraries(agent_test PRIVATE fdir_agent fdir_plant GTest::gtest_main)
target_sources(agent_test PRIVATE switched_controller_test.cc fault_monitor_test.cc fdi_worker_test.cc rejoin_state_test.cc)
target_compile_definitions(agent_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(agent_test)

# The chapter-4 vehicle law in an in-process lockstep team (section-4.3 scenarios).
add_executable(ch4_follower_law_test ch4_follower_law_test.cc)
target_link_libraries(ch4_follower_law_test PRIVATE fdir_agent GTest::gtest_main)
target_compile_definitions(ch4_follower_law_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(ch4_follower_law_test)
# The chapter-6 vehicle law through the VehicleLaw interface (no DDS).
add_executable(ch6_regulation_law_test ch6_regulation_law_test.cc)
target_link_libraries(ch6_regulation_law_test PRIVATE fdir_agent GTest::gtest_main)
target_compile_definitions(ch6_regulation_law_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(ch6_regulation_law_test)
# The chapter-3 law's Design / Adopt halves and its actuator-limit rule (team certificate, issue 14).
add_executable(ch3_follower_law_test ch3_follower_law_test.cc)
target_link_libraries(ch3_follower_law_test PRIVATE fdir_agent GTest::gtest_main)
target_compile_definitions(ch3_follower_law_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(ch3_follower_law_test)
