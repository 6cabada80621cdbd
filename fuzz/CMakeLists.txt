# libFuzzer targets for every decoder of untrusted input (issue 13): the scenario loader, the design
# store's reader, the plant's FaultCommand and Command checks, the graph_switcher's GraphSwitchCommand
# check and fdir_design's argument and --fault parsers.
#
# * FDIR_FUZZ=ON (clang++ only, see launch_scripts/fuzz): fuzz_<name>, instrumented libFuzzer binaries.
# * Ordinary builds: fuzz_<name>_replay runs the seeds (fuzz/corpus/<name>) and every crash found so far
#   (fuzz/regressions/<name>) through the same target as a test (fuzz.replay.<name>), and fuzz.smoke
#   builds the FDIR_FUZZ binaries with clang and fuzzes each for a few seconds.
set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                -gline-tables-only)
if(FDIR_FUZZ)
  # The libraries that decode untrusted input get coverage and sanitizers; the math below them
  # (supervisor_free) is built plain, which keeps the fuzz build affordable.
  foreach(lib fdir_scenario fdir_design_store fdir_plant fdir_wire fdir_graph_schedule fdir_design_lib)
    set_property(TARGET ${lib} APPEND PROPERTY COMPILE_OPTIONS ${_fuzz_flags})
  endforeach()
endif()

function(fdir_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  if(FDIR_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cc ${F_SOURCES})
    target_compile_options(${target} PRIVATE ${_fuzz_flags})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} fuzz_${name}.cc replay_main.cc ${F_SOURCES})
    target_link_libraries(${target} PRIVATE fdir_cli)
    set(_inputs ${_fuzz_dir}/corpus/${name})
    if(EXISTS ${_fuzz_dir}/regressions/${name})
      list(APPEND _inputs ${_fuzz_dir}/regressions/${name})
    endif()
    add_test(NAME fuzz.replay.${name} COMMAND ${target} ${_inputs})
  endif()
  target_include_directories(${target} PRIVATE ${_fuzz_dir} ${F_INCLUDES})
  target_link_libraries(${target} PRIVATE ${F_LIBS})
  target_compile_definitions(${target} PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endfunction()

fdir_fuzz_target(scenario LIBS fdir_scenario)
fdir_fuzz_target(design_file LIBS fdir_design_store)
# No DDS library is linked: the message structs (fdir_messages) and the wire codec (fdir_wire) only.
fdir_fuzz_target(plant_messages LIBS fdir_plant fdir_wire)
fdir_fuzz_target(graph_switch LIBS fdir_graph_schedule)
fdir_fuzz_target(fault_spec LIBS fdir_design_lib)

if(NOT FDIR_FUZZ)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME fuzz.smoke
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/launch_scripts/fuzz --seconds 5
                   --build ${CMAKE_BINARY_DIR}/fuzz-build)
  set_tests_properties(fuzz.smoke PROPERTIES TIMEOUT 2400 LABELS fuzz RUN_SERIAL TRUE)
endif()
