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
include(GNUInstallDirs)  # bin, lib, include, share of `cmake --install` (packaging at the end)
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
add_subdirectory(tools/domain_runs)
add_subdirectory(tests)
add_subdirectory(fuzz)
add_subdirectory(bench)

# --- Packaging: `cmake --install build --prefix P` -------------------------------------------------
# P/bin: the processes and tools (their own install() rules); P/share/fdir-team: VERSION, the shipped
# scenarios and the launch scripts with their python harness (the installed run_scenario finds P/bin
# through launch_scripts/fdir_install.json); P/include/fdir_team and P/lib: the design library
# (supervisor_free) and the FDI library (fdi), with the CMake package fdir_team
# (find_package(fdir_team) -> fdir_team::supervisor_free, fdir_team::fdi). tests/install checks it.
include(CMakePackageConfigHelpers)
set(FDIR_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/fdir-team)
set(FDIR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fdir_team)
install(FILES VERSION LICENSE CHANGELOG.md README.md DESTINATION ${FDIR_SHARE_DIR})
install(DIRECTORY scenarios DESTINATION ${FDIR_SHARE_DIR})
install(PROGRAMS launch_scripts/run_scenario launch_scripts/reproduce_ch3 launch_scripts/reproduce_ch4
                 launch_scripts/reproduce_ch5 launch_scripts/reproduce_ch6 launch_scripts/make_security
        DESTINATION ${FDIR_SHARE_DIR}/launch_scripts)
install(FILES launch_scripts/fdir_cli.py launch_scripts/repro_common.py launch_scripts/ch3_suite.py launch_scripts/ch5_suite.py
        DESTINATION ${FDIR_SHARE_DIR}/launch_scripts)
# Where the installed scripts find the binaries, relative to their own folder.
file(RELATIVE_PATH _fdir_bin_from_scripts /${FDIR_SHARE_DIR}/launch_scripts /${CMAKE_INSTALL_BINDIR})
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fdir_install.json CONTENT "{\"bin\": \"${_fdir_bin_from_scripts}\"}\n")
install(FILES ${CMAKE_BINARY_DIR}/fdir_install.json DESTINATION ${FDIR_SHARE_DIR}/launch_scripts)
# P/bin/run_scenario: a link to the installed script (python resolves it to find the harness beside it).
file(RELATIVE_PATH _fdir_scripts_from_bin /${CMAKE_INSTALL_BINDIR} /${FDIR_SHARE_DIR}/launch_scripts)
install(CODE "file(CREATE_LINK ${_fdir_scripts_from_bin}/run_scenario \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/run_scenario\" SYMBOLIC)")

install(TARGETS fdir_supervisor_free fdir_fdi EXPORT fdir_teamTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY supervisor_free/include/supervisor_free fdi/include/fdi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdir_team)
install(EXPORT fdir_teamTargets NAMESPACE fdir_team:: DESTINATION ${FDIR_CMAKE_DIR})
configure_package_config_file(cmake/fdir_teamConfig.cmake.in ${CMAKE_BINARY_DIR}/fdir_teamConfig.cmake
                              INSTALL_DESTINATION ${FDIR_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_BINDIR FDIR_SHARE_DIR)
# 0.x: a minor release may change the designs' interfaces.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/fdir_teamConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/fdir_teamConfig.cmake ${CMAKE_BINARY_DIR}/fdir_teamConfigVersion.cmake
        DESTINATION ${FDIR_CMAKE_DIR})
