# The centralized HLS baseline: library tests, and the hls_baseline binary's exit codes and summary.
include(GoogleTest)
add_executable(baseline_test central_supervisor_test.cc)
target_link_libraries(baseline_test PRIVATE fdir_baseline GTest::gtest_main)
target_compile_definitions(baseline_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(baseline_test DISCOVERY_TIMEOUT 60)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME hls_baseline.cli
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh $<TARGET_FILE:hls_baseline>
                 ${PROJECT_SOURCE_DIR}/scenarios ${Python3_EXECUTABLE})
