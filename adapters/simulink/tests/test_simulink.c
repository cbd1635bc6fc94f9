/* The Simulink wrappers: a Unit-Delay wiring of ph15_sl_step (state copied between two
 * distinct objects every sample, as a Simulink Unit Delay does) and the array-port form
 * produce exactly what the stateful ph15_step produces on the same inputs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "ph15_sl.h"

#define N_STEPS 600

static ph15_controller ctl;
static ph15_params params;
static ph15_state s_a, s_b, s_arr_a, s_arr_b;

/* a moving arm (joint angles), a moving reference, and one device error at k = 500 */
static void sample(int k, ph15_input *in) {
    const double t = 1e-3 * (double)k;
    memset(in, 0, sizeof *in);
    in->sample_id = (uint32_t)k;
    in->device_ok = k == 500 ? 0 : 1;
    in->dt = (ph15_real)1e-3;
    in->q[0] = (ph15_real)(0.1 * sin(2.0 * t));
    in->q[1] = (ph15_real)(0.2 + 0.1 * sin(3.0 * t));
    in->q[2] = (ph15_real)(0.3 + 0.1 * cos(2.5 * t) - 0.1);
    in->x_d[0] = (ph15_real)(0.02 * sin(t));
    in->x_d[1] = (ph15_real)(0.01 * t);
    in->xd_d[0] = (ph15_real)(0.02 * cos(t));
    in->xd_d[1] = (ph15_real)0.01;
    in->xdd_d[0] = (ph15_real)(-0.02 * sin(t));
}

static void test_unit_delay_wiring_equals_stateful(void **unused) {
    ph15_config cfg;
    ph15_input in;
    ph15_output o_ref, o_sl;
    ph15_real q0[3], tau[3], f_hat[3];
    uint32_t flags;
    int32_t fault;
    int k, faulted_at = -1;
    double peak = 0.0;
    (void)unused;
    ph15_config_default(&cfg);
    assert_int_equal(ph15_init(&ctl, &cfg, NULL), PH15_OK);
    assert_int_equal(ph15_sl_init(&cfg, &params), PH15_OK);
    sample(0, &in);
    memcpy(q0, in.q, sizeof q0);
    assert_int_equal(ph15_reset(&ctl, q0, 0u), PH15_OK);
    assert_int_equal(ph15_sl_reset(&params, NULL, q0, 0u, &s_a), PH15_OK);
    assert_int_equal(ph15_sl_reset(&params, NULL, q0, 0u, &s_arr_a), PH15_OK);
    for (k = 1; k <= N_STEPS; ++k) {
        const int32_t st_ref = (sample(k, &in), ph15_step(&ctl, &in, &o_ref));
        const int32_t st_sl = ph15_sl_step(&params, &s_a, &in, &s_b, &o_sl);
        const int32_t st_arr = ph15_sl_step_arrays(&params, &s_arr_a, &s_arr_b, in.sample_id,
                                                   in.dt, in.q, in.x_d, in.xd_d, in.xdd_d,
                                                   in.device_ok, tau, f_hat, &flags, &fault);
        assert_int_equal(st_sl, st_ref);
        assert_int_equal(st_arr, st_ref);
        assert_memory_equal(o_sl.tau, o_ref.tau, sizeof o_ref.tau);
        assert_memory_equal(o_sl.f_hat, o_ref.f_hat, sizeof o_ref.f_hat);
        assert_memory_equal(o_sl.tau_ndob, o_ref.tau_ndob, sizeof o_ref.tau_ndob);
        assert_int_equal(o_sl.flags, o_ref.flags);
        assert_int_equal(o_sl.fault, o_ref.fault);
        assert_memory_equal(tau, o_ref.tau, sizeof tau);
        assert_memory_equal(f_hat, o_ref.f_hat, sizeof f_hat);
        assert_int_equal(flags, o_ref.flags);
        assert_int_equal(fault, o_ref.fault);
        /* Unit Delay: the output state becomes the next input state (a copy) */
        memcpy(&s_a, &s_b, sizeof s_a);
        memcpy(&s_arr_a, &s_arr_b, sizeof s_arr_a);
        peak = fmax(peak, fabs((double)o_ref.tau[1]));
        if (faulted_at < 0 && st_ref == PH15_FAULTED) {
            faulted_at = k;
        }
    }
    assert_int_equal(faulted_at, 500); /* device_ok = 0 reached the runtime */
    assert_int_equal(fault, PH15_CAUSE_DEVICE);
    assert_true(peak > 0.01);
    print_message("%d samples bit-identical (struct and array forms), peak |tau2| %.3f N m\n",
                  N_STEPS, peak);
}

static void test_invalid_config_and_null(void **unused) {
    ph15_config cfg;
    ph15_input in;
    ph15_output out;
    ph15_real tau[3] = {7, 7, 7};
    const ph15_real q0[3] = {0, 0, 0};
    (void)unused;
    ph15_config_default(&cfg);
    cfg.K[1] = 1.0; /* K not symmetric */
    assert_int_equal(ph15_sl_init(&cfg, &params), PH15_ERR_CONFIG);
    assert_int_equal(ph15_sl_reset(&params, NULL, q0, 0u, &s_a), PH15_ERR_STATE);
    sample(1, &in);
    memset(&out, 0x5a, sizeof out); /* what the output bus held before */
    assert_int_equal(ph15_sl_step(&params, &s_a, &in, &s_b, &out), PH15_ERR_STATE);
    {
        static const ph15_output zero; /* no controller: every output 0, tau included */
        assert_memory_equal(&out, &zero, sizeof out);
    }
    {
        ph15_real f_hat[3] = {7, 7, 7};
        uint32_t flags = 7u;
        int32_t fault = 7;
        assert_int_equal(ph15_sl_step_arrays(&params, &s_a, &s_b, 1u, in.dt, in.q, in.x_d,
                                             in.xd_d, in.xdd_d, 1, tau, f_hat, &flags, &fault),
                         PH15_ERR_STATE);
        /* the ports do not keep their last values (a Simulink output would command the
         * last torque): zero torque and force, and a fault code that is not a cause */
        assert_true(tau[0] == 0 && tau[1] == 0 && tau[2] == 0);
        assert_true(f_hat[0] == 0 && f_hat[1] == 0 && f_hat[2] == 0);
        assert_int_equal(flags, 0u);
        assert_int_equal(fault, PH15_SL_FAULT_NOT_RUNNING);
    }
    assert_int_equal(ph15_sl_init(NULL, &params), PH15_ERR_NULL);
    tau[1] = 7;
    assert_int_equal(ph15_sl_step_arrays(&params, &s_a, &s_b, 1u, in.dt, NULL, in.x_d, in.xd_d,
                                         in.xdd_d, 1, tau, NULL, NULL, NULL),
                     PH15_ERR_NULL);
    assert_true(tau[1] == 0);
    assert_int_equal(ph15_sl_reset(&params, NULL, q0, 0u, NULL), PH15_ERR_NULL);
}

/* Claim (ph15_sl.h ph15_sl_reset): the reset carries the motor thermal model of the state
 * the model held (s_prev) into the new one, so a recovery wired into a fresh buffer does
 * not cool the motors: windings seeded at 99 degC keep the folded-back limit; without
 * s_prev a zeroed buffer starts at ambient with the full limit. */
static void test_reset_carries_the_thermal_model(void **unused) {
    static ph15_state fresh;
    ph15_config cfg;
    ph15_real q0[3] = {(ph15_real)0.1, (ph15_real)0.3, (ph15_real)0.4};
    ph15_real w[3], h[3];
    int i;
    (void)unused;
    ph15_config_default(&cfg);
    assert_int_equal(ph15_sl_init(&cfg, &params), PH15_OK);
    assert_int_equal(ph15_sl_reset(&params, NULL, q0, 0u, &s_a), PH15_OK);
    for (i = 0; i < 3; ++i) {
        w[i] = (ph15_real)99.0;
        h[i] = (ph15_real)60.0;
    }
    assert_int_equal(ph15_thermal_set_pure(&params, &s_a, w, h), PH15_OK);
    memset(&fresh, 0, sizeof fresh);
    assert_int_equal(ph15_sl_reset(&params, &s_a, q0, 5u, &fresh), PH15_OK);
    for (i = 0; i < 3; ++i) {
        assert_true(fresh.T_w[i] == s_a.T_w[i] && fresh.T_h[i] == s_a.T_h[i]);
        assert_true(fresh.tau_lim[i] < cfg.tau_max[i]); /* still folded back */
    }
    assert_int_equal(fresh.last_id, 5u);
    assert_int_equal(ph15_sl_reset(&params, &s_a, q0, 6u, &s_a), PH15_OK); /* in place */
    assert_true(s_a.tau_lim[1] < cfg.tau_max[1]);
    memset(&fresh, 0, sizeof fresh);
    assert_int_equal(ph15_sl_reset(&params, NULL, q0, 7u, &fresh), PH15_OK);
    for (i = 0; i < 3; ++i) {
        assert_true(fresh.T_w[i] == (ph15_real)0.0 && fresh.tau_lim[i] == cfg.tau_max[i]);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unit_delay_wiring_equals_stateful),
        cmocka_unit_test(test_invalid_config_and_null),
        cmocka_unit_test(test_reset_carries_the_thermal_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
