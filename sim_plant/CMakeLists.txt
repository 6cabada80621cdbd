# Plant physics (no DDS) and the sim_plant process over it.
add_library(fdir_plant STATIC src/discretization.cc src/actuators.cc src/team_plant.cc src/fault_validation.cc)
target_include_directories(fdir_plant PUBLIC include)
target_link_libraries(fdir_plant PUBLIC Eigen3::Eigen fdir_scenario fdir_supervisor_free)

add_library(fdir_plant_node STATIC src/plant_node.cc)
target_link_libraries(fdir_plant_node PUBLIC fdir_plant fdir_runtime)

add_executable(sim_plant src/main.cc)
target_link_libraries(sim_plant PRIVATE fdir_plant_node)
install(TARGETS sim_plant)
