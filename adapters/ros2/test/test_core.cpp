// Host test of ph15_ros2::Core (no ROS): joint-convention algebra, lifecycle, equality
// with direct ph15_step calls, fault handling, and NO heap allocation in activate()/update()
// (global operator new is counted). Build (adapters/tests/test_adapters.py does this):
//   g++ -std=c++17 -Wall -Wextra -Werror -Iadapters/ros2/include -Iruntime/include
//       -Igenerated adapters/ros2/test/test_core.cpp build/adapters/runtime/libph15.a -lm
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include "ph15_ros2/core.hpp"

namespace {
long g_news = 0;
int g_checks = 0;
int g_failures = 0;

#define CHECK(cond)                                                                   \
    do {                                                                              \
        ++g_checks;                                                                   \
        if (!(cond)) {                                                                \
            ++g_failures;                                                             \
            std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                             \
    } while (0)
}  // namespace

void *operator new(std::size_t n) {
    ++g_news;
    if (void *p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void *operator new[](std::size_t n) {
    ++g_news;
    if (void *p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void *p) noexcept { std::free(p); }
void operator delete[](void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t) noexcept { std::free(p); }

using ph15_ros2::Core;
using ph15_ros2::CoreOptions;
using ph15_ros2::JointMap;

// a moving arm in the paper's joints
static void paper_q(int k, double q[3]) {
    const double t = 1e-3 * k;
    q[0] = 0.2 * std::sin(1.5 * t);
    q[1] = 0.3 + 0.1 * std::sin(2.0 * t);
    q[2] = 0.5 + 0.1 * std::cos(1.7 * t);
}

// hardware positions of the Omni ROS driver for paper q, written out by hand:
// waist flipped, elbow relative to joint 2
static void omni_from_paper(const double q[3], double p[3]) {
    p[0] = -q[0];
    p[1] = q[1];
    p[2] = q[2] - q[1];
}

static void test_joint_map_algebra() {
    const JointMap m = JointMap::omni_ros_driver();
    const double q[3] = {0.1, 0.2, 0.5};
    double p[3];
    ph15_real back[3];
    omni_from_paper(q, p);
    m.position_to_paper(p, back);
    for (int i = 0; i < 3; ++i) CHECK(std::fabs(static_cast<double>(back[i]) - q[i]) < 1e-15);
    // power: effort . p_dot == tau . q_dot for every sign pattern and both elbow forms
    double worst = 0.0;
    for (int combo = 0; combo < 16; ++combo) {
        JointMap j;
        j.sign = {{combo & 1 ? -1.0 : 1.0, combo & 2 ? -1.0 : 1.0, combo & 4 ? -1.0 : 1.0}};
        j.joint3_relative = (combo & 8) != 0;
        j.offset = {{0.1, -0.2, 0.3}};
        for (int n = 0; n < 10; ++n) {
            const double v[3] = {std::sin(n + 1.0), std::cos(2.0 * n), std::sin(0.5 * n + 2)};
            const ph15_real tau[3] = {static_cast<ph15_real>(std::cos(n)),
                                      static_cast<ph15_real>(0.5 * std::sin(n)),
                                      static_cast<ph15_real>(-0.7)};
            ph15_real qd[3];
            double effort[3];
            j.rate_to_paper(v, qd);
            j.effort_from_paper(tau, effort);
            double p_hw = 0.0, p_paper = 0.0;
            for (int i = 0; i < 3; ++i) {
                p_hw += effort[i] * v[i];
                p_paper += static_cast<double>(tau[i]) * static_cast<double>(qd[i]);
            }
            worst = std::fmax(worst, std::fabs(p_hw - p_paper));
        }
    }
    CHECK(worst < 1e-14);
    std::string why;
    JointMap bad;
    bad.sign[1] = 0.0;
    CHECK(!bad.valid(&why) && why.find("joint_sign[1]") != std::string::npos);
    std::printf("joint map: power mismatch max %.2g over 16 conventions\n", worst);
}

static void test_cycle_equals_runtime_without_allocation() {
    static ph15_controller ref;
    ph15_config cfg;
    ph15_config_default(&cfg);
    CoreOptions opt;
    opt.joints = JointMap::omni_ros_driver();
    Core core;
    std::string err;
    const long before_configure = g_news;
    CHECK(core.configure(cfg, opt, &err));
    CHECK(g_news > before_configure);  // on_configure allocates the controller
    CHECK(ph15_init(&ref, &cfg, nullptr) == PH15_OK);

    double q[3], p[3], effort[3];
    paper_q(0, q);
    omni_from_paper(q, p);
    const long before_rt = g_news;
    CHECK(core.activate(p) == PH15_OK);
    ph15_real q0[3];
    core.options().joints.position_to_paper(p, q0);
    CHECK(ph15_reset(&ref, q0, 0u) == PH15_OK);
    ph15_input in{};
    in.device_ok = 1;
    ph15_output out{};
    double peak = 0.0;
    int equal = 0;
    for (int k = 1; k <= 2000; ++k) {
        paper_q(k, q);
        omni_from_paper(q, p);
        const ph15_status st = core.update(p, nullptr, 1e-3, true, effort);
        in.sample_id = static_cast<std::uint32_t>(k);
        in.dt = static_cast<ph15_real>(1e-3);
        core.options().joints.position_to_paper(p, in.q);
        CHECK(ph15_step(&ref, &in, &out) == st);
        // effort = A^T tau, written out by hand for the Omni convention
        const double want[3] = {-static_cast<double>(out.tau[0]),
                                static_cast<double>(out.tau[1]) + static_cast<double>(out.tau[2]),
                                static_cast<double>(out.tau[2])};
        equal += effort[0] == want[0] && effort[1] == want[1] && effort[2] == want[2];
        peak = std::fmax(peak, std::fabs(effort[1]));
    }
    const long rt_allocs = g_news - before_rt;
    CHECK(equal == 2000);
    CHECK(rt_allocs == 0);
    CHECK(core.output().cycles == 2000u);
    CHECK(peak > 0.01);
    std::printf("2000 update() cycles: efforts equal to direct ph15_step, peak %.3f N m, "
                "heap allocations in activate()+update(): %ld\n", peak, rt_allocs);
}

static void test_lifecycle_and_faults() {
    ph15_config cfg;
    ph15_config_default(&cfg);
    Core core;
    double p[3] = {0.0, 0.2, 0.3}, effort[3] = {9, 9, 9};
    CHECK(core.update(p, nullptr, 1e-3, true, effort) == PH15_ERR_STATE);  // not configured
    CHECK(effort[0] == 0.0 && effort[1] == 0.0 && effort[2] == 0.0);
    CHECK(core.activate(p) == PH15_ERR_STATE);

    std::string err;
    ph15_config bad = cfg;
    bad.dt_min = -1.0;
    CHECK(!core.configure(bad, CoreOptions{}, &err));
    CHECK(err.rfind("ph15_config.", 0) == 0);
    CHECK(!core.is_configured());

    CHECK(core.configure(cfg, CoreOptions{}, &err));
    effort[1] = 9;
    CHECK(core.update(p, nullptr, 1e-3, true, effort) == PH15_ERR_STATE);  // not active
    CHECK(effort[1] == 0.0);
    CHECK(core.activate(p) == PH15_OK);
    CHECK(core.update(p, nullptr, 1e-3, true, effort) == PH15_OK);
    {
        // a second activate while running is refused and changes nothing (no mid-run reset)
        const std::uint32_t cycles = core.output().cycles;
        CHECK(core.activate(p) == PH15_ERR_STATE);
        CHECK(core.is_active());
        CHECK(core.update(p, nullptr, 1e-3, true, effort) == PH15_OK);
        CHECK(core.output().cycles == cycles + 1u);
    }
    CHECK(core.update(p, nullptr, 1e-3, false, effort) == PH15_FAULTED);  // device error
    CHECK(core.output().fault == PH15_CAUSE_DEVICE);
    CHECK(std::isfinite(effort[0]) && std::isfinite(effort[1]) && std::isfinite(effort[2]));
    CHECK(core.update(p, nullptr, 1e-3, true, effort) == PH15_FAULTED);  // latched
    core.deactivate();                                                   // explicit recovery:
    CHECK(core.activate(p) == PH15_OK);                                  // the lifecycle's
    CHECK(core.update(p, nullptr, 1e-3, true, effort) == PH15_OK);
    CHECK(core.update(p, nullptr, 5e-3, true, effort) == PH15_REJECTED);  // dt out of range
    CHECK(core.output().reject_cause == PH15_CAUSE_DT);
    core.deactivate();
    CHECK(core.update(p, nullptr, 1e-3, true, effort) == PH15_ERR_STATE);

    // velocity interface: the host's qd is used (mapped), the filter is not
    CoreOptions vopt;
    vopt.use_velocity = true;
    vopt.joints = JointMap::omni_ros_driver();
    CHECK(core.configure(cfg, vopt, &err));
    CHECK(core.activate(p) == PH15_OK);
    const double v[3] = {0.1, -0.2, 0.3};
    CHECK(core.update(p, v, 1e-3, true, effort) == PH15_OK);
    const ph15_output &o = core.output();
    CHECK((o.flags & PH15_FLAG_QD_FILTERED) == 0u);
    CHECK(std::fabs(static_cast<double>(o.qd[0]) + 0.1) < 1e-6);
    CHECK(std::fabs(static_cast<double>(o.qd[1]) + 0.2) < 1e-6);
    CHECK(std::fabs(static_cast<double>(o.qd[2]) - 0.1) < 1e-6);  // 0.3 + (-0.2)
    // a velocity interface not yet written since activate (NaN, ros2_control's initial
    // value): those samples use the runtime's filter instead of being rejected (and two of
    // them faulting); once the hardware has written a finite velocity, a NaN is a failed
    // sensor: rejected (qd_nonfinite), and a second one latches (an audit finding: before,
    // a velocity that stayed NaN switched to the filter for good, unnoticed)
    const double v_nan[3] = {NAN, 0.0, 0.0};
    core.deactivate();
    CHECK(core.activate(p) == PH15_OK);
    for (int k = 0; k < 3; ++k) {
        CHECK(core.update(p, v_nan, 1e-3, true, effort) == PH15_OK);
        CHECK((core.output().flags & PH15_FLAG_QD_FILTERED) != 0u);
    }
    CHECK(core.update(p, v, 1e-3, true, effort) == PH15_OK);  // written: used from now on
    CHECK((core.output().flags & PH15_FLAG_QD_FILTERED) == 0u);
    CHECK(core.update(p, v_nan, 1e-3, true, effort) == PH15_REJECTED);
    CHECK(core.output().reject_cause == PH15_CAUSE_QD_NONFINITE);
    CHECK(core.update(p, v_nan, 1e-3, true, effort) == PH15_FAULTED);
    CHECK(core.output().fault == PH15_CAUSE_QD_NONFINITE);
    // the recovery keeps the fault's record: its last entry is the faulting cycle
    {
        const ph15_record *rec = nullptr;
        std::int32_t cause = -1;
        CHECK(core.last_fault_record(&rec, &cause) > 0);  // the device fault's, earlier
        CHECK(cause == PH15_CAUSE_DEVICE);
        core.deactivate();
        CHECK(core.activate(p) == PH15_OK);
        const std::int32_t n = core.last_fault_record(&rec, &cause);
        CHECK(n > 1 && n <= PH15_RECORD_LEN);
        CHECK(cause == PH15_CAUSE_QD_NONFINITE);
        CHECK(rec[n - 1].status == PH15_FAULTED && rec[n - 1].cause == PH15_CAUSE_QD_NONFINITE);
        CHECK(rec[n - 2].status == PH15_REJECTED);
        ph15_record now[PH15_RECORD_LEN];
        CHECK(ph15_record_copy(&core.controller()->state, now, PH15_RECORD_LEN) == 0);  // reset
    }
}

int main() {
    test_joint_map_algebra();
    test_cycle_equals_runtime_without_allocation();
    test_lifecycle_and_faults();
    std::printf("ph15_ros2 core: %d of %d checks passed\n", g_checks - g_failures, g_checks);
    return g_failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
