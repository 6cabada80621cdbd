# Unit tests of supervisor_free (GoogleTest).
include(GoogleTest)
add_executable(supervisor_free_tests
  case_study.h
  graph_test.cc
  riccati_test.cc
  certification_test.cc
  consensus_gain_test.cc
  sdp_test.cc
  healthy_design_test.cc
  reconfiguration_test.cc
  case_study_ch5.h
  switching_test.cc
)
find_package(Threads REQUIRED)
target_link_libraries(supervisor_free_tests PRIVATE fdir_supervisor_free GTest::gtest_main Threads::Threads)
gtest_discover_tests(supervisor_free_tests DISCOVERY_TIMEOUT 60)

# design_store (chapter-5 design files): separate binary, it links the I/O library.
if(TARGET fdir_design_store)
  add_executable(design_store_tests design_store_test.cc)
  target_link_libraries(design_store_tests PRIVATE fdir_design_store GTest::gtest_main)
  gtest_discover_tests(design_store_tests DISCOVERY_TIMEOUT 60)
endif()

# Chapter 4 (docs/design/ch4.md): subspaces, healthy design H1-H8, reconfiguration R1-R10, Cases I-V.
add_executable(supervisor_free_ch4_tests
  case_study_ch4.h
  subspace_test.cc
  hinf_consensus_test.cc
  hinf_reconfiguration_test.cc
  actuator_sets_test.cc
)
target_link_libraries(supervisor_free_ch4_tests PRIVATE fdir_supervisor_free GTest::gtest_main)
gtest_discover_tests(supervisor_free_ch4_tests DISCOVERY_TIMEOUT 60)
# Chapter 6 (output regulation of a heterogeneous team): its own binary.
add_executable(output_regulation_tests output_regulation_test.cc ch6_closed_loop_test.cc case_study_ch6.h)
target_link_libraries(output_regulation_tests PRIVATE fdir_supervisor_free GTest::gtest_main)
gtest_discover_tests(output_regulation_tests DISCOVERY_TIMEOUT 60)

# Issue 14: the team certificate computed by the team (distributed Arnoldi, propose/verify/commit).
add_executable(team_certificate_tests team_certificate_test.cc case_study.h)
target_link_libraries(team_certificate_tests PRIVATE fdir_supervisor_free GTest::gtest_main)
gtest_discover_tests(team_certificate_tests DISCOVERY_TIMEOUT 60)
