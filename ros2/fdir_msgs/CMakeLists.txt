# The ROS 2 message package of fdir-team's wire types. Not part of the fdir-team build: copy this
# folder into a colcon workspace (src/fdir_msgs) and `colcon build --packages-select fdir_msgs`.
# msg/*.msg list the fields of idl/fdir_msgs.idl one for one (tests/ros2/test_msg_matches_idl.py
# checks it), so a team started with --naming ros2 is read as these types.
cmake_minimum_required(VERSION 3.8)
project(fdir_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  msg/Measurement.msg
  msg/VehicleState.msg
  msg/Command.msg
  msg/PlantTruth.msg
  msg/Telemetry.msg
  msg/ParticipantStatus.msg
  msg/RunStatus.msg
  msg/FdirStatus.msg
  msg/FaultCommand.msg
  msg/FaultAck.msg
  msg/FaultApplied.msg
  msg/GraphState.msg
  msg/NeighbourSet.msg
  msg/GraphSwitchCommand.msg
  msg/GraphSwitchAck.msg)

ament_package()
