// ph15_ros2/core.hpp - the ROS-independent core of the ros2_control controller
// (src/ph15_controller.cpp): joint-convention conversion, lifecycle and the real-time
// cycle around the ph15 C runtime. Header-only, C++17, no ROS headers, so it is built and
// tested on any host (adapters/ros2/test/test_core.cpp).
//
// Allocation: configure() allocates the ph15_controller once (non-real-time, on_configure);
// activate() and update() never allocate, never throw, never block.
#ifndef PH15_ROS2_CORE_HPP
#define PH15_ROS2_CORE_HPP

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <new>
#include <string>

#include "ph15/ph15.h"

namespace ph15_ros2 {

/// Convention of the hardware interface's joint positions relative to the paper's q
/// (phantom_model.md §1.1: q3 is the ABSOLUTE forearm angle):
///   u_i = sign_i * p_i;  q1 = u1 + offset1;  q2 = u2 + offset2;
///   q3 = u3 + (joint3_relative ? u2 : 0) + offset3         (q = A p + offset)
/// Velocities map with A, efforts with A^T (virtual work), so effort . p_dot = tau . q_dot.
/// The default is the identity (a hardware interface that already reports the paper's
/// joints); omni_ros_driver() is the convention of the widely forked PHANToM ROS driver,
/// which flips the waist and reports the elbow relative to joint 2 (ecosystem.md (a)).
struct JointMap {
    std::array<double, 3> sign{{1.0, 1.0, 1.0}};
    bool joint3_relative{false};
    std::array<double, 3> offset{{0.0, 0.0, 0.0}};

    static JointMap omni_ros_driver() noexcept {
        JointMap m;
        m.sign = {{-1.0, 1.0, 1.0}};
        m.joint3_relative = true;
        return m;
    }

    bool valid(std::string *why) const {
        for (std::size_t i = 0; i < 3; ++i) {
            if (sign[i] != 1.0 && sign[i] != -1.0) {
                if (why != nullptr) *why = "joint_sign[" + std::to_string(i) + "] must be +1 or -1";
                return false;
            }
            if (!std::isfinite(offset[i])) {
                if (why != nullptr) *why = "joint_offset[" + std::to_string(i) + "] not finite";
                return false;
            }
        }
        return true;
    }

    void position_to_paper(const double p[3], ph15_real q[3]) const noexcept {
        rate_to_paper(p, q);
        for (std::size_t i = 0; i < 3; ++i) {
            q[i] = static_cast<ph15_real>(static_cast<double>(q[i]) + offset[i]);
        }
    }

    void rate_to_paper(const double v[3], ph15_real qd[3]) const noexcept {
        const double u1 = sign[0] * v[0], u2 = sign[1] * v[1], u3 = sign[2] * v[2];
        qd[0] = static_cast<ph15_real>(u1);
        qd[1] = static_cast<ph15_real>(u2);
        qd[2] = static_cast<ph15_real>(u3 + (joint3_relative ? u2 : 0.0));
    }

    void effort_from_paper(const ph15_real tau[3], double effort[3]) const noexcept {
        const double t1 = static_cast<double>(tau[0]);
        const double t2 = static_cast<double>(tau[1]);
        const double t3 = static_cast<double>(tau[2]);
        effort[0] = sign[0] * t1;
        effort[1] = sign[1] * (t2 + (joint3_relative ? t3 : 0.0));
        effort[2] = sign[2] * t3;
    }
};

struct CoreOptions {
    JointMap joints;
    bool use_velocity{false};  ///< pass the velocity state interface as qd (else: filter)
};

/// Lifecycle: configure (allocates) -> activate(q) -> update()* -> deactivate.
class Core {
public:
    /// Non-real-time: validate, allocate and ph15_init. False (and *error) on refusal.
    bool configure(const ph15_config &cfg, const CoreOptions &opt, std::string *error) {
        std::string why;
        active_ = false;
        if (!opt.joints.valid(&why)) {
            if (error != nullptr) *error = why;
            return false;
        }
        if (ph15_abi_version() != PH15_ABI_VERSION || ph15_sizeof_real() != sizeof(ph15_real) ||
            ph15_sizeof_controller() != sizeof(ph15_controller)) {
            // the double and float runtimes export the same names: a mismatch links
            if (error != nullptr) *error = "libph15 was built for other structs (ABI/ph15_real)";
            return false;
        }
        if (!ctl_) {
            ctl_.reset(new ph15_controller());  // the only allocation
        }
        ph15_config c = cfg;
        if (opt.use_velocity) {
            c.use_host_qd = 1;
        }
        ph15_config_error err{};
        if (ph15_init(ctl_.get(), &c, &err) != PH15_OK) {
            if (error != nullptr) {
                *error = std::string("ph15_config.") + (err.field ? err.field : "?") + ": " +
                         (err.reason ? err.reason : "?");
            }
            ctl_.reset();
            return false;
        }
        opt_ = opt;
        return true;
    }

    bool is_configured() const noexcept { return static_cast<bool>(ctl_); }
    bool is_active() const noexcept { return active_; }

    /// on_activate: start at the measured positions (hardware convention), from inactive
    /// only (ros2_control activates once; a second activate while running would reset
    /// mid-motion: PH15_ERR_STATE, nothing changes). Clears a latched fault. No allocation.
    /// A latched fault's record (the cycles that led to it) is kept before the reset clears
    /// it: last_fault_record().
    ph15_status activate(const double position[3]) noexcept {
        if (!ctl_ || active_) return PH15_ERR_STATE;
        ph15_real q[3];
        opt_.joints.position_to_paper(position, q);
        if (reset_once_ && ctl_->state.fault != PH15_CAUSE_NONE) {
            fault_record_n_ = ph15_record_copy(&ctl_->state, fault_record_.data(),
                                               static_cast<std::int32_t>(fault_record_.size()));
            fault_cause_ = ctl_->state.fault;
        }
        const ph15_status st = ph15_reset(ctl_.get(), q, sample_id_);
        active_ = st == PH15_OK;
        reset_once_ = reset_once_ || active_;
        velocity_written_ = false;
        return st;
    }

    /// The record of the last fault a recovery (activate) cleared, oldest first, and its
    /// first cause; 0 entries before any. Copy it out from a non-RT thread as needed.
    std::int32_t last_fault_record(const ph15_record **entries, std::int32_t *cause) const noexcept {
        if (entries != nullptr) *entries = fault_record_.data();
        if (cause != nullptr) *cause = fault_cause_;
        return fault_record_n_;
    }

    void deactivate() noexcept { active_ = false; }

    /// The real-time cycle: positions (and velocities, may be nullptr) in the hardware
    /// convention, dt [s] = the controller manager's period, device_ok = 0 latches the fault.
    /// Writes efforts [N m] in the hardware convention: zero unless the runtime returned
    /// PH15_OK, PH15_REJECTED (held torque) or PH15_FAULTED (the safe reaction).
    ph15_status update(const double position[3], const double *velocity, double dt,
                       bool device_ok, double effort[3]) noexcept {
        if (!ctl_ || !active_) {
            effort[0] = effort[1] = effort[2] = 0.0;
            return PH15_ERR_STATE;
        }
        in_.sample_id = ++sample_id_;
        in_.dt = static_cast<ph15_real>(dt);
        in_.device_ok = device_ok ? 1 : 0;
        opt_.joints.position_to_paper(position, in_.q);
        // a velocity interface holds NaN until the hardware writes it (ros2_control's
        // initial value): until the first finite sample after activate, a non-finite one
        // falls back to the runtime's filter; afterwards it is the sensor's failure and goes
        // to the runtime, which rejects it (qd_nonfinite) and latches when it persists
        const bool finite = velocity != nullptr && std::isfinite(velocity[0]) &&
                            std::isfinite(velocity[1]) && std::isfinite(velocity[2]);
        if (opt_.use_velocity && finite) {
            velocity_written_ = true;
        }
        in_.qd_valid =
            (opt_.use_velocity && velocity != nullptr && (finite || velocity_written_)) ? 1 : 0;
        if (in_.qd_valid) {
            opt_.joints.rate_to_paper(velocity, in_.qd);
        }
        const ph15_status st = ph15_step(ctl_.get(), &in_, &out_);
        if (st < 0) {
            effort[0] = effort[1] = effort[2] = 0.0;
            return st;
        }
        opt_.joints.effort_from_paper(out_.tau, effort);
        return st;
    }

    /// Reference for PH15_REF_INPUT [m, m/s, m/s^2] (set from the RT thread, e.g. from a
    /// realtime_tools::RealtimeBuffer read in update()).
    void set_reference(const double x_d[3], const double xd_d[3], const double xdd_d[3]) noexcept {
        for (std::size_t i = 0; i < 3; ++i) {
            in_.x_d[i] = static_cast<ph15_real>(x_d[i]);
            in_.xd_d[i] = static_cast<ph15_real>(xd_d[i]);
            in_.xdd_d[i] = static_cast<ph15_real>(xdd_d[i]);
        }
    }

    const ph15_output &output() const noexcept { return out_; }
    ph15_controller *controller() noexcept { return ctl_.get(); }
    const CoreOptions &options() const noexcept { return opt_; }

private:
    std::unique_ptr<ph15_controller> ctl_;
    CoreOptions opt_{};
    ph15_input in_{};
    ph15_output out_{};
    std::uint32_t sample_id_{0};
    bool active_{false};
    bool reset_once_{false};        // the state has been reset (its fault field is real)
    bool velocity_written_{false};  // a finite velocity arrived since activate
    std::array<ph15_record, PH15_RECORD_LEN> fault_record_{};
    std::int32_t fault_record_n_{0};
    std::int32_t fault_cause_{PH15_CAUSE_NONE};
};

}  // namespace ph15_ros2

#endif  // PH15_ROS2_CORE_HPP
