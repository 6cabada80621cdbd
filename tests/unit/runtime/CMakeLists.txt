# The command-line helpers (runtime/cli.h) and the shared flags (runtime/process_options.h):
# parsing only, no participant is created.
add_executable(runtime_cli_test cli_test.cc)
target_link_libraries(runtime_cli_test PRIVATE fdir_runtime GTest::gtest_main)
gtest_discover_tests(runtime_cli_test)
