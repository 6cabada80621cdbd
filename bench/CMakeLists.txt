# Benchmarks print figures; they are not tests.
foreach(source IN ITEMS design_bench.cc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE fdir_supervisor_free)
  endif()
endforeach()
