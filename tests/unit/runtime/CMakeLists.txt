# The command-line helpers (runtime/cli.h) and the shared flags (runtime/process_options.h):
# parsing only, no participant is created.
add_executable(runtime_cli_test cli_test.cc)
target_link_libraries(runtime_cli_test PRIVATE fdir_runtime GTest::gtest_main)
gtest_discover_tests(runtime_cli_test)

# The step-loop CPU and context switches and the hop records every process gives bench/step_bench.
add_executable(process_usage_test process_usage_test.cc hop_times_test.cc)
target_link_libraries(process_usage_test PRIVATE fdir_runtime GTest::gtest_main)
gtest_discover_tests(process_usage_test)

# The operator's request/reply (runtime/operator_request.h) over both backends: DDS domains 198-199.
add_executable(runtime_operator_request_test operator_request_test.cc)
target_link_libraries(runtime_operator_request_test PRIVATE fdir_runtime fdir_transport GTest::gtest_main)
gtest_discover_tests(runtime_operator_request_test PROPERTIES TIMEOUT 120 LABELS "transport")
