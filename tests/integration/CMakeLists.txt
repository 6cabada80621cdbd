# Distributed integration tests: real processes on loopback through
# launch_scripts/run_scenario. Each test gets its own DDS domain id (the second
# argument) so that tests running in parallel never hear each other. Two build
# trees testing on one machine at once need disjoint ranges: give each its own
# FDIR_TEST_DOMAIN_BASE (the ids run upward from it, one per test).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(FDIR_TEST_DOMAIN_BASE 40 CACHE STRING "first DDS domain id of the integration tests")
set(_domain ${FDIR_TEST_DOMAIN_BASE})
foreach(name leader_follower_consensus lockstep_determinism backends_agree lost_vehicle leaderless_consensus
             realtime_mode bad_input online_reconfiguration fault_commands graph_switching graph_switch_reject
             estimator_fdi ch3_oracle_ordering ch5_oracle_ordering startup_failure scenario_injection
             design_file_containment neighbour_subscriptions ch4_recovery ch4_lockstep_determinism ch6_regulation
             ch6_mixed_dimensions killed_monitor topic_tool interrupt operator_switch_confirmed two_runs_one_domain
             killed_plant ros2_naming ch4_own_fdi team_certificate team_certificate_lost
             slow_discovery lossy_links stalled_agent dead_switcher every_actuator_lost
             lost_neighbour_topology ch4_independent_check team_cooperative restarted_agent
             team_same_step restarted_switching restarted_exo team_limits team_cert_restart restarted_oracle)
  add_test(NAME integration.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py ${_domain})
  set_tests_properties(integration.${name} PROPERTIES
    ENVIRONMENT "FDIR_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
    TIMEOUT 900
    LABELS integration
    RUN_SERIAL TRUE)
  math(EXPR _domain "${_domain} + 1")
endforeach()
# Network-namespace tests need root and /dev/net/tun; without them they exit 77.
set_tests_properties(integration.slow_discovery integration.lossy_links PROPERTIES SKIP_RETURN_CODE 77)

# Secure mode (issue 13) on each vendor; fdir_forge is the attacker.
foreach(dds cyclone fast)  # mixed: see README, Secure mode
  add_test(NAME integration.secure_mode_${dds}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_secure_mode.py ${_domain} ${dds})
  set_tests_properties(integration.secure_mode_${dds} PROPERTIES
    ENVIRONMENT "FDIR_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
    TIMEOUT 900
    LABELS integration
    RUN_SERIAL TRUE)
  math(EXPR _domain "${_domain} + 1")
endforeach()

# The attacker of the secure-mode tests (forged run status and vehicle states).
add_executable(fdir_forge forge_main.cc)
target_link_libraries(fdir_forge PRIVATE fdir_runtime)
