cmake_minimum_required(VERSION 3.22)
# The one version of the project: VERSION at the root, read here and by the launch scripts
# (launch_scripts/fdir_cli.py, launch_scripts/build, launch_scripts/install_deps).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION FDIR_VERSION LIMIT_COUNT 1)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION)
project(fdir_team VERSION ${FDIR_VERSION} LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
# FDIR_FUZZ=ON (clang++): the decoders' libraries are instrumented for libFuzzer with ASan and UBSan
# (fuzz/CMakeLists.txt); build only the fuzz_* targets (launch_scripts/fuzz does it).
option(FDIR_FUZZ "build the libFuzzer targets of fuzz/ (clang++ only)" OFF)
if(FDIR_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FDIR_FUZZ=ON needs clang++ (got ${CMAKE_CXX_COMPILER_ID}): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()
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
find_package(CLI11 REQUIRED)

enable_testing()

# Libraries first (math free of I/O and DDS), then the processes over them.
add_subdirectory(supervisor_free)
add_subdirectory(design_store)
add_subdirectory(fdi)
add_subdirectory(idl)
add_subdirectory(transport)
add_subdirectory(scenario)
add_subdirectory(runtime)
add_subdirectory(sim_plant)
add_subdirectory(agent)
add_subdirectory(monitor)
add_subdirectory(graph_switcher)
add_subdirectory(baseline)
add_subdirectory(tools/fdir_design)
add_subdirectory(tools/fault_inject)
add_subdirectory(tools/graph_switch)
add_subdirectory(tools/fdir_topic)
add_subdirectory(tests)
add_subdirectory(fuzz)
add_subdirectory(bench)
