# Transport tests. Every test uses its own DDS domain (ids 150..199, see
# test_support.h) so that tests running in parallel never hear each other.
include(GoogleTest)

add_executable(transport_echo echo_main.cc)
target_link_libraries(transport_echo PRIVATE fdir_transport fdir_cli)

add_executable(transport_discovery_check discovery_check.cc)
target_link_libraries(transport_discovery_check PRIVATE fdir_transport fdir_cli)

add_executable(transport_unit_tests
  message_samples.cc
  options_test.cc
  roundtrip_test.cc
  wakeup_test.cc
  cross_process_test.cc
  text_field_test.cc)
target_link_libraries(transport_unit_tests PRIVATE fdir_transport GTest::gtest_main)
target_compile_definitions(transport_unit_tests PRIVATE
  FDIR_TRANSPORT_ECHO_PATH="$<TARGET_FILE:transport_echo>")
add_dependencies(transport_unit_tests transport_echo)
gtest_discover_tests(transport_unit_tests
  DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 120 LABELS "transport")

# A small mixed team across processes (the 40-process check is run by hand:
# run_discovery_check.sh <tool> 180 20 20).
add_test(NAME transport_discovery_check_mixed
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_discovery_check.sh
          $<TARGET_FILE:transport_discovery_check> 175 2 2 60)
set_tests_properties(transport_discovery_check_mixed PROPERTIES TIMEOUT 90 LABELS "transport")
