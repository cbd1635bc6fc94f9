/*
 * test_faults_ext.c - fault table rows 13, 14, 15, 19 and 22 of reliability.md part (b)
 * (rows 1-12: test_faults.c; row 20, the soak: soak/; the table: docs/fault_table.md).
 *
 * The loop is plant.h's: the generated model integrated with RK4 at 0.25 ms substeps under
 * the zero-order-hold torque, closed through ph15_step with the default controller (law
 * V2, NDOB ONLINE, Table I gains, K = 7.5 N/m, D = 5.48 N s/m, L = Y / Mhat = 9.58 1/s).
 *
 *   row 13  payload step +-300 g (observer convergence, sag bound, no oscillation) and a
 *           +-50 % payload model error (stable, bounded tracking).
 *   row 14  device error -> FAULT in the same cycle; the observer restarts from 0 on
 *           recovery; no torque while the device is still not OK after a reset (RAMP).
 *   row 15  read failures modelled as the host handing over its previous sample (stale
 *           id): k = 1, 2 tolerated (R-REJECT), k = 3 = max_stale_cycles + 1 latches;
 *           a failing device read reported as device_ok = 0 latches at k = 1.
 *   row 18  every torque finite and bounded (DAC-convertible) under random corruption.
 *   row 19  the 32-bit sample id started near UINT32_MAX (wrap: stale, reordered, gaps,
 *           bit-identical outputs); the cycle counter near UINT32_MAX; the time counter
 *           at 49.7 days.
 *   row 22  every fault cause: record present, first cause correct, the last 50 cycles
 *           intact and frozen, nothing dropped.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "plant.h"

static const ph15_real k_res[3] = {PH15_R(1.153e-4), PH15_R(1.370e-4), PH15_R(1.370e-4)};

static sim S, R;

/* controller model payload m_model, plant payload m_plant (cavusoglu2002 otherwise),
 * stiffness K I (0: Table I) */
static void setup_loop_k(sim *s, ph15_real m_model, ph15_real m_plant, int reaction,
                         ph15_real K) {
    ph15_config cfg;
    ph15_real p[PH15_NP], pi[PH15_NPI];
    ph15_config_default(&cfg);
    if (K > PH15_R(0.0)) {
        cfg.K[0] = cfg.K[4] = cfg.K[8] = K;
    }
    cfg.p_model[PH15_P_PAYLOAD_MASS] = m_model;
    cfg.fault_reaction = reaction;
    memcpy(p, cfg.p_model, sizeof(p));
    p[PH15_P_PAYLOAD_MASS] = m_plant;
    t_lump(p, pi);
    assert_int_equal(sim_init(s, &cfg, t_pose(), pi), PH15_OK);
    memcpy(s->enc_res, k_res, sizeof(s->enc_res));
}

static void setup_loop(sim *s, ph15_real m_model, ph15_real m_plant, int reaction) {
    setup_loop_k(s, m_model, m_plant, reaction, PH15_R(0.0));
}

static void set_plant_payload(sim *s, ph15_real m) {
    ph15_real p[PH15_NP];
    memcpy(p, s->c.params.cfg.p_model, sizeof(p));
    p[PH15_P_PAYLOAD_MASS] = m;
    t_lump(p, s->pl.pi);
}

/* the static gravity mismatch g_plant(q) - g_model(q); at rest the observer's estimate
 * converges to its negative (z -> ghat - tau = g_model - g_plant, eq. 8), which the
 * compensation tau = tauhat_imp - tau_NDOB turns into + (g_plant - g_model) */
static void gravity_mismatch(const sim *s, const ph15_real q[3], ph15_real d[3]) {
    ph15_model_terms mp, mm;
    const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
    int i;
    t_model(s->pl.pi, q, zero, &mp);
    t_model(s->c.params.pi_model, q, zero, &mm);
    for (i = 0; i < 3; ++i) {
        d[i] = mp.g[i] - mm.g[i];
    }
}

static double dist3(const ph15_real a[3], const ph15_real b[3]) {
    double s = 0.0;
    int i;
    for (i = 0; i < 3; ++i) {
        const double d = (double)a[i] - (double)b[i];
        s += d * d;
    }
    return sqrt(s);
}

static void plant_tip(const sim *s, ph15_real x[3]) {
    ph15_model_terms m;
    const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
    t_model(s->pl.pi, s->pl.q, zero, &m);
    ph15_copy3(m.x, x);
}

/* ---------------------------------------------------------------------------------- */
/* Row 13                                                                              */
/* ---------------------------------------------------------------------------------- */

/* Claim (row 13): a payload step of +300 g (and -300 g back) at a fixed set-point: the
 * observer estimate converges to the new gravity mismatch with its own time constant
 * (|tau_NDOB + dg| <= 1 % of the step from 10/L = 1.04 s after the step on: the decay alone
 * leaves e^{-10} = 4.5e-5, the rest is the (M - Mhat_obs) qdd residual of the arm's return,
 * measured 0.32 %), the tip sag stays below m g / (L D) (the impulse m g / L of the residual
 * force e^{-Lt} m g through the Cartesian damper D: d x_peak <= int F for m x'' + D x' + K x
 * = F, x >= 0), and there is no oscillation: after 0.3 s the error never grows again
 * (changes below 1 um ignored), the tip never passes the set-point (overshoot <= 1 um, the
 * same resolution) and ends, 4 s after the step, within the sag bound decayed through the
 * slow pole -K/D from t = 1 s on (bound e^{-3 K/D} = 0.93 mm with Table I's K, D). */
static void test_row13_payload_step(void **unused) {
    const ph15_real base = PH15_R(0.05);
    int sign;
    (void)unused;
    for (sign = 1; sign >= -1; sign -= 2) {
        const ph15_real m0 = sign > 0 ? base : base + PH15_R(0.3);
        const ph15_real m1 = sign > 0 ? base + PH15_R(0.3) : base;
        const double L = 9.58, K = 7.5, D = 5.477225575051661, grav = 9.81;
        const double bound = 0.3 * grav / (L * D);
        ph15_real x_ref[3], d1[3], x[3];
        double peak = 0.0, overshoot = 0.0, final_err, conv_err = 0.0, step_mag = 0.0;
        double prev_e = 0.0;
        int k, i, reversals = 0;
        setup_loop(&S, base, m0, PH15_REACT_RAMP);
        assert_int_equal(sim_run(&S, 3000), 0); /* settled with the observer converged */
        ph15_copy3(S.x0, x_ref);
        gravity_mismatch(&S, S.in.q, d1);
        {
            ph15_real d0[3];
            gravity_mismatch(&S, S.in.q, d0);
            set_plant_payload(&S, m1);
            gravity_mismatch(&S, S.in.q, d1);
            for (i = 0; i < 3; ++i) {
                const double dd = fabs((double)(d1[i] - d0[i]));
                step_mag = dd > step_mag ? dd : step_mag;
            }
        }
        for (k = 1; k <= 4000; ++k) {
            double e;
            assert_int_equal(sim_tick(&S), PH15_OK);
            plant_tip(&S, x);
            e = dist3(x, x_ref);
            if (e > peak) {
                peak = e;
            }
            if (k >= 2 && e > prev_e + 1e-6 && k > 300) {
                reversals += 1; /* the error grows again after the first 0.3 s */
            }
            prev_e = e;
            if (k >= 1040) {
                ph15_real d[3];
                gravity_mismatch(&S, S.in.q, d);
                for (i = 0; i < 3; ++i) {
                    const double ee = fabs((double)(S.out.tau_ndob[i] + d[i]));
                    conv_err = ee > conv_err ? ee : conv_err;
                }
            }
            /* overshoot: the tip on the far side of the set-point along the sag direction */
            if (k > 300) {
                const double along = sign * ((double)x[1] - (double)x_ref[1]);
                overshoot = along > overshoot ? along : overshoot;
            }
        }
        final_err = prev_e;
        print_message("row 13: payload %+.0f g: peak sag %.2f mm (bound m g/(L D) = %.2f mm), "
                      "final %.3f mm, overshoot %.3f mm, |tau_NDOB + dg| after 10/L %.2e N m "
                      "(step %.3f N m), %d error reversals after 0.3 s\n",
                      sign * 300.0, peak * 1e3, bound * 1e3, final_err * 1e3, overshoot * 1e3,
                      conv_err, step_mag, reversals);
        assert_true(peak <= bound);
        assert_true(final_err <= bound * exp(-3.0 * K / D));
        assert_true(overshoot <= 1e-6);
        assert_int_equal(reversals, 0); /* monotone return: the error never grows again */
        assert_true(conv_err <= 0.01 * step_mag);
        assert_true(t_output_finite(&S.out));
    }
}

/* Claim (row 13, model error): with the payload model 50 % low or high (model 0.1 or 0.3 kg
 * for a 0.2 kg payload) the loop tracks the 2 cm, 0.5 Hz circle without a fault, the
 * tracking error of the last 2 s of 8 s is bounded (< 5 mm) and does not grow (last-second
 * max <= 1.05 x the max of the second before), the observer carries the mismatch. */
static void test_row13_payload_model_error(void **unused) {
    static const ph15_real models[2] = {PH15_R(0.1), PH15_R(0.3)};
    int m;
    (void)unused;
    for (m = 0; m < 2; ++m) {
        double e_prev_sec = 0.0, e_last_sec = 0.0;
        int k;
        setup_loop(&S, models[m], PH15_R(0.2), PH15_REACT_RAMP);
        S.ref_R = PH15_R(0.02);
        S.ref_w = PH15_R(3.141592653589793);
        for (k = 1; k <= 8000; ++k) {
            double e;
            assert_int_equal(sim_tick(&S), PH15_OK);
            e = dist3(S.out.x, S.out.x_d);
            if (k > 6000 && k <= 7000 && e > e_prev_sec) {
                e_prev_sec = e;
            }
            if (k > 7000 && e > e_last_sec) {
                e_last_sec = e;
            }
        }
        print_message("row 13: model payload %.1f kg for 0.2 kg: tracking error max %.2f mm "
                      "(second 7), %.2f mm (second 8)\n", (double)models[m], e_prev_sec * 1e3,
                      e_last_sec * 1e3);
        assert_true(e_last_sec < 5e-3);
        assert_true(e_last_sec <= 1.05 * e_prev_sec + 1e-4);
    }
}

/* ---------------------------------------------------------------------------------- */
/* Row 14                                                                              */
/* ---------------------------------------------------------------------------------- */

/* Claim (row 14): device_ok = 0 latches PH15_CAUSE_DEVICE in the same cycle; after the
 * operator's ph15_reset the observer restarts from zero (first estimate |tau_NDOB_i| <=
 * Y_i |qd_i|, not the old estimate) and re-converges to the carried mismatch within 10/L;
 * a reset while the device is still not OK latches again at the first sample and, with
 * RAMP, outputs exactly zero torque until the device is OK and the operator resets again. */
static void test_row14_device_error_observer_reset(void **unused) {
    ph15_real est_before[3], d[3];
    double err = 0.0, first_est;
    int k, i;
    (void)unused;
    setup_loop(&S, PH15_R(0.0), PH15_R(0.2), PH15_REACT_RAMP); /* 200 g the model lacks */
    assert_int_equal(sim_run(&S, 2000), 0);
    ph15_copy3(S.out.tau_ndob, est_before);
    assert_true(t_max3abs(est_before) > 0.1);
    sim_prepare(&S);
    S.in.device_ok = 0;
    assert_int_equal(sim_commit(&S), PH15_FAULTED);
    assert_int_equal(S.out.fault, PH15_CAUSE_DEVICE);
    S.pl.blocked = 1; /* the operator holds the limp arm (plant.h's plant has no stops) */
    for (k = 0; k < 300; ++k) { /* the ramp; the device comes back, the fault stays */
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
    }
    /* reset while the device still reports an error: no torque (RAMP), fault again */
    assert_int_equal(sim_reset(&S), PH15_OK);
    for (k = 0; k < 50; ++k) {
        sim_prepare(&S);
        S.in.device_ok = 0;
        assert_int_equal(sim_commit(&S), PH15_FAULTED);
        assert_int_equal(S.out.fault, PH15_CAUSE_DEVICE);
        for (i = 0; i < 3; ++i) {
            assert_true(S.out.tau[i] == PH15_R(0.0));
        }
    }
    S.pl.blocked = 0;
    assert_int_equal(sim_reset(&S), PH15_OK);
    assert_int_equal(S.c.state.fault, PH15_CAUSE_NONE);
    assert_int_equal(sim_tick(&S), PH15_OK);
    first_est = t_max3abs(S.out.tau_ndob);
    for (i = 0; i < 3; ++i) {
        const double lim = (double)S.c.params.cfg.ndob_Y[i] * t_abs(S.out.qd[i]) * (1.0 + 1e-6) +
                           1e-12;
        assert_true(t_abs(S.out.tau_ndob[i]) <= lim);
    }
    for (k = 1; k < 1100; ++k) {
        assert_int_equal(sim_tick(&S), PH15_OK);
    }
    gravity_mismatch(&S, S.in.q, d);
    for (i = 0; i < 3; ++i) {
        const double e = fabs((double)(S.out.tau_ndob[i] + d[i]));
        err = e > err ? e : err;
    }
    print_message("row 14: estimate before the fault %.4f N m, after reset %.2e N m, after "
                  "1.1 s |tau_NDOB + dg| %.2e N m\n", t_max3abs(est_before), first_est, err);
    /* 1.1 s = 10.5 observer time constants: e^{-10.5} = 2.7e-5 of the mismatch from the
     * decay; measured 8.9e-4 N m (0.2 %: the residual of the arm's motion) */
    assert_true(err <= 0.01 * t_max3abs(d));
}

/* ---------------------------------------------------------------------------------- */
/* Row 15                                                                              */
/* ---------------------------------------------------------------------------------- */

/* Claim (row 15): a failed encoder read for k consecutive cycles, modelled as the host
 * handing over its previous sample again (same id, same q): k = 1, 2 are rejected as stale
 * with the torque held bit for bit and the next fresh sample is used (SAMPLE_GAP, the k
 * skipped ids counted); k = 3 (= max_stale_cycles + 1) latches the stale fault on the 3rd.
 * A read failure reported as device_ok = 0 latches at k = 1. */
static void test_row15_read_failures(void **unused) {
    int kfail;
    sim W;
    (void)unused;
    setup_loop(&W, PH15_R(0.0), PH15_R(0.0), PH15_REACT_RAMP);
    W.ref_R = PH15_R(0.02);
    W.ref_w = PH15_R(6.283185307179586);
    assert_int_equal(sim_run(&W, 500), 0);
    for (kfail = 1; kfail <= 4; ++kfail) {
        ph15_input last;
        ph15_real held[3];
        uint32_t skipped0;
        int n;
        S = W;
        last = S.in;
        ph15_copy3(S.out.tau, held);
        skipped0 = S.out.skipped_ids;
        for (n = 1; n <= kfail; ++n) {
            ph15_status st;
            uint32_t id_now;
            sim_prepare(&S);
            id_now = S.in.sample_id;
            S.in = last; /* read failed: the previous sample again */
            st = sim_commit(&S);
            S.id = id_now; /* the device's counter moved on */
            if (n <= S.c.params.cfg.max_stale_cycles) {
                assert_int_equal(st, PH15_REJECTED);
                assert_int_equal(S.out.reject_cause, PH15_CAUSE_STALE);
                assert_true(t_bits_equal3(S.out.tau, held));
            } else {
                assert_int_equal(st, PH15_FAULTED);
                assert_int_equal(S.out.fault, PH15_CAUSE_STALE);
                print_message("row 15: %d failed reads: stale fault latched by read failure "
                              "#%d\n", kfail, n);
                break;
            }
        }
        if (kfail <= S.c.params.cfg.max_stale_cycles) {
            assert_int_equal(sim_tick(&S), PH15_OK);
            assert_true((S.out.flags & PH15_FLAG_SAMPLE_GAP) != 0u);
            assert_int_equal(S.out.skipped_ids, skipped0 + (uint32_t)kfail);
            assert_true(t_rate_ok(&S.c.params.cfg, held, S.out.tau,
                                  (double)T_DT * (double)(kfail + 1)));
        }
    }
    S = W;
    sim_prepare(&S);
    S.in.device_ok = 0;
    assert_int_equal(sim_commit(&S), PH15_FAULTED);
    assert_int_equal(S.out.fault, PH15_CAUSE_DEVICE);
}

/* ---------------------------------------------------------------------------------- */
/* Row 19                                                                              */
/* ---------------------------------------------------------------------------------- */

#define WRAP_STEPS 200

/* run the circle from reset id id0 for WRAP_STEPS cycles; outputs into outs */
static void wrap_run(sim *s, uint32_t id0, ph15_output *outs) {
    ph15_real q[3];
    int k;
    setup_loop(s, PH15_R(0.0), PH15_R(0.1), PH15_REACT_RAMP);
    s->ref_R = PH15_R(0.02);
    s->ref_w = PH15_R(6.283185307179586);
    s->id = id0;
    sim_measure(s, q);
    assert_int_equal(ph15_reset(&s->c, q, id0), PH15_OK);
    for (k = 0; k < WRAP_STEPS; ++k) {
        assert_int_equal(sim_tick(s), PH15_OK);
        assert_int_equal(s->out.flags & PH15_FLAG_SAMPLE_GAP, 0u);
        outs[k] = s->out;
    }
}

/* Claim (row 19, sample id): started 100 ids before UINT32_MAX, the id wraps to 0 with no
 * gap, no rejection and outputs bit-identical to a run started at id 100; across the wrap a
 * repeated id is stale, an id from before the wrap is reordered, and a gap over the wrap
 * counts exactly the skipped ids. */
static void test_row19_sample_id_wrap(void **unused) {
    static ph15_output a[WRAP_STEPS], b[WRAP_STEPS];
    ph15_input keep;
    uint32_t skipped0;
    int k;
    (void)unused;
    wrap_run(&S, 100u, a);
    wrap_run(&R, 0xFFFFFFFFu - 100u, b);
    assert_true(R.id < 1000u); /* it wrapped */
    for (k = 0; k < WRAP_STEPS; ++k) {
        assert_memory_equal(&a[k], &b[k], sizeof(a[k]));
    }
    /* stale across the wrap: ids ..., 0xFFFFFFFF, 0, then 0 again */
    setup_loop(&S, PH15_R(0.0), PH15_R(0.0), PH15_REACT_RAMP);
    S.id = 0xFFFFFFFEu;
    {
        ph15_real q[3];
        sim_measure(&S, q);
        assert_int_equal(ph15_reset(&S.c, q, S.id), PH15_OK);
    }
    assert_int_equal(sim_tick(&S), PH15_OK); /* id 0xFFFFFFFF */
    assert_int_equal(sim_tick(&S), PH15_OK); /* id 0 */
    keep = S.in;
    S.id -= 1u;
    sim_prepare(&S);
    S.in = keep;
    assert_int_equal(sim_commit(&S), PH15_REJECTED);
    assert_int_equal(S.out.reject_cause, PH15_CAUSE_STALE);
    sim_prepare(&S);
    S.in.sample_id = 0xFFFFFFFFu; /* from before the wrap: older than 0 */
    assert_int_equal(sim_commit(&S), PH15_REJECTED);
    assert_int_equal(S.out.reject_cause, PH15_CAUSE_REORDERED);
    S.id = 0u;
    skipped0 = S.out.skipped_ids;
    assert_int_equal(sim_tick(&S), PH15_OK); /* id 1 */
    assert_int_equal(S.out.skipped_ids, skipped0);
    /* a gap over the wrap: reset at 0xFFFFFFFD, next sample id 2 -> 4 ids skipped */
    setup_loop(&S, PH15_R(0.0), PH15_R(0.0), PH15_REACT_RAMP);
    S.id = 0xFFFFFFFDu;
    {
        ph15_real q[3];
        sim_measure(&S, q);
        assert_int_equal(ph15_reset(&S.c, q, S.id), PH15_OK);
    }
    S.id = 1u;
    assert_int_equal(sim_tick(&S), PH15_OK); /* id 2 */
    assert_true((S.out.flags & PH15_FLAG_SAMPLE_GAP) != 0u);
    assert_int_equal(S.out.skipped_ids, 4u);
    print_message("row 19: sample id wrap: %d cycles bit-identical to a run from id 100; "
                  "stale/reordered/gap correct across the wrap\n", WRAP_STEPS);
}

/* Claim (row 19, cycle counter): the accepted-cycle counter started near UINT32_MAX wraps
 * modulo 2^32 in out.cycles and changes nothing else: every other output stays bit-identical
 * to the same run with the counter started at its reset value. */
static void test_row19_cycle_counter_wrap(void **unused) {
    static ph15_output a[WRAP_STEPS], b[WRAP_STEPS];
    sim W;
    int k, first_diff = -1;
    (void)unused;
    setup_loop(&W, PH15_R(0.0), PH15_R(0.2), PH15_REACT_RAMP); /* observer carries 200 g */
    W.ref_R = PH15_R(0.02);
    W.ref_w = PH15_R(6.283185307179586);
    assert_int_equal(sim_run(&W, 1000), 0);
    S = W;
    R = W;
    R.c.state.cycles = 0xFFFFFFFFu - 9u; /* 49.7 days of accepted cycles */
    for (k = 0; k < WRAP_STEPS; ++k) {
        assert_int_equal(sim_tick(&S), PH15_OK);
        assert_int_equal(sim_tick(&R), PH15_OK);
        a[k] = S.out;
        b[k] = R.out;
        assert_int_equal(b[k].cycles, (uint32_t)(0xFFFFFFFFu - 9u + (uint32_t)k + 1u));
        b[k].cycles = a[k].cycles;
        if (first_diff < 0 && memcmp(&a[k], &b[k], sizeof(a[k])) != 0) {
            first_diff = k;
        }
    }
    if (first_diff >= 0) {
        fail_msg("cycle counter wrap changes the outputs at cycle %d (tau_NDOB %.6f vs %.6f "
                 "N m on joint 2)", first_diff, (double)b[first_diff].tau_ndob[1],
                 (double)a[first_diff].tau_ndob[1]);
    }
    print_message("row 19: cycle counter wrap: outputs bit-identical over %d cycles\n",
                  WRAP_STEPS);
}

/* Claim (row 19, time): at 49.7 days since reset (time = 4.294967e6 s) the time counter
 * still advances by the accepted dt (double build: 1000 cycles add 1 s to 1e-6 s; float
 * build: the compensated sum keeps the total within one float ulp, 0.5 s at that
 * magnitude). */
static void test_row19_time_counter(void **unused) {
    sim W;
    double t0, t1;
    int k;
    (void)unused;
    setup_loop(&W, PH15_R(0.0), PH15_R(0.0), PH15_REACT_RAMP);
    assert_int_equal(sim_run(&W, 100), 0);
    W.c.state.time = (ph15_real)4294967.296;
    t0 = (double)W.c.state.time;
    for (k = 0; k < 1000; ++k) {
        const double before = (double)W.c.state.time;
        assert_int_equal(sim_tick(&W), PH15_OK);
        assert_true((double)W.out.time >= before);
    }
    t1 = (double)W.out.time;
#ifdef PH15_USE_FLOAT
    /* the compensated sum keeps the total right; a float's resolution at 4.29e6 s is 0.5 s */
    print_message("row 19: float time at 4.29e6 s advanced %.3f s in 1000 cycles of 1 ms "
                  "(compensated sum; resolution 0.5 s at this magnitude)\n", t1 - t0);
    assert_true(fabs((t1 - t0) - 1.0) <= 0.5);
#else
    print_message("row 19: time at 4.29e6 s advanced %.9f s in 1000 cycles of 1 ms\n",
                  t1 - t0);
    assert_true(fabs((t1 - t0) - 1.0) <= 1e-6);
#endif
}

/* ---------------------------------------------------------------------------------- */
/* Row 22                                                                              */
/* ---------------------------------------------------------------------------------- */

/* the record = the last min(50, n) logged cycles, oldest first, ending at the fault */
static void check_record(const sim *s, int32_t cause) {
    ph15_record rec[PH15_RECORD_LEN + 4];
    const int32_t n = ph15_record_copy(&s->c.state, rec, PH15_RECORD_LEN + 4);
    const uint32_t nlog = s->n_log;
    const int32_t want = nlog < (uint32_t)PH15_RECORD_LEN ? (int32_t)nlog : PH15_RECORD_LEN;
    int32_t i;
    assert_int_equal(n, want); /* present, nothing dropped */
    for (i = 0; i < n; ++i) {
        const ph15_record *e = &s->log[(nlog - (uint32_t)n + (uint32_t)i) % SIM_LOG_LEN];
        assert_int_equal(rec[i].sample_id, e->sample_id);
        assert_int_equal(rec[i].status, e->status);
        assert_int_equal(rec[i].cause, e->cause);
        assert_int_equal(rec[i].flags, e->flags);
        assert_memory_equal(&rec[i].dt, &e->dt, sizeof(e->dt));
        assert_true(t_bits_equal3(rec[i].q, e->q));
        assert_true(t_bits_equal3(rec[i].tau, e->tau));
        /* plant.h: the cycle's estimate, or the last PH15_OK one for a rejected/faulted cycle */
        assert_true(t_bits_equal3(rec[i].tau_ndob, e->tau_ndob));
    }
    assert_int_equal(rec[n - 1].status, PH15_FAULTED);
    assert_int_equal(rec[n - 1].cause, cause);
    assert_int_equal(s->c.state.fault, cause);
}

typedef enum { I_QNAN, I_QRANGE, I_QDNAN, I_QDRANGE, I_REFNAN, I_REFRANGE, I_DT, I_STALE,
               I_REORDER, I_JUMP, I_FROZEN, I_NUMERIC, I_DEVICE, I_COUNT } inj_kind;

static const int32_t k_cause[I_COUNT] = {
    PH15_CAUSE_Q_NONFINITE, PH15_CAUSE_Q_RANGE, PH15_CAUSE_QD_NONFINITE, PH15_CAUSE_QD_RANGE,
    PH15_CAUSE_REF_NONFINITE, PH15_CAUSE_REF_RANGE, PH15_CAUSE_DT, PH15_CAUSE_STALE,
    PH15_CAUSE_REORDERED, PH15_CAUSE_ENCODER_JUMP, PH15_CAUSE_ENCODER_FROZEN,
    PH15_CAUSE_NUMERIC, PH15_CAUSE_DEVICE};

/* one bad sample of kind `kind` (n: index within the injection, from 1) */
static ph15_status bad_tick(sim *s, int kind, int n, const ph15_input *last) {
    sim_prepare(s);
    switch (kind) {
    case I_QNAN: s->in.q[1] = t_qnan(); break;
    case I_QRANGE: s->in.q[2] = T_BIG; break;
    case I_QDNAN: s->in.qd_valid = 1; s->in.qd[0] = t_snan(); break;
    case I_QDRANGE: s->in.qd_valid = 1; s->in.qd[1] = PH15_R(1e3); break;
    case I_REFNAN: s->in.xd_d[2] = -t_inf(); break;
    case I_REFRANGE: s->in.x_d[0] = PH15_R(7.0); break;
    case I_DT: s->in.dt = PH15_R(0.0); break;
    case I_STALE: {
        const uint32_t id = s->in.sample_id;
        (void)id;
        s->in = *last; /* the previous sample handed over again */
        break;
    }
    case I_REORDER: s->in.sample_id = last->sample_id - (uint32_t)n; break;
    case I_JUMP: s->in.q[0] += PH15_R(0.1); break;
    case I_NUMERIC: s->c.state.u_prev[1] = t_qnan(); break;
    case I_DEVICE: s->in.device_ok = 0; break;
    default: break;
    }
    return sim_commit(s);
}

/* Claim (row 22): for every fault cause (13 injections after 30 and after 600 normal
 * cycles, RAMP and HOLD): the record is present with min(50, cycles since reset) entries
 * equal to the test's own log, ends with the faulting cycle carrying that first cause, stays
 * frozen through 100 further cycles that bring other faults (device error, NaN, stale id),
 * and the fault keeps its first cause; after ph15_reset the record restarts empty. */
static void test_row22_record_for_every_cause(void **unused) {
    int kind, warm, reaction;
    (void)unused;
    for (reaction = 0; reaction < 2; ++reaction) {
        for (warm = 0; warm < 2; ++warm) {
            for (kind = 0; kind < I_COUNT; ++kind) {
                const int n_warm = warm ? 600 : 30;
                ph15_record rec0[PH15_RECORD_LEN], rec1[PH15_RECORD_LEN];
                int32_t n0;
                ph15_input last;
                ph15_status st = PH15_OK;
                int n, k;
                /* frozen: K = 200 N/m and a 5 cm set-point step make the law push */
                setup_loop_k(&S, PH15_R(0.0), PH15_R(0.1), reaction,
                             kind == I_FROZEN ? PH15_R(200.0) : PH15_R(0.0));
                S.ref_R = kind == I_FROZEN ? PH15_R(0.0) : PH15_R(0.02);
                S.ref_w = PH15_R(6.283185307179586);
                assert_int_equal(sim_run(&S, n_warm), 0);
                last = S.in;
                if (kind == I_FROZEN) {
                    S.x0[1] += PH15_R(0.05); /* the law pushes while q stays frozen */
                    for (n = 1; n <= 400; ++n) {
                        sim_prepare(&S);
                        ph15_copy3(last.q, S.in.q);
                        st = sim_commit(&S);
                        if (st != PH15_OK) {
                            break;
                        }
                    }
                } else {
                    for (n = 1; n <= 10; ++n) {
                        st = bad_tick(&S, kind, n, &last);
                        if (st == PH15_FAULTED) {
                            break;
                        }
                        assert_int_equal(st, PH15_REJECTED);
                    }
                }
                assert_int_equal(st, PH15_FAULTED);
                assert_int_equal(S.out.fault, k_cause[kind]);
                check_record(&S, k_cause[kind]);
                n0 = ph15_record_copy(&S.c.state, rec0, PH15_RECORD_LEN);
                for (k = 0; k < 100; ++k) {
                    const int other = k % 3 == 0 ? I_DEVICE : k % 3 == 1 ? I_QNAN : I_STALE;
                    if (k % 2) {
                        st = bad_tick(&S, other, 1, &last);
                    } else {
                        st = sim_tick(&S);
                    }
                    assert_int_equal(st, PH15_FAULTED);
                    assert_int_equal(S.out.fault, k_cause[kind]);
                    assert_true(t_output_finite(&S.out));
                    assert_true(t_within_limits(&S.c.params.cfg, S.out.tau));
                }
                assert_int_equal(ph15_record_copy(&S.c.state, rec1, PH15_RECORD_LEN), n0);
                assert_memory_equal(rec0, rec1, (size_t)n0 * sizeof(rec0[0]));
                S.pl.qd[0] = S.pl.qd[1] = S.pl.qd[2] = PH15_R(0.0);
                assert_int_equal(sim_reset(&S), PH15_OK);
                assert_int_equal(ph15_record_copy(&S.c.state, rec1, PH15_RECORD_LEN), 0);
            }
        }
    }
    print_message("row 22: 13 causes x {30, 600} warm cycles x {RAMP, HOLD}: records "
                  "complete, first cause kept, frozen, reset empties them\n");
}

/* ---------------------------------------------------------------------------------- */
/* Internal non-finite values and the HOLD reaction's defensive paths (fault table      */
/* "numeric" entry; they complete the coverage required by coverage/run_coverage.py)    */
/* ---------------------------------------------------------------------------------- */

/* corrupt the gravity-only lumped parameters (PH15_PI_G2_*, PH15_PI_G3_*) as a bit flip in
 * the parameter block would: g overflows to Inf at any pose with s2, c2 > 0 */
#ifdef PH15_USE_FLOAT
#define T_REAL_MAX FLT_MAX
#else
#define T_REAL_MAX DBL_MAX
#endif

static void corrupt_gravity_params(ph15_params *p) {
    const ph15_real big = PH15_R(0.95) * T_REAL_MAX;
    p->pi_model[PH15_PI_G2_S2] = p->pi_model[PH15_PI_G2_C2] = big;
    p->pi_model[PH15_PI_G3_S3] = p->pi_model[PH15_PI_G3_C3] = big;
}

static ph15_status setup_cfg(sim *s, ph15_config *cfg) {
    ph15_status st = sim_init(s, cfg, t_pose(), NULL);
    memcpy(s->enc_res, k_res, sizeof(s->enc_res));
    return st;
}

/* Claim: each internal value is checked on its own: (a) gravity non-finite while the torque
 * and the estimate are finite (gravity_off = 1, gravity parameters corrupted), (b) f_hat
 * overflowing from a huge but finite observer state (|z| = half the largest finite value: f_hat = J^-T tau_NDOB
 * exceeds the range while tau stays finite) both latch PH15_CAUSE_NUMERIC in that cycle with
 * a finite output within one rate step of the previous torque. */
static void test_numeric_each_internal_value(void **unused) {
    ph15_config cfg;
    int which;
    (void)unused;
    for (which = 0; which < 2; ++which) {
        ph15_real prev[3];
        ph15_model_terms m;
        const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
        ph15_config_default(&cfg);
        cfg.gravity_off = which == 0 ? 1 : 0;
        assert_int_equal(setup_cfg(&S, &cfg), PH15_OK);
        S.pl.blocked = 1; /* gravity_off: the host would compensate; here the arm is held */
        assert_int_equal(sim_run(&S, 300), 0);
        ph15_copy3(S.out.tau, prev);
        if (which == 0) {
            corrupt_gravity_params(&S.c.params);
            t_model(S.c.params.pi_model, S.in.q, zero, &m);
            assert_false(t_finite3(m.g)); /* the precondition: g is not finite */
        } else {
            S.c.state.z[0] = S.c.state.z[1] = S.c.state.z[2] = PH15_R(0.5) * T_REAL_MAX;
        }
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
        assert_int_equal(S.out.fault, PH15_CAUSE_NUMERIC);
        assert_true(t_output_finite(&S.out));
        assert_true(t_rate_ok(&S.c.params.cfg, prev, S.out.tau, (double)T_DT));
    }
}

/* Claim: the HOLD reaction never outputs a non-finite torque: (c) with the gravity parameters
 * corrupted after a warm start it keeps the last finite gravity torque (a non-finite g is
 * never stored); (d) corrupted before the reset (the stored gravity itself is Inf) it holds
 * zero; (e) with gravity_off = 1 it holds -hold_damping qd only; (f) with hold_damping =
 * 1e308 (a valid configuration) the overflowing damping term falls back to gravity. */
/* Claim (row 14): a device error ramps the torque to zero even when the configured reaction
 * is HOLD: a device that reports an error cannot be trusted to execute a hold. */
static void test_row14_device_error_ramps_under_hold(void **unused) {
    ph15_config cfg;
    int k, i;
    (void)unused;
    ph15_config_default(&cfg);
    cfg.fault_reaction = PH15_REACT_HOLD;
    assert_int_equal(setup_cfg(&S, &cfg), PH15_OK);
    assert_int_equal(sim_run(&S, 300), 0);
    sim_prepare(&S);
    S.in.device_ok = 0;
    assert_int_equal(sim_commit(&S), PH15_FAULTED);
    assert_int_equal(S.out.fault, PH15_CAUSE_DEVICE);
    for (k = 0; k < 200; ++k) {
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
        assert_true(t_within_limits(&S.c.params.cfg, S.out.tau));
    }
    for (i = 0; i < 3; ++i) {
        assert_true(S.out.tau[i] == PH15_R(0.0));
    }
}

/* Claim (row 14, audit finding): a device error that arrives after another cause latched a
 * HOLD (a reference fault: HOLD by default) switches the reaction to RAMP for good: the
 * torque ramps to zero at the rate limit even after the device reports OK again, the flag
 * PH15_FLAG_RAMP_FORCED says why, out.fault keeps the first cause and the frozen record is
 * unchanged; ph15_reset() clears it. Before, the HOLD went on while the device failed. */
static void test_row14_device_error_after_a_hold_fault_ramps(void **unused) {
    ph15_config cfg;
    ph15_record rec0[PH15_RECORD_LEN], rec1[PH15_RECORD_LEN];
    int32_t n0;
    int k, i, zero_at = -1;
    (void)unused;
    ph15_config_default(&cfg);
    assert_int_equal(cfg.ref_fault_reaction, PH15_REACT_HOLD);
    assert_int_equal(setup_cfg(&S, &cfg), PH15_OK);
    assert_int_equal(sim_run(&S, 300), 0);
    for (k = 0; k < 2; ++k) { /* a persistent NaN reference latches ref_nonfinite */
        sim_prepare(&S);
        S.in.x_d[1] = t_qnan();
        (void)sim_commit(&S);
    }
    assert_int_equal(S.c.state.fault, PH15_CAUSE_REF_NONFINITE);
    for (k = 0; k < 300; ++k) { /* HOLD: the gravity torque is held, not ramped */
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
        assert_false(S.out.flags & PH15_FLAG_RAMP_FORCED);
    }
    assert_true(t_max3abs(S.out.tau) > 0.01); /* the case is not vacuous: a load is held */
    n0 = ph15_record_copy(&S.c.state, rec0, PH15_RECORD_LEN);
    S.pl.blocked = 1; /* the arm rests on something: without torque it would sag beyond the
                       * range ph15_reset accepts */
    sim_prepare(&S);
    S.in.device_ok = 0; /* one device error, then the device reports OK again */
    assert_int_equal(sim_commit(&S), PH15_FAULTED);
    assert_int_equal(S.out.fault, PH15_CAUSE_REF_NONFINITE);
    assert_true(S.out.flags & PH15_FLAG_RAMP_FORCED);
    for (k = 0; k < 500; ++k) {
        ph15_real prev[3];
        ph15_copy3(S.out.tau, prev);
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
        assert_int_equal(S.out.fault, PH15_CAUSE_REF_NONFINITE);
        assert_true(S.out.flags & PH15_FLAG_RAMP_FORCED);
        assert_true(t_rate_ok(&S.c.params.cfg, prev, S.out.tau, (double)T_DT));
        for (i = 0; i < 3; ++i) {
            assert_true(t_abs(S.out.tau[i]) <= t_abs(prev[i])); /* toward zero only */
        }
        if (zero_at < 0 && S.out.tau[0] == PH15_R(0.0) && S.out.tau[1] == PH15_R(0.0) &&
            S.out.tau[2] == PH15_R(0.0)) {
            zero_at = k;
        }
    }
    assert_true(zero_at >= 0);
    assert_int_equal(ph15_record_copy(&S.c.state, rec1, PH15_RECORD_LEN), n0);
    assert_memory_equal(rec0, rec1, (size_t)n0 * sizeof(ph15_record));
    assert_int_equal(sim_reset(&S), PH15_OK);
    assert_int_equal(S.c.state.ramp_forced, 0);
    assert_int_equal(sim_tick(&S), PH15_OK);
    assert_false(S.out.flags & PH15_FLAG_RAMP_FORCED);
    print_message("HOLD of a reference fault, then one device error: zero torque after %d "
                  "cycles of ramp\n", zero_at + 1);
}

/* two consecutive NaN samples: REJECTED, then the fault latches (q_nonfinite) */
static void latch_by_invalid_q(sim *s) {
    sim_prepare(s);
    s->in.q[0] = (ph15_real)NAN;
    assert_int_equal(sim_commit(s), PH15_REJECTED);
    sim_prepare(s);
    s->in.q[0] = (ph15_real)NAN;
    assert_int_equal(sim_commit(s), PH15_FAULTED);
}

static void test_hold_reaction_defensive_paths(void **unused) {
    ph15_config cfg;
    ph15_real g_last[3];
    int k, i;
    (void)unused;
    /* (c) */
    ph15_config_default(&cfg);
    cfg.fault_reaction = PH15_REACT_HOLD;
    assert_int_equal(setup_cfg(&S, &cfg), PH15_OK);
    S.host_qd = 1;
    assert_int_equal(sim_run(&S, 300), 0);
    ph15_copy3(S.c.state.g_hold, g_last);
    corrupt_gravity_params(&S.c.params);
    S.pl.blocked = 1;
    for (k = 0; k < 200; ++k) {
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
        assert_int_equal(S.out.fault, PH15_CAUSE_NUMERIC);
        assert_true(t_output_finite(&S.out));
        assert_true(t_within_limits(&S.c.params.cfg, S.out.tau));
    }
    assert_true(t_bits_equal3(S.c.state.g_hold, g_last));
    /* (d) */
    assert_int_equal(setup_cfg(&R, &cfg), PH15_OK);
    corrupt_gravity_params(&R.c.params);
    R.pl.blocked = 1;
    assert_int_equal(sim_reset(&R), PH15_OK);
    assert_false(t_finite3(R.c.state.g_hold));
    for (k = 0; k < 50; ++k) {
        assert_int_equal(sim_tick(&R), PH15_FAULTED);
        assert_true(t_output_finite(&R.out));
        for (i = 0; i < 3; ++i) {
            assert_true(R.out.tau[i] == PH15_R(0.0));
        }
    }
    /* (e) */
    ph15_config_default(&cfg);
    cfg.fault_reaction = PH15_REACT_HOLD;
    cfg.gravity_off = 1;
    assert_int_equal(setup_cfg(&S, &cfg), PH15_OK);
    S.host_qd = 1;
    S.pl.blocked = 1;
    assert_int_equal(sim_run(&S, 100), 0);
    S.pl.blocked = 0;
    latch_by_invalid_q(&S); /* a device error would ramp, whatever the reaction */
    for (k = 0; k < 300; ++k) {
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
        for (i = 0; i < 3; ++i) {
            assert_true(S.c.state.g_hold[i] == PH15_R(0.0));
        }
    }
    for (i = 0; i < 3; ++i) { /* settled to -d qd: the arm falls, damped */
        const double target = -(double)cfg.hold_damping[i] * (double)S.out.qd[i];
        assert_true(fabs((double)S.out.tau[i] - target) <= (double)cfg.dtau_max[i] * 1e-3 + 1e-9);
    }
    /* (f) */
    ph15_config_default(&cfg);
    cfg.fault_reaction = PH15_REACT_HOLD;
    cfg.hold_damping[0] = cfg.hold_damping[1] = cfg.hold_damping[2] = T_REAL_MAX;
    assert_int_equal(setup_cfg(&S, &cfg), PH15_OK);
    S.host_qd = 1;
    assert_int_equal(sim_run(&S, 300), 0);
    ph15_copy3(S.c.state.g_hold, g_last);
    S.pl.qd[0] = S.pl.qd[1] = S.pl.qd[2] = PH15_R(3.0); /* a shove: d qd overflows */
    latch_by_invalid_q(&S);
    for (k = 0; k < 300; ++k) {
        assert_int_equal(sim_tick(&S), PH15_FAULTED);
        assert_true(t_output_finite(&S.out));
        assert_true(t_within_limits(&S.c.params.cfg, S.out.tau));
    }
    for (i = 0; i < 3; ++i) { /* the overflowing damping fell back to holding gravity */
        assert_true(fabs((double)(S.out.tau[i] - S.c.state.g_hold[i])) <= 1e-6 ||
                    fabs((double)S.out.qd[i]) <= 1.0);
    }
    (void)g_last;
}

/* Claim: with use_host_qd = 0 a host velocity (qd_valid = 1, even NaN) is ignored: the
 * sample is used with the filtered velocity (PH15_FLAG_QD_FILTERED), nothing is rejected. */
static void test_host_qd_ignored_when_disabled(void **unused) {
    ph15_config cfg;
    int k;
    (void)unused;
    ph15_config_default(&cfg);
    cfg.use_host_qd = 0;
    assert_int_equal(setup_cfg(&S, &cfg), PH15_OK);
    for (k = 0; k < 50; ++k) {
        sim_prepare(&S);
        S.in.qd_valid = 1;
        S.in.qd[k % 3] = t_qnan();
        assert_int_equal(sim_commit(&S), PH15_OK);
        assert_true((S.out.flags & PH15_FLAG_QD_FILTERED) != 0u);
        assert_true(t_output_finite(&S.out));
    }
}

/* ---------------------------------------------------------------------------------- */
/* Row 18                                                                              */
/* ---------------------------------------------------------------------------------- */

static uint32_t lcg(uint32_t *x) {
    *x = *x * 1664525u + 1013904223u;
    return *x >> 8;
}

static ph15_real bad_value(uint32_t r) {
    switch (r % 7u) {
    case 0: return t_qnan();
    case 1: return t_snan();
    case 2: return t_inf();
    case 3: return -t_inf();
    case 4: return PH15_R(1e20);
    case 5: return PH15_R(-1e20);
    default: return T_BIG;
    }
}

/* Claim (row 18): the runtime never hands the adapter a torque that cannot be converted:
 * over 20000 closed-loop cycles in which a random input field (q, qd, x_d, xd_d, xdd_d, dt)
 * or observer state value gets NaN, +-Inf, +-1e20 or the largest finite value (20 % of the
 * cycles; reset after each latched fault), every out.tau is finite and |tau_i| <= tau_max_i,
 * so the DAC conversion lrint(tau_i / tau_max_i * 32767) is always inside int16 (the
 * conversion is done here: `make sanitize` runs it under float-cast-overflow). There is no
 * such conversion in the runtime (no API for it): the OpenHaptics adapter converts to mN m
 * in double (adapters/openhaptics/ph15_openhaptics.c, ph15_oh_torque_to_device). */
static void test_row18_torque_always_convertible(void **unused) {
    uint32_t x = 12345u;
    long n_bad = 0, n_fault = 0, k;
    int i;
    (void)unused;
    setup_loop(&S, PH15_R(0.0), PH15_R(0.1), PH15_REACT_RAMP);
    S.ref_R = PH15_R(0.02);
    S.ref_w = PH15_R(6.283185307179586);
    for (k = 0; k < 20000; ++k) {
        ph15_status st;
        sim_prepare(&S);
        if (lcg(&x) % 5u == 0u) {
            const uint32_t f = lcg(&x) % 7u, j = lcg(&x) % 3u;
            const ph15_real v = bad_value(lcg(&x));
            n_bad += 1;
            switch (f) {
            case 0: S.in.q[j] = v; break;
            case 1: S.in.qd_valid = 1; S.in.qd[j] = v; break;
            case 2: S.in.x_d[j] = v; break;
            case 3: S.in.xd_d[j] = v; break;
            case 4: S.in.xdd_d[j] = v; break;
            case 5: S.in.dt = v; break;
            default: S.c.state.z[j] = v; break;
            }
        }
        st = sim_commit(&S);
        assert_true(st == PH15_OK || st == PH15_REJECTED || st == PH15_FAULTED);
        for (i = 0; i < 3; ++i) {
            const double tau = (double)S.out.tau[i];
            const double lim = (double)S.c.params.cfg.tau_max[i];
            long counts;
            assert_true(isfinite(tau));
            assert_true(fabs(tau) <= lim);
            counts = lrint(tau / lim * 32767.0);
            assert_true(counts >= -32767 && counts <= 32767);
        }
        if (st == PH15_FAULTED) {
            n_fault += 1;
            S.pl.qd[0] = S.pl.qd[1] = S.pl.qd[2] = PH15_R(0.0);
            if (fabs((double)S.pl.q[0]) > 1.0 || S.pl.q[1] < PH15_R(-0.9) ||
                S.pl.q[1] > PH15_R(1.8) || S.pl.q[2] < PH15_R(-0.3) || S.pl.q[2] > PH15_R(2.8)) {
                ph15_copy3(t_pose(), S.pl.q); /* the operator puts the arm back */
            }
            assert_int_equal(sim_reset(&S), PH15_OK);
        }
    }
    print_message("row 18: %ld corrupted cycles of 20000, %ld fault cycles (each reset): every "
                  "torque finite, within tau_max, int16-convertible\n", n_bad, n_fault);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_row13_payload_step),
        cmocka_unit_test(test_row13_payload_model_error),
        cmocka_unit_test(test_row14_device_error_observer_reset),
        cmocka_unit_test(test_row15_read_failures),
        cmocka_unit_test(test_row14_device_error_ramps_under_hold),
        cmocka_unit_test(test_row14_device_error_after_a_hold_fault_ramps),
        cmocka_unit_test(test_row19_sample_id_wrap),
        cmocka_unit_test(test_row19_cycle_counter_wrap),
        cmocka_unit_test(test_row19_time_counter),
        cmocka_unit_test(test_row22_record_for_every_cause),
        cmocka_unit_test(test_row18_torque_always_convertible),
        cmocka_unit_test(test_numeric_each_internal_value),
        cmocka_unit_test(test_hold_reaction_defensive_paths),
        cmocka_unit_test(test_host_qd_ignored_when_disabled),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
