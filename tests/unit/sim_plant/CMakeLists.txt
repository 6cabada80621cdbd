add_executable(sim_plant_test discretization_test.cc team_plant_test.cc realtime_schedule_test.cc)
target_link_libraries(sim_plant_test PRIVATE fdir_plant GTest::gtest_main)
target_compile_definitions(sim_plant_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(sim_plant_test)
