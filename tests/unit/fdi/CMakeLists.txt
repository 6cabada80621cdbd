# The closed-loop simulation shared by fdi_test and bench/fdi_bench.
add_library(fdi_closed_loop_sim STATIC closed_loop_sim.cc)
target_include_directories(fdi_closed_loop_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_closed_loop_sim PUBLIC fdir_fdi)

add_executable(fdi_test oracle_fdi_test.cc estimator_fdi_test.cc set_estimator_fdi_test.cc)
target_link_libraries(fdi_test PRIVATE fdir_fdi fdi_closed_loop_sim GTest::gtest_main)
gtest_discover_tests(fdi_test)

# The exact products of the detectors' loops (an internal header of fdir_fdi) against Eigen, bit for bit.
add_executable(fdi_exact_products_test exact_products_test.cc)
target_include_directories(fdi_exact_products_test PRIVATE ${PROJECT_SOURCE_DIR}/fdi/src)
target_link_libraries(fdi_exact_products_test PRIVATE Eigen3::Eigen GTest::gtest_main)
gtest_discover_tests(fdi_exact_products_test)
