/*
 * fuzz_step.c - libFuzzer target over the runtime's ph15_step with the controller state
 * carried across a fuzzed sequence of samples (double; float with -DPH15_USE_FLOAT).
 *
 * Input: an 18-byte header choosing the configuration, then records (fuzz_driver.h).
 *   h0  bit 0: RAW records (whole ph15_input from the bytes) instead of RANGED ones;
 *       bit 1: sample ids start 16 (h0 >> 2) below the 32-bit wrap (else 1000 + h0 2^24)
 *   h1  law = V1 + h1 % 3          h2  ndob_mode = h2 % 4      h3  reference = h3 % 3
 *   h4  bit 0 HOLD reaction, 1 use_host_qd, 2 gravity_off, 3 Euler observer,
 *       4 reference smoothing (20 ms), 5 blend_time 0, 6 all max_*_cycles 0,
 *       7 offline_frame CARTESIAN
 *   h5  bit 0 parameter set (cavusoglu2002 / mahi_cad), bits 1..6 hot windings at the start
 *       (0: cold; else ph15_thermal_set at ambient + n/63 of 1.2 x the allowed rise, so P8's
 *       foldback is reached), bit 7 ref_fault_reaction RAMP (else HOLD); h6..h7 seed of a
 *       +-30 % perturbation of p_model (0: none)
 *   h8..h9 K = k I, k in [0, 500] N/m       h10..h11 D = d I, d in [0, 30] N s/m
 *   h12..h17 reset q (3 x 16 bits) in the device joint box
 * The configuration is valid by construction: ph15_init must accept it. Properties P1..P7
 * of fuzz_driver.h are checked after every call.
 */
#include "fuzz_driver.h"
#include "ph15_ranges.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static ph15_controller c; /* large: not on the stack */
    ph15_config cfg;
    ph15_config_error err;
    fz_reader r;
    fz_drv d;
    uint8_t h0, h4, h5;
    uint16_t seed;
    int i;
    if (size < 18) {
        return 0;
    }
    fz_init(&r, data, size);
    ph15_config_default(&cfg);
    h0 = fz_u8(&r);
    cfg.law = PH15_LAW_V1 + (int32_t)(fz_u8(&r) % 3);
    cfg.ndob_mode = (int32_t)(fz_u8(&r) % 4);
    cfg.reference = (int32_t)(fz_u8(&r) % 3);
    h4 = fz_u8(&r);
    cfg.fault_reaction = (h4 & 1) ? PH15_REACT_HOLD : PH15_REACT_RAMP;
    cfg.use_host_qd = (h4 >> 1) & 1;
    cfg.gravity_off = (h4 >> 2) & 1;
    cfg.ndob_discretization = (h4 & 8) ? PH15_NDOB_EULER : PH15_NDOB_ZOH;
    if (h4 & 16) {
        cfg.ref_smoothing_tau = (ph15_real)0.02;
    }
    if (h4 & 32) {
        cfg.blend_time = (ph15_real)0.0;
    }
    if (h4 & 64) {
        cfg.max_invalid_cycles = 0;
        cfg.max_stale_cycles = 0;
        cfg.max_dt_cycles = 0;
    }
    cfg.offline_frame = (h4 & 128) ? PH15_OFFLINE_CARTESIAN : PH15_OFFLINE_JOINT;
    h5 = fz_u8(&r);
    cfg.ref_fault_reaction = (h5 & 128) ? PH15_REACT_RAMP : PH15_REACT_HOLD;
    seed = fz_u16(&r);
    {
        uint64_t s = seed;
        for (i = 0; i < PH15_NP; ++i) {
            const double v = ph15r_p_nominal[h5 & 1][i];
            cfg.p_model[i] = (ph15_real)(seed ? v * (1.0 + PH15R_P_REL * fz_unit(&s)) : v);
        }
    }
    {
        const double k = fz_range16(&r, 0.0, 500.0);
        const double dm = fz_range16(&r, 0.0, 30.0);
        for (i = 0; i < 9; ++i) {
            cfg.K[i] = (ph15_real)0.0;
            cfg.D[i] = (ph15_real)0.0;
        }
        cfg.K[0] = cfg.K[4] = cfg.K[8] = (ph15_real)k;
        cfg.D[0] = cfg.D[4] = cfg.D[8] = (ph15_real)dm;
    }
    FZ_CHECK(ph15_init(&c, &cfg, &err) == PH15_OK, "valid config rejected: %s: %s", err.field,
             err.reason);
    memset(&d, 0, sizeof d);
    d.c = &c;
    d.cfg = &c.params.cfg;
    d.check_p5 = 1;
    for (i = 0; i < 3; ++i) {
        d.q[i] = (ph15_real)fz_range16(&r, (double)cfg.q_min[i], (double)cfg.q_max[i]);
        d.q[i] = fz_clampr(d.q[i], cfg.q_min[i], cfg.q_max[i]);
    }
    /* an audit found the ids never near the wrap (the highest start was 16.8 M below it) */
    d.id = (h0 & 2) ? 0xFFFFFFFFu - 16u * (uint32_t)(h0 >> 2) : 1000u + (uint32_t)h0 * 16777216u;
    FZ_CHECK(ph15_reset(&c, d.q, d.id) == PH15_OK, "reset at q in the box failed");
    if ((h5 >> 1) & 63) {
        const double amb = (double)cfg.thermal_ambient_c;
        const double rise = 1.2 * ((double)cfg.thermal_max_c - amb) * (double)((h5 >> 1) & 63) / 63.0;
        const double h_frac = (double)cfg.thermal_r_ha / (double)(cfg.thermal_r_wh + cfg.thermal_r_ha);
        ph15_real Tw[3], Th[3];
        for (i = 0; i < 3; ++i) {
            Tw[i] = (ph15_real)(amb + rise);
            Th[i] = (ph15_real)(amb + rise * h_frac);
        }
        FZ_CHECK(ph15_thermal_set(&c, Tw, Th) == PH15_OK, "plausible windings refused");
    }
    fz_drv_reset_oracle(&d);
    fz_drv_run(&d, &r, h0 & 1);
    return 0;
}
