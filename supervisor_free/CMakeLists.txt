# supervisor_free: the math of the supervisor-free (distributed) reconfiguration (docs/design/ch3.md, ch5.md, ch6.md).
# Pure library: Eigen + CSDP (Debian libsdp-dev) + LAPACK/BLAS; no I/O, no DDS, no global state.
# Users include "supervisor_free/<name>.h" (include root: supervisor_free/include).

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(LAPACK REQUIRED)  # also finds BLAS; CSDP needs both
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)

add_library(fdir_supervisor_free STATIC
  src/linalg.cc
  src/zero_order_hold.cc
  src/graph.cc
  src/riccati.cc
  src/certification.cc
  src/consensus_gain.cc
  src/sdp.cc
  src/healthy_design.cc
  src/faults.cc
  src/stuck_compensation.cc
  src/reconfiguration_lmi.cc
  src/reconfiguration.cc
  src/switching.cc
  src/quadratic_switching.cc
  src/convex_hull.cc
  src/local_redesign.cc
  src/switching_bounds.cc
  src/subspace.cc
  src/hinf_consensus.cc
  src/hinf_reconfiguration.cc
  src/hinf_analysis.cc
  src/actuator_sets.cc
  src/hinf_set_reconfiguration.cc
  src/output_regulation.cc
  src/output_regulation_loop.cc
  src/output_regulation_mission.cc
  src/team_certificate.cc
)
target_include_directories(fdir_supervisor_free
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fdir_team>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CSDP_INCLUDE_DIR})
target_compile_features(fdir_supervisor_free PUBLIC cxx_std_20)
target_link_libraries(fdir_supervisor_free
  PUBLIC Eigen3::Eigen
  PRIVATE ${CSDP_LIBRARY} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES} m)
set_target_properties(fdir_supervisor_free PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Installed with its headers as fdir_team::supervisor_free (the CMake package, see the root CMakeLists.txt).
set_target_properties(fdir_supervisor_free PROPERTIES EXPORT_NAME supervisor_free)
add_library(fdir_team::supervisor_free ALIAS fdir_supervisor_free)
