/*
 * ph15_config.c - defaults (Table I "Simulation" column) and validation of ph15_config.
 *
 * Validation rejects, never repairs: the first bad field is reported by name.
 */
#include <string.h>

#include "ph15_internal.h"

/* Unit plausibility (reliability.md (b) row 24, swapped units): a revolute joint's limit
 * beyond one turn is degrees given for radians; a length beyond 2 m (the PHANToM 1.5A's tip
 * moves within about 0.4 m) is millimetres given for metres. */
#define PH15_TWO_PI_LIMIT PH15_R(6.283185307179586)
#define PH15_LENGTH_LIMIT_M PH15_R(2.0)

#ifdef PH15_USE_FLOAT
static const ph15_real k_default_p[PH15_NP] = PH15_P_SET_CAVUSOGLU2002_F;
#else
static const ph15_real k_default_p[PH15_NP] = PH15_P_SET_CAVUSOGLU2002;
#endif

static void set3(ph15_real v[3], ph15_real a, ph15_real b, ph15_real c) {
    v[0] = a;
    v[1] = b;
    v[2] = c;
}

static void set_diag(ph15_real A[9], ph15_real d) {
    int i;
    for (i = 0; i < 9; ++i) {
        A[i] = PH15_R(0.0);
    }
    A[0] = d;
    A[4] = d;
    A[8] = d;
}

void ph15_config_default(ph15_config *cfg) {
    int i;
    if (cfg == NULL) {
        return;
    }
    memset(cfg, 0, sizeof(*cfg));
    for (i = 0; i < PH15_NP; ++i) {
        cfg->p_model[i] = k_default_p[i];
    }
    cfg->law = PH15_LAW_V2;
    set_diag(cfg->K, PH15_R(7.5));               /* Table I: K_m = 7.5 I N/m */
    set_diag(cfg->D, PH15_R(5.477225575051661)); /* Table I: D_m = 2 sqrt(7.5) I N s/m */
    cfg->gravity_off = 0;

    cfg->reference = PH15_REF_INPUT;
    cfg->circle_radius = PH15_R(0.02); /* eq. 12: R = 0.02 m */
    cfg->circle_period = PH15_R(5.0);  /* eq. 12: t1 = 5 s */
    set3(cfg->setpoint, PH15_R(0.01), PH15_R(0.04), PH15_R(0.0)); /* Condition 3 */
    cfg->setpoint_ramp_time = PH15_R(2.0);                         /* Condition 3: 2 s */
    cfg->ref_smoothing_tau = PH15_R(0.0);
    cfg->ref_pos_limit = PH15_R(0.5);
    cfg->ref_vel_limit = PH15_R(2.0);
    cfg->ref_acc_limit = PH15_R(50.0);

    set3(cfg->ndob_Mhat, PH15_R(1.0e-3), PH15_R(1.0e-3), PH15_R(1.0e-3)); /* Table I */
    set3(cfg->ndob_Y, PH15_R(9.58e-3), PH15_R(9.58e-3), PH15_R(9.58e-3)); /* Table I */
    cfg->ndob_discretization = PH15_NDOB_ZOH;
    /* OFFLINE holds the captured estimate as a tip force through each pose's J^T: a tool's
     * weight stays compensated while the surgeon moves the scope. The literal constant
     * joint torque (JOINT) misses part of it after a move and, in AUTO, can keep the
     * detector OFFLINE while the arm sinks (a 0.3 kg tool lifted by 2 N with the pHRI gains
     * fell to q_range; CARTESIAN: 13 mm drift, runtime/python/tests/test_offline_frame.py) */
    cfg->offline_frame = PH15_OFFLINE_CARTESIAN;
    cfg->ndob_mode = PH15_NDOB_ONLINE;
    cfg->blend_time = PH15_R(0.05);

    cfg->handson_on_N = PH15_R(0.5);
    cfg->handson_off_N = PH15_R(0.2);
    cfg->handson_dwell_on = PH15_R(0.05);
    cfg->handson_dwell_off = PH15_R(0.3);
    cfg->handson_baseline_tau = PH15_R(1.0);

    /* 5 % of |det J| at home with C02 lengths (l1^2 l2 = 7.86e-3 m^3) */
    cfg->dls_det_threshold = PH15_R(3.93e-4);
    cfg->dls_lambda_max = PH15_R(0.02);

    cfg->use_host_qd = 1;
    /* Encoder: 2 pi / (4096 eta) = (1.153, 1.370, 1.370)e-4 rad (phantom_model.md §5). A 1 kHz
     * backward difference turns it into up to 0.137 rad/s of quantisation noise (~0.056 rad/s
     * rms: the difference of two uniform errors, res / (sqrt 6 T)). That noise is differenced,
     * i.e. concentrated near Nyquist, so a first-order 50 Hz low-pass cuts it to ~0.010 rad/s
     * rms, for a lag of 1/(2 pi 50 Hz) = 3.2 ms (+ T/2 from the difference): far below the
     * impedance (~1.6 Hz) and observer (L = 9.58 1/s) time scales. MAHI's hardware filters at
     * 50 Hz too. Measured in runtime/python/tests/test_velocity_filter.py. */
    cfg->qd_filter_cutoff_hz = PH15_R(50.0);
    set3(cfg->v_max, PH15_R(10.0), PH15_R(10.0), PH15_R(10.0));
    /* 4 encoder counts of margin per sample */
    set3(cfg->jump_margin, PH15_R(4.6e-4), PH15_R(5.5e-4), PH15_R(5.5e-4));
    cfg->dt_nominal = PH15_R(1.0e-3);
    cfg->dt_min = PH15_R(0.5e-3);
    cfg->dt_max = PH15_R(1.5e-3);
    /* 0.25 s: the stalls of a non-RT host loop (reliability.md (b) row 7 injects 5, 30 and
     * 100 ms) are credited as the time they took, with margin; at v_max = 10 rad/s the
     * encoder-jump check then already allows 2.5 rad, most of a joint's range, so a longer
     * interval could not be checked against anything and stays unknown time (dt_nominal) */
    cfg->dt_stall_max = PH15_R(0.25);

    /* stall torque x capstan ratio (phantom_model.md §5), held for seconds only: the
     * thermal model below folds the limit back toward the continuous rating tau_cont */
    set3(cfg->tau_max, PH15_R(1.716), PH15_R(1.445), PH15_R(1.445));
    set3(cfg->dtau_max, PH15_R(20.0), PH15_R(20.0), PH15_R(20.0)); /* 0.02 N m per ms */
    /* [U1] limits (phantom_model.md §1.4) */
    set3(cfg->q_min, PH15_R(-1.5708), PH15_R(-1.07), PH15_R(-0.40));
    set3(cfg->q_max, PH15_R(1.5708), PH15_R(1.97), PH15_R(2.92));
    cfg->coupling_min = PH15_R(-0.93);
    cfg->coupling_max = PH15_R(0.95);
    cfg->q_plausible_margin = PH15_R(0.3);
    cfg->joint_wall_k = PH15_R(10.0); /* MAHI's hard-stop springs */
    cfg->joint_wall_d = PH15_R(0.1);
    cfg->joint_wall_tau_max = PH15_R(0.5);
    /* 40 rad/s^2: the bounded braking torque (0.5 N m) decelerates the heaviest axis (the
     * turret with the arm out: Mhat_11 <= 4.9e-3 kg m^2 over the joint box with the default
     * p_model) at >= 100 rad/s^2, and joints 2, 3 (Mhat_22 = 2.4e-3, Mhat_33 = 0.9e-3) even
     * against gravity, so the assumed deceleration is reachable with margin. At the
     * surgeon's 0.5 rad/s the limit starts 0.003 rad before the stop, at 2 rad/s 0.05 rad
     * before it. Gain: the hard-stop damping (0.1 N m s/rad). */
    cfg->joint_brake_acc = PH15_R(40.0);
    cfg->joint_brake_d = PH15_R(0.1);
    set3(cfg->ws_min, PH15_R(-0.15), PH15_R(-0.15), PH15_R(-0.20));
    set3(cfg->ws_max, PH15_R(0.15), PH15_R(0.20), PH15_R(0.20));
    cfg->ws_wall_k = PH15_R(200.0);
    cfg->ws_wall_d = PH15_R(5.0);
    cfg->ws_wall_f_max = PH15_R(2.0);
    cfg->max_invalid_cycles = 1; /* reliability.md (b) row 1: two bad samples -> fault */
    cfg->max_stale_cycles = 2;   /* row 4: k_max = 2 */
    cfg->max_dt_cycles = 3;      /* row 7 */
    cfg->frozen_tau = PH15_R(0.1);
    cfg->frozen_time = PH15_R(0.1);
    cfg->fault_reaction = PH15_REACT_RAMP;
    cfg->ref_fault_reaction = PH15_REACT_HOLD;
    set3(cfg->hold_damping, PH15_R(0.05), PH15_R(0.05), PH15_R(0.05));

    /* motor thermal model: Maxon RE 25 118743 (phantom_model.md §5, the params file's
     * [device]); continuous torque eta x 28.6 mN m. Ambient 40 degC, not the datasheet's
     * 25: the controller cannot measure it, so it assumes the warmest expected. With these
     * values tau_cont held forever heats a winding by 3.25 W x 17.1 K/W = 55.6 K, to
     * 95.6 degC < thermal_max_c (the condition ph15_config_validate checks). */
    cfg->motor_kt = PH15_R(23.4e-3);
    cfg->motor_r = PH15_R(2.18);
    set3(cfg->gear_ratio, PH15_R(13.3), PH15_R(11.2), PH15_R(11.2));
    cfg->thermal_r_wh = PH15_R(3.1);
    cfg->thermal_r_ha = PH15_R(14.0);
    cfg->thermal_tau_w = PH15_R(12.0);
    cfg->thermal_tau_h = PH15_R(612.0);
    cfg->thermal_ambient_c = PH15_R(40.0);
    cfg->thermal_warn_c = PH15_R(90.0);
    cfg->thermal_max_c = PH15_R(100.0);
    set3(cfg->tau_cont, PH15_R(0.380), PH15_R(0.320), PH15_R(0.320));
}

/* --- validation ------------------------------------------------------------------ */

typedef struct checker {
    ph15_config_error *err;
    int ok;
} checker;

static int fail(checker *c, const char *field, const char *reason) {
    if (c->ok && c->err != NULL) {
        c->err->field = field;
        c->err->reason = reason;
    }
    c->ok = 0;
    return 0;
}

static int finite_n(checker *c, const char *field, const ph15_real *v, int n) {
    int i;
    for (i = 0; i < n; ++i) {
        if (!ph15_finite(v[i])) {
            return fail(c, field, "not finite (NaN or Inf)");
        }
    }
    return 1;
}

static int positive_n(checker *c, const char *field, const ph15_real *v, int n) {
    int i;
    if (!finite_n(c, field, v, n)) {
        return 0;
    }
    for (i = 0; i < n; ++i) {
        if (!(v[i] > PH15_R(0.0))) {
            return fail(c, field, "must be > 0");
        }
    }
    return 1;
}

static int nonneg_n(checker *c, const char *field, const ph15_real *v, int n) {
    int i;
    if (!finite_n(c, field, v, n)) {
        return 0;
    }
    for (i = 0; i < n; ++i) {
        if (!(v[i] >= PH15_R(0.0))) {
            return fail(c, field, "must be >= 0");
        }
    }
    return 1;
}

static int enum_in(checker *c, const char *field, int32_t v, int32_t lo, int32_t hi) {
    if (v < lo || v > hi) {
        return fail(c, field, "unknown value");
    }
    return 1;
}

/* Symmetric positive semi-definite: symmetry to rounding, all principal minors >= 0. */
static int sym_psd(checker *c, const char *field, const ph15_real A[9]) {
    ph15_real scale = PH15_R(0.0);
    ph15_real tol;
    int i;
    if (!finite_n(c, field, A, 9)) {
        return 0;
    }
    for (i = 0; i < 9; ++i) {
        scale = ph15_max(scale, PH15_FABS(A[i]));
    }
    tol = PH15_R(1e-9) * scale;
    /* every test is written so that a NaN (a minor overflowing to Inf - Inf for huge
     * entries) fails it: a NaN comparison is false and must not let the matrix through */
    if (!(PH15_FABS(A[1] - A[3]) <= tol) || !(PH15_FABS(A[2] - A[6]) <= tol) ||
        !(PH15_FABS(A[5] - A[7]) <= tol)) {
        return fail(c, field, "not symmetric");
    }
    if (!(A[0] >= PH15_R(0.0)) || !(A[4] >= PH15_R(0.0)) || !(A[8] >= PH15_R(0.0))) {
        return fail(c, field, "not positive semi-definite (negative diagonal)");
    }
    if (!(A[0] * A[4] - A[1] * A[3] >= -tol * scale) ||
        !(A[0] * A[8] - A[2] * A[6] >= -tol * scale) ||
        !(A[4] * A[8] - A[5] * A[7] >= -tol * scale) ||
        !(ph15_det3(A) >= -tol * scale * scale)) {
        return fail(c, field, "not positive semi-definite (negative principal minor)");
    }
    return 1;
}

/* Motor thermal model (ph15_safety.c). Besides positive, finite values and the order
 * ambient < warn < max: (1) tau_cont <= tau_max; (2) forward Euler over the longest
 * interval it is given (dt_stall_max) contracts: dt_stall_max (1/tau_w + (r_ha/r_wh + 1) /
 * tau_h) <= 0.1; (3) the continuous torque held forever keeps the winding below the limit:
 * P_cont (r_wh + r_ha) < max - ambient, P_cont = motor_r (tau_cont / (gear_ratio kt))^2.
 * (3) is what makes the foldback hold the limit: with the winding at the limit and the
 * housing at most at its own equilibrium for that winding temperature, the heat leaving
 * the winding, (max - ambient) / (r_wh + r_ha), then exceeds P_cont. */
static void check_thermal(checker *c, const ph15_config *cfg) {
    int i;
    positive_n(c, "motor_kt", &cfg->motor_kt, 1);
    positive_n(c, "motor_r", &cfg->motor_r, 1);
    positive_n(c, "gear_ratio", cfg->gear_ratio, 3);
    positive_n(c, "thermal_r_wh", &cfg->thermal_r_wh, 1);
    positive_n(c, "thermal_r_ha", &cfg->thermal_r_ha, 1);
    positive_n(c, "thermal_tau_w", &cfg->thermal_tau_w, 1);
    positive_n(c, "thermal_tau_h", &cfg->thermal_tau_h, 1);
    finite_n(c, "thermal_ambient_c", &cfg->thermal_ambient_c, 1);
    finite_n(c, "thermal_warn_c", &cfg->thermal_warn_c, 1);
    finite_n(c, "thermal_max_c", &cfg->thermal_max_c, 1);
    positive_n(c, "tau_cont", cfg->tau_cont, 3);
    if (!c->ok) {
        return;
    }
    if (!(cfg->thermal_ambient_c < cfg->thermal_warn_c &&
          cfg->thermal_warn_c < cfg->thermal_max_c)) {
        fail(c, "thermal_warn_c", "need thermal_ambient_c < thermal_warn_c < thermal_max_c");
        return;
    }
    if (!(cfg->dt_stall_max * (PH15_R(1.0) / cfg->thermal_tau_w +
                               (cfg->thermal_r_ha / cfg->thermal_r_wh + PH15_R(1.0)) /
                                   cfg->thermal_tau_h) <=
          PH15_R(0.1))) {
        fail(c, "thermal_tau_w", "time constants too short for the step's forward Euler "
                                 "over dt_stall_max");
        return;
    }
    for (i = 0; i < 3; ++i) {
        const ph15_real k = cfg->gear_ratio[i] * cfg->motor_kt;
        ph15_real cur, rise;
        /* k^2 underflowing to 0 would be a division by zero (no division then) */
        if (!(k * k > PH15_R(0.0)) || !ph15_finite(cfg->motor_r / (k * k))) {
            fail(c, "motor_kt", "winding loss per torque^2 overflows");
            return;
        }
        cur = cfg->tau_cont[i] / k;
        rise = cfg->motor_r * cur * cur * (cfg->thermal_r_wh + cfg->thermal_r_ha);
        if (!(cfg->tau_cont[i] <= cfg->tau_max[i])) {
            fail(c, "tau_cont", "must be <= tau_max");
            return;
        }
        if (!(rise < cfg->thermal_max_c - cfg->thermal_ambient_c)) {
            fail(c, "tau_cont", "held forever it heats the winding beyond thermal_max_c");
            return;
        }
    }
}

static void check_model(checker *c, const ph15_real *p) {
    static const int masses[] = {PH15_P_BE_M, PH15_P_DF_M, PH15_P_A_M, PH15_P_C_M};
    static const int inertia_diag[] = {PH15_P_BE_IXX, PH15_P_BE_IYY, PH15_P_BE_IZZ,
                                       PH15_P_DF_IXX, PH15_P_DF_IYY, PH15_P_DF_IZZ,
                                       PH15_P_A_IXX,  PH15_P_A_IYY,  PH15_P_A_IZZ,
                                       PH15_P_C_IXX,  PH15_P_C_IYY,  PH15_P_C_IZZ};
    size_t i;
    if (!finite_n(c, "p_model", p, PH15_NP)) {
        return;
    }
    if (!(p[PH15_P_L1] > PH15_R(0.0)) || !(p[PH15_P_L2] > PH15_R(0.0)) ||
        !(p[PH15_P_L3] > PH15_R(0.0))) {
        fail(c, "p_model[PH15_P_L1..L3]", "link lengths must be > 0");
        return;
    }
    if (!(p[PH15_P_GRAVITY] >= PH15_R(0.0))) {
        fail(c, "p_model[PH15_P_GRAVITY]", "must be >= 0");
        return;
    }
    if (!(p[PH15_P_TURRET_IYY] >= PH15_R(0.0)) || !(p[PH15_P_PAYLOAD_MASS] >= PH15_R(0.0)) ||
        !(p[PH15_P_ROTOR_1] >= PH15_R(0.0)) || !(p[PH15_P_ROTOR_2] >= PH15_R(0.0)) ||
        !(p[PH15_P_ROTOR_3] >= PH15_R(0.0))) {
        fail(c, "p_model[turret/payload/rotor]", "must be >= 0");
        return;
    }
    for (i = 0; i < sizeof(masses) / sizeof(masses[0]); ++i) {
        if (!(p[masses[i]] > PH15_R(0.0))) {
            fail(c, "p_model[PH15_P_*_M]", "body mass must be > 0");
            return;
        }
    }
    for (i = 0; i < sizeof(inertia_diag) / sizeof(inertia_diag[0]); ++i) {
        if (!(p[inertia_diag[i]] >= PH15_R(0.0))) {
            fail(c, "p_model[PH15_P_*_I**]", "principal inertia entries must be >= 0");
            return;
        }
    }
}

ph15_status ph15_config_validate(const ph15_config *cfg, ph15_config_error *err) {
    checker ck;
    checker *c = &ck;
    ph15_real L;
    int i;
    ck.err = err;
    ck.ok = 1;
    if (err != NULL) {
        err->field = "";
        err->reason = "";
    }
    if (cfg == NULL) {
        fail(c, "cfg", "NULL");
        return PH15_ERR_NULL;
    }
    check_model(c, cfg->p_model);
    enum_in(c, "law", cfg->law, PH15_LAW_V1, PH15_LAW_V3);
    sym_psd(c, "K", cfg->K);
    sym_psd(c, "D", cfg->D);
    enum_in(c, "gravity_off", cfg->gravity_off, 0, 1);

    enum_in(c, "reference", cfg->reference, PH15_REF_INPUT, PH15_REF_SETPOINT);
    if (positive_n(c, "ref_pos_limit", &cfg->ref_pos_limit, 1) &&
        cfg->ref_pos_limit > PH15_LENGTH_LIMIT_M) {
        fail(c, "ref_pos_limit", "beyond 2 m (millimetres instead of metres?)");
    }
    positive_n(c, "ref_vel_limit", &cfg->ref_vel_limit, 1);
    positive_n(c, "ref_acc_limit", &cfg->ref_acc_limit, 1);
    positive_n(c, "circle_radius", &cfg->circle_radius, 1);
    positive_n(c, "circle_period", &cfg->circle_period, 1);
    if (c->ok && 2 * cfg->circle_radius > cfg->ref_pos_limit) {
        fail(c, "circle_radius", "circle leaves ref_pos_limit");
    }
    if (c->ok) {
        /* eq. 12's own speed R w and acceleration R w^2, w = 2 pi / t1: the generated
         * reference obeys the limits an input reference must (a period in ms instead of
         * s once ran at 12.6 m/s; a tiny one overflowed to an infinite xdd_d) */
        const ph15_real w = PH15_R(6.283185307179586) / cfg->circle_period;
        if (!(cfg->circle_radius * w <= cfg->ref_vel_limit)) {
            fail(c, "circle_period", "the circle's speed R 2 pi / circle_period exceeds "
                                     "ref_vel_limit");
        } else if (!(cfg->circle_radius * w * w <= cfg->ref_acc_limit)) {
            fail(c, "circle_period", "the circle's acceleration R (2 pi / circle_period)^2 "
                                     "exceeds ref_acc_limit");
        }
    }
    if (finite_n(c, "setpoint", cfg->setpoint, 3)) {
        for (i = 0; i < 3; ++i) {
            if (PH15_FABS(cfg->setpoint[i]) > cfg->ref_pos_limit) {
                fail(c, "setpoint", "outside ref_pos_limit");
            }
        }
    }
    nonneg_n(c, "setpoint_ramp_time", &cfg->setpoint_ramp_time, 1);
    nonneg_n(c, "ref_smoothing_tau", &cfg->ref_smoothing_tau, 1);

    positive_n(c, "ndob_Mhat", cfg->ndob_Mhat, 3);
    positive_n(c, "ndob_Y", cfg->ndob_Y, 3);
    enum_in(c, "ndob_discretization", cfg->ndob_discretization, PH15_NDOB_ZOH, PH15_NDOB_EULER);
    enum_in(c, "ndob_mode", cfg->ndob_mode, PH15_NDOB_OFF, PH15_NDOB_AUTO);
    nonneg_n(c, "blend_time", &cfg->blend_time, 1);
    enum_in(c, "offline_frame", cfg->offline_frame, PH15_OFFLINE_JOINT, PH15_OFFLINE_CARTESIAN);

    /* > 0: the release test is |f_hat - baseline| < handson_off_N, never true for 0 */
    positive_n(c, "handson_off_N", &cfg->handson_off_N, 1);
    positive_n(c, "handson_on_N", &cfg->handson_on_N, 1);
    if (c->ok && !(cfg->handson_on_N > cfg->handson_off_N)) {
        fail(c, "handson_on_N", "must exceed handson_off_N (hysteresis)");
    }
    nonneg_n(c, "handson_dwell_on", &cfg->handson_dwell_on, 1);
    nonneg_n(c, "handson_dwell_off", &cfg->handson_dwell_off, 1);
    positive_n(c, "handson_baseline_tau", &cfg->handson_baseline_tau, 1);

    positive_n(c, "dls_det_threshold", &cfg->dls_det_threshold, 1);
    if (positive_n(c, "dls_lambda_max", &cfg->dls_lambda_max, 1) &&
        cfg->dls_lambda_max > PH15_LENGTH_LIMIT_M) {
        /* lambda^2 enters the damped normal equations next to J J^T (~ 0.1 m^2): a huge
         * one overflowed their adjugate to Inf, and Inf * (1 / det) = NaN */
        fail(c, "dls_lambda_max", "beyond 2 m (millimetres instead of metres?)");
    }

    enum_in(c, "use_host_qd", cfg->use_host_qd, 0, 1);
    positive_n(c, "v_max", cfg->v_max, 3);
    nonneg_n(c, "jump_margin", cfg->jump_margin, 3);
    positive_n(c, "dt_nominal", &cfg->dt_nominal, 1);
    positive_n(c, "dt_min", &cfg->dt_min, 1);
    positive_n(c, "dt_max", &cfg->dt_max, 1);
    if (c->ok && !(cfg->dt_min <= cfg->dt_nominal && cfg->dt_nominal <= cfg->dt_max)) {
        fail(c, "dt_min", "need dt_min <= dt_nominal <= dt_max");
    }
    if (c->ok && cfg->dt_max > PH15_R(0.1)) {
        fail(c, "dt_max", "must be <= 0.1 s");
    }
    if (c->ok && cfg->ref_smoothing_tau > PH15_R(0.0) &&
        !(cfg->ref_smoothing_tau >= cfg->dt_min)) {
        /* the filter's derivatives divide by tau: a tau far below a sample smooths nothing
         * and overflowed them to Inf (fuzz finding F6: 4e-314 s under V3 reported an
         * infinite xdd_d from a PH15_OK cycle) */
        fail(c, "ref_smoothing_tau", "0 (off) or at least dt_min");
    }
    /* >= dt_max: the credit rule of ph15_step.c (dt in (0, dt_stall_max] is elapsed time)
     * must cover every plausible dt it covered before; <= 1 s: a longer gap is a lost loop
     * for the host's watchdog, not a stall whose motion the jump check could still bound */
    if (positive_n(c, "dt_stall_max", &cfg->dt_stall_max, 1) && c->ok) {
        if (!(cfg->dt_stall_max >= cfg->dt_max)) {
            fail(c, "dt_stall_max", "must be >= dt_max");
        } else if (cfg->dt_stall_max > PH15_R(1.0)) {
            fail(c, "dt_stall_max", "must be <= 1 s");
        }
    }
    if (positive_n(c, "qd_filter_cutoff_hz", &cfg->qd_filter_cutoff_hz, 1) &&
        !(cfg->qd_filter_cutoff_hz * cfg->dt_nominal < PH15_R(0.5))) {
        fail(c, "qd_filter_cutoff_hz", "must be below the Nyquist frequency 1/(2 dt_nominal)");
    }

    positive_n(c, "tau_max", cfg->tau_max, 3);
    positive_n(c, "dtau_max", cfg->dtau_max, 3);
    if (finite_n(c, "q_min", cfg->q_min, 3) && finite_n(c, "q_max", cfg->q_max, 3)) {
        for (i = 0; i < 3; ++i) {
            if (!(cfg->q_min[i] < cfg->q_max[i])) {
                fail(c, "q_min", "joint limits inverted (q_min >= q_max)");
            }
        }
        /* swapped units (reliability.md (b) row 24): a revolute joint's limits beyond one
         * turn are degrees given for radians, not a configuration */
        for (i = 0; i < 3; ++i) {
            if (PH15_FABS(cfg->q_min[i]) > PH15_TWO_PI_LIMIT) {
                fail(c, "q_min", "beyond +-2 pi rad (degrees instead of radians?)");
            }
            if (PH15_FABS(cfg->q_max[i]) > PH15_TWO_PI_LIMIT) {
                fail(c, "q_max", "beyond +-2 pi rad (degrees instead of radians?)");
            }
        }
    }
    if (finite_n(c, "coupling_min", &cfg->coupling_min, 1) &&
        finite_n(c, "coupling_max", &cfg->coupling_max, 1)) {
        if (!(cfg->coupling_min < cfg->coupling_max)) {
            fail(c, "coupling_min", "coupling limits inverted");
        }
        if (PH15_FABS(cfg->coupling_min) > PH15_TWO_PI_LIMIT) {
            fail(c, "coupling_min", "beyond +-2 pi rad (degrees instead of radians?)");
        }
        if (PH15_FABS(cfg->coupling_max) > PH15_TWO_PI_LIMIT) {
            fail(c, "coupling_max", "beyond +-2 pi rad (degrees instead of radians?)");
        }
    }
    if (nonneg_n(c, "q_plausible_margin", &cfg->q_plausible_margin, 1) &&
        cfg->q_plausible_margin > PH15_TWO_PI_LIMIT) {
        fail(c, "q_plausible_margin", "beyond 2 pi rad (degrees instead of radians?)");
    }
    nonneg_n(c, "joint_wall_k", &cfg->joint_wall_k, 1);
    nonneg_n(c, "joint_wall_d", &cfg->joint_wall_d, 1);
    nonneg_n(c, "joint_wall_tau_max", &cfg->joint_wall_tau_max, 1);
    positive_n(c, "joint_brake_acc", &cfg->joint_brake_acc, 1);
    nonneg_n(c, "joint_brake_d", &cfg->joint_brake_d, 1);
    if (finite_n(c, "ws_min", cfg->ws_min, 3) && finite_n(c, "ws_max", cfg->ws_max, 3)) {
        for (i = 0; i < 3; ++i) {
            if (!(cfg->ws_min[i] < cfg->ws_max[i])) {
                fail(c, "ws_min", "workspace box inverted (ws_min >= ws_max)");
            }
        }
        for (i = 0; i < 3; ++i) {
            if (PH15_FABS(cfg->ws_min[i]) > PH15_LENGTH_LIMIT_M) {
                fail(c, "ws_min", "beyond +-2 m (millimetres instead of metres?)");
            }
            if (PH15_FABS(cfg->ws_max[i]) > PH15_LENGTH_LIMIT_M) {
                fail(c, "ws_max", "beyond +-2 m (millimetres instead of metres?)");
            }
        }
    }
    nonneg_n(c, "ws_wall_k", &cfg->ws_wall_k, 1);
    nonneg_n(c, "ws_wall_d", &cfg->ws_wall_d, 1);
    nonneg_n(c, "ws_wall_f_max", &cfg->ws_wall_f_max, 1);
    if (cfg->max_invalid_cycles < 0 || cfg->max_invalid_cycles > 1000) {
        fail(c, "max_invalid_cycles", "must be in [0, 1000]");
    }
    if (cfg->max_stale_cycles < 0 || cfg->max_stale_cycles > 1000) {
        fail(c, "max_stale_cycles", "must be in [0, 1000]");
    }
    if (cfg->max_dt_cycles < 0 || cfg->max_dt_cycles > 1000) {
        fail(c, "max_dt_cycles", "must be in [0, 1000]");
    }
    positive_n(c, "frozen_tau", &cfg->frozen_tau, 1);
    positive_n(c, "frozen_time", &cfg->frozen_time, 1);
    enum_in(c, "fault_reaction", cfg->fault_reaction, PH15_REACT_RAMP, PH15_REACT_HOLD);
    enum_in(c, "ref_fault_reaction", cfg->ref_fault_reaction, PH15_REACT_RAMP,
            PH15_REACT_HOLD);
    nonneg_n(c, "hold_damping", cfg->hold_damping, 3);
    check_thermal(c, cfg);

    /* derived constants (the same checks as ph15_init, so validate == init) */
    if (c->ok) {
        ph15_real pi[PH15_NPI];
        (void)PH15_GEN_LUMP(cfg->p_model, pi);
        for (i = 0; i < PH15_NPI; ++i) {
            if (!ph15_finite(pi[i])) {
                fail(c, "p_model", "lumped parameters overflow (values too large)");
                break;
            }
        }
    }
    if (c->ok) {
        for (i = 0; i < 3; ++i) {
            /* an L that underflows to 0 is an observer that never converges, and the
             * detector's settling time 5 / L (ph15_params_derive) would divide by it (fuzz
             * finding F4) or overflow; both checks in one condition (one break: MISRA 15.4) */
            L = cfg->ndob_Y[i] / cfg->ndob_Mhat[i];
            if (!ph15_finite(L) || !(L > PH15_R(0.0)) || !ph15_finite(PH15_R(5.0) / L)) {
                fail(c, "ndob_Y",
                     ph15_finite(L) ? "L = Y / Mhat underflows (settling time 5 / L not finite)"
                                    : "L = Y / Mhat overflows");
                break;
            }
        }
    }
    if (c->ok && cfg->ndob_discretization == PH15_NDOB_EULER) {
        for (i = 0; i < 3; ++i) {
            L = cfg->ndob_Y[i] / cfg->ndob_Mhat[i];
            if (!(L * cfg->dt_max < PH15_R(1.0))) {
                fail(c, "ndob_Y", "forward Euler needs L dt_max < 1 (L = Y / Mhat)");
            }
        }
    }
    return c->ok ? PH15_OK : PH15_ERR_CONFIG;
}

/* The derivation behind ph15_init, on a bare ph15_params (ph15_internal.h). The mailbox of
 * ph15_update.c derives into its own slot with it, so a published set is bit for bit what
 * ph15_init would have made of the same config (reliability.md (b) row 21). */
ph15_status ph15_params_derive(ph15_params *p, const ph15_config *cfg, ph15_config_error *err) {
    ph15_status st;
    int i;
    p->magic = 0u;
    st = ph15_config_validate(cfg, err);
    if (st != PH15_OK) {
        return st;
    }
    p->cfg = *cfg;
    (void)PH15_GEN_LUMP(cfg->p_model, p->pi_model);
    for (i = 0; i < PH15_NPI; ++i) {
        if (!ph15_finite(p->pi_model[i])) {
            if (err != NULL) {
                err->field = "p_model";
                err->reason = "lumped parameters overflow (values too large)";
            }
            return PH15_ERR_CONFIG;
        }
    }
    for (i = 0; i < 3; ++i) {
        p->ndob_L[i] = cfg->ndob_Y[i] / cfg->ndob_Mhat[i];
        if (!ph15_finite(p->ndob_L[i])) {
            if (err != NULL) {
                err->field = "ndob_Y";
                err->reason = "L = Y / Mhat overflows";
            }
            return PH15_ERR_CONFIG;
        }
    }
    p->qd_filter_tau = PH15_R(1.0) / (PH15_R(6.283185307179586) * cfg->qd_filter_cutoff_hz);
    /* The torque-rate limit's longest interval (ph15_step.c): what an accepted sample could
     * be credited before stalls were, its own dt_max plus a tolerated run of rejections of
     * one kind at dt_max each. A stall's time is credited to the velocity, the jump check,
     * the observer and the reference, but is no licence for a larger torque step (the
     * torque was held, not ramped, meanwhile): the per-cycle change stays within
     * dtau_max * dt_rate_cap, a bound that existed before. */
    {
        int32_t run = cfg->max_dt_cycles;
        if (cfg->max_stale_cycles > run) {
            run = cfg->max_stale_cycles;
        }
        if (cfg->max_invalid_cycles > run) {
            run = cfg->max_invalid_cycles;
        }
        p->dt_rate_cap = cfg->dt_max * (PH15_R(1.0) + (ph15_real)run);
    }
    /* The hands-on detector's settling time (ph15_ndob.c): the observer estimates a constant
     * load with the error e^{-L t} (ZOH, design_notes.md §2), so after 5 / L the residual of
     * any load the arm can carry (|tau| <= tau_max: a few N at the tip) is below 0.7 % of it,
     * far under handson_on_N; the slowest axis sets the time (0.52 s with Table I's L). */
    {
        ph15_real L_min = p->ndob_L[0];
        for (i = 1; i < 3; ++i) {
            L_min = ph15_min(L_min, p->ndob_L[i]);
        }
        p->handson_settle = PH15_R(5.0) / L_min;
    }
    /* thermal model constants (ph15_safety.c) */
    for (i = 0; i < 3; ++i) { /* finite: ph15_config_validate checked it */
        const ph15_real k = cfg->gear_ratio[i] * cfg->motor_kt;
        p->thermal_p_coef[i] = cfg->motor_r / (k * k);
    }
    p->thermal_cw_inv = cfg->thermal_r_wh / cfg->thermal_tau_w;
    p->thermal_ch_inv = cfg->thermal_r_ha / cfg->thermal_tau_h;
    p->magic = PH15_PARAMS_MAGIC;
    return PH15_OK;
}

ph15_status ph15_init(ph15_controller *c, const ph15_config *cfg, ph15_config_error *err) {
    if (c == NULL) {
        if (err != NULL) {
            err->field = "controller";
            err->reason = "NULL";
        }
        return PH15_ERR_NULL;
    }
    c->state.magic = 0u; /* ph15_reset is required after every init */
    return ph15_params_derive(&c->params, cfg, err);
}
