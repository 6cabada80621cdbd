# Unit tests (GoogleTest) per library, and distributed integration tests that
# launch the real processes on localhost through launch_scripts/run_scenario.
include(GoogleTest)
# Listing a test binary's tests at build time may take more than the default 5 s on a loaded machine.
set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_TIMEOUT 60)

foreach(dir unit/supervisor_free unit/transport unit/runtime unit/scenario unit/sim_plant unit/agent unit/monitor unit/fdi unit/fdir_design unit/baseline unit/security integration ros2)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Documentation: every design-note reference in a tracked file resolves inside the repository
# (docs/README.md). Needs only Python and git.
add_test(NAME docs.references
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_references.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.references PROPERTIES LABELS docs TIMEOUT 60)

# Every binary in build/bin and every launch script: --help, --version (one version), malformed
# numbers and unused flags refused with exit 2 (tests/cli/test_command_lines.py). Starts no team.
add_test(NAME cli.command_lines
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_command_lines.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cli.command_lines PROPERTIES TIMEOUT 300 LABELS cli)

# The reproduce_* suites' [k/N], time left and --resume (launch_scripts/repro_common.py Suite), with
# stand-in runs. Starts no team.
add_test(NAME cli.suite_resume
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_suite_resume.py)
set_tests_properties(cli.suite_resume PROPERTIES TIMEOUT 60 LABELS cli)

# cmake --install into a temporary prefix, a project of its own built with find_package(fdir_team)
# calling a design, and the installed launch scripts finding the installed binaries.
# Needs every installed target built (a full build).
add_test(NAME install.find_package
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.py ${CMAKE_BINARY_DIR}
                 ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER})
set_tests_properties(install.find_package PROPERTIES TIMEOUT 300 LABELS install)

# run_scenario's closing line without J, harness.read_trajectory of a team of mixed sizes. No team.
add_test(NAME cli.launcher_helpers
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_launcher_helpers.py)
set_tests_properties(cli.launcher_helpers PROPERTIES TIMEOUT 60 LABELS cli)
