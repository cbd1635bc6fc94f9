# ph15_ros2: ros2_control controller plugin around the ph15 runtime (example package).
# Not built in this repository's CI (no ROS there); its ROS-independent core
# (include/ph15_ros2/core.hpp) is tested on the host by adapters/tests/test_adapters.py.
#   colcon build --packages-select ph15_ros2 --cmake-args -DCMAKE_PREFIX_PATH=<ph15 prefix>
cmake_minimum_required(VERSION 3.16)
project(ph15_ros2 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(ament_cmake REQUIRED)
find_package(controller_interface REQUIRED)
find_package(hardware_interface REQUIRED)
find_package(pluginlib REQUIRED)
find_package(rclcpp REQUIRED)
find_package(rclcpp_lifecycle REQUIRED)
find_package(ph15 0.1 REQUIRED)  # the installed C runtime (lib/cmake/ph15)

add_library(ph15_controller SHARED src/ph15_controller.cpp)
target_include_directories(ph15_controller PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# the static double runtime, PIC (it is built with POSITION_INDEPENDENT_CODE)
target_link_libraries(ph15_controller PUBLIC ph15::ph15)
ament_target_dependencies(ph15_controller PUBLIC
  controller_interface hardware_interface pluginlib rclcpp rclcpp_lifecycle)

pluginlib_export_plugin_description_file(controller_interface ph15_controller_plugin.xml)

install(TARGETS ph15_controller
  ARCHIVE DESTINATION lib LIBRARY DESTINATION lib RUNTIME DESTINATION bin)
install(DIRECTORY include/ DESTINATION include)
install(FILES config/ph15_controller.yaml DESTINATION share/${PROJECT_NAME}/config)

ament_export_include_directories(include)
ament_export_libraries(ph15_controller)
ament_export_dependencies(controller_interface hardware_interface pluginlib rclcpp
                          rclcpp_lifecycle)
ament_package()
