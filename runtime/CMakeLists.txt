# What every process main shares: flags, shutdown on signals.
add_library(fdir_runtime STATIC src/process_options.cc src/process_main.cc src/shutdown.cc src/startup_failure.cc)
target_include_directories(fdir_runtime PUBLIC include)
target_link_libraries(fdir_runtime PUBLIC fdir_scenario fdir_transport spdlog::spdlog)

# The wire codes and FDIR/fault-log packing (wire_codec.h) and the vector
# conversions: no DDS, shared by the process nodes and the pure libraries.
add_library(fdir_wire STATIC src/wire_codec.cc)
target_include_directories(fdir_wire PUBLIC include)
target_link_libraries(fdir_wire PUBLIC fdir_messages fdir_scenario fdir_fdi fdir_supervisor_free)
target_link_libraries(fdir_runtime PUBLIC fdir_wire)
