add_executable(fdi_test oracle_fdi_test.cc)
target_link_libraries(fdi_test PRIVATE fdir_fdi GTest::gtest_main)
gtest_discover_tests(fdi_test)
