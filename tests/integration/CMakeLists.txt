# Distributed integration tests: real processes on loopback through
# launch_scripts/run_scenario. Each test gets its own DDS domain id (the second
# argument) so that tests running in parallel never hear each other.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(_domain 40)
foreach(name leader_follower_consensus lockstep_determinism backends_agree lost_vehicle leaderless_consensus
             realtime_mode bad_input online_reconfiguration fault_commands graph_switching graph_switch_reject
             estimator_fdi ch3_oracle_ordering ch5_oracle_ordering startup_failure ch6_regulation)
  add_test(NAME integration.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py ${_domain})
  set_tests_properties(integration.${name} PROPERTIES
    ENVIRONMENT "FDIR_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
    TIMEOUT 900
    LABELS integration
    RUN_SERIAL TRUE)
  math(EXPR _domain "${_domain} + 1")
endforeach()
