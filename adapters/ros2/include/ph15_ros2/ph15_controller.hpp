// ph15_ros2/ph15_controller.hpp - ros2_control controller plugin around ph15_ros2::Core.
// Claims <joint>/position (and <joint>/velocity with use_velocity) state interfaces and
// <joint>/effort command interfaces for the three base joints. Written against the
// ros2_control Humble API (get_value/set_value; Jazzy+ prefers get_optional).
#ifndef PH15_ROS2_PH15_CONTROLLER_HPP
#define PH15_ROS2_PH15_CONTROLLER_HPP

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "controller_interface/controller_interface.hpp"
#include "ph15_ros2/core.hpp"
#include "rclcpp/duration.hpp"
#include "rclcpp/time.hpp"
#include "rclcpp_lifecycle/state.hpp"

namespace ph15_ros2 {

class Ph15Controller : public controller_interface::ControllerInterface {
public:
    controller_interface::CallbackReturn on_init() override;
    controller_interface::InterfaceConfiguration command_interface_configuration() const override;
    controller_interface::InterfaceConfiguration state_interface_configuration() const override;
    controller_interface::CallbackReturn on_configure(const rclcpp_lifecycle::State &) override;
    controller_interface::CallbackReturn on_activate(const rclcpp_lifecycle::State &) override;
    controller_interface::CallbackReturn on_deactivate(const rclcpp_lifecycle::State &) override;
    controller_interface::return_type update(const rclcpp::Time &time,
                                             const rclcpp::Duration &period) override;

private:
    void read_state(double q[3], double qd[3]) const;
    void write_effort(const double effort[3]);

    Core core_;                                  // allocates in on_configure only
    std::vector<std::string> joints_;
    bool use_velocity_{false};
    std::array<std::size_t, 3> pos_index_{};     // into state_interfaces_ (set on_activate)
    std::array<std::size_t, 3> vel_index_{};
    std::array<std::size_t, 3> cmd_index_{};     // into command_interfaces_
};

}  // namespace ph15_ros2

#endif  // PH15_ROS2_PH15_CONTROLLER_HPP
