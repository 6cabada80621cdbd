# Unit tests (GoogleTest) per library, and distributed integration tests that
# launch the real processes on localhost through launch_scripts/run_scenario.
include(GoogleTest)

foreach(dir unit/supervisor_free unit/transport unit/scenario unit/sim_plant unit/agent unit/monitor unit/fdi unit/fdir_design unit/baseline unit/security integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
