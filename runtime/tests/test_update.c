/*
 * test_update.c - the parameter-update mailbox of ph15_update.h (reliability.md (b) row 21:
 * "RT side never blocks; no torn parameter sets (version counter)"), single-threaded
 * semantics. The concurrent part (a writer thread against the stepping RT loop, under
 * ThreadSanitizer) is runtime/tests/stress_update.c.
 *
 * Claims: publish/apply move exactly the published parameters (bit for bit what ph15_init
 * makes of the same config) under strictly increasing versions; an invalid config is
 * refused with ph15_init's status and field and publishes nothing; apply with nothing new
 * changes nothing; several publications between two applies give the newest; the writer
 * never writes the slot the reader runs; a gain change mid-motion is bumpless in torque
 * (rate limit); the state fields that depend on the config are re-derived (observer
 * estimate continuous under a Y change, mode requests, blend fraction); misuse gets a
 * status, never a crash.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "plant.h"
#include "ph15/ph15_update.h"

static ph15_update_mailbox g_mb; /* ~4.7 kB: static, not on the stack */
static ph15_controller g_c, g_ref;
static sim g_sim;

/* A valid config whose gains encode `tag` (K = (5 + tag/2) I, D = (3 + tag/4) I). */
static void tagged_cfg(ph15_config *cfg, int tag) {
    int i;
    ph15_config_default(cfg);
    for (i = 0; i < 9; i += 4) {
        cfg->K[i] = PH15_R(5.0) + PH15_R(0.5) * (ph15_real)tag;
        cfg->D[i] = PH15_R(3.0) + PH15_R(0.25) * (ph15_real)tag;
    }
}

/* The params ph15_init derives from the tagged config (the reference of every comparison). */
static const ph15_params *ref_params(int tag) {
    ph15_config cfg;
    tagged_cfg(&cfg, tag);
    assert_int_equal(ph15_init(&g_ref, &cfg, NULL), PH15_OK);
    return &g_ref.params;
}

static void init_controller(ph15_controller *c, int tag) {
    ph15_config cfg;
    tagged_cfg(&cfg, tag);
    assert_int_equal(ph15_init(c, &cfg, NULL), PH15_OK);
    assert_int_equal(ph15_reset(c, t_pose(), 100u), PH15_OK);
}

static uint32_t publish_tag(int tag) {
    ph15_config cfg;
    ph15_config_error err;
    uint32_t v = 0u;
    tagged_cfg(&cfg, tag);
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, &err, &v), PH15_OK);
    assert_true(v != 0u);
    return v;
}

/* Claim: a fresh mailbox has nothing to take; apply is a no-op that leaves every byte of
 * the controller as it was and reports version 0. */
static void test_empty_mailbox_apply_is_noop(void **unused) {
    static ph15_controller before;
    uint32_t v = 77u;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    before = g_c;
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &v), PH15_UPDATE_NONE);
    assert_int_equal(v, 0u);
    assert_memory_equal(&before, &g_c, sizeof(g_c));
    assert_int_equal(ph15_update_applied_version(&g_mb), 0u);
    assert_int_equal(ph15_update_published_version(&g_mb), 0u);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_UPDATE_NONE);
}

/* Claim: publish -> version 1, apply takes exactly ph15_init's params of that config and
 * acknowledges version 1; a second apply is a no-op (bit-identical controller). */
static void test_publish_apply_version(void **unused) {
    static ph15_controller before;
    uint32_t v = 0u, va = 0u;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    v = publish_tag(3);
    assert_int_equal(v, 1u);
    assert_int_equal(ph15_update_published_version(&g_mb), 1u);
    assert_int_equal(ph15_update_applied_version(&g_mb), 0u); /* not taken yet */
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, 1u);
    assert_memory_equal(&g_c.params, ref_params(3), sizeof(ph15_params));
    assert_int_equal(ph15_update_applied_version(&g_mb), 1u);
    before = g_c;
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_NONE);
    assert_int_equal(va, 1u);
    assert_memory_equal(&before, &g_c, sizeof(g_c));
    assert_int_equal(publish_tag(4), 2u);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, 2u);
    assert_memory_equal(&g_c.params, ref_params(4), sizeof(ph15_params));
    assert_int_equal(g_mb.takes, 2u);
    assert_int_equal(g_mb.publications, 2u);
}

/* One refused config: the same status and field as ph15_init, nothing published. */
static void expect_refused(ph15_config *cfg, const char *field) {
    ph15_config_error e1, e2;
    uint32_t v = 12345u;
    const uint32_t pub = ph15_update_published_version(&g_mb);
    const ph15_status s1 = ph15_update_publish(&g_mb, cfg, &e1, &v);
    const ph15_status s2 = ph15_init(&g_ref, cfg, &e2);
    assert_int_equal(s1, s2);
    assert_int_equal(s1, PH15_ERR_CONFIG);
    assert_string_equal(e1.field, field);
    assert_string_equal(e1.field, e2.field);
    assert_string_equal(e1.reason, e2.reason);
    assert_int_equal(v, 12345u); /* version_out untouched */
    assert_int_equal(ph15_update_published_version(&g_mb), pub);
    assert_int_equal(ph15_update_publish(&g_mb, cfg, NULL, NULL), PH15_ERR_CONFIG);
}

/* Claim: invalid configs are refused with ph15_init's status naming the field, publish
 * nothing, and do not disturb a valid set already waiting (it is still the one taken). */
static void test_invalid_config_rejected(void **unused) {
    ph15_config cfg;
    ph15_config_error err;
    uint32_t va = 0u;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    assert_int_equal(publish_tag(5), 1u); /* a valid set waits */

    tagged_cfg(&cfg, 1);
    cfg.K[4] = t_qnan();
    expect_refused(&cfg, "K");
    tagged_cfg(&cfg, 1);
    cfg.tau_max[1] = PH15_R(-1.0);
    expect_refused(&cfg, "tau_max");
    tagged_cfg(&cfg, 1);
    cfg.dt_min = PH15_R(2.0e-3); /* cross-field: dt_min > dt_nominal */
    expect_refused(&cfg, "dt_min");
    tagged_cfg(&cfg, 1);
    cfg.ndob_mode = 9;
    expect_refused(&cfg, "ndob_mode");
    tagged_cfg(&cfg, 1);
    cfg.p_model[PH15_P_PAYLOAD_MASS] = T_BIG; /* derived: lumped parameters overflow */
    {
        ph15_config_error e1, e2;
        const ph15_status s1 = ph15_update_publish(&g_mb, &cfg, &e1, NULL);
        const ph15_status s2 = ph15_init(&g_ref, &cfg, &e2);
        assert_int_equal(s1, s2);
        if (s1 != PH15_OK) {
            assert_string_equal(e1.field, e2.field);
        } else {
            /* accepted by both (the lumps stayed finite): take it out again below */
            assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_UPDATE_TAKEN);
            assert_int_equal(publish_tag(5), 3u);
        }
    }
    assert_int_equal(ph15_update_publish(&g_mb, NULL, &err, NULL), PH15_ERR_NULL);
    assert_string_equal(err.field, "cfg");
    assert_true(g_mb.rejections >= 9u);

    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_memory_equal(&g_c.params, ref_params(5), sizeof(ph15_params));
    assert_int_equal(va, ph15_update_published_version(&g_mb));
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_NONE);
}

/* Claim: several publications between two applies -> the newest is taken (versions of the
 * intermediate ones skipped), then nothing; versions strictly increase. */
static void test_newest_taken(void **unused) {
    uint32_t va = 0u, v = 0u;
    int tag;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    for (tag = 1; tag <= 5; ++tag) {
        const uint32_t vn = publish_tag(tag);
        assert_int_equal(vn, v + 1u);
        v = vn;
    }
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, 5u);
    assert_memory_equal(&g_c.params, ref_params(5), sizeof(ph15_params));
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_NONE);
    assert_int_equal(va, 5u);
    assert_int_equal(publish_tag(6), 6u);
    assert_int_equal(publish_tag(7), 7u);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, 7u);
    assert_memory_equal(&g_c.params, ref_params(7), sizeof(ph15_params));
}

/* Claim (no torn set): over every interleaving of up to 3 publications between applies,
 * the slot the reader took is never written by later publications, and each taken set is
 * bit-identical to ph15_init's params of the newest published tag; versions increase. */
static void test_reader_slot_never_written(void **unused) {
    static ph15_update_slot saved;
    uint32_t va = 0u, last = 0u;
    int round, n, tag = 0;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    for (round = 0; round < 24; ++round) {
        const int npub = round % 4; /* 0..3 publications, then an apply */
        for (n = 0; n < npub; ++n) {
            tag = (tag + 1) % 16;
            (void)publish_tag(tag);
        }
        if (round > 0) {
            /* the reader's slot is untouched by the publications since its take */
            assert_memory_equal(&g_mb.slot[g_mb.front], &saved, sizeof(saved));
        }
        {
            const int32_t r = ph15_update_apply(&g_c, &g_mb, &va);
            assert_int_equal(r, npub > 0 ? PH15_UPDATE_TAKEN : PH15_UPDATE_NONE);
        }
        if (npub > 0) {
            assert_true((int32_t)(va - last) > 0);
            last = va;
            assert_memory_equal(&g_c.params, ref_params(tag), sizeof(ph15_params));
        }
        assert_true(g_mb.front < 3u && g_mb.back < 3u && (g_mb.shared & 3u) < 3u);
        assert_true(g_mb.front != g_mb.back && g_mb.front != (g_mb.shared & 3u) &&
                    g_mb.back != (g_mb.shared & 3u));
        saved = g_mb.slot[g_mb.front];
    }
}

/* Start the closed loop on the circle (R = 2 cm, 1 rad/s) with host velocity (so qd is
 * the plant's: the observer shift below is exact), run 1.5 s. */
static void start_motion(int tag) {
    ph15_config cfg;
    tagged_cfg(&cfg, tag);
    assert_int_equal(sim_init(&g_sim, &cfg, t_pose(), NULL), PH15_OK);
    g_sim.host_qd = 1;
    g_sim.ref_R = PH15_R(0.02);
    g_sim.ref_w = PH15_R(1.0);
    assert_int_equal(sim_run(&g_sim, 1500), 0);
}

/* n ticks; every per-cycle torque change within the CURRENT set's dtau_max dt; returns the
 * largest change [N m] and ORs the flags seen into *flags. */
static double run_checked(int n, uint32_t *flags) {
    double worst = 0.0;
    int k, i;
    for (k = 0; k < n; ++k) {
        assert_int_equal(sim_tick(&g_sim), PH15_OK);
        assert_true(t_rate_ok(&g_sim.c.params.cfg, g_sim.prev.tau, g_sim.out.tau,
                              (double)g_sim.dt));
        assert_true(t_within_limits(&g_sim.c.params.cfg, g_sim.out.tau));
        *flags |= g_sim.out.flags;
        for (i = 0; i < 3; ++i) {
            const double d = fabs((double)g_sim.out.tau[i] - (double)g_sim.prev.tau[i]);
            worst = d > worst ? d : worst;
        }
    }
    return worst;
}

/* Claim: mid-motion, a stiffness/damping change (K 6 -> 50 N/m) and a gravity_off change
 * applied at a cycle boundary keep every torque step within dtau_max dt (0.02 N m): the
 * rate limiter engages on the gravity switch; the observer state z is kept bit for bit
 * (Y unchanged); nothing is rejected. */
static void test_torque_continuity_mid_motion(void **unused) {
    ph15_config cfg;
    ph15_real z[3];
    uint32_t flags = 0u, va = 0u;
    double worst;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    start_motion(2);
    tagged_cfg(&cfg, 2);
    cfg.K[0] = cfg.K[4] = cfg.K[8] = PH15_R(50.0);
    cfg.D[0] = cfg.D[4] = cfg.D[8] = PH15_R(10.0);
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    ph15_copy3(g_sim.c.state.z, z);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_true(t_bits_equal3(z, g_sim.c.state.z));
    worst = run_checked(1000, &flags);
    assert_true(worst <= 0.02 * (1.0 + 1e-5));
    print_message("gain change: largest torque step %.3g N m (limit 0.02)\n", worst);

    cfg.gravity_off = 1; /* the law drops g: a step of ~0.3 N m, which the limiter spreads */
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, 2u);
    flags = 0u;
    worst = run_checked(1000, &flags);
    assert_true((flags & PH15_FLAG_RATE_LIMITED) != 0u);
    assert_true(worst <= 0.02 * (1.0 + 1e-5));
    print_message("gravity_off switch: largest torque step %.3g N m, rate limiter engaged\n",
                  worst);
}

/* Claim: an update of ndob_Y keeps the estimate tau_NDOB = z + Y qd continuous (z and the
 * held input shifted by (Y_old - Y_new) qd); with the same Y, z is kept bit for bit; the
 * torque stays within the rate limit. */
static void test_observer_gain_change_keeps_estimate(void **unused) {
    ph15_config cfg;
    ph15_real est_before[3], u_before[3];
    uint32_t flags = 0u;
    int i;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    start_motion(1);
    for (i = 0; i < 3; ++i) {
        est_before[i] = g_sim.c.state.z[i] + g_sim.c.params.cfg.ndob_Y[i] * g_sim.c.state.qd_filt[i];
        u_before[i] = g_sim.c.state.u_prev[i];
    }
    assert_true(t_max3abs(g_sim.c.state.qd_filt) > 1e-3); /* moving: the shift is not 0 */
    tagged_cfg(&cfg, 1);
    for (i = 0; i < 3; ++i) {
        cfg.ndob_Y[i] = PH15_R(2.0) * cfg.ndob_Y[i];
        cfg.ndob_Mhat[i] = PH15_R(2.0) * cfg.ndob_Mhat[i]; /* same bandwidth L */
    }
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    for (i = 0; i < 3; ++i) {
        const double est = (double)(g_sim.c.state.z[i] +
                                    g_sim.c.params.cfg.ndob_Y[i] * g_sim.c.state.qd_filt[i]);
        const double du = (double)(g_sim.c.state.u_prev[i] - u_before[i]);
        const double want_du = (double)((cfg.ndob_Y[i] / PH15_R(2.0) - cfg.ndob_Y[i]) *
                                        g_sim.c.state.qd_filt[i]);
        assert_true(fabs(est - (double)est_before[i]) <= 64.0 * T_EPS * (1.0 + fabs(est)));
        assert_true(fabs(du - want_du) <= 64.0 * T_EPS * (1.0 + fabs((double)u_before[i])));
    }
    (void)run_checked(500, &flags);
}

/* Claim: ndob_mode in a published set is a mode request when it differs from the running
 * set's (blended like ph15_set_mode); when it does not differ, the RT side's own
 * ph15_set_mode choice stays; a blend in progress keeps its fraction under a new
 * blend_time. */
static void test_mode_and_blend_rules(void **unused) {
    ph15_config cfg;
    uint32_t flags = 0u;
    double w_before, w_after;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    start_motion(0);
    assert_int_equal(g_sim.c.state.mode_active, PH15_NDOB_ONLINE);
    tagged_cfg(&cfg, 0);
    cfg.ndob_mode = PH15_NDOB_OFFLINE;
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    assert_int_equal(g_sim.c.state.mode_request, PH15_NDOB_OFFLINE);
    (void)run_checked(10, &flags); /* 10 ms of the 50 ms blend */
    assert_true((flags & PH15_FLAG_BLENDING) != 0u);
    assert_int_equal(g_sim.c.state.mode_active, PH15_NDOB_OFFLINE);
    w_before = (double)(g_sim.c.state.blend_t / g_sim.c.params.cfg.blend_time);
    assert_true(w_before > 0.1 && w_before < 0.5);
    cfg.blend_time = PH15_R(0.2); /* ndob_mode unchanged (OFFLINE): no new request */
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    w_after = (double)(g_sim.c.state.blend_t / g_sim.c.params.cfg.blend_time);
    assert_true(fabs(w_after - w_before) <= 16.0 * T_EPS);
    (void)run_checked(300, &flags);

    /* the RT side switches OFF itself; a set with the same ndob_mode leaves that alone */
    assert_int_equal(ph15_set_mode(&g_sim.c, PH15_NDOB_OFF), PH15_OK);
    (void)run_checked(300, &flags);
    cfg.K[0] = PH15_R(9.0);
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    assert_int_equal(g_sim.c.state.mode_request, PH15_NDOB_OFF);
    /* AUTO by update: the detector restarts its baselines */
    cfg.ndob_mode = PH15_NDOB_AUTO;
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    assert_int_equal(g_sim.c.state.mode_request, PH15_NDOB_AUTO);
    assert_int_equal(g_sim.c.state.hands_on, -1);
    (void)run_checked(300, &flags);
}

/* Claim: apply works in every controller state: between ph15_init and ph15_reset (the
 * reset then uses the new set), and while a fault is latched (the fault stays latched, the
 * new reaction applies, only ph15_reset leaves it). A NaN-q fault latches under RAMP (the
 * torque starts ramping down); an update to HOLD then takes the torque, within the rate
 * limit, to the HOLD target g(q) - hold_damping qd of each valid sample (g at the last
 * valid q for an invalid one), computed here from the model (a device fault always ramps,
 * so it could not show this). */
static void test_apply_before_reset_and_during_fault(void **unused) {
    ph15_config cfg;
    int k, n_valid = 0;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    tagged_cfg(&cfg, 0);
    assert_int_equal(ph15_init(&g_c, &cfg, NULL), PH15_OK);
    cfg.ndob_mode = PH15_NDOB_OFF;
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    assert_int_equal(ph15_reset(&g_c, t_pose(), 1u), PH15_OK);
    assert_int_equal(g_c.state.mode_active, PH15_NDOB_OFF);

    start_motion(0);
    for (k = 0; k < 10 && g_sim.c.state.fault == PH15_CAUSE_NONE; ++k) {
        sim_prepare(&g_sim);
        g_sim.in.q[1] = t_qnan();
        (void)sim_commit(&g_sim);
    }
    assert_int_equal(g_sim.c.state.fault, PH15_CAUSE_Q_NONFINITE);
    assert_int_equal(g_sim.c.params.cfg.fault_reaction, PH15_REACT_RAMP);
    for (k = 0; k < 5; ++k) { /* RAMP: every |tau_i| shrinks */
        int i;
        assert_int_equal(sim_tick(&g_sim), PH15_FAULTED);
        for (i = 0; i < 3; ++i) {
            assert_true(t_abs(g_sim.out.tau[i]) <= t_abs(g_sim.prev.tau[i]));
        }
    }
    tagged_cfg(&cfg, 0);
    cfg.fault_reaction = PH15_REACT_HOLD;
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    for (k = 0; k < 300; ++k) {
        const ph15_config *c = &g_sim.c.params.cfg;
        const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
        ph15_real q_hold[3];
        ph15_model_terms m;
        int32_t c_in;
        int i, valid;
        sim_prepare(&g_sim);
        /* the HOLD target uses this sample's state when it passes the state checks, else
         * the last valid state (plant.h tracks its q; ph15.h PH15_REACT_HOLD) */
        c_in = ph15_check_input(&g_sim.c.params, &g_sim.c.state, &g_sim.in);
        valid = c_in == PH15_CAUSE_NONE || c_in == PH15_CAUSE_REF_NONFINITE ||
                c_in == PH15_CAUSE_REF_RANGE;
        ph15_copy3(valid ? g_sim.in.q : g_sim.q_valid, q_hold);
        t_model(g_sim.c.params.pi_model, q_hold, zero, &m);
        assert_int_equal(sim_commit(&g_sim), PH15_FAULTED);
        assert_int_equal(g_sim.out.fault, PH15_CAUSE_Q_NONFINITE);
        n_valid += valid;
        for (i = 0; i < 3; ++i) { /* the rate-limited approach to the HOLD target */
            const double step = (double)c->dtau_max[i] * 1e-3;
            const double prev = (double)g_sim.prev.tau[i];
            const double target = (double)m.g[i] - (double)c->hold_damping[i] *
                                                       (valid ? (double)g_sim.out.qd[i] : 0.0);
            const double expect = target < prev - step ? prev - step
                                  : target > prev + step ? prev + step : target;
            assert_true(fabs((double)g_sim.out.tau[i] - expect) <=
                        8.0 * T_EPS * (fabs(expect) + step));
        }
    }
    print_message("update to HOLD during a q_nonfinite fault: %d of 300 samples valid\n",
                  n_valid);
    assert_true(n_valid > 250); /* the arm is held: its samples stay plausible */
    {
        /* held, not ramped: RAMP would have taken every torque to 0 within two cycles */
        const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
        ph15_model_terms m;
        t_model(g_sim.c.params.pi_model, g_sim.in.q, zero, &m);
        assert_true(t_max3abs(m.g) > 0.01);
        assert_true(t_max3abs(g_sim.out.tau) > 0.5 * t_max3abs(m.g));
    }
    assert_int_equal(sim_reset(&g_sim), PH15_OK);
    assert_int_equal(sim_run(&g_sim, 100), 0);
}

/* Claim (ph15_update.h, gravity_off; an audit finding): a set with gravity_off = 1 applied
 * during a latched HOLD fault whose samples stay invalid takes the held gravity away at once:
 * the torque walks to zero at the rate limit (before, the old gravity was held for good,
 * since an invalid sample never refreshes it). */
static void test_gravity_off_reaches_a_hold_with_invalid_samples(void **unused) {
    ph15_config cfg;
    int k, i;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    tagged_cfg(&cfg, 0);
    cfg.fault_reaction = PH15_REACT_HOLD;
    assert_int_equal(sim_init(&g_sim, &cfg, t_pose(), NULL), PH15_OK);
    g_sim.host_qd = 1;
    assert_int_equal(sim_run(&g_sim, 500), 0);
    for (k = 0; k < 2; ++k) { /* two NaN samples latch q_nonfinite: HOLD */
        sim_prepare(&g_sim);
        g_sim.in.q[1] = (ph15_real)NAN;
        (void)sim_commit(&g_sim);
    }
    assert_int_equal(g_sim.c.state.fault, PH15_CAUSE_Q_NONFINITE);
    assert_true(t_max3abs(g_sim.c.state.g_hold) > 0.01); /* a real load is held */
    cfg.gravity_off = 1;
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    for (i = 0; i < 3; ++i) {
        assert_true(g_sim.c.state.g_hold[i] == PH15_R(0.0));
    }
    for (k = 0; k < 300; ++k) {
        sim_prepare(&g_sim);
        g_sim.in.q[1] = (ph15_real)NAN; /* the samples stay invalid */
        assert_int_equal(sim_commit(&g_sim), PH15_FAULTED);
        assert_true(t_rate_ok(&g_sim.c.params.cfg, g_sim.prev.tau, g_sim.out.tau, 1e-3));
        for (i = 0; i < 3; ++i) {
            assert_true(t_abs(g_sim.out.tau[i]) <= t_abs(g_sim.prev.tau[i]));
        }
    }
    for (i = 0; i < 3; ++i) {
        assert_true(g_sim.out.tau[i] == PH15_R(0.0));
    }
}

/* Claim: misuse returns a status and changes nothing: NULL arguments, a mailbox that was
 * never initialised, a controller that ph15_init refused (the waiting set is kept for a
 * later apply), a second writer while a publish is in progress, corrupt indices. */
static void test_misuse(void **unused) {
    static ph15_update_mailbox raw;
    static ph15_controller dead;
    ph15_config cfg;
    ph15_config_error err;
    uint32_t va = 0u;
    uint32_t saved;
    (void)unused;
    tagged_cfg(&cfg, 1);
    assert_int_equal(ph15_update_init(NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_update_publish(NULL, &cfg, &err, NULL), PH15_ERR_NULL);
    assert_string_equal(err.field, "mailbox");
    memset(&raw, 0xA5, sizeof(raw));
    assert_int_equal(ph15_update_publish(&raw, &cfg, &err, NULL), PH15_ERR_STATE);
    assert_string_equal(err.field, "mailbox");
    init_controller(&g_c, 0);
    assert_int_equal(ph15_update_apply(&g_c, &raw, NULL), PH15_ERR_STATE);
    assert_int_equal(ph15_update_apply(NULL, &g_mb, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_update_apply(&g_c, NULL, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_update_apply_pure(NULL, &g_c.state, &g_mb, NULL), PH15_ERR_NULL);
    assert_int_equal(ph15_update_applied_version(NULL), 0u);
    assert_int_equal(ph15_update_published_version(NULL), 0u);

    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    assert_int_equal(publish_tag(1), 1u);
    cfg.K[0] = t_inf();
    assert_int_equal(ph15_init(&dead, &cfg, NULL), PH15_ERR_CONFIG);
    assert_int_equal(ph15_update_apply(&dead, &g_mb, NULL), PH15_ERR_STATE);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN); /* still there */
    assert_int_equal(va, 1u);

    /* a publish "in progress" on another thread: the second writer is refused */
    g_mb.writer_busy = 1u;
    tagged_cfg(&cfg, 2);
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, &err, &va), PH15_ERR_STATE);
    assert_non_null(strstr(err.reason, "one writer"));
    assert_int_equal(ph15_update_published_version(&g_mb), 1u);
    g_mb.writer_busy = 0u;

    /* corrupt indices: refused, no out-of-bounds access */
    saved = g_mb.back;
    g_mb.back = 7u;
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, &err, NULL), PH15_ERR_STATE);
    g_mb.back = saved;
    assert_int_equal(publish_tag(2), 2u);
    saved = g_mb.front;
    g_mb.front = 3u;
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_ERR_STATE);
    g_mb.front = saved;
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, 2u);
    g_mb.shared = 3u | 0x80000000u; /* corrupt shared index */
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_ERR_STATE);
    assert_memory_equal(&g_c.params, ref_params(2), sizeof(ph15_params));
}

/* Claim: the version counter wraps from 2^32 - 1 to 1 (0 is reserved for "none") and stays
 * newer in the wrap-aware comparison. */
static void test_version_wrap(void **unused) {
    uint32_t va = 0u;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    g_mb.next_version = UINT32_MAX;
    assert_int_equal(publish_tag(1), UINT32_MAX);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, UINT32_MAX);
    assert_int_equal(publish_tag(2), 1u);
    assert_true((int32_t)(1u - UINT32_MAX) > 0);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, &va), PH15_UPDATE_TAKEN);
    assert_int_equal(va, 1u);
    assert_memory_equal(&g_c.params, ref_params(2), sizeof(ph15_params));
}

/* Claim (ph15_update.h, thermal rule): apply keeps the modelled temperatures (the motors
 * did not cool) and the next ph15_step folds back with the NEW thermal parameters: a
 * winding at 95 degC, below a published thermal_warn_c of 96 degC, gets its full tau_max
 * again from the next cycle, and back to the default set (warn 90) the same temperature
 * folds the limit back again. */
/* One cycle of g_sim at rest at the pose of the reset (t_pose()), sample id `id`. */
static ph15_status step_at_rest(uint32_t id) {
    memset(&g_sim.in, 0, sizeof(g_sim.in));
    g_sim.in.sample_id = id;
    g_sim.in.device_ok = 1;
    g_sim.in.dt = T_DT;
    ph15_copy3(t_pose(), g_sim.in.q);
    return ph15_step(&g_sim.c, &g_sim.in, &g_sim.out);
}

static void test_thermal_state_kept_new_parameters_used(void **unused) {
    ph15_config cfg;
    ph15_config_error err;
    ph15_real w[3], h[3];
    const ph15_real T = PH15_R(95.0);
    uint32_t v = 0u;
    int i;
    (void)unused;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    for (i = 0; i < 3; ++i) {
        w[i] = T;
        h[i] = PH15_R(60.0);
    }
    assert_int_equal(ph15_thermal_set(&g_c, w, h), PH15_OK);
    assert_true(g_c.state.tau_lim[1] < g_c.params.cfg.tau_max[1]); /* 95 > 90: folded back */
    tagged_cfg(&cfg, 0);
    cfg.thermal_warn_c = PH15_R(96.0);
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, &err, &v), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    for (i = 0; i < 3; ++i) {
        assert_true(g_c.state.T_w[i] == T - cfg.thermal_ambient_c); /* kept bit for bit */
    }
    g_sim.c = g_c;
    assert_int_equal(step_at_rest(101u), PH15_OK);
    for (i = 0; i < 3; ++i) {
        assert_true(g_sim.out.tau_limit[i] == cfg.tau_max[i]); /* below the new warning */
    }
    assert_true((g_sim.out.flags & PH15_FLAG_THERMAL) == 0u);
    tagged_cfg(&cfg, 0); /* back to warn = 90 degC */
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, &err, &v), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_sim.c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    g_sim.in.sample_id = 102u;
    assert_int_equal(ph15_step(&g_sim.c, &g_sim.in, &g_sim.out), PH15_OK);
    assert_true(g_sim.out.tau_limit[1] < cfg.tau_max[1]);
    assert_true((g_sim.out.flags & PH15_FLAG_THERMAL) != 0u);
}

/* Claim (ph15_update.h, ph15.h T_ambient_ref): a new thermal_ambient_c does not change the
 * modelled absolute temperatures, through an apply and through ph15_init + ph15_reset:
 * windings at 98 degC (housings 60 degC) under an ambient of 40 degC are still at 98 degC
 * (60 degC) under 25 degC, so the limit stays folded back (before: the rises were kept, the
 * windings read 83 degC and the full stall torque came back). A new ambient above a
 * motor's temperature puts that motor at the new ambient (a rise is never negative). */
static void test_thermal_ambient_change_keeps_temperatures(void **unused) {
    ph15_config cfg;
    ph15_config_error err;
    ph15_real w[3], h[3], lim_before[3];
    uint32_t v = 0u;
    int i, way;
    (void)unused;
    for (way = 0; way < 2; ++way) { /* 0: ph15_update apply; 1: ph15_init + ph15_reset */
        assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
        init_controller(&g_c, 0);
        for (i = 0; i < 3; ++i) {
            w[i] = PH15_R(98.0);
            h[i] = PH15_R(60.0);
        }
        assert_int_equal(ph15_thermal_set(&g_c, w, h), PH15_OK);
        ph15_copy3(g_c.state.tau_lim, lim_before);
        tagged_cfg(&cfg, 0);
        assert_true(cfg.thermal_ambient_c == PH15_R(40.0));
        cfg.thermal_ambient_c = PH15_R(25.0);
        if (way == 0) {
            assert_int_equal(ph15_update_publish(&g_mb, &cfg, &err, &v), PH15_OK);
            assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_UPDATE_TAKEN);
        } else {
            assert_int_equal(ph15_init(&g_c, &cfg, &err), PH15_OK);
            assert_int_equal(ph15_reset(&g_c, t_pose(), 100u), PH15_OK);
        }
        for (i = 0; i < 3; ++i) {
            const double Tw = (double)(g_c.params.cfg.thermal_ambient_c + g_c.state.T_w[i]);
            const double Th = (double)(g_c.params.cfg.thermal_ambient_c + g_c.state.T_h[i]);
            assert_true(fabs(Tw - 98.0) <= 8.0 * T_EPS * 98.0);
            assert_true(fabs(Th - 60.0) <= 8.0 * T_EPS * 60.0);
        }
        g_sim.c = g_c;
        assert_int_equal(step_at_rest(101u), PH15_OK);
        for (i = 0; i < 3; ++i) {
            /* 98 degC: 80 % of the way from 90 to 100 degC, as before the change (the
             * winding cooled by at most one cycle) */
            assert_true(fabs((double)g_sim.out.T_winding[i] - 98.0) < 0.01);
            assert_true(fabs((double)g_sim.out.tau_limit[i] - (double)lim_before[i]) <
                        0.01 * (double)cfg.tau_max[i]);
        }
    }
    /* a hotter ambient than the motor: the rise becomes 0 (the motor at the new ambient) */
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    init_controller(&g_c, 0);
    for (i = 0; i < 3; ++i) {
        w[i] = PH15_R(50.0);
        h[i] = PH15_R(45.0);
    }
    assert_int_equal(ph15_thermal_set(&g_c, w, h), PH15_OK);
    tagged_cfg(&cfg, 0);
    cfg.thermal_ambient_c = PH15_R(60.0);
    cfg.thermal_warn_c = PH15_R(95.0); /* the config rules: ambient < warn, margin at tau_cont */
    cfg.thermal_max_c = PH15_R(120.0);
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, &err, &v), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    for (i = 0; i < 3; ++i) {
        assert_true(g_c.state.T_w[i] == PH15_R(0.0) && g_c.state.T_h[i] == PH15_R(0.0));
        assert_true(g_c.state.T_ambient_ref == PH15_R(60.0));
    }
}

/* Claim: the pure form gives the same params and state as the controller form. */
static void test_pure_form(void **unused) {
    static ph15_params p;
    static ph15_state s;
    static ph15_update_mailbox mb2;
    ph15_config cfg;
    (void)unused;
    init_controller(&g_c, 0);
    p = g_c.params;
    s = g_c.state;
    assert_int_equal(ph15_update_init(&g_mb), PH15_OK);
    assert_int_equal(ph15_update_init(&mb2), PH15_OK);
    tagged_cfg(&cfg, 9);
    cfg.ndob_mode = PH15_NDOB_OFFLINE;
    assert_int_equal(ph15_update_publish(&g_mb, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_publish(&mb2, &cfg, NULL, NULL), PH15_OK);
    assert_int_equal(ph15_update_apply(&g_c, &g_mb, NULL), PH15_UPDATE_TAKEN);
    assert_int_equal(ph15_update_apply_pure(&p, &s, &mb2, NULL), PH15_UPDATE_TAKEN);
    assert_memory_equal(&p, &g_c.params, sizeof(p));
    assert_memory_equal(&s, &g_c.state, sizeof(s));
    assert_int_equal(ph15_sizeof_update_mailbox(), sizeof(ph15_update_mailbox));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty_mailbox_apply_is_noop),
        cmocka_unit_test(test_publish_apply_version),
        cmocka_unit_test(test_invalid_config_rejected),
        cmocka_unit_test(test_newest_taken),
        cmocka_unit_test(test_reader_slot_never_written),
        cmocka_unit_test(test_torque_continuity_mid_motion),
        cmocka_unit_test(test_observer_gain_change_keeps_estimate),
        cmocka_unit_test(test_mode_and_blend_rules),
        cmocka_unit_test(test_apply_before_reset_and_during_fault),
        cmocka_unit_test(test_gravity_off_reaches_a_hold_with_invalid_samples),
        cmocka_unit_test(test_misuse),
        cmocka_unit_test(test_version_wrap),
        cmocka_unit_test(test_pure_form),
        cmocka_unit_test(test_thermal_state_kept_new_parameters_used),
        cmocka_unit_test(test_thermal_ambient_change_keeps_temperatures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
