# fault_inject: the operator's CLI that publishes one FaultCommand.
add_library(fdir_fault_request STATIC fault_request.cc)
target_include_directories(fdir_fault_request PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdir_fault_request PUBLIC fdir_runtime)

add_executable(fault_inject main.cc)
target_link_libraries(fault_inject PRIVATE fdir_fault_request)
install(TARGETS fault_inject)
