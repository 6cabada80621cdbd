# What every process main shares: flags, shutdown on signals.
add_library(fdir_runtime STATIC src/process_options.cc src/process_main.cc src/shutdown.cc)
target_include_directories(fdir_runtime PUBLIC include)
target_link_libraries(fdir_runtime PUBLIC fdir_scenario fdir_transport spdlog::spdlog)
