/*
 * fuzz_init.c - libFuzzer target over the runtime's configuration validation: ph15_init on
 * fuzzed ph15_config bytes (double; float with -DPH15_USE_FLOAT), then a short fuzzed run of
 * every configuration it accepts.
 *
 * Input: byte 0 bit 0 selects how the configuration is made:
 *   RAW    the whole struct from the bytes (every field any bit pattern, enums any int32);
 *   EDITS  ph15_config_default() plus (byte 1 % 16) edits, each = field (1 byte), element
 *          (1 byte), value kind (1 byte), value (8 bytes): raw double bits, a special value
 *          (0, -0, NaN, +-Inf, DBL_MIN, subnormal, +-DBL_MAX, 1e+-300, ...), the default
 *          scaled by 2^k, negated, or a small integer for int32 fields.
 * The rest of the input are RANGED records (fuzz_driver.h) for the accepted configuration.
 * Properties:
 *   C1  ph15_init returns PH15_OK or PH15_ERR_CONFIG, and ph15_config_validate agrees;
 *   C2  on PH15_ERR_CONFIG err.field and err.reason are non-empty strings, and the
 *       controller is left unusable (ph15_reset / ph15_step return PH15_ERR_STATE);
 *   C3  on PH15_OK, the negative statuses are the documented ones (step before reset ->
 *       PH15_ERR_STATE, NULL arguments -> PH15_ERR_NULL, reset at a NaN q -> PH15_ERR_ARG),
 *       ph15_reset at the middle of the joint box succeeds (P6), and every step
 *       keeps P1..P4 and P7 of fuzz_driver.h: an accepted configuration never leads to a
 *       crash, a sanitizer report, a non-finite / out-of-limit / too-fast torque or any
 *       non-finite output. (P5, "a valid sample stream never faults", is not asserted
 *       here: a configuration may legitimately make the model overflow, which latches
 *       PH15_CAUSE_NUMERIC.)
 */
#include <float.h>
#include <stddef.h>

#include "fuzz_driver.h"

typedef struct fz_field {
    const char *name;
    size_t offset;
    int count;
    int is_int;
} fz_field;

#define FR(f, n) {#f, offsetof(ph15_config, f), n, 0}
#define FI(f) {#f, offsetof(ph15_config, f), 1, 1}

static const fz_field k_fields[] = {
    FR(p_model, PH15_NP), FI(law), FR(K, 9), FR(D, 9), FI(gravity_off), FI(reference),
    FR(circle_radius, 1), FR(circle_period, 1), FR(setpoint, 3), FR(setpoint_ramp_time, 1),
    FR(ref_smoothing_tau, 1), FR(ref_pos_limit, 1), FR(ref_vel_limit, 1),
    FR(ref_acc_limit, 1), FR(ndob_Mhat, 3), FR(ndob_Y, 3), FI(ndob_discretization),
    FI(ndob_mode), FR(blend_time, 1), FI(offline_frame), FR(handson_on_N, 1), FR(handson_off_N, 1),
    FR(handson_dwell_on, 1), FR(handson_dwell_off, 1), FR(handson_baseline_tau, 1),
    FR(dls_det_threshold, 1), FR(dls_lambda_max, 1), FI(use_host_qd),
    FR(qd_filter_cutoff_hz, 1), FR(v_max, 3), FR(jump_margin, 3), FR(dt_nominal, 1),
    FR(dt_min, 1), FR(dt_max, 1), FR(dt_stall_max, 1), FR(tau_max, 3), FR(dtau_max, 3),
    FR(q_min, 3), FR(q_max, 3),
    FR(coupling_min, 1), FR(coupling_max, 1), FR(q_plausible_margin, 1), FR(joint_wall_k, 1),
    FR(joint_wall_d, 1), FR(joint_wall_tau_max, 1), FR(joint_brake_acc, 1),
    FR(joint_brake_d, 1), FR(ws_min, 3), FR(ws_max, 3),
    FR(ws_wall_k, 1), FR(ws_wall_d, 1), FR(ws_wall_f_max, 1), FI(max_invalid_cycles),
    FI(max_stale_cycles), FI(max_dt_cycles), FR(frozen_tau, 1), FR(frozen_time, 1),
    FI(fault_reaction), FI(ref_fault_reaction), FR(hold_damping, 3),
    FR(motor_kt, 1), FR(motor_r, 1), FR(gear_ratio, 3), FR(thermal_r_wh, 1),
    FR(thermal_r_ha, 1), FR(thermal_tau_w, 1), FR(thermal_tau_h, 1), FR(thermal_ambient_c, 1),
    FR(thermal_warn_c, 1), FR(thermal_max_c, 1), FR(tau_cont, 3),
};
#define FZ_NFIELDS ((int)(sizeof k_fields / sizeof k_fields[0]))

static const double k_special[16] = {
    0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 1e300, DBL_MIN, 4.9e-324, DBL_MAX, -DBL_MAX, 1e-12,
    1e12, 3.4e38, 1.2e-38, 1.4e-45};

static int g_verbose; /* PH15_FUZZ_VERBOSE=1: print the edits (triage of a crash) */

static void edit(ph15_config *cfg, fz_reader *r) {
    const fz_field *f = &k_fields[fz_u8(r) % FZ_NFIELDS];
    const int elem = (int)(fz_u8(r) % (uint8_t)f->count);
    const uint8_t kind = fz_u8(r);
    const uint64_t bits = fz_u64(r);
    char *base = (char *)cfg + f->offset;
    if (f->is_int) {
        int32_t v;
        memcpy(&v, base, sizeof v);
        switch (kind % 4) {
        case 0:
            v = (int32_t)(uint32_t)bits;
            break;
        case 1:
            v = (int32_t)(bits % 9u) - 2; /* -2 .. 6 */
            break;
        case 2:
            v = (bits & 1u) ? INT32_MAX : INT32_MIN;
            break;
        default:
            v = (int32_t)(bits % 2001u) - 1000;
            break;
        }
        memcpy(base, &v, sizeof v);
        if (g_verbose) {
            fprintf(stderr, "edit: %s = %d\n", f->name, (int)v);
        }
        return;
    }
    {
        ph15_real *slot = (ph15_real *)(void *)base + elem;
        double v = (double)*slot;
        double raw;
        switch (kind % 6) {
        case 0:
            memcpy(&raw, &bits, sizeof raw);
            v = raw;
            break;
        case 1:
            v = (bits & 16u) ? -k_special[bits % 16u] : k_special[bits % 16u];
            break;
        case 2: /* scale the current value by 2^k, k in -64..63 */
            v = ldexp(v, (int)(bits % 128u) - 64);
            break;
        case 3:
            v = -v;
            break;
        case 4:
            v = (bits & 1u) ? (double)NAN : ((bits & 2u) ? (double)INFINITY : -(double)INFINITY);
            break;
        default: /* a nearby value: current * (1 + u), u in [-1, 1] */
            v = v * (1.0 + ((double)(bits >> 11) / 9007199254740992.0 * 2.0 - 1.0));
            break;
        }
        *slot = (ph15_real)v; /* double -> float: out-of-range -> +-Inf (IEEE, not UB) */
        if (g_verbose) {
            fprintf(stderr, "edit: %s[%d] = %.17g\n", f->name, elem, (double)*slot);
        }
    }
}

static int nonempty(const char *s) { return s != NULL && s[0] != '\0'; }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static ph15_controller c;
    ph15_config cfg;
    ph15_config_error err, err2;
    ph15_status st, st2;
    fz_reader r;
    fz_drv d;
    uint8_t mode;
    int i, n;
    if (size < 2) {
        return 0;
    }
    fz_init(&r, data, size);
    g_verbose = getenv("PH15_FUZZ_VERBOSE") != NULL;
    mode = fz_u8(&r);
    if (mode & 1u) {
        fz_bytes(&r, &cfg, sizeof cfg);
    } else {
        ph15_config_default(&cfg);
        n = fz_u8(&r) % 16;
        for (i = 0; i < n; ++i) {
            edit(&cfg, &r);
        }
    }
    memset(&c, 0xA5, sizeof c); /* garbage, as a caller's uninitialised storage */
    err.field = err.reason = NULL;
    st = ph15_init(&c, &cfg, &err);
    st2 = ph15_config_validate(&cfg, &err2);
    FZ_CHECK(st == PH15_OK || st == PH15_ERR_CONFIG, "ph15_init -> %d", (int)st);
    FZ_CHECK(st == st2, "ph15_init -> %d but ph15_config_validate -> %d", (int)st, (int)st2);
    if (st != PH15_OK) {
        ph15_input in;
        ph15_output out;
        const ph15_real q0[3] = {0, 0, 0};
        FZ_CHECK(nonempty(err.field) && nonempty(err.reason), "error without a field/reason");
        FZ_CHECK(ph15_reset(&c, q0, 0u) == PH15_ERR_STATE, "reset after a refused config");
        memset(&in, 0, sizeof in);
        FZ_CHECK(ph15_step(&c, &in, &out) == PH15_ERR_STATE, "step after a refused config");
        return 0;
    }
    memset(&d, 0, sizeof d);
    d.c = &c;
    d.cfg = &c.params.cfg;
    d.check_p5 = 0;
    for (i = 0; i < 3; ++i) {
        d.q[i] = (ph15_real)(0.5 * (double)cfg.q_min[i] + 0.5 * (double)cfg.q_max[i]);
        d.q[i] = fz_clampr(d.q[i], cfg.q_min[i], cfg.q_max[i]);
    }
    {
        /* negative statuses: documented, and never a crash */
        ph15_input in0;
        ph15_output out0;
        const ph15_real qbad[3] = {(ph15_real)NAN, 0, 0};
        memset(&in0, 0, sizeof in0);
        FZ_CHECK(ph15_step(&c, &in0, &out0) == PH15_ERR_STATE, "step before reset");
        FZ_CHECK(ph15_step(&c, NULL, &out0) == PH15_ERR_NULL, "step(NULL input)");
        FZ_CHECK(ph15_step(NULL, &in0, &out0) == PH15_ERR_NULL, "step(NULL controller)");
        FZ_CHECK(ph15_reset(&c, qbad, 0u) == PH15_ERR_ARG, "reset at a NaN q");
        FZ_CHECK(ph15_reset(&c, NULL, 0u) == PH15_ERR_NULL, "reset(NULL q)");
    }
    d.id = 7u;
    st = ph15_reset(&c, d.q, d.id);
    FZ_CHECK(st == PH15_OK, "reset at the middle of an accepted joint box -> %d", (int)st);
    fz_drv_reset_oracle(&d);
    fz_drv_run(&d, &r, 0);
    return 0;
}
