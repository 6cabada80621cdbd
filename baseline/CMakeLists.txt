# The centralized high-level-supervisor (HLS) comparison baseline of thesis §3.3.3 (last column of
# Table 3.1). Deliberately outside the supervisor-free runtime: no DDS, no agent processes. One
# simulator receives every vehicle's (oracle) FDI data and re-designs all gains centrally by LQR on
# the whole team's error dynamics. fdir_baseline is pure (no I/O); hls_baseline is the thin CLI.
add_library(fdir_baseline STATIC src/central_supervisor.cc src/central_simulation.cc)
target_include_directories(fdir_baseline PUBLIC include)
target_link_libraries(fdir_baseline PUBLIC Eigen3::Eigen fdir_scenario fdir_supervisor_free fdir_plant fdir_agent fdir_fdi)

add_executable(hls_baseline src/main.cc)
target_link_libraries(hls_baseline PRIVATE fdir_baseline fdir_cli nlohmann_json::nlohmann_json)
install(TARGETS hls_baseline)
