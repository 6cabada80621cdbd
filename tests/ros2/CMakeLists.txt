# ROS 2 naming (issue 16): the message package ros2/fdir_msgs is checked against idl/fdir_msgs.idl,
# and a stock Cyclone DDS subscriber is built from the .msg files alone (the DDS IDL ROS 2's rosidl
# would make of them, generated here into the build tree, then idlc) to read a team started with
# --naming ros2 (tests/integration/test_ros2_naming.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(IDLC_EXECUTABLE idlc REQUIRED)

file(GLOB _msg_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/ros2/fdir_msgs/msg/*.msg)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_command(
  OUTPUT ${_gen}/fdir_ros2_msgs.idl
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/msg_files.py dds-idl ${CMAKE_SOURCE_DIR}/ros2/fdir_msgs/msg
          ${_gen}/fdir_ros2_msgs.idl
  DEPENDS ${_msg_files} ${CMAKE_CURRENT_SOURCE_DIR}/msg_files.py
  COMMENT "DDS IDL of ros2/fdir_msgs/msg/*.msg"
  VERBATIM)
# -t: no XTypes type information, as rmw_cyclonedds registers its types (matched by name).
add_custom_command(
  OUTPUT ${_gen}/fdir_ros2_msgs.h ${_gen}/fdir_ros2_msgs.c
  COMMAND ${IDLC_EXECUTABLE} -t -x final -o ${_gen} ${_gen}/fdir_ros2_msgs.idl
  DEPENDS ${_gen}/fdir_ros2_msgs.idl
  COMMENT "idlc fdir_ros2_msgs.idl"
  VERBATIM)
add_executable(fdir_ros2_echo ros2_echo.c ${_gen}/fdir_ros2_msgs.c)
target_include_directories(fdir_ros2_echo PRIVATE ${_gen})
target_link_libraries(fdir_ros2_echo PRIVATE CycloneDDS::ddsc)
target_compile_options(fdir_ros2_echo PRIVATE -Wno-unused-parameter)
# Test support, not a tool of the project: kept out of build/bin (cli.command_lines checks every program there).
set_target_properties(fdir_ros2_echo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME ros2.msg_matches_idl
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_msg_matches_idl.py ${CMAKE_SOURCE_DIR})
set_tests_properties(ros2.msg_matches_idl PROPERTIES LABELS ros2 TIMEOUT 60)
