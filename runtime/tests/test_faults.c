/*
 * test_faults.c - fault injection into the closed loop, reliability.md part (b) rows 1-12
 * (plus device error, internal non-finite values and the fault record), for the safe
 * reactions R-REJECT, R-RAMP and R-HOLD defined there.
 *
 * The loop: a simulated PHANToM (plant.h: the generated model integrated with RK4 at
 * 0.25 ms substeps) carrying a 200 g scope/camera that the controller's model knows, so
 * every joint but the turret carries a gravity load and a ramp to zero is long enough to
 * be observed; the default controller (law V2, NDOB ONLINE) tracks a 2 cm, 1 Hz circle
 * (REF_INPUT) so the torque changes every cycle and "held exactly" is meaningful.
 *
 * Latency convention (printed by the tests, cited in the report): detection = the first
 * bad sample is rejected in the same cycle it arrives (0 cycles); "latched after n" = the
 * n-th consecutive bad sample returns PH15_FAULTED.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>

#include "plant.h"

#define PAYLOAD_KG PH15_R(0.2)

/* encoder resolution 2 pi / (4096 eta) (phantom_model.md §5, ph15_config.c) */
static const ph15_real k_enc_res[3] = {PH15_R(1.153e-4), PH15_R(1.370e-4), PH15_R(1.370e-4)};

static sim g_warm;      /* RAMP, filtered velocity (qd_valid = 0) */
static sim g_warm_hqd;  /* RAMP, host velocity (qd_valid = 1) */
static sim g_warm_hold; /* HOLD reaction, host velocity */
static sim S, R;        /* working copies */

static void loaded_config(ph15_config *cfg, ph15_real pi_plant[PH15_NPI]) {
    ph15_config_default(cfg);
    cfg->p_model[PH15_P_PAYLOAD_MASS] = PAYLOAD_KG; /* a known payload */
    t_lump(cfg->p_model, pi_plant);
}

static void make_warm(sim *w, int reaction, int host_qd) {
    ph15_config cfg;
    ph15_real pi[PH15_NPI];
    loaded_config(&cfg, pi);
    cfg.fault_reaction = reaction;
    assert_int_equal(sim_init(w, &cfg, t_pose(), pi), PH15_OK);
    w->host_qd = host_qd;
    w->ref_R = PH15_R(0.02);
    w->ref_w = PH15_R(6.283185307179586);
    assert_int_equal(sim_run(w, 600), 0);
    assert_true(t_output_finite(&w->out));
}

static int group_setup(void **state) {
    (void)state;
    make_warm(&g_warm, PH15_REACT_RAMP, 0);
    make_warm(&g_warm_hqd, PH15_REACT_RAMP, 1);
    make_warm(&g_warm_hold, PH15_REACT_HOLD, 1);
    return 0;
}

/* --- injection ------------------------------------------------------------------ */

enum { TGT_NONE, TGT_Q, TGT_QD, TGT_XD, TGT_XDD, TGT_XDDD, TGT_DT };

static const char *tgt_name(int tgt) {
    static const char *const names[] = {"none", "q", "qd", "x_d", "xd_d", "xdd_d", "dt"};
    return names[tgt];
}

static void inject(ph15_input *in, int tgt, int j, ph15_real v) {
    switch (tgt) {
    case TGT_Q: in->q[j] = v; break;
    case TGT_QD: in->qd[j] = v; break;
    case TGT_XD: in->x_d[j] = v; break;
    case TGT_XDD: in->xd_d[j] = v; break;
    case TGT_XDDD: in->xdd_d[j] = v; break;
    case TGT_DT: in->dt = v; break;
    default: break;
    }
}

static ph15_status tick_injected(sim *s, int tgt, int j, ph15_real v) {
    sim_prepare(s);
    inject(&s->in, tgt, j, v);
    return sim_commit(s);
}

static const ph15_config *cfg_of(const sim *s) { return &s->c.params.cfg; }

/* The time the runtime credits a sample it does not use with (ph15.h dt_pending), written
 * out from the documented rule: its dt when finite and in (0, dt_stall_max] (up to dt_max a
 * plausible period, beyond it a host stall), else the nominal period. */
static double held_interval(const ph15_config *cfg, ph15_real dt) {
    return (isfinite(dt) && dt > PH15_R(0.0) && dt <= cfg->dt_stall_max) ? (double)dt
                                                                          : (double)cfg->dt_nominal;
}

/* The longest interval the torque-rate limit is given (ph15.h, ph15_params.dt_rate_cap),
 * from the config: dt_max (1 + the largest of the three tolerated rejection runs). */
static double rate_cap(const ph15_config *cfg) {
    int32_t run = cfg->max_dt_cycles;
    run = cfg->max_stale_cycles > run ? cfg->max_stale_cycles : run;
    run = cfg->max_invalid_cycles > run ? cfg->max_invalid_cycles : run;
    return (double)cfg->dt_max * (1.0 + (double)run);
}

/* The fault path's rate interval for a sample (ph15_step.c fault_reaction): its dt when
 * valid, else the credit rule above; at most the cap. */
static double fault_rate_dt(const ph15_config *cfg, const ph15_input *in, int valid) {
    const double dt = valid ? (double)in->dt : held_interval(cfg, in->dt);
    return dt < rate_cap(cfg) ? dt : rate_cap(cfg);
}

/* One bad sample: R-REJECT. The previous torque is held bit for bit, the cause is
 * reported, the rejection is counted, no fault latches, the next good sample is used. */
static void expect_single_reject(const sim *warm, int tgt, int j, ph15_real v, int32_t cause) {
    ph15_real held[3];
    double interval;
    uint32_t rejected0;
    ph15_status st;
    S = *warm;
    ph15_copy3(S.out.tau, held);
    rejected0 = S.c.state.rejected;
    st = tick_injected(&S, tgt, j, v);
    if (st != PH15_REJECTED || S.out.reject_cause != cause) {
        print_error("%s[%d] = %g: status %s cause %s, expected PH15_REJECTED %s\n", tgt_name(tgt),
                    j, (double)v, ph15_status_name(st), ph15_cause_name(S.out.reject_cause),
                    ph15_cause_name(cause));
        fail();
    }
    assert_true(t_bits_equal3(S.out.tau, held));
    assert_int_equal(S.out.fault, PH15_CAUSE_NONE);
    assert_int_equal(S.out.rejected, rejected0 + 1u);
    assert_int_equal(S.c.state.rejected, rejected0 + 1u);
    assert_true(t_output_finite(&S.out));
    /* the next sample's interval: its own period plus the rejected sample's credited time
     * (a dt reported in (dt_max, dt_stall_max] is trusted as a stall), rate limited over at
     * most dt_rate_cap */
    interval = (double)T_DT + held_interval(cfg_of(&S), S.in.dt);
    interval = interval < rate_cap(cfg_of(&S)) ? interval : rate_cap(cfg_of(&S));
    assert_int_equal(sim_tick(&S), PH15_OK);
    assert_true(t_output_finite(&S.out));
    assert_true(t_rate_ok(cfg_of(&S), held, S.out.tau, interval));
}

/* The fault record: ph15_record_copy returns the last <= 50 cycles oldest first, equal
 * (sample id, status, cause, flags, dt, q, tau, tau_ndob bit for bit) to what the test
 * logged from the inputs and outputs (plant.h sim_commit: tau_ndob of a rejected or faulted
 * cycle = the last PH15_OK output's), ending with the faulting cycle (status PH15_FAULTED,
 * the fault's cause). */
static void check_record_at_fault(const sim *s, uint32_t fault_index) {
    ph15_record rec[PH15_RECORD_LEN + 4];
    const int32_t n = ph15_record_copy(&s->c.state, rec, PH15_RECORD_LEN + 4);
    const int32_t expect_n =
        fault_index + 1u < (uint32_t)PH15_RECORD_LEN ? (int32_t)fault_index + 1 : PH15_RECORD_LEN;
    int32_t i;
    assert_int_equal(n, expect_n);
    for (i = 0; i < n; ++i) {
        const uint32_t at = fault_index - (uint32_t)(n - 1) + (uint32_t)i;
        const ph15_record *e = &s->log[at % SIM_LOG_LEN];
        if (rec[i].sample_id != e->sample_id || rec[i].status != e->status ||
            rec[i].cause != e->cause || rec[i].flags != e->flags ||
            memcmp(&rec[i].dt, &e->dt, sizeof(e->dt)) != 0 || !t_bits_equal3(rec[i].q, e->q) ||
            !t_bits_equal3(rec[i].tau, e->tau) || !t_bits_equal3(rec[i].tau_ndob, e->tau_ndob)) {
            print_error("record[%d]: id %u status %d cause %d; logged id %u status %d cause %d\n",
                        (int)i, (unsigned)rec[i].sample_id, (int)rec[i].status, (int)rec[i].cause,
                        (unsigned)e->sample_id, (int)e->status, (int)e->cause);
            fail();
        }
    }
    assert_int_equal(rec[n - 1].status, PH15_FAULTED);
    assert_int_equal(rec[n - 1].cause, s->c.state.fault);
}

/* Explicit recovery: ph15_reset clears the fault and the record; the torque restarts
 * from zero (first command within one rate-limit step of 0) and the counters from 0. */
static void check_reset_recovers(sim *s) {
    ph15_record rec[4];
    const ph15_config *cfg = cfg_of(s);
    int i;
    assert_int_equal(sim_reset(s), PH15_OK);
    assert_int_equal(s->c.state.fault, PH15_CAUSE_NONE);
    assert_int_equal(ph15_record_copy(&s->c.state, rec, 4), 0);
    assert_int_equal(sim_tick(s), PH15_OK);
    assert_int_equal(s->out.fault, PH15_CAUSE_NONE);
    assert_int_equal(s->out.cycles, 1u);
    assert_int_equal(s->out.rejected, 0u);
    for (i = 0; i < 3; ++i) {
        assert_true(t_abs(s->out.tau[i]) <= (double)(cfg->dtau_max[i] * T_DT) * (1.0 + 1e-6));
    }
}

/* Feed bad samples until the fault latches; the first n - 1 are rejected with the torque
 * held bit for bit. Returns n (the sample that latched) and checks the first reaction
 * step and the record. */
static int expect_latch(sim *s, int tgt, int j, ph15_real v, int32_t cause, int max_n) {
    ph15_real held[3];
    int n;
    ph15_copy3(s->out.tau, held);
    for (n = 1; n <= max_n; ++n) {
        const ph15_status st = tick_injected(s, tgt, j, v);
        assert_true(t_output_finite(&s->out));
        assert_true(t_within_limits(cfg_of(s), s->out.tau));
        if (st == PH15_FAULTED) {
            if (s->out.fault != cause) {
                print_error("%s[%d] = %g: fault %s, expected %s\n", tgt_name(tgt), j, (double)v,
                            ph15_cause_name(s->out.fault), ph15_cause_name(cause));
                fail();
            }
            /* the reaction starts from the held torque, within one rate-limit step over the
             * latching sample's interval (a reference fault's sample is valid) */
            assert_true(t_rate_ok(cfg_of(s), held, s->out.tau,
                                  fault_rate_dt(cfg_of(s), &s->in,
                                                cause == PH15_CAUSE_REF_NONFINITE ||
                                                    cause == PH15_CAUSE_REF_RANGE)));
            check_record_at_fault(s, s->n_log - 1u);
            return n;
        }
        assert_int_equal(st, PH15_REJECTED);
        assert_int_equal(s->out.reject_cause, cause);
        assert_true(t_bits_equal3(s->out.tau, held));
    }
    print_error("%s[%d] = %g: no fault after %d samples\n", tgt_name(tgt), j, (double)v, max_n);
    fail();
    return -1;
}

/* The latched reaction over `cycles` further samples (bad ones if tgt != TGT_NONE, good
 * ones otherwise). RAMP: every joint's torque moves toward 0 by at most dtau_max dt per
 * cycle, never changes sign, reaches exactly 0 within ceil(|tau| / step) + 1 cycles and
 * stays there. HOLD: the torque equals the rate-limited approach to g(q_last_valid) -
 * hold_damping qd (qd = 0 and the last valid q when the sample is bad). In both: status
 * FAULTED with the first cause, finite, within limits, never at a limit, and the record
 * frozen. */
static void check_reaction(sim *s, int tgt, int j, ph15_real v, int cycles) {
    const ph15_config *cfg = cfg_of(s);
    const int32_t cause = s->c.state.fault;
    ph15_record rec0[PH15_RECORD_LEN], rec1[PH15_RECORD_LEN];
    const int32_t n0 = ph15_record_copy(&s->c.state, rec0, PH15_RECORD_LEN);
    double budget[3]; /* rate-limit capacity accumulated since the reaction began */
    int k, i;
    for (i = 0; i < 3; ++i) {
        budget[i] = -t_abs(s->out.tau[i]);
    }
    for (k = 1; k <= cycles; ++k) {
        ph15_real prev[3], target[3], q_held[3];
        double dt_eff;
        int valid;
        ph15_status st;
        ph15_copy3(s->out.tau, prev);
        sim_prepare(s);
        inject(&s->in, tgt, j, v);
        {
            /* the reaction uses the sample's state when the state passed its checks: every
             * check but the reference ones (ph15_step.c) */
            const int32_t c_in = ph15_check_input(&s->c.params, &s->c.state, &s->in);
            valid = c_in == PH15_CAUSE_NONE || c_in == PH15_CAUSE_REF_NONFINITE ||
                    c_in == PH15_CAUSE_REF_RANGE;
        }
        /* the fault path limits the rate over this sample's own interval: its dt when
         * valid, else the credit of held time (its dt if finite and in (0, dt_stall_max],
         * else the nominal period), at most the cap (fuzz finding F1: held time is not
         * credited twice) */
        dt_eff = fault_rate_dt(cfg, &s->in, valid);
        ph15_copy3(s->q_valid, q_held);
        st = sim_commit(s);
        assert_int_equal(st, PH15_FAULTED);
        assert_int_equal(s->out.fault, cause);
        assert_true(t_output_finite(&s->out));
        assert_true(t_within_limits(cfg, s->out.tau));
        assert_false(t_at_a_limit(cfg, s->out.tau));
        assert_true(t_rate_ok(cfg, prev, s->out.tau, dt_eff));
        if (ph15_fault_reaction_of(cfg, cause) == PH15_REACT_RAMP) {
            for (i = 0; i < 3; ++i) {
                assert_true(t_abs(s->out.tau[i]) <= t_abs(prev[i]));
                assert_true((double)s->out.tau[i] * (double)prev[i] >= 0.0);
                budget[i] += (double)cfg->dtau_max[i] * dt_eff;
                if (budget[i] > (double)cfg->dtau_max[i] * dt_eff) { /* one step of margin */
                    assert_true(s->out.tau[i] == PH15_R(0.0));
                }
            }
        } else {
            if (valid) {
                ph15_model_terms m;
                t_model(s->c.params.pi_model, s->in.q, s->out.qd, &m);
                for (i = 0; i < 3; ++i) {
                    target[i] = m.g[i] - cfg->hold_damping[i] * s->out.qd[i];
                }
            } else {
                /* gravity at the last valid q (plant.h sim_commit tracks it from the
                 * samples), computed here from the model (qd = 0 without a valid
                 * sample), not read from the runtime's g_hold */
                const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
                ph15_model_terms m;
                t_model(s->c.params.pi_model, q_held, zero, &m);
                for (i = 0; i < 3; ++i) {
                    target[i] = cfg->gravity_off ? PH15_R(0.0) : m.g[i];
                }
            }
            for (i = 0; i < 3; ++i) {
                const double step = (double)cfg->dtau_max[i] * dt_eff;
                const double lo = (double)prev[i] - step, hi = (double)prev[i] + step;
                const double t = (double)target[i];
                const double expect = t < lo ? lo : (t > hi ? hi : t);
                const double slack = 8.0 * T_EPS * (fabs(expect) + step);
                assert_true(fabs((double)s->out.tau[i] - expect) <= slack);
            }
        }
    }
    /* the record stopped at the fault */
    assert_int_equal(ph15_record_copy(&s->c.state, rec1, PH15_RECORD_LEN), n0);
    assert_memory_equal(rec0, rec1, (size_t)n0 * sizeof(ph15_record));
}

/* Full persistent-fault scenario from a warm snapshot: latch, react, check the record,
 * recover by ph15_reset. Returns the latch count n. */
static int persistent(const sim *warm, int tgt, int j, ph15_real v, int32_t cause, int max_n) {
    int n;
    S = *warm;
    n = expect_latch(&S, tgt, j, v, cause, max_n);
    check_reaction(&S, tgt, j, v, 60);
    check_reset_recovers(&S);
    return n;
}

/* --- row 1: q --------------------------------------------------------------------- */

typedef struct bad_value {
    ph15_real v;
    int32_t cause;
    const char *name;
} bad_value;

static int q_bad_values(const ph15_config *cfg, int j, bad_value out[12]) {
    int n = 0;
    out[n++] = (bad_value){t_qnan(), PH15_CAUSE_Q_NONFINITE, "qNaN"};
    out[n++] = (bad_value){t_snan(), PH15_CAUSE_Q_NONFINITE, "sNaN"};
    out[n++] = (bad_value){t_neg_nan(), PH15_CAUSE_Q_NONFINITE, "-NaN"};
    out[n++] = (bad_value){t_inf(), PH15_CAUSE_Q_NONFINITE, "+Inf"};
    out[n++] = (bad_value){-t_inf(), PH15_CAUSE_Q_NONFINITE, "-Inf"};
    out[n++] = (bad_value){T_BIG, PH15_CAUSE_Q_RANGE, "+1e308"};
    out[n++] = (bad_value){-T_BIG, PH15_CAUSE_Q_RANGE, "-1e308"};
    out[n++] = (bad_value){cfg->q_max[j] + cfg->q_plausible_margin + PH15_R(1e-3),
                           PH15_CAUSE_Q_RANGE, "above range"};
    out[n++] = (bad_value){cfg->q_min[j] - cfg->q_plausible_margin - PH15_R(1e-3),
                           PH15_CAUSE_Q_RANGE, "below range"};
    return n;
}

/* Claim (row 1, single cycle): NaN (quiet, signalling, negative), +-Inf, +-1e308 (float:
 * +-3e38) and values beyond the joint range + plausibility margin in any one element of q
 * are rejected in the cycle they arrive (R-REJECT): previous torque held bit for bit,
 * cause q_nonfinite / q_range, counted; the next good sample is used. */
static void test_row01_q_single_cycle(void **unused) {
    bad_value bad[12];
    int j, b, n, cases = 0;
    (void)unused;
    for (j = 0; j < 3; ++j) {
        n = q_bad_values(cfg_of(&g_warm), j, bad);
        for (b = 0; b < n; ++b) {
            expect_single_reject(&g_warm, TGT_Q, j, bad[b].v, bad[b].cause);
            cases += 1;
        }
    }
    print_message("row 1 single: %d cases rejected in the same cycle (0 cycles latency)\n", cases);
}

/* Claim (row 1, persistent): two consecutive bad q samples latch PH15_FAULTED with
 * out.fault = the cause (the first is rejected with the torque held); the RAMP reaction
 * then takes every torque to exactly 0 at <= dtau_max dt per cycle without a sign change;
 * a NaN never turns into a torque limit; the record holds the last 50 cycles ending at the
 * faulting one and stops changing; ph15_reset recovers with torque from 0. */
static void test_row01_q_persistent_ramp(void **unused) {
    bad_value bad[12];
    int j, b, n;
    (void)unused;
    for (j = 0; j < 3; ++j) {
        n = q_bad_values(cfg_of(&g_warm), j, bad);
        for (b = 0; b < n; ++b) {
            const int latch = persistent(&g_warm, TGT_Q, j, bad[b].v, bad[b].cause, 5);
            assert_int_equal(latch, cfg_of(&g_warm)->max_invalid_cycles + 1);
        }
    }
    print_message("row 1 persistent: fault latched by bad sample #%d (max_invalid_cycles = %d)\n",
                  cfg_of(&g_warm)->max_invalid_cycles + 1,
                  (int)cfg_of(&g_warm)->max_invalid_cycles);
}

/* Claim (row 1): subnormal joint angles (the smallest and the largest subnormal, either
 * sign, in each element and in all at once, for 300 cycles) are valid input: accepted
 * (PH15_OK) with finite, limited output, and the mean step time stays below a tenth of
 * the servo period (no deadline blow-up). Run at the home pose, where q ~ 0 is physical. */
static void test_row01_q_subnormal_accepted(void **unused) {
    ph15_config cfg;
    ph15_real pi[PH15_NPI];
    const ph15_real home[3] = {0, 0, 0};
    const ph15_real subs[4] = {t_subnormal_min(), -t_subnormal_min(), t_subnormal_max(),
                               -t_subnormal_max()};
    int j, b, k;
    (void)unused;
    assert_true(fpclassify(subs[0]) == FP_SUBNORMAL && fpclassify(subs[2]) == FP_SUBNORMAL);
    ph15_config_default(&cfg); /* unloaded: the arm stays within counts of home */
    (void)pi;
    assert_int_equal(sim_init(&R, &cfg, home, NULL), PH15_OK);
    assert_int_equal(sim_run(&R, 1000), 0);
    for (j = 0; j < 4; ++j) {
        for (b = 0; b < 4; ++b) {
            S = R;
            for (k = 0; k < 300; ++k) {
                sim_prepare(&S);
                if (j < 3) {
                    S.in.q[j] = subs[b];
                } else {
                    S.in.q[0] = S.in.q[1] = S.in.q[2] = subs[(b + k) % 4];
                }
                if (sim_commit(&S) != PH15_OK) {
                    print_error("subnormal case %d/%d cycle %d: %s\n", j, b, k,
                                ph15_cause_name(S.out.reject_cause));
                    fail();
                }
                assert_true(t_output_finite(&S.out));
                assert_true(t_within_limits(&cfg, S.out.tau));
            }
        }
    }
    /* cost: interleaved blocks of 200 steps with all-subnormal and with normal q (plant
     * held, so only ph15_step is timed); interleaving cancels load drift on a shared host */
    {
        static sim A, B;
        clock_t t_sub = 0, t_norm = 0;
        int blk;
        A = R;
        B = R;
        A.pl.blocked = B.pl.blocked = 1;
        for (blk = 0; blk < 25; ++blk) {
            const clock_t c0 = clock();
            clock_t c1, c2;
            for (k = 0; k < 200; ++k) {
                sim_prepare(&A);
                A.in.q[0] = A.in.q[1] = A.in.q[2] = subs[k % 4];
                assert_int_equal(sim_commit(&A), PH15_OK);
            }
            c1 = clock();
            for (k = 0; k < 200; ++k) {
                sim_prepare(&B);
                B.in.q[0] = R.in.q[0] + (ph15_real)(k % 4) * PH15_R(1e-6);
                B.in.q[1] = R.in.q[1];
                B.in.q[2] = R.in.q[2];
                assert_int_equal(sim_commit(&B), PH15_OK);
            }
            c2 = clock();
            t_sub += c1 - c0;
            t_norm += c2 - c1;
        }
        {
            const double us_sub = 1e6 * (double)t_sub / (double)CLOCKS_PER_SEC / 5000.0;
            const double us_norm = 1e6 * (double)t_norm / (double)CLOCKS_PER_SEC / 5000.0;
            print_message("row 1: mean step %.3f us with subnormal q, %.3f us normal (ratio "
                          "%.1f)\n", us_sub, us_norm, us_norm > 0.0 ? us_sub / us_norm : 0.0);
            /* budget: a tenth of the servo period on average; the relative slowdown of the
             * x86 subnormal slow path (~10x here) is reported, not asserted */
            assert_true(us_sub < 0.1 * 1e6 * (double)T_DT);
        }
    }
}

/* --- row 2: host qd and the reference ------------------------------------------ */

/* Claim (row 2): the host's joint velocity (qd_valid = 1) is checked like q: NaN
 * (quiet/signalling/negative), +-Inf -> qd_nonfinite; +-1e308 and |qd| just above v_max ->
 * qd_range; one sample -> R-REJECT with the torque held bit for bit; two -> FAULTED, RAMP
 * to 0, record, reset. */
static void test_row02_host_qd(void **unused) {
    const ph15_config *cfg = cfg_of(&g_warm_hqd);
    int j, b;
    (void)unused;
    for (j = 0; j < 3; ++j) {
        const bad_value bad[8] = {
            {t_qnan(), PH15_CAUSE_QD_NONFINITE, "qNaN"},
            {t_snan(), PH15_CAUSE_QD_NONFINITE, "sNaN"},
            {t_neg_nan(), PH15_CAUSE_QD_NONFINITE, "-NaN"},
            {t_inf(), PH15_CAUSE_QD_NONFINITE, "+Inf"},
            {-t_inf(), PH15_CAUSE_QD_NONFINITE, "-Inf"},
            {T_BIG, PH15_CAUSE_QD_RANGE, "+1e308"},
            {cfg->v_max[j] * PH15_R(1.001), PH15_CAUSE_QD_RANGE, "v_max+"},
            {-cfg->v_max[j] * PH15_R(1.001), PH15_CAUSE_QD_RANGE, "-v_max-"},
        };
        for (b = 0; b < 8; ++b) {
            expect_single_reject(&g_warm_hqd, TGT_QD, j, bad[b].v, bad[b].cause);
            assert_int_equal(persistent(&g_warm_hqd, TGT_QD, j, bad[b].v, bad[b].cause, 5), 2);
        }
    }
}

/* Claim (row 2): the desired motion of PH15_REF_INPUT (x_d, xd_d, xdd_d, each element) is
 * checked: NaN/Inf -> ref_nonfinite; +-1e308 or just beyond ref_pos/vel/acc_limit ->
 * ref_range; single -> R-REJECT (held bit for bit), two -> FAULTED with the reaction of
 * reference faults, ref_fault_reaction: HOLD by default (row 2: setpoint faults -> R-HOLD,
 * the arm holds gravity of the measured state with damping although fault_reaction is
 * RAMP), RAMP when so configured. Setpoint/gain faults on the configuration side are
 * rejected by ph15_init (test_config.c). */
static void test_row02_reference(void **unused) {
    const ph15_config *cfg = cfg_of(&g_warm);
    int t, j, b;
    (void)unused;
    for (t = TGT_XD; t <= TGT_XDDD; ++t) {
        const ph15_real lim = t == TGT_XD ? cfg->ref_pos_limit
                              : t == TGT_XDD ? cfg->ref_vel_limit : cfg->ref_acc_limit;
        for (j = 0; j < 3; ++j) {
            const bad_value bad[7] = {
                {t_qnan(), PH15_CAUSE_REF_NONFINITE, "qNaN"},
                {t_snan(), PH15_CAUSE_REF_NONFINITE, "sNaN"},
                {t_inf(), PH15_CAUSE_REF_NONFINITE, "+Inf"},
                {-t_inf(), PH15_CAUSE_REF_NONFINITE, "-Inf"},
                {-T_BIG, PH15_CAUSE_REF_RANGE, "-1e308"},
                {lim * PH15_R(1.001), PH15_CAUSE_REF_RANGE, "limit+"},
                {-lim * PH15_R(1.001), PH15_CAUSE_REF_RANGE, "-limit-"},
            };
            for (b = 0; b < 7; ++b) {
                expect_single_reject(&g_warm, t, j, bad[b].v, bad[b].cause);
                assert_int_equal(persistent(&g_warm, t, j, bad[b].v, bad[b].cause, 5), 2);
            }
        }
    }
    /* the persistent runs above held the arm (check_reaction: gravity of the measured state
     * minus damping, rate limited) although fault_reaction is RAMP: reference faults use
     * ref_fault_reaction, HOLD by default (row 2: setpoint faults -> R-HOLD; the state is
     * valid). Configured to RAMP, they ramp. */
    assert_int_equal(cfg->fault_reaction, PH15_REACT_RAMP);
    assert_int_equal(ph15_fault_reaction_of(cfg, PH15_CAUSE_REF_NONFINITE), PH15_REACT_HOLD);
    assert_int_equal(ph15_fault_reaction_of(cfg, PH15_CAUSE_REF_RANGE), PH15_REACT_HOLD);
    assert_int_equal(ph15_fault_reaction_of(cfg, PH15_CAUSE_Q_NONFINITE), PH15_REACT_RAMP);
    assert_int_equal(ph15_fault_reaction_of(NULL, PH15_CAUSE_REF_RANGE), -1);
    {
        static sim warm_ramp;
        warm_ramp = g_warm;
        warm_ramp.c.params.cfg.ref_fault_reaction = PH15_REACT_RAMP;
        assert_int_equal(persistent(&warm_ramp, TGT_XD, 1, t_qnan(), PH15_CAUSE_REF_NONFINITE, 5),
                         2);
        assert_int_equal(ph15_fault_reaction_of(cfg_of(&S), PH15_CAUSE_REF_NONFINITE),
                         PH15_REACT_RAMP);
    }
}

/* Claim (row 2 with law V3; ph15.h PH15_LAW_V3): eq. 6 uses x_d only, so with
 * PH15_REF_INPUT the input's xd_d and xdd_d are not validated; whatever they hold (NaN,
 * Inf, 1e308, finite values), every cycle is PH15_OK, every real of the output is finite,
 * the output reports xd_d = xdd_d = 0 (without smoothing), and every output is bit for bit
 * that of a twin fed xd_d = xdd_d = 0: the values reach no arithmetic. With the reference
 * smoothing on, the same (the filter is fed x_d only). Before the fix a NaN xd_d came out
 * of a PH15_OK cycle as out->xd_d, and through the smoothing filter as out->xdd_d. */
static void test_row02_v3_ignores_the_velocity_reference(void **unused) {
    static sim a, b;
    const ph15_real junk[5] = {t_qnan(), t_inf(), -t_inf(), T_BIG, PH15_R(0.3)};
    int smooth, k, i;
    (void)unused;
    for (smooth = 0; smooth <= 1; ++smooth) {
        ph15_config cfg;
        ph15_real pi[PH15_NPI];
        loaded_config(&cfg, pi);
        cfg.law = PH15_LAW_V3;
        cfg.ref_smoothing_tau = smooth ? PH15_R(0.2) : PH15_R(0.0);
        assert_int_equal(sim_init(&a, &cfg, t_pose(), pi), PH15_OK);
        assert_int_equal(sim_init(&b, &cfg, t_pose(), pi), PH15_OK);
        a.ref_R = b.ref_R = PH15_R(0.02);
        a.ref_w = b.ref_w = PH15_R(6.283185307179586);
        for (k = 0; k < 500; ++k) {
            sim_prepare(&a);
            sim_prepare(&b);
            for (i = 0; i < 3; ++i) {
                a.in.xd_d[i] = junk[(k + i) % 5];
                a.in.xdd_d[i] = junk[(k + i + 2) % 5];
                b.in.xd_d[i] = PH15_R(0.0);
                b.in.xdd_d[i] = PH15_R(0.0);
            }
            assert_int_equal(sim_commit(&a), PH15_OK);
            assert_int_equal(sim_commit(&b), PH15_OK);
            assert_true(t_output_finite(&a.out));
            assert_memory_equal(&a.out, &b.out, sizeof(a.out));
            if (!smooth) {
                for (i = 0; i < 3; ++i) {
                    assert_true(a.out.xd_d[i] == PH15_R(0.0) && a.out.xdd_d[i] == PH15_R(0.0));
                }
            }
        }
    }
}

/* --- row 3: encoder jumps ------------------------------------------------------- */

static ph15_real jump_bound(const ph15_config *cfg, int j) {
    return cfg->v_max[j] * T_DT + cfg->jump_margin[j];
}

/* Claim (row 3, single glitch): a one-sample encoder jump beyond v_max dt + margin (1.5x
 * the bound either sign, a flipped bit 12 = 4096 counts) in any joint is rejected
 * (encoder_jump) with the torque held, and the glitch's value is not propagated: the
 * following 200 outputs are bit-identical whatever the glitch was (even a NaN), i.e. the
 * sample is treated as missing. Against a glitch-free twin run the filtered velocity
 * deviates by less than one encoder count's filtered effect (alpha res / dt) and the
 * observer estimate by less than one rate-limit step, whereas differentiating the glitch
 * would have put alpha jump / dt (>= 3.7 rad/s) into qd. A 16-bit counter wrap
 * (65536 counts) is implausible (q_range). */
static void test_row03_encoder_glitch(void **unused) {
    static ph15_output outs[4][200];
    const ph15_config *cfg = cfg_of(&g_warm);
    const double alpha = (double)T_DT / ((double)g_warm.c.params.qd_filter_tau + (double)T_DT);
    double worst_qd = 0.0, worst_ndob = 0.0;
    int j, b, k, i;
    (void)unused;
    for (j = 0; j < 3; ++j) {
        const ph15_real amps[4] = {PH15_R(1.5) * jump_bound(cfg, j),
                                   -PH15_R(1.5) * jump_bound(cfg, j),
                                   PH15_R(4096.0) * k_enc_res[j], t_qnan()};
        const double one_count = alpha * (double)k_enc_res[j] / (double)T_DT;
        for (b = 0; b < 4; ++b) {
            double dqd = 0.0, dndob = 0.0;
            S = g_warm;
            R = g_warm;
            sim_prepare(&S);
            S.in.q[j] = b < 3 ? S.in.q[j] + amps[b] : amps[b];
            assert_int_equal(sim_commit(&S), PH15_REJECTED);
            assert_int_equal(S.out.reject_cause,
                             b < 3 ? PH15_CAUSE_ENCODER_JUMP : PH15_CAUSE_Q_NONFINITE);
            assert_true(t_bits_equal3(S.out.tau, R.out.tau));
            assert_int_equal(sim_tick(&R), PH15_OK);
            for (k = 0; k < 200; ++k) {
                assert_int_equal(sim_tick(&S), PH15_OK);
                assert_int_equal(sim_tick(&R), PH15_OK);
                outs[b][k] = S.out;
                for (i = 0; i < 3; ++i) {
                    const double e = fabs((double)(S.out.qd[i] - R.out.qd[i]));
                    const double en = fabs((double)(S.out.tau_ndob[i] - R.out.tau_ndob[i]));
                    dqd = e > dqd ? e : dqd;
                    dndob = en > dndob ? en : dndob;
                }
            }
            assert_true(dqd < one_count);
            assert_true(dndob < (double)(cfg->dtau_max[j] * T_DT));
            worst_qd = dqd > worst_qd ? dqd : worst_qd;
            worst_ndob = dndob > worst_ndob ? dndob : worst_ndob;
        }
        for (b = 1; b < 4; ++b) {
            assert_memory_equal(outs[0], outs[b], sizeof(outs[0]));
        }
        /* a 16-bit counter wrap lands outside the plausible range */
        expect_single_reject(&g_warm, TGT_Q, j, t_pose()[j] + PH15_R(65536.0) * k_enc_res[j],
                             PH15_CAUSE_Q_RANGE);
    }
    print_message("row 3: after a glitch, outputs identical for every glitch value; vs no "
                  "glitch: |d qd| <= %.2e rad/s (one count: >= 2.8e-2), |d tau_NDOB| <= %.2e N m\n",
                  worst_qd, worst_ndob);
}

/* Claim (row 3, persistent): a jump that stays (a permanent encoder offset: 3x the
 * one-cycle bound, or bit 12 flipped) is rejected once and latches encoder_jump on the
 * second sample; RAMP to 0; record; reset. The bound grows with the time since the last
 * used sample (v_max (dt + pending) + margin: the rejected sample's time is credited), so
 * an offset between 1x and 2x the one-cycle bound is rejected once and then accepted as
 * motion over 2 dt - asserted here so a change of that rule is noticed. */
static void test_row03_encoder_jump_persistent(void **unused) {
    const ph15_config *cfg = cfg_of(&g_warm);
    ph15_real qd0[3];
    int j, n, k, b;
    (void)unused;
    for (j = 0; j < 3; ++j) {
        const ph15_real offs[2] = {PH15_R(3.0) * jump_bound(cfg, j),
                                   -PH15_R(4096.0) * k_enc_res[j]};
        for (b = 0; b < 2; ++b) {
            ph15_real held[3];
            S = g_warm;
            ph15_copy3(S.out.tau, held);
            for (n = 1; n <= 2; ++n) {
                ph15_status st;
                sim_prepare(&S);
                S.in.q[j] += offs[b];
                st = sim_commit(&S);
                if (n == 1) {
                    assert_int_equal(st, PH15_REJECTED);
                    assert_int_equal(S.out.reject_cause, PH15_CAUSE_ENCODER_JUMP);
                    assert_true(t_bits_equal3(S.out.tau, held));
                } else {
                    assert_int_equal(st, PH15_FAULTED);
                    assert_int_equal(S.out.fault, PH15_CAUSE_ENCODER_JUMP);
                }
            }
            check_record_at_fault(&S, S.n_log - 1u);
            for (k = 0; k < 60; ++k) {
                sim_prepare(&S);
                S.in.q[j] += offs[b];
                assert_int_equal(sim_commit(&S), PH15_FAULTED);
                assert_true(t_rate_ok(cfg, S.prev.tau, S.out.tau, (double)T_DT));
            }
            for (k = 0; k < 3; ++k) {
                assert_true(S.out.tau[k] == PH15_R(0.0));
            }
            check_reset_recovers(&S);
        }
        /* 1.5x: rejected once, then accepted over the doubled interval */
        S = g_warm;
        ph15_copy3(S.out.qd, qd0);
        sim_prepare(&S);
        S.in.q[j] += PH15_R(1.5) * jump_bound(cfg, j);
        assert_int_equal(sim_commit(&S), PH15_REJECTED);
        sim_prepare(&S);
        S.in.q[j] += PH15_R(1.5) * jump_bound(cfg, j);
        assert_int_equal(sim_commit(&S), PH15_OK);
        print_message("row 3: joint %d: a persistent 1.5x-bound offset is accepted on the 2nd "
                      "sample; the filtered qd then jumps by %.2f rad/s\n", j,
                      fabs((double)(S.out.qd[j] - qd0[j])));
    }
}

/* --- rows 4 and 5: stale and reordered samples ---------------------------------- */

/* Claim (row 4): a sample whose id does not advance (the same sample delivered again)
 * for k = 1, 2, 3, 20 cycles: the first max_stale_cycles (2) are rejected (stale) with
 * the last torque held bit for bit and counted in out.rejected; the third latches
 * FAULTED (stale) and the RAMP reaction runs for the rest; k <= 2 recovers with the next
 * fresh sample. */
static void test_row04_stale(void **unused) {
    static const int ks[4] = {1, 2, 3, 20};
    const ph15_config *cfg = cfg_of(&g_warm);
    int t, n;
    (void)unused;
    for (t = 0; t < 4; ++t) {
        const int k = ks[t];
        ph15_real held[3], q_last[3];
        uint32_t rejected0, id_last;
        S = g_warm;
        ph15_copy3(S.out.tau, held);
        ph15_copy3(S.in.q, q_last);
        rejected0 = S.out.rejected;
        id_last = S.id;
        for (n = 1; n <= k; ++n) {
            ph15_status st;
            sim_prepare(&S);
            S.in.sample_id = id_last; /* not advancing */
            ph15_copy3(q_last, S.in.q);
            st = sim_commit(&S);
            if (n <= cfg->max_stale_cycles) {
                assert_int_equal(st, PH15_REJECTED);
                assert_int_equal(S.out.reject_cause, PH15_CAUSE_STALE);
                assert_true(t_bits_equal3(S.out.tau, held));
                assert_int_equal(S.out.rejected, rejected0 + (uint32_t)n);
            } else {
                assert_int_equal(st, PH15_FAULTED);
                assert_int_equal(S.out.fault, PH15_CAUSE_STALE);
                assert_true(t_rate_ok(cfg, S.prev.tau, S.out.tau, (double)cfg->dt_nominal));
                assert_true(t_output_finite(&S.out));
                if (n == cfg->max_stale_cycles + 1) {
                    check_record_at_fault(&S, S.n_log - 1u);
                }
            }
        }
        if (k <= cfg->max_stale_cycles) {
            assert_int_equal(sim_tick(&S), PH15_OK); /* id_last + 1 */
            assert_int_equal(S.out.rejected, rejected0 + (uint32_t)k);
            assert_int_equal(S.c.state.stale_run, 0);
        } else {
            check_reaction(&S, TGT_NONE, 0, 0, 40); /* fresh samples do not clear it */
            check_reset_recovers(&S);
        }
    }
    print_message("row 4: stale tolerated %d cycles, fault latched by stale sample #%d\n",
                  (int)cfg->max_stale_cycles, (int)cfg->max_stale_cycles + 1);
}

static ph15_status send_id(sim *s, uint32_t id) {
    sim_prepare(s);
    s->in.sample_id = id;
    return sim_commit(s);
}

/* Claim (row 5): ids 1, 4, 2, 3 (libfranka's reorder pattern): 4 is used (the gap of 2
 * counted, SAMPLE_GAP flagged), 2 and 3 are rejected (reordered) with the torque of 4 held
 * bit for bit and the state still at sample 4; a duplicate of the newest is stale; stale
 * and reordered share one counter, so a third consecutive one latches; ids wrap at 2^32
 * without a false rejection, and an id from before the wrap is reordered. */
static void test_row05_reordered(void **unused) {
    uint32_t L, skipped0;
    ph15_real tau4[3], q4[3];
    const ph15_real q0[3] = {0, 0, 0};
    int k;
    (void)unused;
    S = g_warm;
    L = S.id;
    skipped0 = S.out.skipped_ids;
    assert_int_equal(send_id(&S, L + 1u), PH15_OK);
    assert_int_equal(send_id(&S, L + 4u), PH15_OK);
    assert_true((S.out.flags & PH15_FLAG_SAMPLE_GAP) != 0u);
    assert_int_equal(S.out.skipped_ids, skipped0 + 2u);
    ph15_copy3(S.out.tau, tau4);
    ph15_copy3(S.in.q, q4);
    assert_int_equal(send_id(&S, L + 2u), PH15_REJECTED);
    assert_int_equal(S.out.reject_cause, PH15_CAUSE_REORDERED);
    assert_true(t_bits_equal3(S.out.tau, tau4));
    assert_int_equal(send_id(&S, L + 3u), PH15_REJECTED);
    assert_int_equal(S.out.reject_cause, PH15_CAUSE_REORDERED);
    assert_true(t_bits_equal3(S.out.tau, tau4));
    assert_int_equal(S.c.state.last_id, L + 4u);
    assert_true(t_bits_equal3(S.c.state.q_prev, q4));
    assert_int_equal(send_id(&S, L + 5u), PH15_OK);
    assert_int_equal(S.c.state.stale_run, 0);
    assert_int_equal(send_id(&S, L + 5u), PH15_REJECTED); /* duplicate */
    assert_int_equal(S.out.reject_cause, PH15_CAUSE_STALE);
    assert_int_equal(send_id(&S, L + 3u), PH15_REJECTED);
    assert_int_equal(send_id(&S, L + 4u), PH15_FAULTED); /* third consecutive */
    assert_int_equal(S.out.fault, PH15_CAUSE_REORDERED); /* the latching sample's cause */
    check_record_at_fault(&S, S.n_log - 1u);

    /* wrap-around of the 32-bit id */
    {
        ph15_config cfg;
        ph15_real pi[PH15_NPI];
        loaded_config(&cfg, pi);
        assert_int_equal(sim_init(&R, &cfg, q0, pi), PH15_OK);
        R.id = UINT32_MAX - 3u;
        assert_int_equal(ph15_reset(&R.c, q0, R.id), PH15_OK);
        for (k = 0; k < 8; ++k) {
            assert_int_equal(sim_tick(&R), PH15_OK); /* ..., UINT32_MAX, 0, 1, ... */
        }
        assert_int_equal(R.c.state.last_id, 4u);
        assert_int_equal(send_id(&R, UINT32_MAX), PH15_REJECTED);
        assert_int_equal(R.out.reject_cause, PH15_CAUSE_REORDERED);
        R.id = 4u;
        assert_int_equal(sim_tick(&R), PH15_OK);
    }
}

/* --- row 6: frozen encoder ------------------------------------------------------ */

static void set_diag3(ph15_real A[9], ph15_real d) {
    int i;
    for (i = 0; i < 9; ++i) {
        A[i] = PH15_R(0.0);
    }
    A[0] = A[4] = A[8] = d;
}

/* max_i |tau_prev_i - g_i(q) + comp_prev_i|: the torque the runtime compares with
 * frozen_tau (the law's own push, beyond gravity and the disturbance compensation) */
static double net_torque(const sim *s, const ph15_real q[3]) {
    ph15_model_terms m;
    const ph15_real zero[3] = {0, 0, 0};
    double net = 0.0;
    int i;
    t_model(s->c.params.pi_model, q, zero, &m);
    for (i = 0; i < 3; ++i) {
        const double d = fabs((double)(s->c.state.tau_prev[i] - m.g[i] + s->c.state.comp_prev[i]));
        net = d > net ? d : net;
    }
    return net;
}

/* Claim (row 6): the encoder freezes (cable unplugged: q bit-identical) at the moment a
 * 5 cm set-point step with K = 200 N/m makes the controller push (|tau - g| rises above
 * frozen_tau while the plant really moves): encoder_frozen latches once the condition has
 * held for more than frozen_time, i.e. within frozen_time/dt + 1 cycles of its onset, and
 * not before frozen_time; the RAMP reaction and the record follow. */
static void test_row06_frozen_encoder(void **unused) {
    ph15_config cfg;
    ph15_real pi[PH15_NPI], q_frozen[3];
    int k, onset = -1, latched = -1, i;
    double moved = 0.0;
    (void)unused;
    loaded_config(&cfg, pi);
    set_diag3(cfg.K, PH15_R(200.0));
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&S, 1000), 0);
    ph15_copy3(S.in.q, q_frozen);
    S.x0[1] += PH15_R(0.05);
    for (k = 0; k < 1000; ++k) {
        int cond;
        ph15_status st;
        sim_prepare(&S);
        ph15_copy3(q_frozen, S.in.q);
        cond = t_bits_equal3(S.in.q, S.c.state.q_prev) &&
               net_torque(&S, S.in.q) > (double)cfg.frozen_tau;
        if (cond && onset < 0) {
            onset = k;
        }
        st = sim_commit(&S);
        if (st == PH15_FAULTED) {
            latched = k;
            break;
        }
        assert_int_equal(st, PH15_OK);
    }
    assert_true(onset >= 0 && latched >= 0);
    assert_int_equal(S.out.fault, PH15_CAUSE_ENCODER_FROZEN);
    {
        /* The detector also counts a torque drifting away from its value at the freeze
         * (the observer winding up), which can start before the law's torque crosses
         * frozen_tau: it latches no later than frozen_time after the law-torque onset and
         * never sooner than frozen_time after the freeze itself. */
        const int held = latched - onset + 1; /* cycles with the law-torque condition */
        const int n_time = (int)floor((double)cfg.frozen_time / (double)T_DT + 0.5);
        assert_true(latched + 1 >= n_time); /* not before frozen_time after the freeze */
        assert_true(held <= n_time + 2);    /* frozen_time + 1 cycle (+1 rounding) */
        print_message("row 6: encoder_frozen latched %d cycles after the condition began "
                      "(frozen_time = %d cycles), %d cycles after the freeze\n",
                      held, n_time, latched + 1);
    }
    for (i = 0; i < 3; ++i) {
        const double d = fabs((double)(S.pl.q[i] - q_frozen[i]));
        moved = d > moved ? d : moved;
    }
    assert_true(moved > 10.0 * (double)k_enc_res[0]); /* the arm really moved */
    check_record_at_fault(&S, S.n_log - 1u);
    check_reaction(&S, TGT_NONE, 0, 0, 80);
    S.pl.qd[0] = S.pl.qd[1] = S.pl.qd[2] = PH15_R(0.0); /* operator stops the arm */
    check_reset_recovers(&S);
}

/* Claim (row 6, no false positive): an arm resting perfectly still (plant held, encoder
 * counts bit-identical for 2 s = 20 frozen_time) holding a 200 g payload that the model
 * knows, or a 300 g payload it does not know (carried by the observer): the torque the
 * detector measures, |tau - g + tau_comp|, stays below frozen_tau, so no fault. */
static void test_row06_no_false_positive_at_rest(void **unused) {
    int known, k;
    (void)unused;
    for (known = 1; known >= 0; --known) {
        ph15_config cfg;
        ph15_real pi[PH15_NPI], q_rest[3];
        double max_net = 0.0;
        loaded_config(&cfg, pi);
        if (!known) {
            ph15_real p[PH15_NP];
            memcpy(p, cfg.p_model, sizeof(p));
            p[PH15_P_PAYLOAD_MASS] = PH15_R(0.3);
            cfg.p_model[PH15_P_PAYLOAD_MASS] = PH15_R(0.0);
            t_lump(p, pi);
        }
        assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
        memcpy(S.enc_res, k_enc_res, sizeof(k_enc_res));
        assert_int_equal(sim_run(&S, 3000), 0);
        ph15_copy3(S.in.q, q_rest);
        S.pl.blocked = 1;
        for (k = 0; k < 2000; ++k) {
            double net;
            sim_prepare(&S);
            ph15_copy3(q_rest, S.in.q);
            net = net_torque(&S, S.in.q);
            max_net = net > max_net ? net : max_net;
            assert_int_equal(sim_commit(&S), PH15_OK);
        }
        assert_true(S.c.state.frozen_t == PH15_R(0.0));
        assert_true(max_net < (double)cfg.frozen_tau);
        print_message("row 6: at rest with a %s payload, detector torque <= %.4f N m < "
                      "frozen_tau = %.2f: no fault\n", known ? "known 200 g" : "unmodelled 300 g",
                      max_net, (double)cfg.frozen_tau);
    }
}

/* --- row 7: timing -------------------------------------------------------------- */

static int dt_bad_values(const ph15_config *cfg, ph15_real out[12]) {
    int n = 0;
    out[n++] = PH15_R(0.0);
    out[n++] = -PH15_R(0.0);
    out[n++] = PH15_R(-1e-3);
    out[n++] = PH15_R(2e-3);
    out[n++] = PH15_R(10e-3);
    out[n++] = t_qnan();
    out[n++] = t_snan();
    out[n++] = t_inf();
    out[n++] = -t_inf();
#ifdef PH15_USE_FLOAT
    out[n++] = nextafterf(cfg->dt_max, 1.0f);
    out[n++] = nextafterf(cfg->dt_min, 0.0f);
#else
    out[n++] = nextafter(cfg->dt_max, 1.0);
    out[n++] = nextafter(cfg->dt_min, 0.0);
#endif
    return n;
}

/* Claim (row 7): dt = 0, -0, negative, 2 ms, 10 ms, NaN, +-Inf and the first values
 * outside [dt_min, dt_max] are rejected (cause dt) with the torque held and counted in
 * out.dt_rejected; max_dt_cycles (3) consecutive ones are tolerated (a good sample resets
 * the run), the 4th latches the dt fault; RAMP; record; reset. */
static void test_row07_dt_rejected(void **unused) {
    const ph15_config *cfg = cfg_of(&g_warm);
    ph15_real bad[12];
    const int n = dt_bad_values(cfg, bad);
    int b, k;
    (void)unused;
    for (b = 0; b < n; ++b) {
        const uint32_t dt_rej0 = g_warm.out.dt_rejected;
        expect_single_reject(&g_warm, TGT_DT, 0, bad[b], PH15_CAUSE_DT);
        assert_int_equal(S.out.dt_rejected, dt_rej0 + 1u);
        /* max_dt_cycles tolerated, a good sample resets the run */
        S = g_warm;
        for (k = 0; k < cfg->max_dt_cycles; ++k) {
            assert_int_equal(tick_injected(&S, TGT_DT, 0, bad[b]), PH15_REJECTED);
        }
        assert_int_equal(S.out.dt_rejected, dt_rej0 + (uint32_t)cfg->max_dt_cycles);
        assert_int_equal(sim_tick(&S), PH15_OK);
        for (k = 0; k < cfg->max_dt_cycles; ++k) {
            assert_int_equal(tick_injected(&S, TGT_DT, 0, bad[b]), PH15_REJECTED);
        }
        assert_int_equal(persistent(&g_warm, TGT_DT, 0, bad[b], PH15_CAUSE_DT, 8),
                         cfg->max_dt_cycles + 1);
    }
    print_message("row 7: %d dt values rejected; fault latched by bad dt #%d\n", n,
                  (int)cfg->max_dt_cycles + 1);
}

/* --- stalls of the host loop ---------------------------------------------------- */

/* What the test knows about the last used sample before a stall. */
typedef struct stall_obs {
    ph15_real q_last[3];    /* q of the last sample before the stall */
    ph15_real held[3];      /* the torque output for it (held over the stall) */
    ph15_real qd_before[3]; /* the velocity the controller used for it */
    double elapsed;         /* true time from it to the sample after the stalled one [s] */
} stall_obs;

/* The loop thread stalls after the last tick: the plant moves on under the held torque for
 * the rest of the stall, then the late sample arrives with dt = stall (its commit advances
 * the plant by one more period, to the next sample). The last tick's period was T_DT. */
static ph15_status stall_tick(sim *s, ph15_real stall, stall_obs *o) {
    assert_true(s->dt == T_DT);
    ph15_copy3(s->in.q, o->q_last);
    ph15_copy3(s->out.tau, o->held);
    ph15_copy3(s->out.qd, o->qd_before);
    plant_advance(&s->pl, s->out.tau, stall - T_DT);
    s->t += stall - T_DT;
    sim_prepare(s);
    s->in.dt = stall;
    /* the last sample's period, the rest of the stall, the stalled sample's period */
    o->elapsed = (double)T_DT + (double)(stall - T_DT) + (double)T_DT;
    return sim_commit(s);
}

/* The largest margin by which the motion since the stall's last sample exceeds the jump
 * bound v_max dt + jump_margin for the interval dt (> 0: a jump over that interval). */
static double jump_excess(const sim *s, const stall_obs *o, double dt) {
    const ph15_config *cfg = cfg_of(s);
    double worst = -HUGE_VAL;
    int i;
    for (i = 0; i < 3; ++i) {
        const double e = fabs((double)s->in.q[i] - (double)o->q_last[i]) -
                         ((double)cfg->v_max[i] * dt + (double)cfg->jump_margin[i]);
        worst = e > worst ? e : worst;
    }
    return worst;
}

/* The velocity used for the first sample after a credited stall (s->out.qd, encoder
 * exact) against the plant's true average velocity over the true interval, v_avg =
 * (q - q_last) / elapsed. The built-in filter (ph15_config_default: first-order low-pass
 * of the backward difference, time constant tau = 1 / (2 pi f_c)) moves from its previous
 * value toward the difference over the credited interval T by alpha = T / (tau + T); with
 * the true interval credited, |qd - v_avg| <= (1 - alpha) |qd_before - v_avg| (3 % of the
 * pre-stall deviation at 100 ms, 35 % at 5 ms), plus rounding (64 ulps of the terms).
 * Returns max_i |qd_i / v_avg_i - 1| over joints moving faster than 0.01 rad/s (-1 if none),
 * for the report. */
static double check_stall_velocity(const sim *s, const stall_obs *o) {
    const ph15_config *cfg = cfg_of(s);
    const double tau = 1.0 / (6.283185307179586 * (double)cfg->qd_filter_cutoff_hz);
    const double T = o->elapsed;
    const double alpha = T / (tau + T);
    double worst = -1.0;
    int i;
    for (i = 0; i < 3; ++i) {
        assert_true(s->enc_res[i] == PH15_R(0.0)); /* the sample is the plant's q */
    }
    assert_true(t_finite3(s->out.qd));
    for (i = 0; i < 3; ++i) {
        const double v_avg = ((double)s->in.q[i] - (double)o->q_last[i]) / T;
        const double qd = (double)s->out.qd[i], qd0 = (double)o->qd_before[i];
        const double slack = 64.0 * T_EPS *
                             (fabs(v_avg) + fabs(qd0) + fabs((double)s->in.q[i]) / T);
        const double tol = (1.0 - alpha) * fabs(qd0 - v_avg) + slack;
        if (!(fabs(qd - v_avg) <= tol)) {
            print_error("joint %d after a %.0f ms interval: qd %.9g, true average %.9g, "
                        "before %.9g: |error| %.3g > %.3g\n",
                        i, 1e3 * T, qd, v_avg, qd0, fabs(qd - v_avg), tol);
            fail();
        }
        if (fabs(v_avg) > 0.01) {
            const double r = fabs(qd / v_avg - 1.0);
            worst = r > worst ? r : worst;
        }
    }
    return worst;
}

/* Claim (row 7): +-200 us jitter is accepted: 1000 cycles alternating 0.8/1.2 ms, 2000
 * cycles uniformly random in [0.8, 1.2] ms (fixed-seed LCG) and the exact bounds dt_min,
 * dt_max, with the plant integrated over the true intervals: all PH15_OK, nothing
 * counted. After a 5, 30 or 100 ms stall of the loop thread (plant moving on under the
 * last torque), at rest and on the 1 Hz circle, the late sample is rejected (dt, counted)
 * with the torque held and its dt credited as the time the held torque acted
 * (dt <= dt_stall_max); the next sample is used at once (no encoder_jump: the jump check
 * and the velocity see the true interval), its filtered velocity is the filter's response
 * to the true average velocity over the stall (check_stall_velocity), and the torque moves
 * by at most dtau_max * dt_rate_cap (the stall is no licence for a larger step). The
 * watchdog during the stall itself is the host's; not in this library. */
static void test_row07_dt_jitter_and_stall(void **unused) {
    const ph15_config *cfg = cfg_of(&g_warm);
    static const ph15_real stalls[3] = {PH15_R(5e-3), PH15_R(30e-3), PH15_R(100e-3)};
    uint32_t lcg = 20240601u;
    uint32_t rej0;
    int k;
    (void)unused;
    S = g_warm;
    rej0 = S.out.rejected;
    for (k = 0; k < 3002; ++k) {
        if (k < 1000) {
            S.dt = (k & 1) ? PH15_R(1.2e-3) : PH15_R(0.8e-3);
        } else if (k < 3000) {
            lcg = lcg * 1664525u + 1013904223u;
            S.dt = PH15_R(0.8e-3) + PH15_R(0.4e-3) * (ph15_real)((double)(lcg >> 8) / 16777216.0);
        } else {
            S.dt = k == 3000 ? cfg->dt_min : cfg->dt_max;
        }
        assert_int_equal(sim_tick(&S), PH15_OK);
    }
    assert_int_equal(S.out.rejected, rej0);
    assert_int_equal(S.out.dt_rejected, g_warm.out.dt_rejected);
    /* stalls: at rest (loaded arm holding a fixed point) and moving (the 1 Hz circle) */
    for (k = 0; k < 6; ++k) {
        const ph15_real stall = stalls[k % 3];
        const int moving = k >= 3;
        stall_obs o;
        uint32_t cycles0, dt_rej0;
        double excess_1ms, v_err, dtau = 0.0;
        int i;
        S = g_warm;
        if (!moving) {
            S.ref_R = PH15_R(0.0);
            S.x0[0] = S.out.x[0];
            S.x0[1] = S.out.x[1];
            S.x0[2] = S.out.x[2];
            assert_int_equal(sim_run(&S, 2000), 0);
        }
        cycles0 = S.out.cycles;
        dt_rej0 = S.out.dt_rejected;
        assert_true(S.c.state.dt_pending == PH15_R(0.0));
        assert_int_equal(stall_tick(&S, stall, &o), PH15_REJECTED);
        assert_int_equal(S.out.reject_cause, PH15_CAUSE_DT);
        assert_int_equal(S.out.dt_rejected, dt_rej0 + 1u);
        assert_int_equal(S.c.state.dt_run, 1);
        assert_true(t_bits_equal3(S.out.tau, o.held));
        assert_true(S.c.state.dt_pending == stall); /* credited as the time it took */
        /* the next sample: used at once, over the true interval */
        assert_int_equal(sim_tick(&S), PH15_OK);
        assert_int_equal(S.out.cycles, cycles0 + 1u);
        assert_true(t_output_finite(&S.out));
        v_err = check_stall_velocity(&S, &o);
        assert_true(t_rate_ok(cfg, o.held, S.out.tau, rate_cap(cfg)));
        for (i = 0; i < 3; ++i) {
            const double d = fabs((double)S.out.tau[i] - (double)o.held[i]) /
                             ((double)cfg->dtau_max[i] * rate_cap(cfg));
            dtau = d > dtau ? d : dtau;
        }
        /* would the former 1 ms credit (interval dt_nominal + T_DT) have seen a jump? */
        excess_1ms = jump_excess(&S, &o, (double)cfg->dt_nominal + (double)T_DT);
        if (moving && stall == stalls[2]) {
            assert_true(excess_1ms > 0.0); /* the test sees what the fix changes */
        }
        if (moving) {
            print_message("row 7: %3.0f ms stall moving: rejected dt, next sample OK; qd within "
                          "%.1f %% of the true average velocity; |dtau| = %.2f of dtau_max "
                          "dt_rate_cap (%.1f ms)%s\n",
                          1e3 * (double)stall, 1e2 * v_err, dtau, 1e3 * rate_cap(cfg),
                          excess_1ms > 0.0 ? "; a 1 ms credit would have seen an encoder jump"
                                           : "");
        } else {
            print_message("row 7: %3.0f ms stall at rest: rejected dt, next sample OK; |dtau| = "
                          "%.2f of dtau_max dt_rate_cap\n", 1e3 * (double)stall, dtau);
        }
    }
}

/* Claim (row 7): the credit rule at its bounds: a rejected dt just above dt_max and
 * exactly dt_stall_max is credited as itself; just above dt_stall_max, 0.3 s, 1 s, 1e9,
 * Inf, NaN, 0 and negative dts as dt_nominal (unknown time), each still rejected as dt and
 * counted. A 0.3 s stall (beyond dt_stall_max) keeps the former behaviour: at rest the
 * next sample is used; moving, the next sample is rejected as encoder_jump exactly when
 * the plant's motion exceeds the bound for the credited 1 ms + the next period. */
static void test_row07_stall_beyond_dt_stall_max(void **unused) {
    const ph15_config *cfg = cfg_of(&g_warm);
#ifdef PH15_USE_FLOAT
    const ph15_real above_max = nextafterf(cfg->dt_max, 1.0f);
    const ph15_real above_stall = nextafterf(cfg->dt_stall_max, 2.0f);
#else
    const ph15_real above_max = nextafter(cfg->dt_max, 1.0);
    const ph15_real above_stall = nextafter(cfg->dt_stall_max, 2.0);
#endif
    const double nominal = (double)cfg->dt_nominal;
    const ph15_real dts[10] = {above_max,   cfg->dt_stall_max, above_stall,  PH15_R(0.3),
                               PH15_R(1.0), PH15_R(1e9),       t_inf(),      t_qnan(),
                               PH15_R(0.0), PH15_R(-0.1)};
    const double credit[10] = {(double)above_max, (double)cfg->dt_stall_max, nominal, nominal,
                               nominal,           nominal,                   nominal, nominal,
                               nominal,           nominal};
    int b, moving;
    (void)unused;
    for (b = 0; b < 10; ++b) {
        S = g_warm;
        assert_true(S.c.state.dt_pending == PH15_R(0.0));
        assert_int_equal(tick_injected(&S, TGT_DT, 0, dts[b]), PH15_REJECTED);
        assert_int_equal(S.out.reject_cause, PH15_CAUSE_DT);
        assert_int_equal(S.out.dt_rejected, g_warm.out.dt_rejected + 1u);
        if ((double)S.c.state.dt_pending != credit[b]) {
            print_error("dt %.9g credited %.9g, expected %.9g\n", (double)dts[b],
                        (double)S.c.state.dt_pending, credit[b]);
            fail();
        }
    }
    for (moving = 0; moving < 2; ++moving) {
        const ph15_real stall = PH15_R(0.3);
        stall_obs o;
        double excess;
        ph15_status st;
        S = g_warm;
        if (!moving) {
            S.ref_R = PH15_R(0.0);
            ph15_copy3(S.out.x, S.x0);
            assert_int_equal(sim_run(&S, 2000), 0);
        }
        assert_int_equal(stall_tick(&S, stall, &o), PH15_REJECTED);
        assert_int_equal(S.out.reject_cause, PH15_CAUSE_DT);
        assert_true(S.c.state.dt_pending == cfg->dt_nominal);
        st = sim_tick(&S);
        excess = jump_excess(&S, &o, (double)cfg->dt_nominal + (double)T_DT);
        if (excess > 0.0) {
            assert_int_equal(st, PH15_REJECTED);
            assert_int_equal(S.out.reject_cause, PH15_CAUSE_ENCODER_JUMP);
        } else {
            assert_int_equal(st, PH15_OK);
        }
        if (!moving) {
            assert_int_equal(st, PH15_OK); /* at rest the arm has not moved */
        } else {
            assert_true(excess > 0.0); /* moving 0.3 s: beyond the 2 ms bound */
        }
        print_message("row 7: 300 ms stall %s (beyond dt_stall_max = %.0f ms): credited "
                      "dt_nominal; next sample %s\n",
                      moving ? "moving " : "at rest", 1e3 * (double)cfg->dt_stall_max,
                      st == PH15_OK ? "OK" : ph15_cause_name(S.out.reject_cause));
    }
}

/* Is |b_i - a_i| = dtau_max_i * dt (the rate limit's full step), to the rounding of
 * a_i +- step inside the limiter? */
static int at_rate_step(const ph15_config *cfg, ph15_real a, ph15_real b, int i, double dt) {
    const double step = (double)cfg->dtau_max[i] * dt;
    return fabs(fabs((double)b - (double)a) - step) <= 8.0 * T_EPS * (fabs((double)a) + step);
}

/* Claim (row 7): a credited stall is no licence for a larger torque step. (a) Accepted
 * path: after a 100 ms stall at rest, the first sample brings a reference acceleration
 * step (xdd_d = 20 m/s^2 along x, within ref_acc_limit) whose feed-forward demands more
 * than the cap allows: the torque is rate limited and moves by exactly dtau_max *
 * dt_rate_cap on a joint, by at most that on every joint, not by dtau_max * 101 ms.
 * (b) Fault path: under a latched RAMP fault, the 100 ms stall's sample ramps each joint
 * whose torque exceeds one capped step by exactly dtau_max * min(100 ms, dt_rate_cap)
 * toward 0 (6 ms of ramp instead of the former 1 ms, not 100 ms: no drop to 0). */
static void test_row07_stall_rate_cap(void **unused) {
    const ph15_real stall = PH15_R(100e-3);
    const ph15_config *cfg = cfg_of(&g_warm);
    const double cap = rate_cap(cfg);
    const double stall_step = (double)stall < cap ? (double)stall : cap;
    stall_obs o;
    int i, at_cap = 0, ramped = 0;
    (void)unused;
    assert_true(cap < (double)stall); /* the cap binds for this stall */
    S = g_warm;
    S.ref_R = PH15_R(0.0);
    ph15_copy3(S.out.x, S.x0);
    assert_int_equal(sim_run(&S, 2000), 0);
    assert_int_equal(stall_tick(&S, stall, &o), PH15_REJECTED);
    sim_prepare(&S);
    S.in.xdd_d[0] = PH15_R(20.0);
    assert_int_equal(sim_commit(&S), PH15_OK);
    assert_true((S.out.flags & PH15_FLAG_RATE_LIMITED) != 0u);
    assert_true(t_rate_ok(cfg, o.held, S.out.tau, cap));
    for (i = 0; i < 3; ++i) {
        at_cap += at_rate_step(cfg, o.held[i], S.out.tau[i], i, cap);
    }
    assert_true(at_cap >= 1);
    /* (b) RAMP fault, then a stall */
    S = g_warm;
    assert_int_equal(expect_latch(&S, TGT_Q, 0, t_qnan(), PH15_CAUSE_Q_NONFINITE, 4), 2);
    assert_int_equal(stall_tick(&S, stall, &o), PH15_FAULTED);
    for (i = 0; i < 3; ++i) {
        assert_true(t_abs(S.out.tau[i]) <= t_abs(o.held[i]));
        if (t_abs(o.held[i]) > (double)cfg->dtau_max[i] * stall_step * 1.01) {
            assert_true(at_rate_step(cfg, o.held[i], S.out.tau[i], i, stall_step));
            ramped += 1;
        }
    }
    assert_true(ramped >= 1);
    print_message("row 7: after a 100 ms stall the torque step is capped at dtau_max x %.1f ms: "
                  "%d joint(s) at the cap (accepted path), %d ramped by the capped step (RAMP)\n",
                  1e3 * cap, at_cap, ramped);
}

/* Claim (row 7, observer): a credited stall can make the forward-Euler observer's factor
 * 1 - L dt negative even where ph15_init's L dt_max < 1 holds (default Y, Mhat: L = 9.58
 * 1/s; after a 200 ms stall L dt = 1.9: -0.9, an oscillating estimate, and beyond
 * L dt = 2 a growing one). The factor is clamped at 0, the dead-beat limit of the exact
 * e^{-L dt}: the estimate becomes the held input u_prev exactly, and stays finite. */
static void test_row07_stall_euler_observer(void **unused) {
    const ph15_real stall = PH15_R(0.2);
    ph15_config cfg;
    ph15_real pi[PH15_NPI], u_prev[3];
    stall_obs o;
    int i;
    (void)unused;
    loaded_config(&cfg, pi);
    cfg.ndob_discretization = PH15_NDOB_EULER;
    assert_true(stall <= cfg.dt_stall_max);
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&S, 600), 0);
    assert_int_equal(stall_tick(&S, stall, &o), PH15_REJECTED);
    ph15_copy3(S.c.state.u_prev, u_prev);
    assert_int_equal(sim_tick(&S), PH15_OK);
    assert_true(t_output_finite(&S.out));
    for (i = 0; i < 3; ++i) {
        const double L = (double)cfg.ndob_Y[i] / (double)cfg.ndob_Mhat[i];
        assert_true(L * (double)cfg.dt_max < 1.0); /* a valid Euler configuration */
        assert_true(L * o.elapsed > 1.0);          /* ... whose factor the stall clamps */
        assert_true(S.c.state.ndob_a[i] == PH15_R(0.0));
        assert_true(S.c.state.z[i] == u_prev[i]);
    }
    assert_int_equal(sim_run(&S, 200), 0);
    assert_true(t_output_finite(&S.out));
}

/* Claim (row 7, fault path): with a fault latched (HOLD reaction, filtered velocity, the
 * arm still coasting), a 100 ms stall's sample is unusable (dt), its time is credited as
 * the time it took and its torque step is rate limited over its own interval capped at
 * dt_rate_cap; the next sample passes the checks (no encoder_jump), its velocity is the
 * filter's response to the true average velocity over the stall, and the hold follows
 * g(q) - hold_damping qd at the rate limit (check_reaction). A 0.3 s stall (beyond
 * dt_stall_max) is credited dt_nominal. */
static void test_row07_stall_while_faulted(void **unused) {
    const ph15_real stall = PH15_R(100e-3);
    const ph15_config *cfg;
    stall_obs o;
    double excess_1ms, v_err, pending0;
    (void)unused;
    make_warm(&R, PH15_REACT_HOLD, 0);
    S = R;
    cfg = cfg_of(&S);
    assert_int_equal(expect_latch(&S, TGT_Q, 1, t_qnan(), PH15_CAUSE_Q_NONFINITE, 4), 2);
    check_reaction(&S, TGT_NONE, 0, 0, 5); /* valid samples under HOLD: dt_pending = 0 */
    assert_true(S.c.state.dt_pending == PH15_R(0.0));
    assert_true(t_max3abs(S.pl.qd) > 0.1); /* still coasting */
    /* the stalled sample (check_reaction checks its rate interval: min(stall, cap)) */
    ph15_copy3(S.in.q, o.q_last);
    ph15_copy3(S.out.tau, o.held);
    ph15_copy3(S.out.qd, o.qd_before);
    plant_advance(&S.pl, S.out.tau, stall - T_DT);
    S.t += stall - T_DT;
    o.elapsed = (double)T_DT + (double)(stall - T_DT) + (double)T_DT;
    check_reaction(&S, TGT_DT, 0, stall, 1);
    assert_true(S.c.state.dt_pending == stall);
    /* the next sample: valid (the check_reaction below asserts the HOLD target with qd) */
    sim_prepare(&S);
    assert_int_equal(ph15_check_input(&S.c.params, &S.c.state, &S.in), PH15_CAUSE_NONE);
    excess_1ms = jump_excess(&S, &o, (double)cfg->dt_nominal + (double)T_DT);
    assert_true(excess_1ms > 0.0); /* a 1 ms credit would have made it an encoder jump */
    check_reaction(&S, TGT_NONE, 0, 0, 1);
    assert_true(S.c.state.dt_pending == PH15_R(0.0));
    v_err = check_stall_velocity(&S, &o);
    check_reaction(&S, TGT_NONE, 0, 0, 20);
    /* beyond dt_stall_max: unknown time */
    pending0 = (double)S.c.state.dt_pending;
    check_reaction(&S, TGT_DT, 0, PH15_R(0.3), 1);
    assert_true((double)S.c.state.dt_pending == pending0 + (double)cfg->dt_nominal);
    assert_int_equal(S.out.fault, PH15_CAUSE_Q_NONFINITE);
    print_message("row 7: 100 ms stall with a HOLD fault latched: next sample valid, qd within "
                  "%.1f %% of the true average velocity\n", 1e2 * v_err);
}

/* --- row 8: singular Jacobian --------------------------------------------------- */

/* det J = +-l1 l2 r cos(q2 - q3), r = l1 cos q2 + l2 sin q3 (verify/test_singularities.py).
 * branch 0: r = 0 (tip on the turret axis), at q2 = -1.2 (beyond the joint limit but
 *           plausible; the walls act), q3 = asin(-l1 cos q2 / l2), |cos(q2 - q3)| = 0.75;
 * branch 1: cos(q2 - q3) = 0 (arm stretched), q3 = q2 + pi/2 (beyond the coupling limit). */
static void singular_pose(const ph15_config *cfg, int branch, ph15_real q[3]) {
    const double l1 = (double)cfg->p_model[PH15_P_L1], l2 = (double)cfg->p_model[PH15_P_L2];
    q[0] = PH15_R(0.3);
    if (branch == 0) {
        q[1] = PH15_R(-1.2);
        q[2] = (ph15_real)asin(-l1 * cos((double)q[1]) / l2);
    } else {
        q[1] = PH15_R(0.2);
        q[2] = (ph15_real)((double)q[1] + 1.5707963267948966);
    }
}

static void singular_refs(const sim *s, const ph15_real q[3], ph15_input *in) {
    ph15_model_terms m;
    const ph15_real zero[3] = {0, 0, 0};
    int i;
    t_model(s->c.params.pi_model, q, zero, &m);
    for (i = 0; i < 3; ++i) {
        const ph15_real sg = (i == 1) ? PH15_R(-1.0) : PH15_R(1.0);
        in->x_d[i] = m.x[i] + sg * PH15_R(0.01);
        in->xd_d[i] = sg * PH15_R(0.1);
        in->xdd_d[i] = sg * PH15_R(1.0);
    }
}

/* Claim (row 8, at the singular set): stepping at det J = 0 on each branch (q dithered by
 * 1e-4 rad, INPUT references with nonzero xd_d, xdd_d so V2 uses J^-1 twice) gives no NaN
 * or Inf anywhere in the output, torque within tau_max and rate-limited, DLS and
 * FHAT_INVALID set, and f_hat bounded by |tau_NDOB| / (2 lambda) (the damped inverse's
 * largest singular value). */
static void test_row08_singular_static(void **unused) {
    ph15_config cfg;
    int branch, k;
    (void)unused;
    ph15_config_default(&cfg);
    for (branch = 0; branch < 2; ++branch) {
        ph15_real qs[3];
        double max_det = 0.0;
        singular_pose(&cfg, branch, qs);
        assert_int_equal(sim_init(&S, &cfg, qs, NULL), PH15_OK);
        S.pl.blocked = 1;
        S.host_qd = 1;
        for (k = 0; k < 400; ++k) {
            const double ph = 0.3 * (double)(k + 1);
            double lam2, nf = 0.0, nt = 0.0;
            int i;
            sim_prepare(&S);
            ph15_copy3(qs, S.in.q);
            S.in.q[2] = qs[2] + (ph15_real)(1e-4 * sin(ph));
            S.in.qd[0] = S.in.qd[1] = PH15_R(0.0);
            S.in.qd[2] = (ph15_real)(1e-4 * 0.3 / (double)T_DT * cos(ph));
            singular_refs(&S, qs, &S.in);
            assert_int_equal(sim_commit(&S), PH15_OK);
            assert_true(t_output_finite(&S.out));
            assert_true(t_within_limits(&cfg, S.out.tau));
            assert_true(t_rate_ok(&cfg, S.prev.tau, S.out.tau, (double)T_DT));
            assert_true((S.out.flags & PH15_FLAG_DLS) != 0u);
            assert_true((S.out.flags & PH15_FLAG_FHAT_INVALID) != 0u);
            max_det = fabs((double)S.out.det_J) > max_det ? fabs((double)S.out.det_J) : max_det;
            lam2 = (double)cfg.dls_lambda_max * (double)cfg.dls_lambda_max *
                   (1.0 - pow((double)S.out.det_J / (double)cfg.dls_det_threshold, 2.0));
            for (i = 0; i < 3; ++i) {
                nf += (double)S.out.f_hat[i] * (double)S.out.f_hat[i];
                nt += (double)S.out.tau_ndob[i] * (double)S.out.tau_ndob[i];
            }
            assert_true(sqrt(nf) <= sqrt(nt) / (2.0 * sqrt(lam2)) * (1.0 + 1e-4) + 1e-12);
        }
        print_message("row 8 branch %d: |det J| <= %.2e m^3 over the dither, all finite\n",
                      branch, max_det);
    }
}

/* Sweep q3 over [q3* - 0.1, q3* + 0.1] rad in steps of h with the host velocity fixed at
 * (0, 0, 2) rad/s (tau_imp is then a function of q alone); checks every cycle and returns
 * the largest per-cycle change of tau_imp (sup norm). */
static double singular_sweep(const ph15_config *cfg, int branch, ph15_real h, int *n_damped,
                             double *det_lo, double *det_hi) {
    ph15_real qs[3], q[3];
    const int n = (int)floor(0.2 / (double)h + 0.5);
    double max_d = 0.0;
    int k, i;
    singular_pose(cfg, branch, qs);
    ph15_copy3(qs, q);
    q[2] = qs[2] - PH15_R(0.1);
    assert_int_equal(sim_init(&S, cfg, q, NULL), PH15_OK);
    S.pl.blocked = 1;
    S.host_qd = 1;
    *n_damped = 0;
    *det_lo = 1.0;
    *det_hi = -1.0;
    for (k = 1; k <= n; ++k) {
        int damped;
        sim_prepare(&S);
        ph15_copy3(qs, S.in.q);
        S.in.q[2] = qs[2] - PH15_R(0.1) + h * (ph15_real)k;
        S.in.qd[0] = S.in.qd[1] = PH15_R(0.0);
        S.in.qd[2] = PH15_R(2.0);
        singular_refs(&S, qs, &S.in);
        assert_int_equal(sim_commit(&S), PH15_OK);
        assert_true(t_output_finite(&S.out));
        assert_true(t_within_limits(cfg, S.out.tau));
        assert_true(t_rate_ok(cfg, S.prev.tau, S.out.tau, (double)T_DT));
        damped = fabs((double)S.out.det_J) < (double)cfg->dls_det_threshold;
        assert_int_equal((S.out.flags & PH15_FLAG_DLS) != 0u, damped);
        assert_int_equal((S.out.flags & PH15_FLAG_FHAT_INVALID) != 0u, damped);
        *n_damped += damped;
        *det_lo = (double)S.out.det_J < *det_lo ? (double)S.out.det_J : *det_lo;
        *det_hi = (double)S.out.det_J > *det_hi ? (double)S.out.det_J : *det_hi;
        if (k > 1) {
            for (i = 0; i < 3; ++i) {
                const double d = fabs((double)(S.out.tau_imp[i] - S.prev.tau_imp[i]));
                max_d = d > max_d ? d : max_d;
            }
        }
    }
    return max_d;
}

/* Claim (row 8, crossing at speed): sweeping q3 through each branch of det J = 0 at
 * 2 rad/s (2 mrad per cycle, 0.2 rad, both signs of det J seen): every output finite and
 * limited, per-cycle torque change <= dtau_max dt, DLS/FHAT_INVALID set exactly while
 * |det J| < threshold. The unlimited demand tau_imp is continuous across the crossing and
 * across the DLS threshold: on a fine scan (20 and 10 urad steps) halving the step halves
 * its largest per-cycle change (ratio <= 0.75; a jump would keep it at 1). Its Lipschitz
 * constant (printed) is large at the DLS threshold of the cos branch: at 2 rad/s the
 * demand moves ~1.5 N m within one cycle there, and only the rate limit keeps the torque
 * continuous (see the report: lambda_max vs sigma_min at the threshold). */
static void test_row08_singular_sweep(void **unused) {
    ph15_config cfg;
    int branch;
    (void)unused;
    ph15_config_default(&cfg);
    for (branch = 0; branch < 2; ++branch) {
        int nd, nd1, nd2;
        double lo, hi, lo1, hi1, lo2, hi2;
        const double d0 = singular_sweep(&cfg, branch, PH15_R(2e-3), &nd, &lo, &hi);
        const double d1 = singular_sweep(&cfg, branch, PH15_R(2e-5), &nd1, &lo1, &hi1);
        const double d2 = singular_sweep(&cfg, branch, PH15_R(1e-5), &nd2, &lo2, &hi2);
        assert_true(lo < 0.0 && hi > 0.0);
        assert_true(nd > 0 && nd1 > 0 && nd2 > 0);
        assert_true(d2 <= 0.75 * d1);
        print_message("row 8 branch %d: %d of 100 cycles damped at 2 rad/s; largest demand change "
                      "per 2 mrad cycle %.3f N m; Lipschitz estimate %.0f N m/rad (halving "
                      "ratio %.2f)\n", branch, nd, d0, d2 / 1e-5, d2 / d1);
    }
}

/* --- row 9: joint limits -------------------------------------------------------- */

/* Walls isolated: V3 with K = D = 0 and the observer OFF make tau_imp = g and tau_comp = 0;
 * limits far away (tau_max 100 N m, dtau_max 1e6 N m/s) and a 2 m workspace box leave
 * tau - tau_imp = the joint walls alone. */
static void wall_config(ph15_config *cfg, int wide_coupling) {
    int i;
    ph15_config_default(cfg);
    cfg->law = PH15_LAW_V3;
    set_diag3(cfg->K, PH15_R(0.0));
    set_diag3(cfg->D, PH15_R(0.0));
    cfg->ndob_mode = PH15_NDOB_OFF;
    for (i = 0; i < 3; ++i) {
        cfg->tau_max[i] = PH15_R(100.0);
        cfg->dtau_max[i] = PH15_R(1e6);
        cfg->ws_min[i] = PH15_R(-1.0);
        cfg->ws_max[i] = PH15_R(1.0);
    }
    if (wide_coupling) {
        cfg->coupling_min = PH15_R(-5.0);
        cfg->coupling_max = PH15_R(5.0);
    }
    /* the walls alone: the speed limit near the limits (also row 9) has its own tests */
    cfg->joint_brake_d = PH15_R(0.0);
}

/* Drive joint j (side +1: toward q_max, -1: toward q_min; j = 3: the coupling q3 - q2,
 * via q3 upward or q2 upward) 0.05 rad inside the limit to 0.25 rad beyond at 5 rad/s and
 * back; check every cycle. Returns the largest |wall torque| seen. */
static double wall_run(const ph15_config *cfg, int j, int side) {
    const ph15_real v = PH15_R(5.0), base[3] = {PH15_R(0.2), PH15_R(0.3), PH15_R(0.5)};
    const ph15_real fmax = cfg->joint_wall_tau_max;
    int mover; /* index of the joint that moves */
    ph15_real lim, start, q[3];
    double max_w = 0.0;
    int k, i;
    if (j < 3) {
        mover = j;
        lim = side > 0 ? cfg->q_max[j] : cfg->q_min[j];
        start = lim - (ph15_real)side * PH15_R(0.05);
    } else {
        /* coupling c = q3 - q2: upper limit by raising q3, lower limit by raising q2 */
        mover = side > 0 ? 2 : 1;
        lim = side > 0 ? cfg->coupling_max : cfg->coupling_min;
        start = side > 0 ? base[1] + lim - PH15_R(0.05) : base[2] - lim - PH15_R(0.05);
    }
    ph15_copy3(base, q);
    q[mover] = start;
    assert_int_equal(sim_init(&S, cfg, q, NULL), PH15_OK);
    S.pl.blocked = 1;
    S.host_qd = 1;
    for (k = 1; k <= 120; ++k) {
        const int approach = k <= 60;
        const ph15_real dir = j < 3 ? (ph15_real)side : PH15_R(1.0); /* mover's direction */
        ph15_real pos, c, w[3];
        int beyond;
        sim_prepare(&S);
        q[mover] = approach ? start + dir * v * T_DT * (ph15_real)k
                            : start + dir * v * T_DT * (ph15_real)(120 - k);
        ph15_copy3(q, S.in.q);
        S.in.qd[0] = S.in.qd[1] = S.in.qd[2] = PH15_R(0.0);
        S.in.qd[mover] = approach ? dir * v : -dir * v;
        assert_int_equal(sim_commit(&S), PH15_OK);
        for (i = 0; i < 3; ++i) {
            w[i] = S.out.tau[i] - S.out.tau_imp[i];
        }
        c = q[2] - q[1];
        pos = j < 3 ? q[j] : c;
        beyond = side > 0 ? pos > lim : pos < lim;
        {
            const double tol =
                16.0 * T_EPS * (t_max3abs(S.out.tau) + t_max3abs(S.out.tau_imp)) + 1e-30;
            assert_int_equal((S.out.flags & PH15_FLAG_JOINT_WALL) != 0u, beyond);
            if (j < 3) {
                for (i = 0; i < 3; ++i) {
                    if (i != j || !beyond) {
                        assert_true(t_abs(w[i]) <= tol);
                    }
                }
                if (beyond) {
                    /* bounded, never pulls outward, strictly pushes back while approaching */
                    assert_true(t_abs(w[j]) <= (double)fmax + tol);
                    assert_true((double)side * (double)w[j] <= tol);
                    if (approach) {
                        assert_true((double)side * (double)w[j] < 0.0);
                    }
                    max_w = t_abs(w[j]) > max_w ? t_abs(w[j]) : max_w;
                }
            } else {
                /* generalised force along dc/dq = (0, -1, 1): w1 = -w2, w0 = 0 */
                assert_true(t_abs(w[0]) <= tol);
                assert_true(fabs((double)w[1] + (double)w[2]) <= 2.0 * tol);
                if (beyond) {
                    assert_true(t_abs(w[2]) <= (double)fmax + tol);
                    assert_true((double)side * (double)w[2] <= tol);
                    if (approach) {
                        assert_true((double)side * (double)w[2] < 0.0);
                    }
                    max_w = t_abs(w[2]) > max_w ? t_abs(w[2]) : max_w;
                } else {
                    assert_true(t_abs(w[2]) <= tol);
                }
            }
        }
    }
    return max_w;
}

/* Claim (row 9): approaching each joint limit (both sides) and the parallelogram coupling
 * limit at 5 rad/s up to 0.25 rad beyond and retreating: the wall torque is zero inside,
 * acts only on the joint concerned (coupling: equal and opposite on joints 2 and 3),
 * pushes back while approaching, never pulls outward while retreating, never exceeds
 * joint_wall_tau_max (reached exactly at speed), and JOINT_WALL is flagged exactly while
 * beyond. The speed limit near the limits (joint_brake_d = 0 here) is
 * test_row09_speed_limit. */
static void test_row09_joint_walls(void **unused) {
    ph15_config cfg;
    int j, side;
    (void)unused;
    for (j = 0; j < 4; ++j) {
        wall_config(&cfg, j < 3);
        for (side = -1; side <= 1; side += 2) {
            const double m = wall_run(&cfg, j, side);
            assert_true(fabs(m - (double)cfg.joint_wall_tau_max) <= 1e-6);
        }
    }
}

/* The speed limit's braking torque on one coordinate (the specification of ph15.h:
 * joint_brake_acc, joint_brake_d), evaluated in double on the test side. */
static double brake_expected(const ph15_config *cfg, double v, double vd, double lo,
                             double hi) {
    const double ahead = vd > 0.0 ? hi - v : v - lo;
    const double v_allow = sqrt(2.0 * (double)cfg->joint_brake_acc * (ahead > 0.0 ? ahead : 0.0));
    const double excess = fabs(vd) - v_allow;
    double f = (double)cfg->joint_brake_d * (excess > 0.0 ? excess : 0.0);
    f = f < (double)cfg->joint_wall_tau_max ? f : (double)cfg->joint_wall_tau_max;
    return vd > 0.0 ? -f : f;
}

/* Claim (row 9, speed limit v_max(q)): inside the joint range, a joint moving toward the
 * limit ahead at distance d faster than sqrt(2 joint_brake_acc d) gets the braking torque
 * -sign(qd) min(joint_brake_d (|qd| - sqrt(2 a d)), joint_wall_tau_max) on that joint only
 * (SPEED_LIMIT flagged exactly then), nothing when slower or moving away; the allowed speed
 * shrinks to 0 at the limit; for the coupling q3 - q2 the torque acts along (0, -1, 1).
 * Every joint, both sides, distances 0.3 .. 0.001 rad, speeds 0.2 .. 8 rad/s. */
static void test_row09_speed_limit(void **unused) {
    static const double dists[] = {0.3, 0.1, 0.05, 0.01, 0.001};
    /* none at a boundary sqrt(2 a d) (0.28, 0.89, 2.0, 2.83, 4.9 rad/s): the flag there
     * depends on the last bit of d in float */
    static const double speeds[] = {0.2, 0.5, 2.5, 5.0, 8.0};
    const ph15_real base[3] = {PH15_R(0.2), PH15_R(0.3), PH15_R(0.5)};
    ph15_config cfg;
    int j, side, di, vi, dir, i, n_braked = 0, n_free = 0;
    (void)unused;
    wall_config(&cfg, 1);
    cfg.joint_brake_d = PH15_R(0.1);
    for (j = 0; j < 3; ++j) {
        for (side = -1; side <= 1; side += 2) {
            for (di = 0; di < 5; ++di) {
                for (vi = 0; vi < 5; ++vi) {
                    for (dir = -1; dir <= 1; dir += 2) {
                        const double lim = side > 0 ? (double)cfg.q_max[j] : (double)cfg.q_min[j];
                        const double qj = lim - (double)side * dists[di];
                        const double vd = (double)dir * speeds[vi];
                        const double want = brake_expected(&cfg, qj, vd, (double)cfg.q_min[j],
                                                           (double)cfg.q_max[j]);
                        ph15_real q[3], w[3];
                        double tol;
                        ph15_copy3(base, q);
                        q[j] = (ph15_real)qj;
                        assert_int_equal(sim_init(&S, &cfg, q, NULL), PH15_OK);
                        S.pl.blocked = 1;
                        S.host_qd = 1;
                        sim_prepare(&S);
                        ph15_copy3(q, S.in.q);
                        S.in.qd[0] = S.in.qd[1] = S.in.qd[2] = PH15_R(0.0);
                        S.in.qd[j] = (ph15_real)vd;
                        assert_int_equal(sim_commit(&S), PH15_OK);
                        for (i = 0; i < 3; ++i) {
                            w[i] = S.out.tau[i] - S.out.tau_imp[i];
                        }
                        tol = 64.0 * T_EPS *
                              (t_max3abs(S.out.tau) + t_max3abs(S.out.tau_imp) + 1.0);
                        assert_int_equal((S.out.flags & PH15_FLAG_JOINT_WALL) != 0u, 0);
                        assert_int_equal((S.out.flags & PH15_FLAG_SPEED_LIMIT) != 0u, want != 0.0);
                        for (i = 0; i < 3; ++i) {
                            assert_true(fabs((double)w[i] - (i == j ? want : 0.0)) <= tol);
                        }
                        assert_true(fabs((double)w[j]) <= (double)cfg.joint_wall_tau_max + tol);
                        if (want != 0.0) {
                            ++n_braked;
                            assert_true(dir == side); /* only toward the limit ahead */
                        } else {
                            ++n_free;
                        }
                    }
                }
            }
        }
    }
    /* the coupling: q3 rising toward coupling_max at 3 rad/s, 0.02 rad before it */
    {
        ph15_real q[3], w[3];
        double want_c, want_3, tol;
        wall_config(&cfg, 0);
        cfg.joint_brake_d = PH15_R(0.1);
        ph15_copy3(base, q);
        q[2] = (ph15_real)((double)base[1] + (double)cfg.coupling_max - 0.02);
        want_c = brake_expected(&cfg, (double)(q[2] - q[1]), 3.0, (double)cfg.coupling_min,
                                (double)cfg.coupling_max);
        want_3 = brake_expected(&cfg, (double)q[2], 3.0, (double)cfg.q_min[2],
                                (double)cfg.q_max[2]);
        assert_int_equal(sim_init(&S, &cfg, q, NULL), PH15_OK);
        S.pl.blocked = 1;
        S.host_qd = 1;
        sim_prepare(&S);
        ph15_copy3(q, S.in.q);
        S.in.qd[0] = S.in.qd[1] = PH15_R(0.0);
        S.in.qd[2] = PH15_R(3.0);
        assert_int_equal(sim_commit(&S), PH15_OK);
        for (i = 0; i < 3; ++i) {
            w[i] = S.out.tau[i] - S.out.tau_imp[i];
        }
        tol = 64.0 * T_EPS * (t_max3abs(S.out.tau) + t_max3abs(S.out.tau_imp) + 1.0);
        assert_true(want_c < 0.0);
        assert_true(fabs((double)w[0]) <= tol);
        assert_true(fabs((double)w[1] + want_c) <= tol);
        assert_true(fabs((double)w[2] - (want_c + want_3)) <= tol);
        assert_true((S.out.flags & PH15_FLAG_SPEED_LIMIT) != 0u);
    }
    assert_true(n_braked > 20 && n_free > 20);
    print_message("row 9: speed limit: %d braked and %d free cases, each as specified\n",
                  n_braked, n_free);
}

/* One closed-loop approach of the turret at 2 rad/s toward q_max under gravity
 * compensation alone; returns the largest penetration, *v_cross the speed when it crosses
 * the limit. */
static double limit_approach(const ph15_config *cfg_in, double *v_cross);

/* Claim (row 9, closed loop, default limits): the turret flying into its limit at 2 rad/s
 * under gravity compensation alone is slowed by the speed limit and stopped by the wall
 * (rate-limited, bounded) before the plausibility margin, pushed back inside, with every
 * sample accepted and the torque within tau_max and dtau_max dt; without the speed limit
 * (joint_brake_d = 0) it crosses the limit faster and penetrates deeper. */
static void test_row09_joint_limit_closed_loop(void **unused) {
    ph15_config cfg;
    double pen, pen_off, v_cross, v_cross_off;
    (void)unused;
    ph15_config_default(&cfg);
    pen = limit_approach(&cfg, &v_cross);
    cfg.joint_brake_d = PH15_R(0.0);
    pen_off = limit_approach(&cfg, &v_cross_off);
    assert_true(v_cross < 0.8 * v_cross_off);
    assert_true(pen < 0.8 * pen_off);
    print_message("row 9: turret at 2 rad/s: crosses q_max at %.3f rad/s and penetrates %.4f rad "
                  "(without the speed limit %.3f rad/s, %.4f rad; margin %.2f)\n",
                  v_cross, pen, v_cross_off, pen_off, (double)cfg.q_plausible_margin);
}

static double limit_approach(const ph15_config *cfg_in, double *v_cross) {
    ph15_config cfg = *cfg_in;
    const ph15_real q0[3] = {PH15_R(1.45), PH15_R(0.3), PH15_R(0.5)};
    double pen = 0.0;
    int k, reversed = 0, i;
    *v_cross = 0.0;
    cfg.law = PH15_LAW_V3;
    set_diag3(cfg.K, PH15_R(0.0));
    set_diag3(cfg.D, PH15_R(0.0));
    cfg.ndob_mode = PH15_NDOB_OFF;
    for (i = 0; i < 3; ++i) {
        cfg.ws_min[i] = PH15_R(-1.0);
        cfg.ws_max[i] = PH15_R(1.0);
    }
    assert_int_equal(sim_init(&S, &cfg, q0, NULL), PH15_OK);
    S.pl.qd[0] = PH15_R(2.0);
    for (k = 0; k < 400; ++k) {
        const double over = (double)(S.pl.q[0] - cfg.q_max[0]);
        assert_int_equal(sim_tick(&S), PH15_OK);
        assert_true(t_within_limits(&cfg, S.out.tau));
        assert_true(t_rate_ok(&cfg, S.prev.tau, S.out.tau, (double)T_DT));
        if (S.in.q[0] > cfg.q_max[0]) {
            assert_true((S.out.flags & PH15_FLAG_JOINT_WALL) != 0u);
        }
        if (over > 0.0 && pen == 0.0) {
            *v_cross = (double)S.pl.qd[0];
        }
        pen = over > pen ? over : pen;
        if (pen > 0.0 && S.pl.qd[0] < PH15_R(0.0)) {
            reversed = 1;
        }
    }
    assert_true(pen > 0.0 && pen < (double)cfg.q_plausible_margin);
    assert_true(reversed);
    return pen;
}

/* --- row 10: blocked arm -------------------------------------------------------- */

static uint32_t g_lcg = 7u;
static int dither_count(void) {
    g_lcg = g_lcg * 1664525u + 1013904223u;
    return (int)(g_lcg >> 30) % 3 - 1; /* -1, 0, +1 (bits 30..31: 0..3 -> 0,1,2,0) */
}

/* Claim (row 10): a blocked arm (held fixed for 10 s, encoder dithering +-1 count) with
 * the set-point 5 cm away: the demand grows (the observer attributes the obstacle's
 * reaction to a disturbance) beyond the per-motor limits; every torque stays within
 * tau_max, SATURATED is flagged, and saturation scales the whole vector (the ratios
 * tau_i / tau_k of the unlimited demand tau_imp - tau_comp are preserved, the binding
 * joint sits exactly at its limit); the observer is fed the applied torque, so its
 * estimate obeys the ZOH convex-combination bound |tau_NDOB| <= max(|z_0|, max|u|) +
 * |Y qd| with u = Shat qd + ghat - Y qd - tau_applied (hence <= |ghat| + tau_max + |Shat qd|
 * + 2 |Y qd|). On release no torque step exceeds dtau_max dt; the wound-up compensation
 * then accelerates the arm (peak speed printed) - if it leaves the plausible speed the
 * sample is rejected and the fault latches (report: hazard of windup on release). */
static void test_row10_blocked_arm(void **unused) {
    ph15_config cfg;
    ph15_real pi[PH15_NPI];
    double z0[3], umax[3] = {0, 0, 0}, simple[3] = {0, 0, 0}, peak_speed = 0.0, held = 0.0;
    int k, i, n_dir = 0, sat_tail = 1, first_fault = -1, n_rejected = 0;
    (void)unused;
    loaded_config(&cfg, pi);
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&S, 300), 0);
    for (i = 0; i < 3; ++i) {
        z0[i] = t_abs(S.c.state.z[i]);
    }
    S.x0[1] += PH15_R(0.05);
    S.pl.blocked = 1;
    for (k = 0; k < 10000; ++k) {
        ph15_model_terms m;
        ph15_real Sqd[3], d[3];
        sim_prepare(&S);
        for (i = 0; i < 3; ++i) {
            S.in.q[i] += (ph15_real)dither_count() * k_enc_res[i];
        }
        assert_int_equal(sim_commit(&S), PH15_OK);
        assert_true(t_output_finite(&S.out));
        assert_true(t_within_limits(&cfg, S.out.tau));
        /* observer bound (u of the previous cycles) */
        for (i = 0; i < 3; ++i) {
            const double yqd = fabs((double)(cfg.ndob_Y[i] * S.out.qd[i]));
            const double bound = (z0[i] > umax[i] ? z0[i] : umax[i]) + yqd;
            assert_true(t_abs(S.out.tau_ndob[i]) <= bound * (1.0 + 1e-5) + 1e-9);
        }
        t_model(S.c.params.pi_model, S.in.q, S.out.qd, &m);
        ph15_mv(m.S, S.out.qd, Sqd);
        for (i = 0; i < 3; ++i) {
            const double yqd = fabs((double)(cfg.ndob_Y[i] * S.out.qd[i]));
            const double u =
                fabs((double)(Sqd[i] + m.g[i] - cfg.ndob_Y[i] * S.out.qd[i] - S.out.tau[i]));
            const double sb = fabs((double)m.g[i]) + (double)cfg.tau_max[i] +
                              fabs((double)Sqd[i]) + 2.0 * yqd;
            umax[i] = u > umax[i] ? u : umax[i];
            simple[i] = sb > simple[i] ? sb : simple[i];
            d[i] = S.out.tau_imp[i] - S.out.tau_comp[i];
        }
        if (k >= 5000 && (S.out.flags & PH15_FLAG_SATURATED) == 0u) {
            sat_tail = 0;
        }
        if ((S.out.flags & PH15_FLAG_SATURATED) != 0u &&
            (S.out.flags &
             (PH15_FLAG_RATE_LIMITED | PH15_FLAG_JOINT_WALL | PH15_FLAG_WORKSPACE)) == 0u) {
            double at_limit = 0.0, dot = 0.0;
            int a, b;
            for (a = 0; a < 3; ++a) {
                for (b = a + 1; b < 3; ++b) {
                    const double l = (double)S.out.tau[a] * (double)d[b];
                    const double r = (double)S.out.tau[b] * (double)d[a];
                    assert_true(fabs(l - r) <= 8.0 * T_EPS * (fabs(l) + fabs(r)) + 1e-300);
                }
                /* the cycle's limit: tau_max, or less once the thermal foldback acts */
                at_limit = t_abs(S.out.tau[a]) / (double)S.out.tau_limit[a] > at_limit
                               ? t_abs(S.out.tau[a]) / (double)S.out.tau_limit[a] : at_limit;
                dot += (double)S.out.tau[a] * (double)d[a];
            }
            assert_true(fabs(at_limit - 1.0) <= 4.0 * T_EPS);
            assert_true(dot > 0.0);
            n_dir += 1;
        }
    }
    assert_true(sat_tail);
    assert_true(n_dir > 1000);
    for (i = 0; i < 3; ++i) {
        assert_true(t_abs(S.out.tau_ndob[i]) <= simple[i]);
    }
    print_message("row 10: blocked 10 s: direction preserved in %d saturated cycles; |tau_NDOB| "
                  "= (%.3f, %.3f, %.3f) <= convex bound (%.3f, %.3f, %.3f) <= simple bound "
                  "(%.3f, %.3f, %.3f)\n", n_dir, t_abs(S.out.tau_ndob[0]), t_abs(S.out.tau_ndob[1]),
                  t_abs(S.out.tau_ndob[2]), umax[0], umax[1], umax[2], simple[0], simple[1],
                  simple[2]);
    /* release */
    S.pl.blocked = 0;
    S.pl.qd[0] = S.pl.qd[1] = S.pl.qd[2] = PH15_R(0.0);
    for (k = 0; k < 500; ++k) {
        const ph15_status st = sim_tick(&S);
        /* the rate limit's interval: the sample's dt plus the held time of the rejections
         * before it (an accepted sample) or the sample's own dt (a faulted one: fuzz
         * finding F1), at most dt_rate_cap; a rejection holds the torque */
        const double interval = st == PH15_OK ? (double)T_DT + held : (double)T_DT;
        assert_true(st == PH15_OK || st == PH15_REJECTED || st == PH15_FAULTED);
        assert_true(t_output_finite(&S.out));
        assert_true(t_within_limits(&cfg, S.out.tau));
        assert_true(t_rate_ok(&cfg, S.prev.tau, S.out.tau,
                              interval < rate_cap(&cfg) ? interval : rate_cap(&cfg)));
        held = st == PH15_REJECTED ? held + (double)T_DT : 0.0;
        n_rejected += st == PH15_REJECTED;
        peak_speed = t_max3abs(S.pl.qd) > peak_speed ? t_max3abs(S.pl.qd) : peak_speed;
        if (st == PH15_FAULTED && first_fault < 0) {
            first_fault = k;
            print_message("row 10: release: fault %s after %d ms at %.1f rad/s\n",
                          ph15_cause_name(S.out.fault), k + 1, t_max3abs(S.pl.qd));
        }
    }
    if (first_fault >= 0) {
        for (i = 0; i < 3; ++i) {
            assert_true(S.out.tau[i] == PH15_R(0.0)); /* ramped out within 500 ms */
        }
    }
    print_message("row 10: release: peak joint speed %.1f rad/s (v_max %.0f), %d rejected "
                  "samples\n", peak_speed, (double)cfg.v_max[0], n_rejected);
}

/* Claim (row 10, release by NDOB mode): a block (3 s, set-point 5 cm away in y,
 * Table I's K = 7.5 N/m, D = 2 sqrt(K)), then the arm is let go and runs 3 s. In every
 * mode every cycle is OK (no fault) with the torque within tau_max and dtau_max dt.
 *   - OFF and OFFLINE (captured at reset: 0): the impedance alone, zeta = D / (2 sqrt(K m))
 *     = 1 / sqrt(m) > 1 for an apparent mass m < 1 kg, so the tip returns without
 *     overshoot (asserted: <= 1 mm past the set-point).
 *   - ONLINE: the observer took the obstacle's reaction for a disturbance and compensated
 *     it up to saturation; on release that compensation decays only with 1/L (0.1 s), and
 *     the tip overshoots the set-point by centimetres. AUTO: the detector took the
 *     obstacle for a hand and held the compensation it had reached (OFFLINE) until the
 *     release: a slower but longer overshoot, and after it the estimate no longer matches
 *     the baseline the detector had partly learnt from the obstacle's slowly rising
 *     reaction, so it stays OFFLINE, pushing the tip into the workspace wall, until the
 *     host re-arms it with ph15_set_mode(AUTO) (then the tip returns: asserted). As the
 *     tool change under a hand (test_static_load.py), AUTO cannot tell an obstacle's
 *     slowly rising reaction from a load. Reliability.md row 10 asks for "no overshoot
 *     beyond the stated bound"; the runtime states none for these modes (no compensation
 *     cap). Pinned here (overshoot > 1 cm) so the documented limit cannot silently change;
 *     the figures are printed. A block of more than about 4 s heats the windings past
 *     thermal_warn_c, and the thermal foldback then lowers the saturated torque the
 *     observer can wind up to (test_thermal.c), which shrinks the ONLINE overshoot; the 3 s
 *     here stay below it (asserted: no THERMAL flag). */
static void test_row10_release_by_mode(void **unused) {
    static const int32_t modes[4] = {PH15_NDOB_OFF, PH15_NDOB_OFFLINE, PH15_NDOB_ONLINE,
                                     PH15_NDOB_AUTO};
    static const char *const names[4] = {"OFF", "OFFLINE", "ONLINE", "AUTO"};
    int n, k;
    (void)unused;
    for (n = 0; n < 4; ++n) {
        ph15_config cfg;
        ph15_real pi[PH15_NPI];
        double over = -1.0, v_peak = 0.0, err0, err_end;
        loaded_config(&cfg, pi);
        cfg.ndob_mode = modes[n];
        assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
        /* 300 ms free; OFFLINE: until its capture, which waits for handson_settle (a
         * capture while blocked would hold the contact torque: the OFFLINE hazard) */
        assert_int_equal(sim_run(&S, 300), 0);
        while (modes[n] == PH15_NDOB_OFFLINE && S.c.state.offline_capture) {
            assert_int_equal(sim_run(&S, 1), 0);
        }
        assert_int_equal(S.out.ndob_mode, modes[n] == PH15_NDOB_AUTO ? PH15_NDOB_ONLINE
                                                                     : modes[n]);
        S.x0[1] += PH15_R(0.05);
        S.pl.blocked = 1;
        assert_int_equal(sim_run(&S, 3000), 0);
        assert_true((S.out.flags & PH15_FLAG_THERMAL) == 0u);
        err0 = (double)(S.x0[1] - S.out.x[1]);
        S.pl.blocked = 0;
        S.pl.qd[0] = S.pl.qd[1] = S.pl.qd[2] = PH15_R(0.0);
        for (k = 0; k < 3000; ++k) {
            const double v = sqrt((double)(S.out.xd[0] * S.out.xd[0] + S.out.xd[1] * S.out.xd[1] +
                                           S.out.xd[2] * S.out.xd[2]));
            assert_int_equal(sim_tick(&S), PH15_OK);
            assert_true(t_output_finite(&S.out));
            assert_true(t_within_limits(&cfg, S.out.tau));
            assert_true(t_rate_ok(&cfg, S.prev.tau, S.out.tau, (double)T_DT));
            over = (double)(S.out.x[1] - S.x0[1]) > over ? (double)(S.out.x[1] - S.x0[1]) : over;
            v_peak = v > v_peak ? v : v_peak;
        }
        err_end = fabs((double)(S.out.x[1] - S.x0[1]));
        if (n < 2) {
            assert_true(over <= 1e-3);
        } else {
            assert_true(over > 1e-2);
        }
        print_message("row 10 release, NDOB %-7s: %.1f mm short of the set-point when let go; "
                      "overshoot past it %.1f mm, peak tip speed %.2f m/s, %.1f mm off after "
                      "3 s\n", names[n], 1e3 * err0, 1e3 * (over > 0.0 ? over : 0.0), v_peak,
                      1e3 * err_end);
        if (modes[n] == PH15_NDOB_AUTO) {
            /* still taken for a hand: OFFLINE holds the compensation of an obstacle that is
             * gone; the host's re-arm (ph15_set_mode(AUTO): the baselines re-learn the
             * load) brings the tip back */
            assert_true((S.out.flags & PH15_FLAG_HANDS_ON) != 0u);
            assert_true((S.out.flags & PH15_FLAG_WORKSPACE) != 0u); /* pushed into the wall */
            assert_int_equal(S.out.ndob_mode, PH15_NDOB_OFFLINE);
            assert_int_equal(ph15_set_mode(&S.c, PH15_NDOB_AUTO), PH15_OK);
            assert_int_equal(sim_run(&S, 3000), 0);
            assert_true((S.out.flags & PH15_FLAG_HANDS_ON) == 0u);
            print_message("row 10 release, NDOB AUTO re-armed: %.1f mm off after 3 s more\n",
                          1e3 * fabs((double)(S.out.x[1] - S.x0[1])));
            assert_true(fabs((double)(S.out.x[1] - S.x0[1])) < 2e-3);
        }
    }
}

/* Claim (rows 6/10): a blocked arm whose encoder reads perfectly still, set-point 5 cm
 * away (default K): the observer takes over the obstacle's reaction, the law's own torque
 * (what the frozen-encoder detector measures) stays below frozen_tau, so the arm is not
 * mistaken for a frozen encoder: 10 s without a fault, torque saturated and limited. */
static void test_row10_blocked_still_encoder(void **unused) {
    ph15_config cfg;
    ph15_real pi[PH15_NPI], q_still[3];
    double max_net = 0.0;
    int k;
    (void)unused;
    loaded_config(&cfg, pi);
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&S, 300), 0);
    ph15_copy3(S.in.q, q_still);
    S.x0[1] += PH15_R(0.05);
    S.pl.blocked = 1;
    for (k = 0; k < 10000; ++k) {
        double net;
        sim_prepare(&S);
        ph15_copy3(q_still, S.in.q);
        net = net_torque(&S, S.in.q);
        max_net = net > max_net ? net : max_net;
        assert_int_equal(sim_commit(&S), PH15_OK);
        assert_true(t_within_limits(&cfg, S.out.tau));
    }
    assert_true((S.out.flags & PH15_FLAG_SATURATED) != 0u);
    assert_true(max_net < (double)cfg.frozen_tau);
    print_message("rows 6/10: blocked arm, still encoder: detector torque <= %.3f N m, no fault "
                  "in 10 s\n", max_net);
}

/* Claim (ph15.h offline_f_valid): with offline_frame = CARTESIAN, an explicit switch to
 * OFFLINE at a near-singular pose (FHAT_INVALID: J^-T damped, so f_hat is not the tip
 * force) does not hold that f_hat as a tip force: offline_f_valid = 0 and, once the blend
 * is done, the compensation is the captured joint torque offline_c = tau_NDOB at the switch
 * (as in the JOINT frame), to rounding of the blend's last step. The same switch at the
 * regular test pose captures a valid tip force. */
/* One tick at the held pose q0 (the plant is blocked), with the dither and the references
 * of test_row08_singular_static (q3 +- 1e-4 rad, its host velocity; a still encoder under
 * the law's push would be a frozen encoder). */
static ph15_status offline_capture_tick(sim *s, const ph15_real q0[3], int singular) {
    const double ph = 0.3 * (double)(s->n_log + 1u);
    sim_prepare(s);
    ph15_copy3(q0, s->in.q);
    s->in.q[2] = q0[2] + (ph15_real)(1e-4 * sin(ph));
    s->in.qd[0] = s->in.qd[1] = PH15_R(0.0);
    s->in.qd[2] = (ph15_real)(1e-4 * 0.3 / (double)T_DT * cos(ph));
    if (singular) {
        singular_refs(s, q0, &s->in);
    }
    return sim_commit(s);
}

/* Claim (audit finding): an OFFLINE request captures the estimate of a settled observer.
 * (a) ndob_mode = OFFLINE at reset, with a payload the model does not know: ONLINE while
 * the observer settles (handson_settle = 5 / L since the reset: bit for bit the ONLINE
 * twin's run), then OFFLINE holding the estimate of the first cycle at that age; the
 * captured compensation carries the load: after 3 s the tip sags less than a tenth of what
 * OFF lets it (before, nothing was captured: OFFLINE at reset was OFF, the same sag).
 * (b) An explicit request 0.1 s after the reset waits for the settling in the mode in
 * force. (c) Requested again while OFFLINE, it captures anew (that cycle's estimate). */
static void test_offline_request_captures_a_settled_estimate(void **unused) {
    static ph15_real online_est[1000][3];
    ph15_config cfg;
    ph15_real pi[PH15_NPI];
    double sag_offline, sag_off;
    int k, switched = -1;
    (void)unused;
    loaded_config(&cfg, pi); /* the plant carries the payload ... */
    cfg.p_model[PH15_P_PAYLOAD_MASS] = PH15_R(0.0); /* ... the model does not know it */
    cfg.offline_frame = PH15_OFFLINE_JOINT;
    cfg.ndob_mode = PH15_NDOB_ONLINE; /* the twin */
    assert_int_equal(sim_init(&R, &cfg, t_pose(), pi), PH15_OK);
    for (k = 0; k < 1000; ++k) {
        assert_int_equal(sim_tick(&R), PH15_OK);
        ph15_copy3(R.out.tau_ndob, online_est[k]);
    }
    /* (a) */
    cfg.ndob_mode = PH15_NDOB_OFFLINE;
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(S.c.state.offline_capture, 1);
    for (k = 0; k < 1000; ++k) {
        const int settled_before = S.c.state.ndob_age >= S.c.params.handson_settle;
        assert_int_equal(sim_tick(&S), PH15_OK);
        if (switched < 0 && S.out.ndob_mode == PH15_NDOB_OFFLINE) {
            switched = k;
            assert_false(settled_before); /* the first cycle that reached the settling */
            assert_true(S.c.state.ndob_age >= S.c.params.handson_settle);
            assert_true(t_bits_equal3(S.c.state.offline_c, online_est[k]));
            assert_int_equal(S.c.state.offline_capture, 0);
        } else if (switched < 0) {
            assert_int_equal(S.out.ndob_mode, PH15_NDOB_ONLINE);
            assert_true(t_bits_equal3(S.out.tau_ndob, online_est[k]));
        }
    }
    assert_true(switched > 0);
    assert_int_equal(sim_run(&S, 2000), 0);
    sag_offline = fabs((double)(S.x0[1] - S.out.x[1]));
    cfg.ndob_mode = PH15_NDOB_OFF;
    assert_int_equal(sim_init(&R, &cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&R, 3000), 0);
    sag_off = fabs((double)(R.x0[1] - R.out.x[1]));
    assert_true(sag_offline < 0.1 * sag_off);
    print_message("OFFLINE at reset: captured at cycle %d (handson_settle %.3f s); tip sag "
                  "after 3 s %.1f mm (OFF: %.1f mm)\n", switched + 1,
                  (double)S.c.params.handson_settle, 1e3 * sag_offline, 1e3 * sag_off);
    /* (c) captures anew while OFFLINE */
    {
        ph15_real old_c[3];
        ph15_copy3(S.c.state.offline_c, old_c);
        S.x0[1] += PH15_R(0.01); /* another pose: another estimate in the JOINT frame */
        assert_int_equal(sim_run(&S, 1000), 0);
        assert_true(t_bits_equal3(S.c.state.offline_c, old_c)); /* no request: kept */
        assert_int_equal(ph15_set_mode(&S.c, PH15_NDOB_OFFLINE), PH15_OK);
        assert_int_equal(sim_tick(&S), PH15_OK);
        assert_true(t_bits_equal3(S.c.state.offline_c, S.out.tau_ndob));
        assert_false(t_bits_equal3(S.c.state.offline_c, old_c));
        assert_true(S.out.flags & PH15_FLAG_BLENDING);
        assert_int_equal(S.out.ndob_mode, PH15_NDOB_OFFLINE);
    }
    /* (b) */
    cfg.ndob_mode = PH15_NDOB_ONLINE;
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&S, 100), 0);
    assert_int_equal(ph15_set_mode(&S.c, PH15_NDOB_OFFLINE), PH15_OK);
    for (k = 0; S.c.state.offline_capture; ++k) {
        const int settled_before = S.c.state.ndob_age >= S.c.params.handson_settle;
        assert_false(settled_before);
        assert_int_equal(sim_tick(&S), PH15_OK);
        assert_int_equal(S.out.ndob_mode,
                         S.c.state.offline_capture ? PH15_NDOB_ONLINE : PH15_NDOB_OFFLINE);
        assert_true(k < 1000);
    }
    assert_true(t_bits_equal3(S.c.state.offline_c, S.out.tau_ndob));
}

static void test_offline_cartesian_singular_capture(void **unused) {
    ph15_config cfg;
    int pose, k, i;
    (void)unused;
    ph15_config_default(&cfg);
    cfg.offline_frame = PH15_OFFLINE_CARTESIAN;
    for (pose = 0; pose < 2; ++pose) {
        ph15_real q0[3], captured[3];
        if (pose == 0) {
            singular_pose(&cfg, 0, q0);
        } else {
            ph15_copy3(t_pose(), q0);
        }
        assert_int_equal(sim_init(&S, &cfg, q0, NULL), PH15_OK);
        S.pl.blocked = 1;
        S.host_qd = 1;
        /* past handson_settle: an OFFLINE request captures a settled estimate at once */
        for (k = 0; k < 300 || S.c.state.ndob_age < S.c.params.handson_settle; ++k) {
            const ph15_status st = offline_capture_tick(&S, q0, pose == 0);
            if (st != PH15_OK) {
                print_error("pose %d cycle %d: %s (%s)\n", pose, k, ph15_status_name(st),
                            ph15_cause_name(S.out.reject_cause));
            }
            assert_int_equal(st, PH15_OK);
        }
        assert_int_equal(ph15_set_mode(&S.c, PH15_NDOB_OFFLINE), PH15_OK);
        assert_int_equal(offline_capture_tick(&S, q0, pose == 0), PH15_OK);
        assert_int_equal(S.out.ndob_mode, PH15_NDOB_OFFLINE);
        assert_int_equal((S.out.flags & PH15_FLAG_FHAT_INVALID) != 0u, pose == 0);
        assert_int_equal(S.c.state.offline_f_valid, pose != 0);
        ph15_copy3(S.out.tau_ndob, captured);
        assert_true(t_bits_equal3(S.c.state.offline_c, captured));
        for (k = 0; k < 100; ++k) { /* past the 50 ms blend */
            assert_int_equal(offline_capture_tick(&S, q0, pose == 0), PH15_OK);
        }
        if (pose == 0) {
            for (i = 0; i < 3; ++i) {
                const double c = (double)captured[i];
                assert_true(fabs((double)S.out.tau_comp[i] - c) <=
                            4.0 * T_EPS * (fabs(c) + fabs((double)S.c.state.comp_from[i])));
            }
        }
    }
    print_message("CARTESIAN OFFLINE: a capture at a near-singular pose holds the joint "
                  "torque (offline_f_valid 0); at the test pose the tip force is valid\n");
}

/* --- row 11: observer mode switches --------------------------------------------- */

/* The compensation's target of the cycle just stepped (ph15.h): tau_NDOB (ONLINE), the
 * captured joint torque offline_c (OFFLINE, JOINT frame, or CARTESIAN with an invalid
 * capture), J^T offline_f with the cycle's J (OFFLINE, CARTESIAN), or 0 (OFF). */
static void comp_target(const sim *s, ph15_real target[3]) {
    const ph15_state *st = &s->c.state;
    ph15_real offline[3];
    int i;
    if (s->c.params.cfg.offline_frame == PH15_OFFLINE_CARTESIAN && st->offline_f_valid) {
        ph15_mtv(st->model.J, st->offline_f, offline);
    } else {
        ph15_copy3(st->offline_c, offline);
    }
    for (i = 0; i < 3; ++i) {
        target[i] = st->mode_active == PH15_NDOB_ONLINE    ? s->out.tau_ndob[i]
                    : st->mode_active == PH15_NDOB_OFFLINE ? offline[i]
                                                           : PH15_R(0.0);
    }
}

/* Claim (row 11): ONLINE -> OFFLINE -> ONLINE -> OFF -> ONLINE -> OFFLINE -> OFF switches
 * mid-motion (a 4 cm, 2 Hz circle: joint speeds > 1 rad/s, an unmodelled 100 g payload so
 * the estimate is large) are bumpless: the observer state is untouched by the request,
 * OFFLINE captures the current estimate, the compensation is bit-identical across the
 * switch cycle and then moves by at most |target - from| dt / blend_time + |d target|
 * per cycle (linear blend), BLENDING is flagged for blend_time, and the torque changes by
 * <= dtau_max dt every cycle. In both OFFLINE frames (the target of the CARTESIAN frame,
 * J^T f_c, moves with the pose; the JOINT one is constant). */
static void row11_mode_switch_bumpless(int32_t frame) {
    static const int32_t modes[6] = {PH15_NDOB_OFFLINE, PH15_NDOB_ONLINE, PH15_NDOB_OFF,
                                     PH15_NDOB_ONLINE, PH15_NDOB_OFFLINE, PH15_NDOB_OFF};
    ph15_config cfg;
    ph15_real p[PH15_NP], pi[PH15_NPI];
    const double dw = (double)T_DT / 0.05;
    double worst = 0.0, min_speed = 1e9;
    int m, k, i;
    ph15_config_default(&cfg);
    cfg.offline_frame = frame;
    memcpy(p, cfg.p_model, sizeof(p));
    p[PH15_P_PAYLOAD_MASS] = PH15_R(0.1); /* unknown to the controller */
    t_lump(p, pi);
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    S.host_qd = 1;
    S.ref_R = PH15_R(0.04);
    S.ref_w = PH15_R(12.566370614359172);
    assert_int_equal(sim_run(&S, 1000), 0);
    for (m = 0; m < 6; ++m) {
        ph15_real z_before[3], target_prev[3];
        double jump = 0.0, max_step = 0.0;
        assert_int_equal(S.c.params.cfg.blend_time == PH15_R(0.05), 1);
        ph15_copy3(S.c.state.z, z_before);
        assert_int_equal(ph15_set_mode(&S.c, modes[m]), PH15_OK);
        assert_true(t_bits_equal3(S.c.state.z, z_before));
        min_speed = t_max3abs(S.pl.qd) < min_speed ? t_max3abs(S.pl.qd) : min_speed;
        comp_target(&S, target_prev);
        for (k = 0; k < 300; ++k) {
            ph15_real target[3];
            assert_int_equal(sim_tick(&S), PH15_OK);
            assert_true(t_rate_ok(&cfg, S.prev.tau, S.out.tau, (double)T_DT));
            comp_target(&S, target);
            if (k == 0) {
                assert_int_equal(S.c.state.mode_active, modes[m]);
                assert_true(t_bits_equal3(S.out.tau_comp, S.prev.tau_comp));
                if (modes[m] == PH15_NDOB_OFFLINE) {
                    assert_true(t_bits_equal3(S.c.state.offline_c, S.out.tau_ndob));
                }
                for (i = 0; i < 3; ++i) {
                    const double j1 = fabs((double)(target[i] - S.c.state.comp_from[i]));
                    jump = j1 > jump ? j1 : jump;
                }
            } else {
                for (i = 0; i < 3; ++i) {
                    const double step = fabs((double)(S.out.tau_comp[i] - S.prev.tau_comp[i]));
                    const double bound = fabs((double)(target[i] - S.c.state.comp_from[i])) * dw +
                                         fabs((double)(target[i] - target_prev[i]));
                    assert_true(step <= bound * (1.0 + 1e-4) + 16.0 * T_EPS);
                    max_step = step > max_step ? step : max_step;
                }
            }
            if (k <= 48) {
                assert_true((S.out.flags & PH15_FLAG_BLENDING) != 0u);
            } else if (k >= 51) {
                assert_true((S.out.flags & PH15_FLAG_BLENDING) == 0u);
            }
            ph15_copy3(target, target_prev);
        }
        if (jump > 0.0) {
            worst = max_step / jump > worst ? max_step / jump : worst;
        }
    }
    assert_true(min_speed > 1.0);
    print_message("row 11 (%s frame): switches at >= %.1f rad/s; largest per-cycle "
                  "compensation change = %.3f of the unblended jump\n",
                  frame == PH15_OFFLINE_CARTESIAN ? "CARTESIAN" : "JOINT", min_speed, worst);
}

static void test_row11_mode_switch_bumpless(void **unused) {
    (void)unused;
    row11_mode_switch_bumpless(PH15_OFFLINE_JOINT);
    row11_mode_switch_bumpless(PH15_OFFLINE_CARTESIAN);
}

/* --- row 12: impedance changes -------------------------------------------------- */

/* Claim (row 12): a 5 cm set-point step through REF_INPUT (accepted: inside
 * ref_pos_limit) with K = 7.5 and 200 N/m: the torque is rate-limited (RATE_LIMITED on
 * the step, |d tau| <= dtau_max dt every cycle), never beyond tau_max (K = 200: SATURATED),
 * every sample accepted, the plant converges to the new set-point (no discontinuity fault);
 * with ref_smoothing_tau = 0.2 s the used x_d itself moves by at most 5 cm * dt/(tau+dt)
 * per cycle. K = 200 runs with the host's velocity: with the built-in filtered difference
 * and NDOB ONLINE this step at K = 200 is beyond the envelope the torque-rate limit leaves
 * (test_row12_stiff_step_rate_limit_envelope below). A stiffness change at run time is a
 * parameter update (ph15_update.h; test_update.c: bumpless by the same rate limit). */
static void test_row12_setpoint_step(void **unused) {
    static const ph15_real gains[2] = {PH15_R(7.5), PH15_R(200.0)};
    int g, sm, k, i;
    (void)unused;
    for (g = 0; g < 2; ++g) {
        for (sm = 0; sm < 2; ++sm) {
            ph15_config cfg;
            ph15_real pi[PH15_NPI];
            int n_rate = 0, n_sat = 0;
            double err = 0.0;
            loaded_config(&cfg, pi);
            set_diag3(cfg.K, gains[g]);
            set_diag3(cfg.D, PH15_R(2.0) * PH15_SQRT(gains[g]) * PH15_R(0.5)); /* ~critical */
            cfg.ref_smoothing_tau = sm ? PH15_R(0.2) : PH15_R(0.0);
            assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
            S.host_qd = g == 1; /* see the claim */
            assert_int_equal(sim_run(&S, 1000), 0);
            S.x0[1] += PH15_R(0.05);
            for (k = 0; k < 3000; ++k) {
                const ph15_status st = sim_tick(&S);
                if (st != PH15_OK) {
                    print_error("K %g smoothing %d cycle %d: %s (%s)\n", (double)gains[g], sm,
                                k, ph15_status_name(st), ph15_cause_name(S.out.reject_cause));
                }
                assert_int_equal(st, PH15_OK);
                assert_true(t_within_limits(&cfg, S.out.tau));
                assert_true(t_rate_ok(&cfg, S.prev.tau, S.out.tau, (double)T_DT));
                n_rate += (S.out.flags & PH15_FLAG_RATE_LIMITED) != 0u;
                n_sat += (S.out.flags & PH15_FLAG_SATURATED) != 0u;
                if (k == 0 && !sm) {
                    assert_true((S.out.flags & PH15_FLAG_RATE_LIMITED) != 0u);
                }
                if (sm) {
                    const double tau = (double)cfg.ref_smoothing_tau, dt = (double)T_DT;
                    assert_true(fabs((double)(S.out.x_d[1] - S.prev.x_d[1])) <=
                                0.05 * dt / (tau + dt) * (1.0 + 1e-3) + 1e-7);
                }
            }
            for (i = 0; i < 3; ++i) {
                const double e = fabs((double)(S.out.x[i] - S.x0[i]));
                err = e > err ? e : err;
            }
            assert_true(err < 2e-3);
            if (g == 1 && !sm) {
                assert_true(n_sat > 0);
            }
            print_message("row 12: K = %.1f, smoothing %s: %d rate-limited, %d saturated "
                          "cycles; final error %.2e m\n", (double)gains[g], sm ? "0.2 s" : "off",
                          n_rate, n_sat, err);
        }
    }
}

/* Row 12, the envelope of a stiff set-point step. The torque-rate limit (dtau_max, default
 * 20 N m/s: 72 ms from 0 to tau_max on joints 2 and 3) sits inside the loop: a step whose
 * torque demand changes faster than it makes the torque a slew-limited signal that lags
 * the motion by more the larger the swing, and past some stiffness the loop breaks into a
 * growing oscillation with the torque slewing at the limit on most cycles. The safety
 * layer catches it (every torque within tau_max and dtau_max dt; the arm's speed is
 * implausible for the encoder-jump or host-velocity check and the fault latches), but the
 * arm is at about 10 rad/s by then. Measured claims (5 cm step, D = sqrt(K), the payload
 * config):
 *   - the cause is the rate limit, not the velocity filter or the observer: with the
 *     default dtau_max the step also diverges with the host's exact velocity and NDOB OFF
 *     (K = 300), and with the filtered difference and NDOB ONLINE already at K = 200;
 *   - the two remedies of ph15.h both restore convergence: a faster limit (dtau_max =
 *     60 N m/s: K up to 500, filtered velocity, NDOB ONLINE and OFF) or a smoothed set-point
 *     (ref_smoothing_tau = 0.2 s, reliability.md's ~0.2 s: K = 200 and 300 at the default
 *     limit).
 * A tuning limit that config validation cannot bound (it depends on the size of the
 * step: the 5 mm step of the same gains converges), documented in docs/fault_table.md. */
typedef struct {
    double K, dtau_max, smoothing;
    int host_qd, mode;
    double step; /* set-point step in y [m] */
} stiff_case;

/* 3 s after a set-point step in y: 0 = converged (every cycle OK, error < 2 mm), 1 = a fault
 * latched after cycles that were all OK; every cycle's torque within limits and rate */
static int stiff_step(const stiff_case *c, double *rate_share, double *qd_peak) {
    ph15_config cfg;
    ph15_real pi[PH15_NPI];
    int k, i, n_rate = 0;
    double err = 0.0;
    loaded_config(&cfg, pi);
    set_diag3(cfg.K, (ph15_real)c->K);
    set_diag3(cfg.D, (ph15_real)sqrt(c->K));
    for (i = 0; i < 3; ++i) {
        cfg.dtau_max[i] = (ph15_real)c->dtau_max;
    }
    cfg.ref_smoothing_tau = (ph15_real)c->smoothing;
    cfg.ndob_mode = c->mode;
    assert_int_equal(sim_init(&S, &cfg, t_pose(), pi), PH15_OK);
    S.host_qd = c->host_qd;
    assert_int_equal(sim_run(&S, 1000), 0);
    S.x0[1] += (ph15_real)c->step;
    *qd_peak = 0.0;
    for (k = 0; k < 3000; ++k) {
        const ph15_status st = sim_tick(&S);
        assert_true(t_within_limits(&cfg, S.out.tau));
        assert_true(t_rate_ok(&cfg, S.prev.tau, S.out.tau, (double)T_DT));
        for (i = 0; i < 3; ++i) {
            *qd_peak = fabs((double)S.pl.qd[i]) > *qd_peak ? fabs((double)S.pl.qd[i]) : *qd_peak;
        }
        if (st != PH15_OK) {
            /* the first non-OK cycle: the runaway is an implausible sample (rejected) that
             * latches at once or after its counter, never a non-finite value */
            assert_true(st == PH15_REJECTED || st == PH15_FAULTED);
            for (; k < 3000 && S.out.fault == PH15_CAUSE_NONE; ++k) {
                (void)sim_tick(&S);
                assert_true(t_within_limits(&cfg, S.out.tau));
            }
            assert_true(S.out.fault == PH15_CAUSE_ENCODER_JUMP ||
                        S.out.fault == PH15_CAUSE_QD_RANGE);
            *rate_share = (double)n_rate / (double)(k > 0 ? k : 1);
            return 1;
        }
        n_rate += (S.out.flags & PH15_FLAG_RATE_LIMITED) != 0u;
    }
    for (i = 0; i < 3; ++i) {
        const double e = fabs((double)(S.out.x[i] - S.x0[i]));
        err = e > err ? e : err;
    }
    assert_true(err < 2e-3);
    *rate_share = (double)n_rate / 3000.0;
    return 0;
}

static void test_row12_stiff_step_rate_limit_envelope(void **unused) {
    static const stiff_case diverge[] = {
        {300.0, 20.0, 0.0, 1, PH15_NDOB_OFF, 0.05},    /* exact velocity, no observer */
        {300.0, 20.0, 0.0, 1, PH15_NDOB_ONLINE, 0.05},
        {200.0, 20.0, 0.0, 0, PH15_NDOB_ONLINE, 0.05}, /* filtered velocity + observer */
        {300.0, 20.0, 0.0, 0, PH15_NDOB_OFF, 0.05},
    };
    static const stiff_case converge[] = {
        {200.0, 20.0, 0.0, 1, PH15_NDOB_ONLINE, 0.05}, /* row 12's own K = 200 case */
        {200.0, 60.0, 0.0, 0, PH15_NDOB_ONLINE, 0.05}, /* a faster limit */
        {500.0, 60.0, 0.0, 0, PH15_NDOB_ONLINE, 0.05},
        {500.0, 60.0, 0.0, 0, PH15_NDOB_OFF, 0.05},
        {500.0, 60.0, 0.0, 1, PH15_NDOB_ONLINE, 0.05},
        {200.0, 20.0, 0.2, 0, PH15_NDOB_ONLINE, 0.05}, /* a smoothed set-point */
        {300.0, 20.0, 0.2, 0, PH15_NDOB_ONLINE, 0.05},
        {200.0, 20.0, 0.0, 0, PH15_NDOB_ONLINE, 0.005}, /* a smaller step */
    };
    ph15_config def;
    size_t n;
    int i;
    (void)unused;
    ph15_config_default(&def);
    for (i = 0; i < 3; ++i) {
        assert_true(def.dtau_max[i] == PH15_R(20.0)); /* the envelope's premise */
    }
    for (n = 0; n < sizeof diverge / sizeof diverge[0]; ++n) {
        double share = 0.0, qd_peak = 0.0;
        assert_int_equal(stiff_step(&diverge[n], &share, &qd_peak), 1);
        assert_true(share > 0.5); /* the torque slews at the limit on most cycles */
        print_message("row 12 envelope: K %.0f, dtau_max %.0f, %s, NDOB %s: fault %s at "
                      "%.1f rad/s after %.0f %% rate-limited cycles\n", diverge[n].K,
                      diverge[n].dtau_max, diverge[n].host_qd ? "host qd" : "filtered qd",
                      diverge[n].mode == PH15_NDOB_OFF ? "OFF" : "ONLINE",
                      ph15_cause_name(S.out.fault), qd_peak, 100.0 * share);
    }
    for (n = 0; n < sizeof converge / sizeof converge[0]; ++n) {
        double share = 0.0, qd_peak = 0.0;
        assert_int_equal(stiff_step(&converge[n], &share, &qd_peak), 0);
        print_message("row 12 envelope: %.0f mm step, K %.0f, dtau_max %.0f, smoothing %.1f s, "
                      "%s, NDOB %s: converged, %.0f %% rate-limited cycles, peak %.1f rad/s\n",
                      1e3 * converge[n].step, converge[n].K, converge[n].dtau_max,
                      converge[n].smoothing,
                      converge[n].host_qd ? "host qd" : "filtered qd",
                      converge[n].mode == PH15_NDOB_OFF ? "OFF" : "ONLINE", 100.0 * share,
                      qd_peak);
    }
}

/* --- device, numeric, first cause, HOLD ---------------------------------------- */

/* Claim (row 14): device_ok = 0 latches the device fault in the same cycle (0 cycles
 * latency), before any other check (even with NaN q), with the RAMP reaction, a record
 * ending at that cycle, and recovery only by ph15_reset. */
static void test_device_error(void **unused) {
    int j;
    (void)unused;
    for (j = 0; j < 2; ++j) {
        S = g_warm;
        sim_prepare(&S);
        S.in.device_ok = 0;
        if (j == 1) {
            S.in.q[0] = t_qnan();
        }
        assert_int_equal(sim_commit(&S), PH15_FAULTED);
        assert_int_equal(S.out.fault, PH15_CAUSE_DEVICE);
        check_record_at_fault(&S, S.n_log - 1u);
        check_reaction(&S, TGT_NONE, 0, 0, 60); /* device back: still latched */
        check_reset_recovers(&S);
    }
}

/* Claim: an internal value that becomes non-finite (state corruption: NaN in the observer
 * state z or the filtered velocity, Inf in the observer input) latches the numeric fault
 * in that same cycle; the output is never the NaN (finite, within one rate step of the
 * previous torque, not a limit); RAMP or HOLD (toward the last valid gravity) follows. */
static void test_numeric_fault(void **unused) {
    int which, r;
    (void)unused;
    for (r = 0; r < 2; ++r) {
        for (which = 0; which < 3; ++which) {
            ph15_real prev[3];
            S = r == 0 ? g_warm : g_warm_hold;
            ph15_copy3(S.out.tau, prev);
            if (which == 0) {
                S.c.state.z[1] = t_qnan();
            } else if (which == 1) {
                S.c.state.u_prev[2] = t_inf();
            } else {
                S.c.state.qd_filt[0] = t_snan();
                S.host_qd = 0;
            }
            assert_int_equal(sim_tick(&S), PH15_FAULTED);
            assert_int_equal(S.out.fault, PH15_CAUSE_NUMERIC);
            assert_true(t_output_finite(&S.out));
            assert_false(t_at_a_limit(cfg_of(&S), S.out.tau));
            assert_true(t_rate_ok(cfg_of(&S), prev, S.out.tau, (double)T_DT));
            check_record_at_fault(&S, S.n_log - 1u);
            check_reaction(&S, TGT_NONE, 0, 0, 60);
            check_reset_recovers(&S);
        }
    }
}

/* Claim: the first cause wins: after a q_nonfinite fault, later device errors, bad dt,
 * stale ids, other NaNs and state corruption leave out.fault = q_nonfinite, and the record
 * does not change. */
static void test_first_cause_wins(void **unused) {
    ph15_record rec0[PH15_RECORD_LEN], rec1[PH15_RECORD_LEN];
    int32_t n0;
    int k;
    (void)unused;
    S = g_warm;
    assert_int_equal(expect_latch(&S, TGT_Q, 1, t_qnan(), PH15_CAUSE_Q_NONFINITE, 3), 2);
    n0 = ph15_record_copy(&S.c.state, rec0, PH15_RECORD_LEN);
    for (k = 0; k < 6; ++k) {
        ph15_status st;
        sim_prepare(&S);
        switch (k) {
        case 0: S.in.device_ok = 0; break;
        case 1: S.in.dt = t_qnan(); break;
        case 2: S.in.sample_id = S.id; break;
        case 3: S.in.qd_valid = 1; S.in.qd[0] = t_inf(); break;
        case 4: S.c.state.z[0] = t_qnan(); break;
        default: S.in.x_d[2] = t_qnan(); break;
        }
        st = sim_commit(&S);
        assert_int_equal(st, PH15_FAULTED);
        assert_int_equal(S.out.fault, PH15_CAUSE_Q_NONFINITE);
        assert_true(t_finite3(S.out.tau));
    }
    assert_int_equal(ph15_record_copy(&S.c.state, rec1, PH15_RECORD_LEN), n0);
    assert_memory_equal(rec0, rec1, (size_t)n0 * sizeof(ph15_record));
}

/* Claim (R-HOLD): with fault_reaction = HOLD the torque goes, rate-limited, to
 * g(q_last_valid) - hold_damping qd: with bad samples (NaN q, NaN x_d - a set-point
 * fault, bad dt) to the gravity of the last valid state with qd = 0; with valid samples
 * after a stale fault to g(q) - hold_damping qd of each new sample, so an arm caught in
 * motion is damped (speed below a tenth after 1 s), not driven. */
static void test_hold_reaction(void **unused) {
    int j, n;
    (void)unused;
    for (j = 0; j < 3; ++j) {
        n = persistent(&g_warm_hold, TGT_Q, j, t_qnan(), PH15_CAUSE_Q_NONFINITE, 4);
        assert_int_equal(n, 2);
        n = persistent(&g_warm_hold, TGT_XD, j, t_qnan(), PH15_CAUSE_REF_NONFINITE, 4);
        assert_int_equal(n, 2);
    }
    n = persistent(&g_warm_hold, TGT_DT, 0, PH15_R(0.0), PH15_CAUSE_DT, 6);
    assert_int_equal(n, 4);
    /* stale fault, then valid samples: the hold follows the measured state */
    {
        ph15_model_terms m0, m1;
        const ph15_real zero[3] = {0, 0, 0};
        double moved = 0.0, speed0;
        int i;
        S = g_warm_hold;
        S.ref_R = PH15_R(0.0);
        for (n = 0; n < 3; ++n) {
            sim_prepare(&S);
            S.in.sample_id = S.id;
            sim_commit(&S);
        }
        assert_int_equal(S.out.fault, PH15_CAUSE_STALE);
        t_model(S.c.params.pi_model, S.pl.q, zero, &m0);
        speed0 = t_max3abs(S.pl.qd);
        check_reaction(&S, TGT_NONE, 0, 0, 1000);
        t_model(S.c.params.pi_model, S.pl.q, zero, &m1);
        for (i = 0; i < 3; ++i) {
            const double d = fabs((double)(m1.x[i] - m0.x[i]));
            moved = d > moved ? d : moved;
        }
        assert_true(speed0 > 0.2);
        assert_true(t_max3abs(S.pl.qd) < 0.1 * speed0); /* damped, not driven */
        print_message("R-HOLD: from %.2f rad/s the arm coasts to %.3f rad/s in 1 s, the tip "
                      "%.1f mm (hold_damping %.2f N m s/rad)\n", speed0, t_max3abs(S.pl.qd),
                      1e3 * moved, (double)cfg_of(&S)->hold_damping[0]);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_row01_q_single_cycle),
        cmocka_unit_test(test_row01_q_persistent_ramp),
        cmocka_unit_test(test_row01_q_subnormal_accepted),
        cmocka_unit_test(test_row02_host_qd),
        cmocka_unit_test(test_row02_reference),
        cmocka_unit_test(test_row02_v3_ignores_the_velocity_reference),
        cmocka_unit_test(test_row03_encoder_glitch),
        cmocka_unit_test(test_row03_encoder_jump_persistent),
        cmocka_unit_test(test_row04_stale),
        cmocka_unit_test(test_row05_reordered),
        cmocka_unit_test(test_row06_frozen_encoder),
        cmocka_unit_test(test_row06_no_false_positive_at_rest),
        cmocka_unit_test(test_row07_dt_rejected),
        cmocka_unit_test(test_row07_dt_jitter_and_stall),
        cmocka_unit_test(test_row07_stall_beyond_dt_stall_max),
        cmocka_unit_test(test_row07_stall_while_faulted),
        cmocka_unit_test(test_row07_stall_rate_cap),
        cmocka_unit_test(test_row07_stall_euler_observer),
        cmocka_unit_test(test_row08_singular_static),
        cmocka_unit_test(test_offline_cartesian_singular_capture),
        cmocka_unit_test(test_offline_request_captures_a_settled_estimate),
        cmocka_unit_test(test_row08_singular_sweep),
        cmocka_unit_test(test_row09_joint_walls),
        cmocka_unit_test(test_row09_speed_limit),
        cmocka_unit_test(test_row09_joint_limit_closed_loop),
        cmocka_unit_test(test_row10_blocked_arm),
        cmocka_unit_test(test_row10_blocked_still_encoder),
        cmocka_unit_test(test_row10_release_by_mode),
        cmocka_unit_test(test_row11_mode_switch_bumpless),
        cmocka_unit_test(test_row12_setpoint_step),
        cmocka_unit_test(test_row12_stiff_step_rate_limit_envelope),
        cmocka_unit_test(test_device_error),
        cmocka_unit_test(test_numeric_fault),
        cmocka_unit_test(test_first_cause_wins),
        cmocka_unit_test(test_hold_reaction),
    };
    return cmocka_run_group_tests(tests, group_setup, NULL);
}
