# The closed-loop simulation shared by fdi_test and bench/fdi_bench.
add_library(fdi_closed_loop_sim STATIC closed_loop_sim.cc)
target_include_directories(fdi_closed_loop_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_closed_loop_sim PUBLIC fdir_fdi)

add_executable(fdi_test oracle_fdi_test.cc estimator_fdi_test.cc set_estimator_fdi_test.cc)
target_link_libraries(fdi_test PRIVATE fdir_fdi fdi_closed_loop_sim GTest::gtest_main)
gtest_discover_tests(fdi_test)

