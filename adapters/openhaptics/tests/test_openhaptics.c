/* The OpenHaptics adapter against the fake HD API (fake/HD/hd.h, fake/hd_fake.c):
 * joint conventions (phantom_model.md §1.3) and their power-conjugate torque map, N m ->
 * mN m, dt sources, frame discipline, error -> device_ok = 0 -> fault -> torque ramp, and
 * HD_CALLBACK_DONE semantics. Built for ph15 (double) and ph15f (float). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "hd_fake.h"
#include "ph15_openhaptics.h"

#ifdef PH15_USE_FLOAT
#define REL_TOL 2e-6
#else
#define REL_TOL 1e-13
#endif

static ph15_oh oh; /* large: static, as an application would */
static ph15_controller ref;

/* A device that is held near a pose but not perfectly still (a perfectly frozen encoder
 * under torque would, correctly, latch PH15_CAUSE_ENCODER_FROZEN). */
static void device_pose(const double base[3], int k) {
    int i;
    for (i = 0; i < 3; ++i) {
        hd_fake_state.joint_angles[i] = base[i] + 2e-5 * sin(0.05 * (double)k + (double)i);
    }
}

static void start(const ph15_oh_config *ocfg, const ph15_config *cfg, const double raw[3]) {
    ph15_config_error err;
    hd_fake_reset();
    device_pose(raw, 0);
    assert_int_equal(ph15_oh_init(&oh, ocfg, cfg, &err), PH15_OK);
    assert_int_equal(oh.status, PH15_ERR_STATE); /* not reset yet */
    assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.status, PH15_OK);
    assert_int_equal(hd_fake_state.torque_writes, 1); /* reset commands zero torque */
    assert_true(hd_fake_state.torque[0] == 0.0 && hd_fake_state.torque[1] == 0.0 &&
                hd_fake_state.torque[2] == 0.0);
    assert_int_equal(hd_fake_state.violations, 0);
    hd_fake_clear_log();
}

static void assert_close(double got, double want, double scale) {
    if (!(fabs(got - want) <= REL_TOL * (fabs(want) + scale))) {
        fail_msg("got %.17g, want %.17g", got, want);
    }
}

/* ---------------------------------------------------------------------------------- */
/* conventions                                                                          */
/* ---------------------------------------------------------------------------------- */

static void test_default_convention(void **unused) {
    ph15_oh_config o;
    const double raw[3] = {0.3, -0.2, 0.5};
    ph15_real q[3];
    (void)unused;
    ph15_oh_config_default(&o);
    /* §1.3: OpenHaptics' joint 1 is opposite to theta1; its joint 3 is absolute */
    assert_true(o.convention.sign[0] == -1.0 && o.convention.sign[1] == 1.0 &&
                o.convention.sign[2] == 1.0);
    assert_int_equal(o.convention.joint3_relative, 0);
    assert_int_equal(o.dt_source, PH15_OH_DT_UPDATE_RATE); /* measured: stalls are seen */
    assert_true(o.device == HD_INVALID_HANDLE);
    ph15_oh_angles_to_paper(&o.convention, raw, q);
    assert_true(q[0] == (ph15_real)-0.3 && q[1] == (ph15_real)-0.2 && q[2] == (ph15_real)0.5);
}

static void test_relative_convention_and_offsets(void **unused) {
    ph15_oh_convention c;
    const double raw[3] = {0.25, -0.4, 0.7};
    ph15_real q[3];
    (void)unused;
    memset(&c, 0, sizeof c);
    c.sign[0] = 1.0;
    c.sign[1] = -1.0;
    c.sign[2] = 1.0;
    c.joint3_relative = 1; /* raw joint 3 = theta3 - theta2 (in the device's signs) */
    c.offset[0] = 0.1;
    c.offset[1] = 0.2;
    c.offset[2] = 0.3;
    ph15_oh_angles_to_paper(&c, raw, q);
    assert_close(q[0], 0.25 + 0.1, 1.0);
    assert_close(q[1], 0.4 + 0.2, 1.0);
    assert_close(q[2], 0.7 + 0.4 + 0.3, 1.0); /* absolute = relative + theta2 */
}

/* The torque map is the transpose of the angle map: for every convention and any motion,
 * the power the device's torques do on the device's angle rates equals the power of the
 * paper torques on the paper rates. The paper rates are taken from ph15_oh_angles_to_paper
 * by differencing (the torque code is not consulted for them). */
static void test_torque_is_power_conjugate(void **unused) {
    ph15_oh_convention c;
    int combo, rel, n;
    double worst = 0.0;
    (void)unused;
    for (rel = 0; rel <= 1; ++rel) {
        for (combo = 0; combo < 8; ++combo) {
            memset(&c, 0, sizeof c);
            c.sign[0] = (combo & 1) ? -1.0 : 1.0;
            c.sign[1] = (combo & 2) ? -1.0 : 1.0;
            c.sign[2] = (combo & 4) ? -1.0 : 1.0;
            c.joint3_relative = rel;
            c.offset[1] = 0.05 * (double)combo;
            for (n = 0; n < 20; ++n) {
                const double raw[3] = {0.1 * sin(n), 0.2 * cos(1.3 * n), 0.3 * sin(0.7 * n + 1)};
                const double v[3] = {sin(2.1 * n), cos(0.9 * n), sin(1.7 * n + 0.4)};
                const ph15_real tau[3] = {(ph15_real)(0.5 * cos(n)), (ph15_real)(0.8 * sin(n)),
                                          (ph15_real)(-0.6 * cos(0.3 * n))};
                double moved[3], tau_mNm[3], p_dev = 0.0, p_paper = 0.0;
                ph15_real q0[3], q1[3];
                int i;
                for (i = 0; i < 3; ++i) {
                    moved[i] = raw[i] + v[i];
                }
                ph15_oh_angles_to_paper(&c, raw, q0);
                ph15_oh_angles_to_paper(&c, moved, q1);
                ph15_oh_torque_to_device(&c, tau, tau_mNm);
                for (i = 0; i < 3; ++i) {
                    p_dev += (tau_mNm[i] / 1000.0) * v[i];       /* [N m] x [rad] */
                    p_paper += (double)tau[i] * (double)(q1[i] - q0[i]);
                }
                assert_close(p_dev, p_paper, 1.0);
                worst = fmax(worst, fabs(p_dev - p_paper));
            }
        }
    }
    print_message("power mismatch max %.3g (32 conventions x 20 motions)\n", worst);
}

static void test_invalid_adapter_config(void **unused) {
    ph15_oh_config o;
    ph15_config cfg;
    ph15_config_error err;
    (void)unused;
    ph15_config_default(&cfg);
    ph15_oh_config_default(&o);
    o.convention.sign[1] = 0.5;
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_ERR_CONFIG);
    assert_string_equal(err.field, "convention.sign[1]");
    ph15_oh_config_default(&o);
    o.convention.offset[2] = NAN;
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_ERR_CONFIG);
    assert_string_equal(err.field, "convention.offset[2]");
    ph15_oh_config_default(&o);
    o.convention.joint3_relative = 2;
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_ERR_CONFIG);
    assert_string_equal(err.field, "convention.joint3_relative");
    ph15_oh_config_default(&o);
    o.dt_source = 7;
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_ERR_CONFIG);
    assert_string_equal(err.field, "dt_source");
    ph15_oh_config_default(&o);
    o.dt_source = PH15_OH_DT_CLOCK; /* without a clock */
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_ERR_CONFIG);
    assert_string_equal(err.field, "clock");
    ph15_oh_config_default(&o);
    cfg.tau_max[0] = -1; /* the runtime's own validation passes through */
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_ERR_CONFIG);
    assert_non_null(err.field);
}

/* ---------------------------------------------------------------------------------- */
/* the servo callback                                                                   */
/* ---------------------------------------------------------------------------------- */

/* 300 ticks through the adapter equal 300 direct ph15_step calls with the converted
 * angles, dt = 1 ms and sample ids 1, 2, ...: torques equal 1000 x sign x tau [mN m]. */
static void test_servo_equals_direct_runtime(void **unused) {
    const double raw0[3] = {-0.3, 0.4, 0.5}; /* paper q = (0.3, 0.4, 0.5) */
    ph15_oh_config o;
    ph15_config cfg;
    ph15_input in;
    ph15_output out;
    double peak = 0.0;
    int k, i;
    (void)unused;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    start(&o, &cfg, raw0);
    assert_int_equal(ph15_init(&ref, &cfg, NULL), PH15_OK);
    {
        ph15_real q0[3];
        for (i = 0; i < 3; ++i) { /* §1.3 by hand: theta1 = -joint1, theta2, theta3 as is */
            q0[i] = (ph15_real)(i == 0 ? -hd_fake_state.joint_angles[0]
                                       : hd_fake_state.joint_angles[i]);
        }
        assert_int_equal(ph15_reset(&ref, q0, 0u), PH15_OK);
    }
    memset(&in, 0, sizeof in);
    in.device_ok = 1;
    for (k = 1; k <= 300; ++k) {
        device_pose(raw0, k);
        hd_fake_clear_log();
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        /* one frame, angles read once, torque written once, inside the frame */
        assert_int_equal(hd_fake_count(HD_FAKE_BEGIN, 0u), 1);
        assert_int_equal(hd_fake_count(HD_FAKE_END, 0u), 1);
        assert_int_equal(hd_fake_count(HD_FAKE_GET, HD_CURRENT_JOINT_ANGLES), 1);
        assert_int_equal(hd_fake_count(HD_FAKE_SET, HD_CURRENT_JOINT_TORQUE), 1);
        assert_int_equal(hd_fake_state.log[0].kind, HD_FAKE_CURRENT_DEVICE);
        assert_int_equal(hd_fake_state.violations, 0);
        assert_int_equal(hd_fake_state.frame_depth, 0);
        assert_int_equal(oh.status, PH15_OK);
        assert_int_equal(oh.in.sample_id, (uint32_t)k);
        assert_int_equal(oh.in.qd_valid, 0);
        assert_true(oh.in.dt == cfg.dt_nominal);

        in.sample_id = (uint32_t)k;
        in.dt = (ph15_real)1e-3;
        in.q[0] = (ph15_real)(-hd_fake_state.joint_angles[0]);
        in.q[1] = (ph15_real)hd_fake_state.joint_angles[1];
        in.q[2] = (ph15_real)hd_fake_state.joint_angles[2];
        assert_int_equal(ph15_step(&ref, &in, &out), PH15_OK);
        assert_true(hd_fake_state.torque[0] == -1000.0 * (double)out.tau[0]);
        assert_true(hd_fake_state.torque[1] == 1000.0 * (double)out.tau[1]);
        assert_true(hd_fake_state.torque[2] == 1000.0 * (double)out.tau[2]);
        for (i = 0; i < 3; ++i) {
            peak = fmax(peak, fabs(hd_fake_state.torque[i]));
            assert_true(fabs(hd_fake_state.torque[i]) <= 1000.0 * (double)cfg.tau_max[i]);
        }
    }
    assert_int_equal(oh.out.cycles, 300u);
    assert_true(peak > 50.0); /* a real torque was commanded (mN m) */
    print_message("peak |tau| %.1f mN m over 300 ticks, bit-identical to direct steps\n", peak);
}

static void test_explicit_device_handle(void **unused) {
    const double raw0[3] = {0.0, 0.1, 0.2};
    ph15_oh_config o;
    ph15_config cfg;
    (void)unused;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    o.device = 7u; /* = the fake's current device */
    start(&o, &cfg, raw0);
    device_pose(raw0, 1);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_int_equal(hd_fake_count(HD_FAKE_CURRENT_DEVICE, 0u), 0);
    assert_int_equal(hd_fake_state.log[0].kind, HD_FAKE_BEGIN);
    assert_int_equal(hd_fake_state.log[0].device, 7u);
    assert_int_equal(hd_fake_state.violations, 0);
}

static double clock_values[4];
static int clock_calls;
static double fake_clock(void *user) {
    int *calls = (int *)user;
    return clock_values[(*calls)++ & 3];
}

/* The default time source sees a servo stall (an audit finding against the former default,
 * NOMINAL): joint 2 turning at 0.5 rad/s, then one 30 ms stall, which the scheduler
 * reports as an instantaneous rate of 1000/30 Hz. With the default that sample's dt is
 * out of bounds: rejected, its 30 ms credited to the next, which is OK with the filtered
 * velocity still 0.5 rad/s; with NOMINAL the stall's tick reads
 * the 30 ms of motion as one period: the velocity estimate is many times too large (or
 * the sample is rejected as an encoder jump). */
static void test_default_dt_source_sees_a_stall(void **unused) {
    const double raw0[3] = {-0.3, 0.4, 0.5};
    const double w = 0.5; /* rad/s */
    int src;
    double qd_after[2];
    (void)unused;
    for (src = 0; src < 2; ++src) {
        ph15_oh_config o;
        ph15_config cfg;
        double angle = raw0[1];
        int k;
        ph15_oh_config_default(&o);
        if (src == 1) {
            o.dt_source = PH15_OH_DT_NOMINAL;
        }
        ph15_config_default(&cfg);
        start(&o, &cfg, raw0);
        for (k = 1; k <= 500; ++k) {
            angle += w * 1e-3;
            hd_fake_state.joint_angles[1] = angle;
            assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
            assert_int_equal(oh.status, PH15_OK);
        }
        assert_true(fabs((double)oh.out.qd[1] - w) < 1e-3 * w);
        angle += w * 30e-3; /* the stall */
        hd_fake_state.joint_angles[1] = angle;
        hd_fake_state.update_rate = 1000.0 / 30.0;
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        if (src == 0) {
            /* dt = 30 ms > dt_max: this sample is rejected and its time credited to the
             * next one (the runtime's stall rule, ph15_step.c held_interval) */
            assert_int_equal(oh.status, PH15_REJECTED);
            assert_int_equal(oh.out.reject_cause, PH15_CAUSE_DT);
            angle += w * 1e-3;
            hd_fake_state.joint_angles[1] = angle;
            hd_fake_state.update_rate = 1000.0;
            assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
            assert_int_equal(oh.status, PH15_OK);
        }
        qd_after[src] = oh.status == PH15_OK ? (double)oh.out.qd[1] : HUGE_VAL;
    }
    assert_true(fabs(qd_after[0] - w) < 1e-3 * w);
    assert_true(qd_after[1] > 2.0 * w);
    if (qd_after[1] == HUGE_VAL) {
        print_message("30 ms stall at %.1f rad/s: qd after it %.4f rad/s (default, measured "
                      "dt); with dt NOMINAL the stall's sample is not OK (%s)\n", w,
                      qd_after[0], ph15_cause_name(oh.out.reject_cause));
    } else {
        print_message("30 ms stall at %.1f rad/s: qd after it %.4f rad/s (default, measured "
                      "dt); %.3g rad/s with dt NOMINAL\n", w, qd_after[0], qd_after[1]);
    }
}

static void test_dt_sources(void **unused) {
    const double raw0[3] = {0.0, 0.1, 0.2};
    ph15_oh_config o;
    ph15_config cfg;
    (void)unused;
    ph15_config_default(&cfg);

    /* 1 / HD_INSTANTANEOUS_UPDATE_RATE, read inside the frame every tick */
    ph15_oh_config_default(&o);
    o.dt_source = PH15_OH_DT_UPDATE_RATE;
    start(&o, &cfg, raw0);
    hd_fake_state.update_rate = 800.0;
    device_pose(raw0, 1);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_true(oh.in.dt == (ph15_real)(1.0 / 800.0));
    assert_int_equal(oh.status, PH15_OK);
    assert_close((double)oh.out.time, 1.25e-3, 0.0);
    assert_int_equal(hd_fake_count(HD_FAKE_GET, HD_INSTANTANEOUS_UPDATE_RATE), 1);
    assert_int_equal(hd_fake_state.violations, 0);
    hd_fake_state.update_rate = 0.0; /* no rate: dt = 0, which the runtime rejects */
    device_pose(raw0, 2);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_true(oh.in.dt == (ph15_real)0.0);
    assert_int_equal(oh.status, PH15_REJECTED);
    assert_int_equal(oh.out.reject_cause, PH15_CAUSE_DT);

    /* differences of the caller's clock; the reset reads it once */
    ph15_oh_config_default(&o);
    o.dt_source = PH15_OH_DT_CLOCK;
    o.clock = fake_clock;
    o.clock_user = &clock_calls;
    clock_calls = 0;
    clock_values[0] = 100.0;
    clock_values[1] = 100.0009765625;       /* +2^-10 s */
    clock_values[2] = 100.0009765625 + 1.2e-3;
    start(&o, &cfg, raw0);
    assert_int_equal(clock_calls, 1);
    device_pose(raw0, 1);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_true(oh.in.dt == (ph15_real)0.0009765625);
    device_pose(raw0, 2);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_true(oh.in.dt == (ph15_real)(clock_values[2] - clock_values[1])); /* ~1.2 ms */
    assert_int_equal(oh.status, PH15_OK);
    assert_close((double)oh.out.time, 0.0009765625 + (double)oh.in.dt, 0.0);
    assert_int_equal(hd_fake_count(HD_FAKE_TIMESTAMP, 0u), 0); /* not a clock: unused */
}

/* Build up a torque, then an HD device error: that tick is a FAULT (device_ok = 0 ->
 * PH15_CAUSE_DEVICE), the callback keeps running and the commanded torque ramps to zero
 * at no more than dtau_max per second, then stays zero; ph15_oh_reset_cb recovers. */
static void check_fault_ramp(HDerror code, int at_end_of_frame) {
    const double raw0[3] = {-0.3, 0.4, 0.5};
    ph15_oh_config o;
    ph15_config cfg;
    double prev[3], step_max = 0.0;
    int k, i, zero_at = -1;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    start(&o, &cfg, raw0);
    for (k = 1; k <= 200; ++k) {
        device_pose(raw0, k);
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        assert_int_equal(oh.status, PH15_OK);
    }
    memcpy(prev, hd_fake_state.torque, sizeof prev);
    assert_true(fmax(fabs(prev[0]), fmax(fabs(prev[1]), fabs(prev[2]))) > 50.0);
    if (at_end_of_frame) {
        hd_fake_state.error_at_end = code; /* raised by this tick's hdEndFrame */
        device_pose(raw0, k++);
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        assert_int_equal(oh.status, PH15_OK); /* seen after the step: next tick faults */
        assert_int_equal(oh.error_pending, 1);
        memcpy(prev, hd_fake_state.torque, sizeof prev);
    } else {
        hd_fake_push_error(code);
    }
    for (; k <= 400; ++k) {
        device_pose(raw0, k);
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        assert_int_equal(oh.status, PH15_FAULTED);
        assert_int_equal(oh.out.fault, PH15_CAUSE_DEVICE);
        for (i = 0; i < 3; ++i) {
            const double t = hd_fake_state.torque[i];
            const double limit = 1000.0 * (double)cfg.dtau_max[i] * 1e-3;
            step_max = fmax(step_max, fabs(t - prev[i]));
            assert_true(fabs(t) <= fabs(prev[i]));               /* never grows */
            assert_true(fabs(t - prev[i]) <= limit * (1 + 1e-6)); /* rate-limited */
            assert_true(t == 0.0 || (t > 0.0) == (prev[i] > 0.0)); /* no sign flip */
        }
        if (zero_at < 0 && hd_fake_state.torque[0] == 0.0 && hd_fake_state.torque[1] == 0.0 &&
            hd_fake_state.torque[2] == 0.0) {
            zero_at = k;
        }
        memcpy(prev, hd_fake_state.torque, sizeof prev);
    }
    assert_true(zero_at > 0);
    assert_int_equal(oh.device_errors, 1u);
    assert_int_equal(oh.last_error.errorCode, code);
    assert_int_equal(oh.done, 0);
    assert_int_equal(hd_fake_state.violations, 0);
    /* recovery: only an explicit reset leaves the fault; the adapter keeps its record (the
     * reset wipes the runtime's): it ends at the faulting cycle, PH15_CAUSE_DEVICE */
    assert_int_equal(oh.fault_record_n, 0);
    assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.status, PH15_OK);
    assert_true(oh.fault_record_n > 1 && oh.fault_record_n <= PH15_RECORD_LEN);
    assert_int_equal(oh.fault_cause, PH15_CAUSE_DEVICE);
    assert_int_equal(oh.fault_record[oh.fault_record_n - 1].status, PH15_FAULTED);
    assert_int_equal(oh.fault_record[oh.fault_record_n - 1].cause, PH15_CAUSE_DEVICE);
    assert_int_equal(oh.fault_record[oh.fault_record_n - 2].status, PH15_OK);
    assert_int_equal(oh.ctl.state.record_count, 0); /* the runtime's own: wiped */
    device_pose(raw0, k);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_int_equal(oh.status, PH15_OK);
    assert_int_equal(oh.out.fault, PH15_CAUSE_NONE);
    print_message("error 0x%04x%s: fault, torque at 0 after %d ticks, max step %.2f mN m\n",
                  code, at_end_of_frame ? " (at hdEndFrame)" : "", zero_at - 200, step_max);
}

static void test_device_errors_fault_and_ramp(void **unused) {
    (void)unused;
    check_fault_ramp(HD_DEVICE_FAULT, 0);
    check_fault_ramp(HD_WARM_MOTORS, 0);
    check_fault_ramp(HD_EXCEEDED_MAX_VELOCITY, 0);
    check_fault_ramp(HD_FORCE_ERROR, 1);
}

/* Scheduler errors stop the loop: zero torque in that frame, HD_CALLBACK_DONE, and no
 * further device access until ph15_oh_reset_cb. */
static void test_scheduler_errors_done(void **unused) {
    static const HDerror codes[] = {HD_COMM_ERROR, HD_COMM_CONFIG_ERROR, HD_TIMER_ERROR,
                                    HD_INVALID_PRIORITY, HD_SCHEDULER_FULL};
    const double raw0[3] = {-0.3, 0.4, 0.5};
    ph15_oh_config o;
    ph15_config cfg;
    size_t n;
    int k;
    (void)unused;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    for (n = 0; n < sizeof codes / sizeof codes[0]; ++n) {
        assert_true(ph15_oh_is_scheduler_error(codes[n]));
        start(&o, &cfg, raw0);
        for (k = 1; k <= 50; ++k) {
            device_pose(raw0, k);
            assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        }
        assert_true(hd_fake_state.torque[2] != 0.0);
        hd_fake_push_error(codes[n]);
        hd_fake_clear_log();
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_DONE);
        assert_int_equal(oh.done, 1);
        assert_int_equal(hd_fake_state.torque_writes, 1);
        assert_true(hd_fake_state.torque[0] == 0.0 && hd_fake_state.torque[1] == 0.0 &&
                    hd_fake_state.torque[2] == 0.0);
        assert_int_equal(hd_fake_count(HD_FAKE_BEGIN, 0u), 1);
        assert_int_equal(hd_fake_count(HD_FAKE_END, 0u), 1);
        assert_int_equal(hd_fake_state.violations, 0);
        hd_fake_clear_log();
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_DONE); /* stays done, no I/O */
        assert_int_equal(hd_fake_state.n_log, 0);
        assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
        assert_int_equal(oh.done, 0);
        device_pose(raw0, k);
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    }
    /* a scheduler error raised by hdEndFrame: DONE in the same tick */
    hd_fake_state.error_at_end = HD_TIMER_ERROR;
    device_pose(raw0, k + 1);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.done, 1);
    /* the other error classes are not scheduler errors */
    assert_false(ph15_oh_is_scheduler_error(HD_DEVICE_FAULT));
    assert_false(ph15_oh_is_scheduler_error(HD_WARM_MOTORS));
    assert_false(ph15_oh_is_scheduler_error(HD_EXCEEDED_MAX_FORCE));
    assert_false(ph15_oh_is_scheduler_error(HD_INVALID_ENUM));
}

static void test_not_reset_or_null_is_done(void **unused) {
    ph15_oh_config o;
    ph15_config cfg;
    ph15_config_error err;
    (void)unused;
    hd_fake_reset();
    assert_int_equal(ph15_oh_servo(NULL), HD_CALLBACK_DONE);
    assert_int_equal(ph15_oh_reset_cb(NULL), HD_CALLBACK_DONE);
    assert_int_equal(hd_fake_state.n_log, 0);
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_OK);
    hd_fake_state.torque[1] = 123.0;
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_DONE); /* never reset: ERR_STATE */
    assert_int_equal(oh.status, PH15_ERR_STATE);
    assert_true(hd_fake_state.torque[1] == 0.0);
    assert_int_equal(hd_fake_state.violations, 0);
}

static void test_reset_refused(void **unused) {
    const double raw0[3] = {0.0, 0.1, 0.2};
    ph15_oh_config o;
    ph15_config cfg;
    ph15_config_error err;
    (void)unused;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    hd_fake_reset();
    device_pose(raw0, 0);
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_OK);
    hd_fake_push_error(HD_DEVICE_FAULT); /* device in error: no reset */
    assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.status, PH15_ERR_ARG);
    hd_fake_state.joint_angles[1] = 5.0; /* implausible angle: the runtime refuses */
    assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.status, PH15_ERR_ARG);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_DONE); /* still not reset */
    assert_int_equal(hd_fake_state.violations, 0);
}

/* One servo tick of a device in error (or uncalibrated) while a torque ramps out: FAULTED
 * with PH15_CAUSE_DEVICE, each joint's torque moves by at most dtau_max dt (in mN m) and
 * never grows; prev becomes this tick's torque. */
static void tick_device_fault_ramp(const double raw0[3], int k, const ph15_config *cfg,
                                   double prev[3]) {
    int j;
    device_pose(raw0, k);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_int_equal(oh.status, PH15_FAULTED);
    assert_int_equal(oh.out.fault, PH15_CAUSE_DEVICE);
    for (j = 0; j < 3; ++j) {
        const double step = 1000.0 * (double)cfg->dtau_max[j] * (double)cfg->dt_nominal;
        assert_true(fabs(hd_fake_state.torque[j] - prev[j]) <= step * (1.0 + 1e-6));
        assert_true(fabs(hd_fake_state.torque[j]) <= fabs(prev[j]));
    }
    memcpy(prev, hd_fake_state.torque, 3 * sizeof prev[0]);
}

/* A reset requested while the device reports an error (on the stack now, or raised at the
 * end of the last servo frame) is refused, and the error is not lost: the torque the
 * device holds does not change in the refused reset's frame, the next servo tick reports
 * device_ok = 0, so the runtime latches PH15_CAUSE_DEVICE and its RAMP reaction takes the
 * torque down at the rate limit (dtau_max dt per tick, in mN m) instead of a step. Once
 * the device is quiet, a reset succeeds and restarts from zero torque. */
static void test_reset_refused_while_running_keeps_the_fault(void **unused) {
    const double raw0[3] = {-0.3, 0.4, 0.5};
    ph15_oh_config o;
    ph15_config cfg;
    int way, k, i;
    (void)unused;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    for (way = 0; way < 2; ++way) {
        double held[3], prev[3];
        start(&o, &cfg, raw0);
        for (k = 1; k <= 200; ++k) {
            device_pose(raw0, k);
            assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        }
        if (way == 0) {
            hd_fake_push_error(HD_DEVICE_FAULT); /* on the stack at the reset */
        } else {
            hd_fake_state.error_at_end = HD_DEVICE_FAULT; /* raised by this tick's end */
            device_pose(raw0, ++k);
            assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        }
        memcpy(held, hd_fake_state.torque, sizeof held);
        assert_true(fabs(held[0]) + fabs(held[1]) + fabs(held[2]) > 100.0); /* gravity */
        assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
        assert_int_equal(oh.status, PH15_ERR_ARG);
        assert_memory_equal(held, hd_fake_state.torque, sizeof held); /* no step */
        memcpy(prev, held, sizeof prev);
        for (i = 0; i < 100; ++i) {
            tick_device_fault_ramp(raw0, ++k, &cfg, prev);
        }
        assert_true(prev[0] == 0.0 && prev[1] == 0.0 && prev[2] == 0.0); /* ramped out */
        assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE); /* quiet device */
        assert_int_equal(oh.status, PH15_OK);
        device_pose(raw0, ++k);
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        assert_int_equal(oh.status, PH15_OK);
        assert_int_equal(hd_fake_state.violations, 0);
    }
}

/* Calibration (reliability.md row 14: "calibration not OK -> FAULT ... forces enabled only
 * after calibration OK"; an audit found it unchecked): an uncalibrated device is refused a
 * reset (zero torque, not running); once calibrated the reset succeeds; a tick whose
 * hdCheckCalibration() is not OK reports device_ok = 0, so the runtime latches its device
 * fault and the torque ramps to zero at the rate limit; a reset is refused until the
 * device is calibrated again, then recovers. */
static void test_calibration_not_ok_is_a_device_fault(void **unused) {
    const double raw0[3] = {-0.3, 0.4, 0.5};
    ph15_oh_config o;
    ph15_config cfg;
    ph15_config_error err;
    double prev[3];
    int k;
    (void)unused;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    hd_fake_reset();
    device_pose(raw0, 0);
    assert_int_equal(ph15_oh_init(&oh, &o, &cfg, &err), PH15_OK);
    hd_fake_state.calibration = HD_CALIBRATION_NEEDS_UPDATE;
    hd_fake_state.torque[1] = 77.0;
    assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.status, PH15_ERR_ARG);
    assert_int_equal(oh.calibration, HD_CALIBRATION_NEEDS_UPDATE);
    assert_int_equal(oh.running, 0);
    assert_true(hd_fake_state.torque[1] == 0.0); /* never run: zero commanded */
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_DONE); /* not reset */
    hd_fake_state.calibration = HD_CALIBRATION_OK;
    start(&o, &cfg, raw0); /* calibrated: the reset succeeds */
    for (k = 1; k <= 200; ++k) {
        device_pose(raw0, k);
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
        assert_int_equal(oh.status, PH15_OK);
    }
    memcpy(prev, hd_fake_state.torque, sizeof prev);
    assert_true(fabs(prev[0]) + fabs(prev[1]) + fabs(prev[2]) > 100.0); /* a load held */
    hd_fake_state.calibration = HD_CALIBRATION_NEEDS_MANUAL_INPUT;
    for (k = 201; k <= 400; ++k) {
        tick_device_fault_ramp(raw0, k, &cfg, prev);
    }
    assert_true(prev[0] == 0.0 && prev[1] == 0.0 && prev[2] == 0.0);
    assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.status, PH15_ERR_ARG); /* still not calibrated */
    hd_fake_state.calibration = HD_CALIBRATION_OK;
    assert_int_equal(ph15_oh_reset_cb(&oh), HD_CALLBACK_DONE);
    assert_int_equal(oh.status, PH15_OK);
    device_pose(raw0, ++k);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_int_equal(oh.status, PH15_OK);
    assert_int_equal(hd_fake_state.violations, 0);
}

/* NaN angles from the device are the runtime's business: rejected (torque held), and a
 * second consecutive one latches the fault. */
static void test_nan_angles(void **unused) {
    const double raw0[3] = {-0.3, 0.4, 0.5};
    ph15_oh_config o;
    ph15_config cfg;
    double held[3];
    int k;
    (void)unused;
    ph15_oh_config_default(&o);
    ph15_config_default(&cfg);
    start(&o, &cfg, raw0);
    for (k = 1; k <= 20; ++k) {
        device_pose(raw0, k);
        assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    }
    memcpy(held, hd_fake_state.torque, sizeof held);
    hd_fake_state.joint_angles[1] = NAN;
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_int_equal(oh.status, PH15_REJECTED);
    assert_int_equal(oh.out.reject_cause, PH15_CAUSE_Q_NONFINITE);
    assert_memory_equal(held, hd_fake_state.torque, sizeof held);
    assert_int_equal(ph15_oh_servo(&oh), HD_CALLBACK_CONTINUE);
    assert_int_equal(oh.status, PH15_FAULTED);
    assert_int_equal(oh.out.fault, PH15_CAUSE_Q_NONFINITE);
    assert_true(isfinite(hd_fake_state.torque[0]) && isfinite(hd_fake_state.torque[1]) &&
                isfinite(hd_fake_state.torque[2]));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_convention),
        cmocka_unit_test(test_relative_convention_and_offsets),
        cmocka_unit_test(test_torque_is_power_conjugate),
        cmocka_unit_test(test_invalid_adapter_config),
        cmocka_unit_test(test_servo_equals_direct_runtime),
        cmocka_unit_test(test_explicit_device_handle),
        cmocka_unit_test(test_dt_sources),
        cmocka_unit_test(test_device_errors_fault_and_ramp),
        cmocka_unit_test(test_scheduler_errors_done),
        cmocka_unit_test(test_not_reset_or_null_is_done),
        cmocka_unit_test(test_reset_refused),
        cmocka_unit_test(test_reset_refused_while_running_keeps_the_fault),
        cmocka_unit_test(test_calibration_not_ok_is_a_device_fault),
        cmocka_unit_test(test_default_dt_source_sees_a_stall),
        cmocka_unit_test(test_nan_angles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
