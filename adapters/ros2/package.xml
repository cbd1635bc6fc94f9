<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ph15_ros2</name>
  <version>0.1.0</version>
  <description>
    ros2_control controller (example) wrapping the ph15 runtime: impedance control with a
    nonlinear disturbance observer for the PHANToM Premium 1.5A. Needs the ph15 C library
    installed (its CMake package: find_package(ph15); put its prefix on CMAKE_PREFIX_PATH).
  </description>
  <maintainer email="ph15@example.invalid">ph15 maintainers</maintainer>
  <license>MIT</license>

  <buildtool_depend>ament_cmake</buildtool_depend>

  <depend>controller_interface</depend>
  <depend>hardware_interface</depend>
  <depend>pluginlib</depend>
  <depend>rclcpp</depend>
  <depend>rclcpp_lifecycle</depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
