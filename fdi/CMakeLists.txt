# fdi: fault detection, isolation and identification from an agent's own data.
# Library only (no DDS, no I/O); it never reads the plant's ground truth except
# in the explicitly labelled oracle mode used to reproduce the thesis' tables.
add_library(fdir_fdi STATIC src/oracle_fdi.cc src/output_error_regression.cc src/estimator_fdi.cc src/set_estimator_fdi.cc)
target_include_directories(fdir_fdi PUBLIC include)
target_link_libraries(fdir_fdi PUBLIC fdir_supervisor_free Eigen3::Eigen)
