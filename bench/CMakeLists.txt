# Benchmarks print figures; they are not tests. bench/run_benchmarks runs them all.
add_executable(design_bench design_bench.cc)
target_link_libraries(design_bench PRIVATE fdir_supervisor_free fdir_scenario fdir_cli)
target_compile_definitions(design_bench PRIVATE FDIR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_executable(fdi_bench fdi_bench.cc)
target_link_libraries(fdi_bench PRIVATE fdi_closed_loop_sim fdir_cli)
