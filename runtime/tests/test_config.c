/*
 * test_config.c - configuration validation and API misuse (reliability.md (b) rows 2 and
 * 24: parameter faults are rejected on the non-RT side, before they reach the loop).
 *
 * Every real-valued field of ph15_config is set, one element at a time, to NaN, +Inf
 * and -Inf; every field with a sign requirement to 0 / a negative value; every enum out
 * of range; every cross-field condition violated. Each case must return PH15_ERR_CONFIG
 * from both ph15_config_validate and ph15_init, and ph15_config_error.field must name the
 * field (the C name), so an operator can find the bad entry.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "plant.h"

static ph15_controller g_c; /* ~7 kB: static, not on the stack */

/* Both entry points reject cfg, and name `field` (reason containing `reason`, if given). */
static void expect_reject(const ph15_config *cfg, const char *field, const char *reason,
                          const char *what) {
    ph15_config_error e1, e2;
    ph15_status s1, s2;
    s1 = ph15_config_validate(cfg, &e1);
    s2 = ph15_init(&g_c, cfg, &e2);
    if (s1 != PH15_ERR_CONFIG || s2 != PH15_ERR_CONFIG || strcmp(e1.field, field) != 0 ||
        strcmp(e2.field, field) != 0 ||
        (reason != NULL &&
         (strstr(e1.reason, reason) == NULL || strstr(e2.reason, reason) == NULL))) {
        print_error("case %s: validate=%d field='%s' reason='%s'; init=%d field='%s' reason='%s'; "
                    "expected field '%s' reason '%s'\n",
                    what, (int)s1, e1.field, e1.reason, (int)s2, e2.field, e2.reason, field,
                    reason != NULL ? reason : "(any)");
        fail();
    }
    /* a refused init leaves the controller unusable */
    {
        ph15_input in;
        ph15_output out;
        memset(&in, 0, sizeof(in));
        assert_int_equal(ph15_step(&g_c, &in, &out), PH15_ERR_STATE);
        assert_int_equal(ph15_reset(&g_c, in.q, 0u), PH15_ERR_STATE);
    }
    /* a NULL err is allowed */
    assert_int_equal(ph15_config_validate(cfg, NULL), PH15_ERR_CONFIG);
}

/* Claim: the defaults (Table I "Simulation" column) are valid, ph15_init accepts them and
 * reports an empty field/reason; the other stored parameter set (MAHI CAD) is valid too. */
static void test_defaults_valid(void **unused) {
    ph15_config cfg;
    ph15_config_error err;
#ifdef PH15_USE_FLOAT
    static const ph15_real mahi[PH15_NP] = PH15_P_SET_MAHI_CAD_F;
#else
    static const ph15_real mahi[PH15_NP] = PH15_P_SET_MAHI_CAD;
#endif
    (void)unused;
    ph15_config_default(&cfg);
    assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
    assert_string_equal(err.field, "");
    assert_string_equal(err.reason, "");
    assert_int_equal(ph15_init(&g_c, &cfg, &err), PH15_OK);
    assert_int_equal(g_c.params.magic, PH15_PARAMS_MAGIC);
    memcpy(cfg.p_model, mahi, sizeof(mahi));
    assert_int_equal(ph15_init(&g_c, &cfg, &err), PH15_OK);
    ph15_config_default(NULL); /* documented as "never fails": must not crash */
}

/* Every ph15_real field of ph15_config, with its C name and length. */
typedef struct real_field {
    const char *name;
    size_t offset;
    int count;
} real_field;

#define RF(f, n) {#f, offsetof(ph15_config, f), n}
static const real_field k_real_fields[] = {
    RF(p_model, PH15_NP), RF(K, 9), RF(D, 9), RF(circle_radius, 1), RF(circle_period, 1),
    RF(setpoint, 3), RF(setpoint_ramp_time, 1), RF(ref_smoothing_tau, 1),
    RF(ref_pos_limit, 1), RF(ref_vel_limit, 1), RF(ref_acc_limit, 1), RF(ndob_Mhat, 3),
    RF(ndob_Y, 3), RF(blend_time, 1), RF(handson_on_N, 1), RF(handson_off_N, 1),
    RF(handson_dwell_on, 1), RF(handson_dwell_off, 1), RF(handson_baseline_tau, 1),
    RF(dls_det_threshold, 1), RF(dls_lambda_max, 1), RF(qd_filter_cutoff_hz, 1),
    RF(v_max, 3), RF(jump_margin, 3), RF(dt_nominal, 1), RF(dt_min, 1), RF(dt_max, 1),
    RF(dt_stall_max, 1),
    RF(tau_max, 3), RF(dtau_max, 3), RF(q_min, 3), RF(q_max, 3), RF(coupling_min, 1),
    RF(coupling_max, 1), RF(q_plausible_margin, 1), RF(joint_wall_k, 1), RF(joint_wall_d, 1),
    RF(joint_wall_tau_max, 1), RF(joint_brake_acc, 1), RF(joint_brake_d, 1), RF(ws_min, 3), RF(ws_max, 3), RF(ws_wall_k, 1),
    RF(ws_wall_d, 1), RF(ws_wall_f_max, 1), RF(frozen_tau, 1), RF(frozen_time, 1),
    RF(hold_damping, 3), RF(motor_kt, 1), RF(motor_r, 1), RF(gear_ratio, 3),
    RF(thermal_r_wh, 1), RF(thermal_r_ha, 1), RF(thermal_tau_w, 1), RF(thermal_tau_h, 1),
    RF(thermal_ambient_c, 1), RF(thermal_warn_c, 1), RF(thermal_max_c, 1), RF(tau_cont, 3),
};
#define N_REAL_FIELDS ((int)(sizeof(k_real_fields) / sizeof(k_real_fields[0])))

static ph15_real *field_ptr(ph15_config *cfg, const real_field *f) {
    return (ph15_real *)(void *)((char *)cfg + f->offset);
}

/* Claim: the table above covers every ph15_real of ph15_config: the reals it lists plus
 * the twelve int32 fields account for the struct's size up to alignment padding. */
static void test_field_table_complete(void **unused) {
    size_t reals = 0;
    int i;
    (void)unused;
    for (i = 0; i < N_REAL_FIELDS; ++i) {
        reals += (size_t)k_real_fields[i].count * sizeof(ph15_real);
    }
    /* law, gravity_off, reference, ndob_discretization, ndob_mode, offline_frame,
     * use_host_qd, max_invalid_cycles, max_stale_cycles, max_dt_cycles, fault_reaction,
     * ref_fault_reaction */
    assert_true(reals + 12u * sizeof(int32_t) <= sizeof(ph15_config));
    /* at most one 4-byte pad per int32 field between reals (double build) */
    assert_true(sizeof(ph15_config) - reals - 12u * sizeof(int32_t) <= 12u * 4u);
}

/* Claim (rows 2, 24): NaN (quiet, signalling), +Inf and -Inf in any element of any real
 * field (K, D, tau_max, p_model entries, observer gains, payload mass, ...) is rejected
 * with that field's name and a "not finite" reason. */
static void test_nonfinite_every_field(void **unused) {
    const ph15_real bad[4] = {t_qnan(), t_snan(), t_inf(), -t_inf()};
    ph15_config base, cfg;
    int f, i, b, cases = 0;
    char what[96];
    (void)unused;
    ph15_config_default(&base);
    for (f = 0; f < N_REAL_FIELDS; ++f) {
        for (i = 0; i < k_real_fields[f].count; ++i) {
            for (b = 0; b < 4; ++b) {
                cfg = base;
                field_ptr(&cfg, &k_real_fields[f])[i] = bad[b];
                snprintf(what, sizeof(what), "%s[%d] = bad#%d", k_real_fields[f].name, i, b);
                expect_reject(&cfg, k_real_fields[f].name, "not finite", what);
                cases += 1;
            }
        }
    }
    print_message("non-finite cases rejected with the field named: %d\n", cases);
}

typedef struct sign_case {
    const char *field;
    size_t offset;
    int count;
    int strict; /* 1: must be > 0 (0 rejected); 0: must be >= 0 (0 accepted) */
} sign_case;

#define SC(f, n, s) {#f, offsetof(ph15_config, f), n, s}
static const sign_case k_sign_cases[] = {
    SC(ref_pos_limit, 1, 1), SC(ref_vel_limit, 1, 1), SC(ref_acc_limit, 1, 1),
    SC(circle_radius, 1, 1), SC(circle_period, 1, 1), SC(setpoint_ramp_time, 1, 0),
    SC(ref_smoothing_tau, 1, 0), SC(ndob_Mhat, 3, 1), SC(ndob_Y, 3, 1), SC(blend_time, 1, 0),
    SC(handson_on_N, 1, 1), SC(handson_off_N, 1, 1), SC(handson_dwell_on, 1, 0),
    SC(handson_dwell_off, 1, 0), SC(handson_baseline_tau, 1, 1), SC(dls_det_threshold, 1, 1),
    SC(dls_lambda_max, 1, 1), SC(v_max, 3, 1), SC(jump_margin, 3, 0), SC(dt_nominal, 1, 1),
    SC(dt_min, 1, 1), SC(dt_max, 1, 1), SC(dt_stall_max, 1, 1), SC(qd_filter_cutoff_hz, 1, 1),
    SC(tau_max, 3, 1),
    SC(dtau_max, 3, 1), SC(q_plausible_margin, 1, 0), SC(joint_wall_k, 1, 0),
    SC(joint_wall_d, 1, 0), SC(joint_wall_tau_max, 1, 0), SC(joint_brake_acc, 1, 1),
    SC(joint_brake_d, 1, 0), SC(ws_wall_k, 1, 0),
    SC(ws_wall_d, 1, 0), SC(ws_wall_f_max, 1, 0), SC(frozen_tau, 1, 1), SC(frozen_time, 1, 1),
    SC(hold_damping, 3, 0), SC(motor_kt, 1, 1), SC(motor_r, 1, 1), SC(gear_ratio, 3, 1),
    SC(thermal_r_wh, 1, 1), SC(thermal_r_ha, 1, 1), SC(thermal_tau_w, 1, 1),
    SC(thermal_tau_h, 1, 1), SC(tau_cont, 3, 1),
};

/* Claim: negative values are rejected wherever a sign is required, and zero wherever
 * > 0 is required (limits, gains, periods, thresholds), naming the field; zero is
 * accepted where >= 0 is documented (e.g. blend_time = 0: switch without blend). */
static void test_sign_requirements(void **unused) {
    ph15_config base, cfg;
    ph15_config_error err;
    size_t k;
    int i;
    char what[96];
    (void)unused;
    ph15_config_default(&base);
    for (k = 0; k < sizeof(k_sign_cases) / sizeof(k_sign_cases[0]); ++k) {
        const sign_case *sc = &k_sign_cases[k];
        for (i = 0; i < sc->count; ++i) {
            ph15_real *v;
            cfg = base;
            v = (ph15_real *)(void *)((char *)&cfg + sc->offset);
            v[i] = PH15_R(-1e-3);
            snprintf(what, sizeof(what), "%s[%d] < 0", sc->field, i);
            expect_reject(&cfg, sc->field, sc->strict ? "must be > 0" : "must be >= 0", what);
            v[i] = PH15_R(0.0);
            snprintf(what, sizeof(what), "%s[%d] = 0", sc->field, i);
            if (sc->strict) {
                expect_reject(&cfg, sc->field, "must be > 0", what);
            } else {
                /* >= 0 fields accept 0 */
                if (ph15_config_validate(&cfg, &err) != PH15_OK) {
                    print_error("%s: rejected (%s: %s)\n", what, err.field, err.reason);
                    fail();
                }
            }
        }
    }
}

/* Claim: p_model is checked physically: link lengths and body masses > 0; gravity,
 * turret inertia, payload mass, rotor inertias and principal inertias >= 0. */
static void test_model_parameters(void **unused) {
    static const struct {
        int index;
        ph15_real value;
        const char *field;
    } cases[] = {
        {PH15_P_L1, PH15_R(0.0), "p_model[PH15_P_L1..L3]"},
        {PH15_P_L2, PH15_R(-0.17), "p_model[PH15_P_L1..L3]"},
        {PH15_P_L3, PH15_R(0.0), "p_model[PH15_P_L1..L3]"},
        {PH15_P_GRAVITY, PH15_R(-9.81), "p_model[PH15_P_GRAVITY]"},
        {PH15_P_TURRET_IYY, PH15_R(-1e-4), "p_model[turret/payload/rotor]"},
        {PH15_P_PAYLOAD_MASS, PH15_R(-0.3), "p_model[turret/payload/rotor]"},
        {PH15_P_ROTOR_1, PH15_R(-1e-6), "p_model[turret/payload/rotor]"},
        {PH15_P_ROTOR_3, PH15_R(-1e-6), "p_model[turret/payload/rotor]"},
        {PH15_P_BE_M, PH15_R(0.0), "p_model[PH15_P_*_M]"},
        {PH15_P_DF_M, PH15_R(-0.1), "p_model[PH15_P_*_M]"},
        {PH15_P_A_M, PH15_R(0.0), "p_model[PH15_P_*_M]"},
        {PH15_P_C_M, PH15_R(0.0), "p_model[PH15_P_*_M]"},
        {PH15_P_BE_IXX, PH15_R(-1e-6), "p_model[PH15_P_*_I**]"},
        {PH15_P_C_IZZ, PH15_R(-1e-9), "p_model[PH15_P_*_I**]"},
    };
    ph15_config base, cfg;
    ph15_config_error err;
    size_t k;
    char what[64];
    (void)unused;
    ph15_config_default(&base);
    for (k = 0; k < sizeof(cases) / sizeof(cases[0]); ++k) {
        cfg = base;
        cfg.p_model[cases[k].index] = cases[k].value;
        snprintf(what, sizeof(what), "p_model[%d] = %g", cases[k].index, (double)cases[k].value);
        expect_reject(&cfg, cases[k].field, NULL, what);
    }
    /* a payload (0.3 kg scope + camera) is a valid model */
    cfg = base;
    cfg.p_model[PH15_P_PAYLOAD_MASS] = PH15_R(0.3);
    assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
}

static void set_sym(ph15_real A[9], ph15_real a00, ph15_real a11, ph15_real a22, ph15_real a01,
                    ph15_real a02, ph15_real a12) {
    A[0] = a00;
    A[4] = a11;
    A[8] = a22;
    A[1] = A[3] = a01;
    A[2] = A[6] = a02;
    A[5] = A[7] = a12;
}

/* Claim: K and D must be symmetric and positive semi-definite: an asymmetric matrix, a
 * negative diagonal entry, a negative 2x2 principal minor and a negative determinant with
 * all 2x2 minors >= 0 are each rejected with the matrix named; PSD but singular matrices
 * (e.g. K = 0: pure damping) are accepted. */
static void test_stiffness_damping_matrices(void **unused) {
    ph15_config base, cfg;
    ph15_config_error err;
    int which;
    (void)unused;
    ph15_config_default(&base);
    for (which = 0; which < 2; ++which) {
        const char *name = which == 0 ? "K" : "D";
        ph15_real *A;
        cfg = base;
        A = which == 0 ? cfg.K : cfg.D;
        A[1] = PH15_R(1.0); /* A[3] stays 0 */
        expect_reject(&cfg, name, "not symmetric", "asymmetric");
        cfg = base;
        A = which == 0 ? cfg.K : cfg.D;
        set_sym(A, PH15_R(7.5), PH15_R(-7.5), PH15_R(7.5), 0, 0, 0);
        expect_reject(&cfg, name, "positive semi-definite", "negative diagonal");
        cfg = base;
        A = which == 0 ? cfg.K : cfg.D;
        set_sym(A, PH15_R(1.0), PH15_R(1.0), PH15_R(1.0), PH15_R(2.0), 0, 0);
        expect_reject(&cfg, name, "positive semi-definite", "2x2 minor");
        cfg = base;
        A = which == 0 ? cfg.K : cfg.D;
        /* |off-diagonals| < 1: every 2x2 minor is 1 - 0.81 > 0, det = -2.888 */
        set_sym(A, PH15_R(1.0), PH15_R(1.0), PH15_R(1.0), PH15_R(0.9), PH15_R(0.9), PH15_R(-0.9));
        expect_reject(&cfg, name, "positive semi-definite", "3x3 determinant");
        /* largest finite entries: the minors overflow to Inf - Inf = NaN; a NaN comparison
         * must not let the matrix through (reject, never repair) */
        cfg = base;
        A = which == 0 ? cfg.K : cfg.D;
        set_sym(A, T_BIG, T_BIG, T_BIG, T_BIG, T_BIG, T_BIG);
        expect_reject(&cfg, name, NULL, "overflowing minors");
        /* singular PSD: accepted */
        cfg = base;
        A = which == 0 ? cfg.K : cfg.D;
        set_sym(A, 0, 0, 0, 0, 0, 0);
        assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
        set_sym(A, PH15_R(1.0), PH15_R(1.0), PH15_R(0.0), PH15_R(1.0), 0, 0);
        assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
    }
}

/* Claim: every enum-valued field outside its range is rejected ("unknown value") and
 * the cycle counters outside [0, 1000] are rejected, each with its field name. */
static void test_enums_and_counters(void **unused) {
    static const struct {
        size_t offset;
        const char *field;
        int32_t bad[3];
    } cases[] = {
        {offsetof(ph15_config, law), "law", {0, 4, INT32_MIN}},
        {offsetof(ph15_config, gravity_off), "gravity_off", {-1, 2, INT32_MAX}},
        {offsetof(ph15_config, reference), "reference", {-1, 3, INT32_MAX}},
        {offsetof(ph15_config, ndob_discretization), "ndob_discretization", {-1, 2, 99}},
        {offsetof(ph15_config, ndob_mode), "ndob_mode", {-1, 4, INT32_MIN}},
        {offsetof(ph15_config, offline_frame), "offline_frame", {-1, 2, INT32_MAX}},
        {offsetof(ph15_config, use_host_qd), "use_host_qd", {-1, 2, 7}},
        {offsetof(ph15_config, fault_reaction), "fault_reaction", {-1, 2, INT32_MAX}},
        {offsetof(ph15_config, ref_fault_reaction), "ref_fault_reaction", {-1, 2, INT32_MIN}},
        {offsetof(ph15_config, max_invalid_cycles), "max_invalid_cycles", {-1, 1001, INT32_MIN}},
        {offsetof(ph15_config, max_stale_cycles), "max_stale_cycles", {-1, 1001, INT32_MAX}},
        {offsetof(ph15_config, max_dt_cycles), "max_dt_cycles", {-1, 1001, INT32_MIN}},
    };
    ph15_config base, cfg;
    size_t k;
    int b;
    char what[64];
    (void)unused;
    ph15_config_default(&base);
    for (k = 0; k < sizeof(cases) / sizeof(cases[0]); ++k) {
        for (b = 0; b < 3; ++b) {
            int32_t *v;
            cfg = base;
            v = (int32_t *)(void *)((char *)&cfg + cases[k].offset);
            *v = cases[k].bad[b];
            snprintf(what, sizeof(what), "%s = %ld", cases[k].field, (long)cases[k].bad[b]);
            expect_reject(&cfg, cases[k].field, NULL, what);
        }
    }
}

/* Claim: the cross-field conditions are enforced: q_min < q_max per joint (equal and
 * inverted rejected), coupling and workspace limits ordered, dt_min <= dt_nominal <=
 * dt_max <= 0.1 s, filter cutoff below Nyquist, hands-on on-threshold > off-threshold,
 * the circle and the set-point inside ref_pos_limit, and forward-Euler observers need
 * L dt_max < 1 (L = Y / Mhat), while the exact (ZOH) discretisation accepts any L. */
/* Claim (reliability.md (b) row 24, swapped units): joint and coupling limits given in
 * degrees (beyond +-2 pi), a plausibility margin beyond 2 pi, and a workspace box or a
 * reference limit given in millimetres (beyond 2 m) are refused naming the field; the
 * largest values in radians and metres pass. */
static void test_swapped_units(void **unused) {
    ph15_config base, cfg;
    ph15_config_error err;
    int j;
    (void)unused;
    ph15_config_default(&base);
    for (j = 0; j < 3; ++j) {
        cfg = base;
        cfg.q_max[j] = PH15_R(90.0); /* degrees */
        expect_reject(&cfg, "q_max", "degrees instead of radians", "q_max in degrees");
        cfg = base;
        cfg.q_min[j] = PH15_R(-90.0);
        expect_reject(&cfg, "q_min", "degrees instead of radians", "q_min in degrees");
        cfg = base;
        cfg.ws_max[j] = PH15_R(150.0); /* millimetres */
        expect_reject(&cfg, "ws_max", "millimetres instead of metres", "ws_max in mm");
        cfg = base;
        cfg.ws_min[j] = PH15_R(-150.0);
        expect_reject(&cfg, "ws_min", "millimetres instead of metres", "ws_min in mm");
    }
    cfg = base;
    cfg.coupling_max = PH15_R(55.0);
    expect_reject(&cfg, "coupling_max", "degrees instead of radians", "coupling in degrees");
    cfg = base;
    cfg.coupling_min = PH15_R(-53.0);
    expect_reject(&cfg, "coupling_min", "degrees instead of radians", "coupling in degrees");
    cfg = base;
    cfg.q_plausible_margin = PH15_R(17.0);
    expect_reject(&cfg, "q_plausible_margin", "degrees instead of radians", "margin in deg");
    cfg = base;
    cfg.ref_pos_limit = PH15_R(500.0);
    expect_reject(&cfg, "ref_pos_limit", "millimetres instead of metres", "ref limit in mm");
    /* the extremes in SI units are configurations */
    cfg = base;
    for (j = 0; j < 3; ++j) {
        cfg.q_min[j] = PH15_R(-6.28);
        cfg.q_max[j] = PH15_R(6.28);
        cfg.ws_min[j] = PH15_R(-2.0);
        cfg.ws_max[j] = PH15_R(2.0);
    }
    cfg.coupling_min = PH15_R(-6.28);
    cfg.coupling_max = PH15_R(6.28);
    cfg.ref_pos_limit = PH15_R(2.0);
    assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
}

static void test_cross_field(void **unused) {
    ph15_config base, cfg;
    ph15_config_error err;
    int j;
    char what[64];
    (void)unused;
    ph15_config_default(&base);
    for (j = 0; j < 3; ++j) {
        cfg = base;
        cfg.q_max[j] = cfg.q_min[j];
        snprintf(what, sizeof(what), "q_min[%d] == q_max", j);
        expect_reject(&cfg, "q_min", "inverted", what);
        cfg.q_max[j] = cfg.q_min[j] - PH15_R(0.1);
        snprintf(what, sizeof(what), "q_min[%d] > q_max", j);
        expect_reject(&cfg, "q_min", "inverted", what);
        cfg = base;
        cfg.ws_max[j] = cfg.ws_min[j];
        expect_reject(&cfg, "ws_min", "inverted", "ws_min == ws_max");
    }
    cfg = base;
    cfg.coupling_max = cfg.coupling_min;
    expect_reject(&cfg, "coupling_min", "inverted", "coupling_min == coupling_max");

    cfg = base;
    cfg.dt_min = PH15_R(1.1e-3); /* > dt_nominal = 1 ms */
    expect_reject(&cfg, "dt_min", "dt_min <= dt_nominal <= dt_max", "dt_min > dt_nominal");
    cfg = base;
    cfg.dt_max = PH15_R(0.9e-3); /* < dt_nominal */
    expect_reject(&cfg, "dt_min", "dt_min <= dt_nominal <= dt_max", "dt_nominal > dt_max");
    cfg = base;
    cfg.dt_max = PH15_R(0.2);
    expect_reject(&cfg, "dt_max", "0.1", "dt_max > 0.1 s");
    cfg = base;
    cfg.qd_filter_cutoff_hz = PH15_R(500.0); /* = 1 / (2 dt_nominal) */
    expect_reject(&cfg, "qd_filter_cutoff_hz", "Nyquist", "cutoff at Nyquist");

    cfg = base;
    cfg.handson_on_N = cfg.handson_off_N;
    expect_reject(&cfg, "handson_on_N", "hysteresis", "hands-on on == off");
    cfg.handson_on_N = cfg.handson_off_N * PH15_R(0.5);
    expect_reject(&cfg, "handson_on_N", "hysteresis", "hands-on on < off");

    cfg = base;
    cfg.circle_radius = cfg.ref_pos_limit; /* circle spans 2 R */
    expect_reject(&cfg, "circle_radius", "ref_pos_limit", "circle too large");
    cfg = base;
    cfg.circle_period = PH15_R(0.01); /* 5 ms instead of 5 s: R w = 12.6 m/s */
    expect_reject(&cfg, "circle_period", "ref_vel_limit", "circle too fast");
    cfg = base;
    cfg.circle_period = PH15_R(1e-30); /* w^2 overflows in float: still rejected */
    expect_reject(&cfg, "circle_period", "ref_vel_limit", "circle period tiny");
    cfg = base; /* speed within the limit, acceleration beyond it: R w <= 2, R w^2 > 50 */
    cfg.circle_radius = PH15_R(0.1);
    cfg.circle_period = PH15_R(0.35); /* R w = 1.80 m/s, R w^2 = 32.2: accepted */
    if (ph15_config_validate(&cfg, &err) != PH15_OK) {
        print_error("circle R = 0.1 m, t1 = 0.35 s rejected: %s: %s\n", err.field, err.reason);
        fail();
    }
    cfg.ref_acc_limit = PH15_R(30.0);
    expect_reject(&cfg, "circle_period", "ref_acc_limit", "circle acceleration");
    cfg = base;
    cfg.ref_smoothing_tau = cfg.dt_min * PH15_R(0.5); /* positive but below a sample */
    expect_reject(&cfg, "ref_smoothing_tau", "dt_min", "smoothing shorter than dt_min");
    cfg.ref_smoothing_tau = cfg.dt_min; /* the shortest accepted */
    if (ph15_config_validate(&cfg, &err) != PH15_OK) {
        print_error("ref_smoothing_tau = dt_min rejected: %s: %s\n", err.field, err.reason);
        fail();
    }
    cfg = base;
    cfg.dls_lambda_max = PH15_R(2.5);
    expect_reject(&cfg, "dls_lambda_max", "2 m", "dls_lambda_max in mm");
    cfg = base;
    cfg.setpoint[1] = cfg.ref_pos_limit * PH15_R(1.01);
    expect_reject(&cfg, "setpoint", "ref_pos_limit", "setpoint outside");

    cfg = base;
    cfg.ndob_discretization = PH15_NDOB_EULER;
    assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK); /* L dt_max = 0.014 */
    for (j = 0; j < 3; ++j) {
        cfg = base;
        cfg.ndob_discretization = PH15_NDOB_EULER;
        cfg.ndob_Y[j] = PH15_R(1.0); /* L = 1000 1/s, L dt_max = 1.5 */
        snprintf(what, sizeof(what), "Euler, L[%d] dt_max = 1.5", j);
        expect_reject(&cfg, "ndob_Y", "L dt_max < 1", what);
        cfg.ndob_discretization = PH15_NDOB_ZOH;
        assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
    }
}

/* Claim: dt_stall_max (the longest rejected dt credited as elapsed time) is refused naming
 * the field when NaN, +-Inf, 0, negative, below dt_max (the plausible dts it must cover)
 * or above 1 s; the bounds themselves (= dt_max, = 1 s) are configurations. */
static void test_dt_stall_max(void **unused) {
    const ph15_real nonfinite[3] = {t_qnan(), t_inf(), -t_inf()};
    ph15_config base, cfg;
    ph15_config_error err;
    int b;
    (void)unused;
    ph15_config_default(&base);
    for (b = 0; b < 3; ++b) {
        cfg = base;
        cfg.dt_stall_max = nonfinite[b];
        expect_reject(&cfg, "dt_stall_max", "not finite", "dt_stall_max non-finite");
    }
    cfg = base;
    cfg.dt_stall_max = PH15_R(0.0);
    expect_reject(&cfg, "dt_stall_max", "must be > 0", "dt_stall_max = 0");
    cfg.dt_stall_max = -PH15_R(0.1);
    expect_reject(&cfg, "dt_stall_max", "must be > 0", "dt_stall_max < 0");
    cfg = base;
#ifdef PH15_USE_FLOAT
    cfg.dt_stall_max = nextafterf(cfg.dt_max, 0.0f);
#else
    cfg.dt_stall_max = nextafter(cfg.dt_max, 0.0);
#endif
    expect_reject(&cfg, "dt_stall_max", "must be >= dt_max", "dt_stall_max just below dt_max");
    cfg.dt_stall_max = cfg.dt_min;
    expect_reject(&cfg, "dt_stall_max", "must be >= dt_max", "dt_stall_max = dt_min");
    cfg.dt_stall_max = cfg.dt_max;
    assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
#ifdef PH15_USE_FLOAT
    cfg.dt_stall_max = nextafterf(1.0f, 2.0f);
#else
    cfg.dt_stall_max = nextafter(1.0, 2.0);
#endif
    expect_reject(&cfg, "dt_stall_max", "<= 1 s", "dt_stall_max just above 1 s");
    cfg.dt_stall_max = PH15_R(250.0); /* milliseconds given for seconds */
    expect_reject(&cfg, "dt_stall_max", "<= 1 s", "dt_stall_max = 250 (ms?)");
    cfg.dt_stall_max = PH15_R(1.0);
    assert_int_equal(ph15_config_validate(&cfg, &err), PH15_OK);
}

/* Claim: ph15_init derives the torque-rate limit's interval cap as dt_max (1 + the longest
 * tolerated rejection run), whichever of max_dt_cycles, max_stale_cycles and
 * max_invalid_cycles is the largest (each counter in turn, and all 0), never below one
 * dt_max. */
static void test_rate_cap_derived(void **unused) {
    static const int32_t runs[4][3] = {{3, 2, 1}, {0, 7, 1}, {2, 0, 9}, {0, 0, 0}};
    ph15_config cfg;
    int k;
    (void)unused;
    for (k = 0; k < 4; ++k) {
        int32_t longest = 0;
        int i;
        ph15_config_default(&cfg);
        cfg.max_dt_cycles = runs[k][0];
        cfg.max_stale_cycles = runs[k][1];
        cfg.max_invalid_cycles = runs[k][2];
        for (i = 0; i < 3; ++i) {
            longest = runs[k][i] > longest ? runs[k][i] : longest;
        }
        assert_int_equal(ph15_init(&g_c, &cfg, NULL), PH15_OK);
        assert_true(fabs((double)g_c.params.dt_rate_cap -
                         (double)cfg.dt_max * (1.0 + (double)longest)) <=
                    4.0 * T_EPS * (double)g_c.params.dt_rate_cap);
        assert_true(g_c.params.dt_rate_cap >= cfg.dt_max);
    }
}

/* Claim (ph15.h, ph15_params.handson_settle): the hands-on detector's settling time is five
 * time constants of the slowest observer axis, 5 / min_i (Y_i / Mhat_i), whichever axis that
 * is (default: 5 / 9.58 = 0.522 s). */
static void test_handson_settle_derived(void **unused) {
    static const double Y[3][3] = {{9.58e-3, 9.58e-3, 9.58e-3},
                                   {2e-2, 5e-3, 1e-2},
                                   {2e-2, 1e-2, 4e-3}};
    ph15_config cfg;
    int k, i;
    (void)unused;
    for (k = 0; k < 3; ++k) {
        double L_min = HUGE_VAL;
        ph15_config_default(&cfg);
        for (i = 0; i < 3; ++i) {
            cfg.ndob_Y[i] = (ph15_real)Y[k][i];
            L_min = fmin(L_min, (double)cfg.ndob_Y[i] / (double)cfg.ndob_Mhat[i]);
        }
        assert_int_equal(ph15_init(&g_c, &cfg, NULL), PH15_OK);
        assert_true(fabs((double)g_c.params.handson_settle - 5.0 / L_min) <=
                    8.0 * T_EPS * (5.0 / L_min));
    }
}

/* Claim: values that are finite but overflow the derived constants are rejected by BOTH
 * ph15_config_validate and ph15_init (the header promises the same checks): link lengths
 * whose squares overflow the lumped parameters, and L = Y / Mhat overflowing. */
static void test_derived_overflow(void **unused) {
    ph15_config base, cfg;
    int j;
    (void)unused;
    ph15_config_default(&base);
    cfg = base;
#ifdef PH15_USE_FLOAT
    cfg.p_model[PH15_P_L1] = PH15_R(1e30);
#else
    cfg.p_model[PH15_P_L1] = PH15_R(1e200);
#endif
    expect_reject(&cfg, "p_model", "overflow", "lumped overflow");
    for (j = 0; j < 3; ++j) {
        cfg = base;
        cfg.ndob_Y[j] = T_BIG;
        cfg.ndob_Mhat[j] = PH15_R(1e-3);
        expect_reject(&cfg, "ndob_Y", "overflow", "L overflow");
        /* fuzz finding F4: L underflowing to 0 (or so small that the detector's settling
         * time 5 / L overflows) is rejected, not divided by */
        cfg = base;
        cfg.ndob_Y[j] = PH15_R(1.2e-38); /* a normal float; / T_BIG underflows in both builds */
        cfg.ndob_Mhat[j] = T_BIG;
        expect_reject(&cfg, "ndob_Y", "underflows", "L underflow");
    }
}

/* Claim: NULL pointers are refused with PH15_ERR_NULL by every entry point (and
 * ph15_record_copy copies nothing), never dereferenced. */
static void test_null_pointers(void **unused) {
    ph15_config cfg;
    ph15_config_error err;
    ph15_input in;
    ph15_output out;
    ph15_state s2;
    ph15_record rec[4];
    const ph15_real q[3] = {0, 0, 0};
    (void)unused;
    ph15_config_default(&cfg);
    memset(&in, 0, sizeof(in));
    assert_int_equal(ph15_init(NULL, &cfg, &err), PH15_ERR_NULL);
    assert_string_equal(err.field, "controller");
    assert_int_equal(ph15_init(NULL, &cfg, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_init(&g_c, NULL, &err), PH15_ERR_NULL);
    assert_string_equal(err.field, "cfg");
    assert_int_equal(ph15_config_validate(NULL, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_init(&g_c, &cfg, NULL), PH15_OK);
    assert_int_equal(ph15_reset(NULL, q, 0u), PH15_ERR_NULL);
    assert_int_equal(ph15_reset(&g_c, NULL, 0u), PH15_ERR_NULL);
    assert_int_equal(ph15_reset(&g_c, q, 0u), PH15_OK);
    assert_int_equal(ph15_step(NULL, &in, &out), PH15_ERR_NULL);
    assert_int_equal(ph15_step(&g_c, NULL, &out), PH15_ERR_NULL);
    assert_int_equal(ph15_step(&g_c, &in, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_set_mode(NULL, PH15_NDOB_OFF), PH15_ERR_NULL);
    assert_int_equal(ph15_step_pure(NULL, &g_c.state, &in, &s2, &out), PH15_ERR_NULL);
    assert_int_equal(ph15_step_pure(&g_c.params, NULL, &in, &s2, &out), PH15_ERR_NULL);
    assert_int_equal(ph15_step_pure(&g_c.params, &g_c.state, NULL, &s2, &out), PH15_ERR_NULL);
    assert_int_equal(ph15_step_pure(&g_c.params, &g_c.state, &in, NULL, &out), PH15_ERR_NULL);
    assert_int_equal(ph15_step_pure(&g_c.params, &g_c.state, &in, &s2, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_reset_pure(NULL, q, 0u, &s2), PH15_ERR_NULL);
    assert_int_equal(ph15_reset_pure(&g_c.params, NULL, 0u, &s2), PH15_ERR_NULL);
    assert_int_equal(ph15_reset_pure(&g_c.params, q, 0u, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_set_mode_pure(NULL, &s2, 0), PH15_ERR_NULL);
    assert_int_equal(ph15_set_mode_pure(&g_c.params, NULL, 0), PH15_ERR_NULL);
    assert_int_equal(ph15_record_copy(NULL, rec, 4), 0);
    assert_int_equal(ph15_record_copy(&g_c.state, NULL, 4), 0);
    assert_int_equal(ph15_record_copy(&g_c.state, rec, 0), 0);
    assert_int_equal(ph15_record_copy(&g_c.state, rec, -1), 0);
    assert_string_equal(ph15_cause_name(-1), "unknown");
    assert_string_equal(ph15_cause_name(PH15_CAUSE_COUNT), "unknown");
    assert_string_equal(ph15_status_name(42), "unknown");
    assert_string_equal(ph15_cause_name(PH15_CAUSE_ENCODER_FROZEN), "encoder_frozen");
}

/* Claim: the state machine is enforced: stepping (or setting a mode) before ph15_init or
 * before ph15_reset returns PH15_ERR_STATE; ph15_reset before ph15_init too; a bad mode
 * is PH15_ERR_ARG; ph15_reset with NaN/Inf/implausible q is PH15_ERR_ARG and leaves the
 * previous state (here: a latched fault) untouched. */
static void test_state_machine(void **unused) {
    ph15_config cfg;
    ph15_input in;
    ph15_output out;
    ph15_real q[3] = {0, 0, 0};
    int j;
    (void)unused;
    ph15_config_default(&cfg);
    memset(&in, 0, sizeof(in));
    in.device_ok = 1;
    in.dt = T_DT;
    in.sample_id = 1u;
    memset(&g_c, 0, sizeof(g_c));
    assert_int_equal(ph15_step(&g_c, &in, &out), PH15_ERR_STATE);
    assert_int_equal(ph15_reset(&g_c, q, 0u), PH15_ERR_STATE);
    assert_int_equal(ph15_set_mode(&g_c, PH15_NDOB_OFF), PH15_ERR_STATE);
    assert_int_equal(ph15_init(&g_c, &cfg, NULL), PH15_OK);
    assert_int_equal(ph15_step(&g_c, &in, &out), PH15_ERR_STATE); /* not reset yet */
    assert_int_equal(ph15_set_mode(&g_c, PH15_NDOB_OFF), PH15_ERR_STATE);
    {
        ph15_state s2;
        memset(&s2, 0, sizeof(s2));
        assert_int_equal(ph15_step_pure(&g_c.params, &s2, &in, &s2, &out), PH15_ERR_STATE);
    }
    assert_int_equal(ph15_reset(&g_c, q, 0u), PH15_OK);
    assert_int_equal(ph15_set_mode(&g_c, -1), PH15_ERR_ARG);
    assert_int_equal(ph15_set_mode(&g_c, PH15_NDOB_AUTO + 1), PH15_ERR_ARG);
    assert_int_equal(ph15_step(&g_c, &in, &out), PH15_OK);

    /* latch a fault (device error), then try to reset with bad q */
    in.sample_id = 2u;
    in.device_ok = 0;
    assert_int_equal(ph15_step(&g_c, &in, &out), PH15_FAULTED);
    assert_int_equal(out.fault, PH15_CAUSE_DEVICE);
    for (j = 0; j < 3; ++j) {
        const ph15_real bad[5] = {t_qnan(), t_snan(), t_inf(), -t_inf(),
                                  cfg.q_max[j] + cfg.q_plausible_margin + PH15_R(0.01)};
        int b;
        for (b = 0; b < 5; ++b) {
            q[0] = q[1] = q[2] = PH15_R(0.0);
            q[j] = bad[b];
            assert_int_equal(ph15_reset(&g_c, q, 10u), PH15_ERR_ARG);
            assert_int_equal(g_c.state.fault, PH15_CAUSE_DEVICE); /* still latched */
        }
        q[j] = cfg.q_min[j] - cfg.q_plausible_margin - PH15_R(0.01);
        assert_int_equal(ph15_reset(&g_c, q, 10u), PH15_ERR_ARG);
    }
    q[0] = q[1] = q[2] = PH15_R(0.0);
    assert_int_equal(ph15_reset(&g_c, q, 10u), PH15_OK);
    assert_int_equal(g_c.state.fault, PH15_CAUSE_NONE);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_field_table_complete),
        cmocka_unit_test(test_nonfinite_every_field),
        cmocka_unit_test(test_sign_requirements),
        cmocka_unit_test(test_model_parameters),
        cmocka_unit_test(test_stiffness_damping_matrices),
        cmocka_unit_test(test_enums_and_counters),
        cmocka_unit_test(test_cross_field),
        cmocka_unit_test(test_dt_stall_max),
        cmocka_unit_test(test_rate_cap_derived),
        cmocka_unit_test(test_handson_settle_derived),
        cmocka_unit_test(test_swapped_units),
        cmocka_unit_test(test_derived_overflow),
        cmocka_unit_test(test_null_pointers),
        cmocka_unit_test(test_state_machine),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
