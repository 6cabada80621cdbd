cmake_minimum_required(VERSION 3.22)
project(fdir_team LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
# Every process lands in <build>/bin, where launch_scripts/run_scenario looks first.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(GTest REQUIRED)

enable_testing()

# Libraries first (math free of I/O and DDS), then the processes over them.
add_subdirectory(supervisor_free)
# fdi/ (the FDI module) joins the build with its first sources.
add_subdirectory(idl)
add_subdirectory(transport)
add_subdirectory(scenario)
add_subdirectory(runtime)
add_subdirectory(sim_plant)
add_subdirectory(agent)
add_subdirectory(monitor)
add_subdirectory(tools/fdir_design)
add_subdirectory(tests)
add_subdirectory(bench)
