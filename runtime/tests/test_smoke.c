/* Smoke test: the default controller holds the PHANToM at home in a closed loop with the
 * generated model as the plant, and every output stays finite and within limits. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "ph15/ph15.h"
#include "ph15_internal.h"

static void test_abi(void **unused) {
    (void)unused;
    assert_int_equal(ph15_abi_version(), PH15_ABI_VERSION);
    assert_int_equal(ph15_sizeof_real(), sizeof(ph15_real));
    assert_int_equal(ph15_sizeof_controller(), sizeof(ph15_controller));
}

static void test_default_config_valid(void **unused) {
    ph15_config cfg;
    ph15_config_error err;
    (void)unused;
    ph15_config_default(&cfg);
    assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
}

static void test_closed_loop_hold(void **unused) {
    static ph15_controller c;
    ph15_config cfg;
    ph15_input in;
    ph15_output out;
    ph15_real q[3] = {0, 0, 0}, qd[3] = {0, 0, 0};
    ph15_real pi_plant[PH15_NPI];
    const ph15_real dt = (ph15_real)1e-3;
    int k, i;
    (void)unused;
    ph15_config_default(&cfg);
    cfg.reference = PH15_REF_SETPOINT;
    cfg.setpoint[0] = (ph15_real)0.0;
    cfg.setpoint[1] = (ph15_real)0.0;
    cfg.setpoint[2] = (ph15_real)0.0;
    assert_int_equal(ph15_init(&c, &cfg, NULL), PH15_OK);
    assert_int_equal(ph15_reset(&c, q, 0u), PH15_OK);
    memcpy(pi_plant, c.params.pi_model, sizeof(pi_plant));
    memset(&in, 0, sizeof(in));
    in.device_ok = 1;
    for (k = 1; k <= 3000; ++k) {
        ph15_real x[3], J[9], Jd[9], M[9], S[9], g[3], rhs[3], qdd[3], Minv[9], det;
        in.sample_id = (uint32_t)k;
        in.dt = dt;
        for (i = 0; i < 3; ++i) {
            in.q[i] = q[i];
        }
        assert_true(ph15_step(&c, &in, &out) == PH15_OK);
        for (i = 0; i < 3; ++i) {
            assert_true(isfinite(out.tau[i]));
            assert_true(fabs((double)out.tau[i]) <= (double)cfg.tau_max[i]);
        }
        /* plant: M qdd = tau - S qd - g, semi-implicit Euler (smoke test only) */
        PH15_GEN_DYNAMICS(q, qd, pi_plant, x, J, Jd, M, S, g);
        ph15_mv(S, qd, rhs);
        for (i = 0; i < 3; ++i) {
            rhs[i] = out.tau[i] - rhs[i] - g[i];
        }
        det = ph15_det3(M);
        Minv[0] = (M[4] * M[8] - M[5] * M[7]) / det;
        Minv[1] = (M[2] * M[7] - M[1] * M[8]) / det;
        Minv[2] = (M[1] * M[5] - M[2] * M[4]) / det;
        Minv[3] = (M[5] * M[6] - M[3] * M[8]) / det;
        Minv[4] = (M[0] * M[8] - M[2] * M[6]) / det;
        Minv[5] = (M[2] * M[3] - M[0] * M[5]) / det;
        Minv[6] = (M[3] * M[7] - M[4] * M[6]) / det;
        Minv[7] = (M[1] * M[6] - M[0] * M[7]) / det;
        Minv[8] = (M[0] * M[4] - M[1] * M[3]) / det;
        ph15_mv(Minv, rhs, qdd);
        for (i = 0; i < 3; ++i) {
            qd[i] += dt * qdd[i];
            q[i] += dt * qd[i];
        }
    }
    /* held at home within a millimetre */
    for (i = 0; i < 3; ++i) {
        assert_true(fabs((double)out.x[i]) < 1e-3);
    }
}

/* Claim (ph15.h, README): after a PH15_OK step the state's work memory holds that cycle's
 * model terms (ph15_state.model: the generated dynamics at the sample's q and the velocity
 * used, bit for bit) and J^-1 (ph15_state.Jinv: J^-1 J = I away from singular poses). */
static void test_work_memory_holds_the_cycle_terms(void **unused) {
    static ph15_controller c;
    ph15_config cfg;
    ph15_input in;
    ph15_output out;
    const ph15_real q0[3] = {(ph15_real)0.1, (ph15_real)0.3, (ph15_real)0.5};
    int k, i, j;
    (void)unused;
    ph15_config_default(&cfg);
    cfg.reference = PH15_REF_SETPOINT;
    assert_int_equal(ph15_init(&c, &cfg, NULL), PH15_OK);
    assert_int_equal(ph15_reset(&c, q0, 0u), PH15_OK);
    memset(&in, 0, sizeof(in));
    in.device_ok = 1;
    for (k = 1; k <= 50; ++k) {
        ph15_model_terms m;
        ph15_real I[9];
        in.sample_id = (uint32_t)k;
        in.dt = (ph15_real)1e-3;
        for (i = 0; i < 3; ++i) {
            in.q[i] = q0[i] + (ph15_real)(1e-4 * k * (i + 1));
        }
        assert_int_equal(ph15_step(&c, &in, &out), PH15_OK);
        assert_int_equal(out.flags & PH15_FLAG_DLS, 0);
        PH15_GEN_DYNAMICS(in.q, out.qd, c.params.pi_model, m.x, m.J, m.Jdot, m.M, m.S, m.g);
        assert_memory_equal(&m, &c.state.model, sizeof(m));
        for (i = 0; i < 3; ++i) {
            for (j = 0; j < 3; ++j) {
                I[3 * i + j] = c.state.Jinv[3 * i + 0] * m.J[0 + j] +
                               c.state.Jinv[3 * i + 1] * m.J[3 + j] +
                               c.state.Jinv[3 * i + 2] * m.J[6 + j];
                assert_true(fabs((double)I[3 * i + j] - (i == j ? 1.0 : 0.0)) <
                            (sizeof(ph15_real) == 4 ? 1e-4 : 1e-12));
            }
        }
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_abi),
        cmocka_unit_test(test_default_config_valid),
        cmocka_unit_test(test_closed_loop_hold),
        cmocka_unit_test(test_work_memory_holds_the_cycle_terms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
