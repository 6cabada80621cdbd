# Unit tests of the fdir_design tool library, and one test of the real binary.
include(GoogleTest)
add_executable(fdir_design_test fdir_design_test.cc)
target_link_libraries(fdir_design_test PRIVATE fdir_design_lib GTest::gtest_main)
target_compile_definitions(fdir_design_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(fdir_design_test DISCOVERY_TIMEOUT 60)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME fdir_design.cli
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh $<TARGET_FILE:fdir_design>
                 ${PROJECT_SOURCE_DIR}/scenarios ${Python3_EXECUTABLE})

# Chapter 4 (design.method ch4_hinf) through the tool library.
add_executable(fdir_design_ch4_test ch4_design_test.cc)
target_link_libraries(fdir_design_ch4_test PRIVATE fdir_design_lib GTest::gtest_main)
target_compile_definitions(fdir_design_ch4_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(fdir_design_ch4_test DISCOVERY_TIMEOUT 60)
# Chapter 6 (method ch6_output_regulation) through the tool library.
add_executable(ch6_design_test ch6_design_test.cc)
target_link_libraries(ch6_design_test PRIVATE fdir_design_lib GTest::gtest_main)
target_compile_definitions(ch6_design_test PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(ch6_design_test DISCOVERY_TIMEOUT 60)
