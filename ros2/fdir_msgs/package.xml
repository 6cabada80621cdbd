<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fdir_msgs</name>
  <version>0.9.0</version>
  <description>The wire types of an fdir-team run (idl/fdir_msgs.idl) as ROS 2 messages: with a team started
    with --naming ros2, ros2 topic echo, ros2 bag record and PlotJuggler read its topics.</description>
  <maintainer email="fdir-team@localhost">fdir-team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
