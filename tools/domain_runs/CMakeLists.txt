# domain_runs: which runs of a team are on a DDS domain (run_scenario asks it before it starts one).
add_executable(domain_runs main.cc)
target_link_libraries(domain_runs PRIVATE fdir_runtime)
install(TARGETS domain_runs)
