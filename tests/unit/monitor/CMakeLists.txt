add_executable(monitor_test team_verification_test.cc gnuplot_test.cc run_record_test.cc run_stream_test.cc)
target_link_libraries(monitor_test PRIVATE fdir_monitor GTest::gtest_main)
target_compile_definitions(monitor_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(monitor_test)
