# fdi: fault detection, isolation and identification from an agent's own data.
# Library only (no DDS, no I/O); it never reads the plant's ground truth except
# in the explicitly labelled oracle mode used to reproduce the thesis' tables.
add_library(fdir_fdi STATIC src/oracle_fdi.cc src/output_error_regression.cc src/estimator_fdi.cc src/set_estimator_fdi.cc)
target_include_directories(fdir_fdi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fdir_team>)
target_link_libraries(fdir_fdi PUBLIC fdir_supervisor_free Eigen3::Eigen)
# Installed with its headers as fdir_team::fdi (the CMake package, see the root CMakeLists.txt).
set_target_properties(fdir_fdi PROPERTIES EXPORT_NAME fdi)
add_library(fdir_team::fdi ALIAS fdir_fdi)
