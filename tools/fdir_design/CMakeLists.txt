# fdir_design: the design library as a command-line tool (healthy design, reconfiguration after
# actuator faults). Parsing and reporting live in fdir_design_lib so the unit tests call them directly.
add_library(fdir_design_lib STATIC src/design_request.cc src/design_report.cc src/ch4_report.cc src/ch6_design.cc)
target_include_directories(fdir_design_lib PUBLIC include)
target_link_libraries(fdir_design_lib PUBLIC fdir_cli fdir_scenario fdir_supervisor_free fdir_design_store nlohmann_json::nlohmann_json)

add_executable(fdir_design src/main.cc)
target_link_libraries(fdir_design PRIVATE fdir_design_lib)
install(TARGETS fdir_design)
