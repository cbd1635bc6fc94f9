// ph15_ros2::Ph15Controller - see include/ph15_ros2/ph15_controller.hpp. The conversions
// and the cycle live in core.hpp (tested without ROS); this file only moves values between
// ROS parameters / loaned interfaces and the core. update() does not allocate.
#include "ph15_ros2/ph15_controller.hpp"

#include <exception>

#include "hardware_interface/types/hardware_interface_type_values.hpp"
#include "pluginlib/class_list_macros.hpp"

namespace ph15_ros2 {

using controller_interface::CallbackReturn;
using controller_interface::interface_configuration_type;
using controller_interface::InterfaceConfiguration;

CallbackReturn Ph15Controller::on_init() {
    try {
        auto_declare<std::vector<std::string>>("joints", std::vector<std::string>{});
        auto_declare<std::vector<double>>("joint_sign", {1.0, 1.0, 1.0});
        auto_declare<bool>("joint3_relative", false);
        auto_declare<std::vector<double>>("joint_offset", {0.0, 0.0, 0.0});
        auto_declare<bool>("use_velocity", false);
        auto_declare<int>("law", PH15_LAW_V2);
        auto_declare<int>("ndob_mode", PH15_NDOB_ONLINE);
        auto_declare<std::vector<double>>("stiffness", std::vector<double>{});
        auto_declare<std::vector<double>>("damping", std::vector<double>{});
        auto_declare<std::vector<double>>("setpoint", std::vector<double>{});
    } catch (const std::exception &e) {
        RCLCPP_ERROR(get_node()->get_logger(), "on_init: %s", e.what());
        return CallbackReturn::ERROR;
    }
    return CallbackReturn::SUCCESS;
}

InterfaceConfiguration Ph15Controller::command_interface_configuration() const {
    InterfaceConfiguration c{interface_configuration_type::INDIVIDUAL, {}};
    for (const auto &j : joints_) c.names.push_back(j + "/" + hardware_interface::HW_IF_EFFORT);
    return c;
}

InterfaceConfiguration Ph15Controller::state_interface_configuration() const {
    InterfaceConfiguration c{interface_configuration_type::INDIVIDUAL, {}};
    for (const auto &j : joints_) {
        c.names.push_back(j + "/" + hardware_interface::HW_IF_POSITION);
        if (use_velocity_) c.names.push_back(j + "/" + hardware_interface::HW_IF_VELOCITY);
    }
    return c;
}

CallbackReturn Ph15Controller::on_configure(const rclcpp_lifecycle::State &) {
    auto node = get_node();
    auto fail = [&](const std::string &why) {
        RCLCPP_ERROR(node->get_logger(), "on_configure: %s", why.c_str());
        return CallbackReturn::ERROR;
    };
    joints_ = node->get_parameter("joints").as_string_array();
    if (joints_.size() != 3) return fail("'joints' must name the 3 base joints");
    use_velocity_ = node->get_parameter("use_velocity").as_bool();

    CoreOptions opt;
    opt.use_velocity = use_velocity_;
    const auto sign = node->get_parameter("joint_sign").as_double_array();
    const auto offset = node->get_parameter("joint_offset").as_double_array();
    if (sign.size() != 3 || offset.size() != 3) return fail("joint_sign/joint_offset: 3 values");
    for (std::size_t i = 0; i < 3; ++i) {
        opt.joints.sign[i] = sign[i];
        opt.joints.offset[i] = offset[i];
    }
    opt.joints.joint3_relative = node->get_parameter("joint3_relative").as_bool();

    ph15_config cfg;
    ph15_config_default(&cfg);
    cfg.law = static_cast<int32_t>(node->get_parameter("law").as_int());
    cfg.ndob_mode = static_cast<int32_t>(node->get_parameter("ndob_mode").as_int());
    const auto k = node->get_parameter("stiffness").as_double_array();
    const auto d = node->get_parameter("damping").as_double_array();
    if (!k.empty() || !d.empty()) {
        if (k.size() != 3 || d.size() != 3) return fail("stiffness/damping: 3 diagonal values");
        for (std::size_t i = 0; i < 9; ++i) cfg.K[i] = cfg.D[i] = 0.0;
        for (std::size_t i = 0; i < 3; ++i) {
            cfg.K[4 * i] = k[i];
            cfg.D[4 * i] = d[i];
        }
    }
    const auto sp = node->get_parameter("setpoint").as_double_array();
    if (!sp.empty()) {
        if (sp.size() != 3) return fail("setpoint: [x, y, z] in metres");
        cfg.reference = PH15_REF_SETPOINT;
        for (std::size_t i = 0; i < 3; ++i) cfg.setpoint[i] = sp[i];
    }
    std::string err;
    if (!core_.configure(cfg, opt, &err)) return fail(err);  // allocates the controller
    return CallbackReturn::SUCCESS;
}

CallbackReturn Ph15Controller::on_activate(const rclcpp_lifecycle::State &) {
    // locate the loaned interfaces by name (non-real-time; update() then indexes directly)
    for (std::size_t i = 0; i < 3; ++i) {
        bool pos = false, vel = !use_velocity_, cmd = false;
        for (std::size_t s = 0; s < state_interfaces_.size(); ++s) {
            const auto &si = state_interfaces_[s];
            if (si.get_prefix_name() != joints_[i]) continue;
            if (si.get_interface_name() == hardware_interface::HW_IF_POSITION) {
                pos_index_[i] = s;
                pos = true;
            } else if (si.get_interface_name() == hardware_interface::HW_IF_VELOCITY) {
                vel_index_[i] = s;
                vel = true;
            }
        }
        for (std::size_t c = 0; c < command_interfaces_.size(); ++c) {
            if (command_interfaces_[c].get_prefix_name() == joints_[i]) {
                cmd_index_[i] = c;
                cmd = true;
            }
        }
        if (!pos || !vel || !cmd) {
            RCLCPP_ERROR(get_node()->get_logger(), "joint '%s': interfaces missing",
                         joints_[i].c_str());
            return CallbackReturn::ERROR;
        }
    }
    double q[3], qd[3];
    read_state(q, qd);
    const ph15_status st = core_.activate(q);  // ph15_reset at the measured angles
    if (st != PH15_OK) {
        RCLCPP_ERROR(get_node()->get_logger(), "ph15_reset refused the joint angles: %s",
                     ph15_status_name(st));
        return CallbackReturn::ERROR;
    }
    const double zero[3] = {0.0, 0.0, 0.0};
    write_effort(zero);
    return CallbackReturn::SUCCESS;
}

CallbackReturn Ph15Controller::on_deactivate(const rclcpp_lifecycle::State &) {
    core_.deactivate();
    const double zero[3] = {0.0, 0.0, 0.0};
    write_effort(zero);
    return CallbackReturn::SUCCESS;
}

void Ph15Controller::read_state(double q[3], double qd[3]) const {
    for (std::size_t i = 0; i < 3; ++i) {
        q[i] = state_interfaces_[pos_index_[i]].get_value();
        qd[i] = use_velocity_ ? state_interfaces_[vel_index_[i]].get_value() : 0.0;
    }
}

void Ph15Controller::write_effort(const double effort[3]) {
    for (std::size_t i = 0; i < 3; ++i) {
        (void)command_interfaces_[cmd_index_[i]].set_value(effort[i]);
    }
}

controller_interface::return_type Ph15Controller::update(const rclcpp::Time &,
                                                         const rclcpp::Duration &period) {
    double q[3], qd[3], effort[3];
    read_state(q, qd);
    const ph15_status st =
        core_.update(q, use_velocity_ ? qd : nullptr, period.seconds(), true, effort);
    write_effort(effort);  // zero on a negative status, the safe reaction on a fault
    return st < 0 ? controller_interface::return_type::ERROR
                  : controller_interface::return_type::OK;
}

}  // namespace ph15_ros2

PLUGINLIB_EXPORT_CLASS(ph15_ros2::Ph15Controller, controller_interface::ControllerInterface)
