# design_store: save / load a chapter-5 off-line design (Q1 or C1) with a hash of its inputs, so a
# stale file (inputs changed since it was computed) is refused. I/O lives here, not in supervisor_free.
add_library(fdir_design_store STATIC src/design_store.cc src/scenario_inputs.cc)
target_include_directories(fdir_design_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(fdir_design_store PUBLIC cxx_std_20)
target_link_libraries(fdir_design_store PUBLIC fdir_supervisor_free fdir_scenario PRIVATE nlohmann_json::nlohmann_json)
