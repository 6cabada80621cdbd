# fdir_cli: the command line of every binary (CLI11, strict numbers, --version, exit statuses);
# no DDS, so the tools without a participant (fdir_design, scenario_check, hls_baseline, the
# benchmarks) use it too. fdir_runtime: what every process main of a run shares (the shared
# flags, the process main, shutdown on signals).
configure_file(include/fdir/runtime/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fdir/version.h @ONLY)
add_library(fdir_cli STATIC src/cli.cc)
target_include_directories(fdir_cli PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fdir_cli PUBLIC CLI11::CLI11)

add_library(fdir_runtime STATIC src/process_options.cc src/process_main.cc src/shutdown.cc src/startup_failure.cc
            src/process_usage.cc src/hop_times.cc)
target_include_directories(fdir_runtime PUBLIC include)
target_link_libraries(fdir_runtime PUBLIC fdir_cli fdir_scenario fdir_transport spdlog::spdlog)

# The wire codes and FDIR/fault-log packing (wire_codec.h) and the vector
# conversions: no DDS, shared by the process nodes and the pure libraries.
add_library(fdir_wire STATIC src/wire_codec.cc)
target_include_directories(fdir_wire PUBLIC include)
target_link_libraries(fdir_wire PUBLIC fdir_messages fdir_scenario fdir_fdi fdir_supervisor_free)
target_link_libraries(fdir_runtime PUBLIC fdir_wire)
