/*
 * test_thermal.c - the motor thermal model and its torque foldback (ph15_safety.c,
 * ph15_thermal_update; config fields thermal_* in ph15.h).
 *
 * Claims:
 *   - the model is the two-node RC network of phantom_model.md §5: at constant torque its
 *     winding temperature follows the network's closed-form step response (computed here
 *     from the matrix exponential of the 2x2 system, independently of the runtime's forward
 *     Euler) and settles at ambient + P (r_wh + r_ha);
 *   - a blocked arm held at saturation for 60 s never takes a winding beyond thermal_max_c
 *     (the invariant the config validation makes hold), the foldback starts exactly when a
 *     winding passes thermal_warn_c (flag THERMAL), never goes below tau_cont, every torque
 *     is within its cycle's limit or the rate limit's reach of it, and nothing faults;
 *   - without a foldback, the stall torque would take the winding past thermal_max_c within
 *     20 s (the network's closed form: what the foldback prevents);
 *   - the temperatures survive ph15_reset and ph15_init (a recovery does not cool the
 *     motors); a state that never held a model starts at ambient; a corrupt one is taken
 *     as the hottest state the invariant allows, from which a torque always at the limit
 *     keeps the winding at or below thermal_max_c;
 *   - ph15_thermal_set seeds the model and refuses what it cannot hold;
 *   - the foldback is linear between thermal_warn_c and thermal_max_c;
 *   - holding capacity: a held tool settles its winding at ambient + P (r_wh + r_ha) of
 *     its holding torque; 0.15 kg stays below the foldback, 0.20 kg folds back and sinks;
 *   - the configuration rules of ph15_config_validate, each naming its field.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include <cmocka.h>

#include "plant.h"

static sim S;

/* the closed-form winding rise after t seconds at constant loss P from ambient: the linear
 * system x' = A x + b P, x = (T_w, T_h), x(0) = 0, has x(t) = (e^{At} - I) A^{-1} b P; e^{At}
 * of a 2x2 matrix with distinct real eigenvalues l1, l2 is
 * (e^{l1 t} (A - l2 I) - e^{l2 t} (A - l1 I)) / (l1 - l2) */
static double analytic_rise(const ph15_config *cfg, double P, double t) {
    const double rwh = (double)cfg->thermal_r_wh, rha = (double)cfg->thermal_r_ha;
    const double cw = (double)cfg->thermal_tau_w / rwh, ch = (double)cfg->thermal_tau_h / rha;
    const double a11 = -1.0 / (rwh * cw), a12 = 1.0 / (rwh * cw);
    const double a21 = 1.0 / (rwh * ch), a22 = -1.0 / (rwh * ch) - 1.0 / (rha * ch);
    const double tr = a11 + a22, det = a11 * a22 - a12 * a21;
    const double disc = sqrt(tr * tr / 4.0 - det);
    const double l1 = tr / 2.0 + disc, l2 = tr / 2.0 - disc;
    const double e1 = exp(l1 * t), e2 = exp(l2 * t);
    /* E = e^{At} */
    const double E11 = (e1 * (a11 - l2) - e2 * (a11 - l1)) / (l1 - l2);
    const double E12 = (e1 * a12 - e2 * a12) / (l1 - l2);
    const double E21 = (e1 * a21 - e2 * a21) / (l1 - l2);
    const double E22 = (e1 * (a22 - l2) - e2 * (a22 - l1)) / (l1 - l2);
    /* y = A^{-1} b P with b = (1 / cw, 0) */
    const double b1 = P / cw;
    const double y1 = a22 * b1 / det, y2 = -a21 * b1 / det;
    (void)E21;
    (void)E22;
    return (E11 - 1.0) * y1 + E12 * y2;
}

/* The winding loss per squared joint torque [W/(N m)^2] from the motor data (R i^2 with
 * i = tau / (eta kt)), computed here rather than read from ph15_params */
static double loss_coef(const ph15_config *cfg, int j) {
    const double k = (double)cfg->gear_ratio[j] * (double)cfg->motor_kt;
    return (double)cfg->motor_r / (k * k);
}

static void init_at_rest(ph15_controller *c, const ph15_config *cfg) {
    static const ph15_real q0[3] = {PH15_R(0.2), PH15_R(0.3), PH15_R(0.5)};
    memset(c, 0, sizeof(*c));
    assert_int_equal(ph15_init(c, cfg, NULL), PH15_OK);
    assert_int_equal(ph15_reset(c, q0, 1u), PH15_OK);
}

static void test_step_response_matches_the_rc_network(void **unused) {
    static ph15_controller c;
    ph15_config cfg;
    static const double times[4] = {1.0, 5.0, 20.0, 60.0};
    const double tau = 0.9; /* N m on joint 2: between continuous and stall */
    double P;
    uint32_t flags = 0u;
    int k, n = 0;
    (void)unused;
    ph15_config_default(&cfg);
    init_at_rest(&c, &cfg);
    c.state.tau_prev[1] = (ph15_real)tau;
    P = loss_coef(&cfg, 1) * tau * tau;
    for (k = 1; k <= 60000; ++k) {
        ph15_thermal_update(&c.params, &c.state, T_DT, &flags);
        if (n < 4 && k == (int)(times[n] * 1000.0 + 0.5)) {
            const double want = analytic_rise(&cfg, P, times[n]);
            const double got = (double)c.state.T_w[1];
            /* forward Euler at dt = 1 ms against the exact solution: relative error of
             * the order dt / tau_w = 1e-4; 1e-3 leaves room for float */
            assert_true(fabs(got - want) <= 1e-3 * want);
            print_message("thermal: %.2f N m on joint 2 (%.2f W): winding +%.2f K after %2.0f s "
                          "(closed form +%.2f K)\n", tau, P, got, times[n], want);
            n += 1;
        }
    }
    assert_int_equal(n, 4);
    /* steady state: the longest interval the step may credit, for 20 motor time constants */
    for (k = 0; k < 20 * 612 * 4; ++k) {
        ph15_thermal_update(&c.params, &c.state, PH15_R(0.25), &flags);
    }
    {
        const double want = P * (double)(cfg.thermal_r_wh + cfg.thermal_r_ha);
        assert_true(fabs((double)c.state.T_w[1] - want) <= 1e-4 * want);
        print_message("thermal: steady rise +%.3f K (P (r_wh + r_ha) = +%.3f K)\n",
                      (double)c.state.T_w[1], want);
    }
    /* joints without torque stay at ambient */
    assert_true(c.state.T_w[0] == PH15_R(0.0) && c.state.T_h[2] == PH15_R(0.0));
}

/* A blocked arm pushed into saturation (set-point 5 cm away, NDOB ONLINE): returns the
 * highest winding temperature seen over `seconds`. */
static double g_first_hot; /* [s] when THERMAL first appeared in the last blocked_run */

static double blocked_run(const ph15_config *cfg, int seconds) {
    ph15_real pi[PH15_NPI];
    double T_peak = 0.0;
    int k, i, warned = 0;
    t_lump(cfg->p_model, pi);
    assert_int_equal(sim_init(&S, cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&S, 300), 0);
    S.x0[1] += PH15_R(0.05);
    S.pl.blocked = 1;
    g_first_hot = -1.0;
    for (k = 0; k < seconds * 1000; ++k) {
        int hot = 0;
        assert_int_equal(sim_tick(&S), PH15_OK);
        for (i = 0; i < 3; ++i) {
            const double T = (double)S.out.T_winding[i];
            const double lim = (double)S.out.tau_limit[i];
            const double a = fabs((double)S.out.tau[i]);
            T_peak = T > T_peak ? T : T_peak;
            hot |= T > (double)cfg->thermal_warn_c;
            assert_true(a <= (double)cfg->tau_max[i]);
            /* the limit lies in [tau_cont, tau_max]; the torque is within it, or the rate
             * limit held it above a limit that fell by more than one step */
            assert_true(lim >= (double)cfg->tau_cont[i] && lim <= (double)cfg->tau_max[i]);
            assert_true(a <= lim * (1.0 + 4.0 * T_EPS) ||
                        fabs(a - fabs((double)S.prev.tau[i])) >=
                            (double)cfg->dtau_max[i] * (double)T_DT * (1.0 - 1e-6));
        }
        /* THERMAL exactly while some winding is past thermal_warn_c */
        assert_int_equal((S.out.flags & PH15_FLAG_THERMAL) != 0u, hot);
        if (hot && !warned) {
            g_first_hot = (double)(k + 1) * (double)T_DT;
        }
        warned |= hot;
    }
    assert_true(warned);
    return T_peak;
}

static void test_foldback_holds_the_winding_limit(void **unused) {
    ph15_config cfg;
    double T_peak, lim2;
    (void)unused;
    ph15_config_default(&cfg);
    cfg.p_model[PH15_P_PAYLOAD_MASS] = PH15_R(0.2);
    T_peak = blocked_run(&cfg, 60);
    lim2 = (double)S.out.tau_limit[1];
    /* a rejected sample while hot (a repeated sample id: stale) still reports the thermal
     * state: THERMAL and nothing else among the flags, the limits of this call, and the
     * fault record's entry carries the same flags */
    {
        ph15_record rec[PH15_RECORD_LEN];
        int32_t n;
        sim_prepare(&S);
        S.in.sample_id = S.id; /* not newer than the last one */
        assert_int_equal(sim_commit(&S), PH15_REJECTED);
        assert_int_equal(S.out.flags, PH15_FLAG_THERMAL);
        assert_true(S.out.tau_limit[1] < cfg.tau_max[1]);
        n = ph15_record_copy(&S.c.state, rec, PH15_RECORD_LEN);
        assert_true(n > 0);
        assert_int_equal(rec[n - 1].status, PH15_REJECTED);
        assert_int_equal(rec[n - 1].flags, PH15_FLAG_THERMAL);
    }
    /* the invariant, with the slack of one 1 ms interval at stall torque (forward Euler
     * evaluates the limit after the interval's heating) */
    assert_true(T_peak <= (double)cfg.thermal_max_c +
                              loss_coef(&cfg, 1) * (double)cfg.tau_max[1] *
                                  (double)cfg.tau_max[1] * (double)T_DT *
                                  (double)cfg.thermal_r_wh / (double)cfg.thermal_tau_w);
    print_message("thermal: blocked 60 s at saturation: foldback from %.2f s, winding peak "
                  "%.2f degC (limit %.0f), joint-2 limit now %.3f N m (tau_cont %.3f, tau_max "
                  "%.3f)\n", g_first_hot, T_peak, (double)cfg.thermal_max_c, lim2,
                  (double)cfg.tau_cont[1], (double)cfg.tau_max[1]);
}

/* What the foldback prevents (the README's figure): the closed-form response of the
 * network, with the default motor data, to the stall torque on joint 2 (the blocked arm
 * without a foldback) passes thermal_max_c within 20 s. A check of the parameters and of
 * the claim, not of runtime code: the runtime's side is test_foldback_holds_the_winding_limit. */
static void test_stall_without_foldback_overheats(void **unused) {
    ph15_config cfg;
    double P, T20;
    (void)unused;
    ph15_config_default(&cfg);
    P = loss_coef(&cfg, 1) * (double)cfg.tau_max[1] * (double)cfg.tau_max[1];
    T20 = (double)cfg.thermal_ambient_c + analytic_rise(&cfg, P, 20.0);
    assert_true(T20 > (double)cfg.thermal_max_c);
    print_message("thermal: stall torque on joint 2 (%.1f W) without a foldback: winding %.0f "
                  "degC after 20 s (closed form; limit %.0f)\n", P, T20,
                  (double)cfg.thermal_max_c);
}

static void test_temperatures_survive_reset_and_init(void **unused) {
    static ph15_controller fresh;
    ph15_config cfg;
    ph15_real Tw[3], q[3];
    int i;
    (void)unused;
    ph15_config_default(&cfg);
    cfg.p_model[PH15_P_PAYLOAD_MASS] = PH15_R(0.2);
    (void)blocked_run(&cfg, 10);
    for (i = 0; i < 3; ++i) {
        Tw[i] = S.c.state.T_w[i];
        q[i] = S.in.q[i];
    }
    assert_true(Tw[1] > cfg.thermal_warn_c - cfg.thermal_ambient_c);
    assert_int_equal(ph15_reset(&S.c, q, S.id), PH15_OK);
    for (i = 0; i < 3; ++i) {
        assert_true(S.c.state.T_w[i] == Tw[i]);
    }
    assert_true(S.c.state.tau_lim[1] < cfg.tau_max[1]); /* still folded back */
    assert_int_equal(ph15_init(&S.c, &cfg, NULL), PH15_OK);
    assert_int_equal(ph15_reset(&S.c, q, S.id), PH15_OK);
    for (i = 0; i < 3; ++i) {
        assert_true(S.c.state.T_w[i] == Tw[i]);
    }
    /* a state that never held the model (zeroed memory) starts at ambient */
    init_at_rest(&fresh, &cfg);
    for (i = 0; i < 3; ++i) {
        assert_true(fresh.state.T_w[i] == PH15_R(0.0));
        assert_true(fresh.state.tau_lim[i] == cfg.tau_max[i]);
    }
    /* a corrupted temperature is taken as the hottest state the invariant allows: the
     * winding at the limit (the foldback at tau_cont), the housing at its equilibrium */
    fresh.state.T_w[0] = t_qnan();
    assert_int_equal(ph15_reset(&fresh, q, 1u), PH15_OK);
    assert_true(fresh.state.T_w[0] == cfg.thermal_max_c - cfg.thermal_ambient_c);
    assert_true(fresh.state.T_h[0] < fresh.state.T_w[0] && fresh.state.T_h[0] > PH15_R(0.0));
    /* every other way a kept state can be unusable gets the same hottest state
     * (ph15_thermal_carry; each case is one of its branches, make coverage requires them):
     * a corrupt housing value, a corrupt reference ambient (all joints), and a kept rise
     * that a shift to this config's ambient takes beyond the model's range (winding,
     * housing) */
    {
        static ph15_controller alt; /* a copy: the checks below go on with fresh */
        const ph15_real lim = cfg.thermal_max_c - cfg.thermal_ambient_c;
        const double th_hot = (double)lim * (double)cfg.thermal_r_ha /
                              (double)(cfg.thermal_r_wh + cfg.thermal_r_ha);
        const ph15_real big = PH15_R(10.0) * lim - PH15_R(1.0); /* plausible, near the top */
        int c;
        alt = fresh;
        for (c = 0; c < 4; ++c) {
            for (i = 0; i < 3; ++i) { /* a sane kept state: 5 K and 3 K rises */
                alt.state.T_w[i] = PH15_R(5.0);
                alt.state.T_h[i] = PH15_R(3.0);
            }
            alt.state.T_ambient_ref = cfg.thermal_ambient_c;
            if (c == 0) {
                alt.state.T_h[2] = -t_inf();
            } else if (c == 1) {
                alt.state.T_ambient_ref = t_qnan();
            } else { /* 5 K warmer reference: the kept rises grow by 5 K */
                alt.state.T_ambient_ref = cfg.thermal_ambient_c + PH15_R(5.0);
                if (c == 2) {
                    alt.state.T_w[2] = big;
                } else {
                    alt.state.T_h[2] = big;
                }
            }
            assert_int_equal(ph15_reset(&alt, q, 1u), PH15_OK);
            for (i = 0; i < 3; ++i) {
                const int hottest = i == 2 || c == 1;
                if (hottest) {
                    assert_true(alt.state.T_w[i] == lim);
                    assert_true(fabs((double)alt.state.T_h[i] - th_hot) <=
                                4.0 * T_EPS * th_hot);
                } else {
                    const double shift = c >= 2 ? 5.0 : 0.0;
                    assert_true((double)alt.state.T_w[i] == 5.0 + shift);
                    assert_true((double)alt.state.T_h[i] == 3.0 + shift);
                }
            }
            assert_true(alt.state.T_ambient_ref == cfg.thermal_ambient_c);
        }
    }
    assert_true(fresh.state.tau_lim[0] >= cfg.tau_cont[0] &&
                (double)fresh.state.tau_lim[0] <=
                    (double)cfg.tau_cont[0] + 4.0 * T_EPS * (double)cfg.tau_max[0]);
    /* the invariant from that hottest state: a torque always at the cycle's limit (the
     * worst the step can output) never takes the winding beyond thermal_max_c; 2000 s at
     * the longest interval the step may credit */
    {
        uint32_t flags = 0u;
        const double lim = (double)(cfg.thermal_max_c - cfg.thermal_ambient_c);
        double peak = 0.0;
        int k;
        for (k = 0; k < 8000; ++k) {
            fresh.state.tau_prev[0] = fresh.state.tau_lim[0];
            ph15_thermal_update(&fresh.params, &fresh.state, PH15_R(0.25), &flags);
            peak = (double)fresh.state.T_w[0] > peak ? (double)fresh.state.T_w[0] : peak;
        }
        assert_true(peak <= lim * (1.0 + 4.0 * T_EPS));
        print_message("thermal: from the hottest allowed state, torque always at the limit: "
                      "winding peak +%.4f K (limit +%.1f K), settles at +%.2f K with the limit "
                      "%.3f N m\n", peak, lim, (double)fresh.state.T_w[0],
                      (double)fresh.state.tau_lim[0]);
    }
}

/* A tool the model does not know, held still at the test pose by the observer (NDOB
 * ONLINE, Table I gains); returns the settled joint-2 torque after 5 s. */
static double hold_tool(ph15_config *cfg, double tool_kg) {
    ph15_real p[PH15_NP], pi[PH15_NPI];
    ph15_config_default(cfg);
    memcpy(p, cfg->p_model, sizeof(p));
    p[PH15_P_PAYLOAD_MASS] += (ph15_real)tool_kg;
    t_lump(p, pi);
    assert_int_equal(sim_init(&S, cfg, t_pose(), pi), PH15_OK);
    assert_int_equal(sim_run(&S, 5000), 0);
    return fabs((double)S.out.tau[1]);
}

/* Claim (holding capacity): the winding temperature a held tool settles at is ambient +
 * P (r_wh + r_ha) of its holding torque (the steady state checked above). At the test
 * pose with the default 40 degC ambient, 0.10 and 0.15 kg settle below thermal_warn_c (held
 * indefinitely without foldback); 0.20 kg needs 0.39 N m on joint 2, beyond the 0.32 N m
 * continuous rating, and settles above the limit. Held for 15 min, that tool's winding
 * passes thermal_warn_c (flag THERMAL: the host's warning), the foldback lowers the limit
 * below the holding torque, and the arm sinks toward its stops: the motors are protected,
 * the tool is not held. A scope holder on this device must stay within its continuous
 * capacity (README). */
static void test_holding_capacity(void **unused) {
    static const double tools[3] = {0.10, 0.15, 0.20};
    ph15_config cfg;
    double first_hot = -1.0, sag, tau_hold = 0.0;
    int n, k;
    (void)unused;
    for (n = 0; n < 3; ++n) {
        const double tau2 = hold_tool(&cfg, tools[n]);
        tau_hold = tau2;
        const double T_ss = (double)cfg.thermal_ambient_c +
                            loss_coef(&cfg, 1) * tau2 * tau2 *
                                (double)(cfg.thermal_r_wh + cfg.thermal_r_ha);
        if (n < 2) {
            assert_true(T_ss < (double)cfg.thermal_warn_c);
        } else {
            assert_true(T_ss > (double)cfg.thermal_max_c);
        }
        print_message("thermal: a %.2f kg tool held still: joint 2 carries %.3f N m, its "
                      "winding settles at %.1f degC (warn %.0f)\n", tools[n], tau2, T_ss,
                      (double)cfg.thermal_warn_c);
    }
    /* the 0.20 kg tool for 15 min (every cycle OK) */
    for (k = 0; k < 15 * 60 * 1000; ++k) {
        assert_int_equal(sim_tick(&S), PH15_OK);
        if (first_hot < 0.0 && (S.out.flags & PH15_FLAG_THERMAL) != 0u) {
            first_hot = (double)k * (double)T_DT + 5.0;
        }
    }
    sag = (double)(S.x0[1] - S.out.x[1]);
    assert_true(first_hot > 0.0);
    assert_true((double)S.out.tau_limit[1] < tau_hold); /* folded back below the hold */
    assert_true(sag > 0.05);
    print_message("thermal: the 0.20 kg tool held 15 min: THERMAL from %.0f s, joint-2 limit "
                  "%.3f N m, the tip %.0f mm below the set-point\n", first_hot,
                  (double)S.out.tau_limit[1], 1e3 * sag);
}

/* Claim: ph15_thermal_set seeds the model (before or after ph15_reset, which keeps it),
 * the limits follow at once, and a non-finite or out-of-range value is refused with
 * PH15_ERR_ARG and changes nothing; NULL -> PH15_ERR_NULL, an uninitialised controller ->
 * PH15_ERR_STATE. */
static void test_seeding(void **unused) {
    static ph15_controller c, blank;
    static const ph15_real q0[3] = {PH15_R(0.2), PH15_R(0.3), PH15_R(0.5)};
    ph15_config cfg;
    ph15_real w[3], h[3], before[3];
    const ph15_real bad[5] = {t_qnan(), t_inf(), PH15_R(39.0), PH15_R(700.0), -t_inf()};
    int i, b;
    (void)unused;
    ph15_config_default(&cfg);
    memset(&c, 0, sizeof(c));
    assert_int_equal(ph15_init(&c, &cfg, NULL), PH15_OK);
    for (i = 0; i < 3; ++i) {
        w[i] = cfg.thermal_max_c; /* joint windings at the limit */
        h[i] = PH15_R(60.0);
    }
    w[0] = cfg.thermal_ambient_c; /* joint 1 cold */
    assert_int_equal(ph15_thermal_set(&c, w, h), PH15_OK);
    assert_int_equal(ph15_reset(&c, q0, 1u), PH15_OK); /* keeps the seeded temperatures */
    assert_true(c.state.tau_lim[0] == cfg.tau_max[0]);
    for (i = 1; i < 3; ++i) {
        assert_true(c.state.T_w[i] == cfg.thermal_max_c - cfg.thermal_ambient_c);
        assert_true(c.state.tau_lim[i] >= cfg.tau_cont[i] &&
                    (double)c.state.tau_lim[i] <=
                        (double)cfg.tau_cont[i] + 4.0 * T_EPS * (double)cfg.tau_max[i]);
    }
    /* refused values change nothing */
    for (i = 0; i < 3; ++i) {
        before[i] = c.state.T_w[i];
    }
    for (b = 0; b < 5; ++b) {
        ph15_real w2[3], h2[3];
        memcpy(w2, w, sizeof(w2));
        memcpy(h2, h, sizeof(h2));
        (b % 2 == 0 ? w2 : h2)[b % 3] = bad[b];
        assert_int_equal(ph15_thermal_set(&c, w2, h2), PH15_ERR_ARG);
        for (i = 0; i < 3; ++i) {
            assert_true(c.state.T_w[i] == before[i]);
        }
    }
    assert_int_equal(ph15_thermal_set(NULL, w, h), PH15_ERR_NULL);
    assert_int_equal(ph15_thermal_set(&c, NULL, h), PH15_ERR_NULL);
    assert_int_equal(ph15_thermal_set_pure(&c.params, &c.state, w, NULL), PH15_ERR_NULL);
    memset(&blank, 0, sizeof(blank));
    assert_int_equal(ph15_thermal_set(&blank, w, h), PH15_ERR_STATE);
}

/* Claim (README, ph15.h thermal_warn_c/thermal_max_c): the limit folds back LINEARLY from
 * tau_max at thermal_warn_c to tau_cont at thermal_max_c, and stays tau_cont beyond. Each
 * winding is seeded at a temperature with its housing at the same temperature (no heat
 * flow) and no torque acted (P = 0), so the model leaves the winding where it was; the
 * limit after ph15_reset and in the first step's output equals tau_max - f (tau_max -
 * tau_cont), f = clamp((T - warn) / (max - warn), 0, 1), computed here in double. */
static void test_foldback_is_linear(void **unused) {
    static ph15_controller c;
    static const ph15_real q0[3] = {PH15_R(0.2), PH15_R(0.3), PH15_R(0.5)};
    static const double temps[] = {40.0, 89.0, 90.0, 91.0, 92.5, 95.0, 97.5, 99.0, 100.0,
                                   110.0};
    ph15_config cfg;
    int k, i;
    (void)unused;
    ph15_config_default(&cfg);
    for (k = 0; k < (int)(sizeof temps / sizeof temps[0]); ++k) {
        ph15_real w[3];
        ph15_input in;
        ph15_output out;
        for (i = 0; i < 3; ++i) {
            w[i] = (ph15_real)temps[k];
        }
        memset(&c, 0, sizeof(c));
        assert_int_equal(ph15_init(&c, &cfg, NULL), PH15_OK);
        assert_int_equal(ph15_thermal_set(&c, w, w), PH15_OK);
        assert_int_equal(ph15_reset(&c, q0, 1u), PH15_OK);
        memset(&in, 0, sizeof(in));
        in.sample_id = 2u;
        in.device_ok = 1;
        in.dt = cfg.dt_nominal;
        ph15_copy3(q0, in.q);
        assert_int_equal(ph15_step(&c, &in, &out), PH15_OK);
        for (i = 0; i < 3; ++i) {
            const double warn = (double)cfg.thermal_warn_c, tmax = (double)cfg.thermal_max_c;
            double f = (temps[k] - warn) / (tmax - warn);
            double expect, tol;
            f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
            expect = (double)cfg.tau_max[i] -
                     f * ((double)cfg.tau_max[i] - (double)cfg.tau_cont[i]);
            tol = 8.0 * T_EPS * (double)cfg.tau_max[i];
            assert_true(fabs((double)out.tau_limit[i] - expect) <= tol);
            assert_true(fabs((double)out.T_winding[i] - temps[k]) <= 8.0 * T_EPS * temps[k]);
            assert_true(((out.flags & PH15_FLAG_THERMAL) != 0u) == (temps[k] > warn));
        }
        print_message("winding %.1f degC: limits %.4f %.4f %.4f N m\n", temps[k],
                      (double)out.tau_limit[0], (double)out.tau_limit[1],
                      (double)out.tau_limit[2]);
    }
}

static void expect_field(const ph15_config *cfg, const char *field) {
    ph15_config_error err;
    static ph15_controller c;
    assert_int_equal(ph15_config_validate(cfg, &err), PH15_ERR_CONFIG);
    assert_string_equal(err.field, field);
    assert_int_equal(ph15_init(&c, cfg, &err), PH15_ERR_CONFIG); /* validate == init */
    assert_string_equal(err.field, field);
}

static void test_config_rules(void **unused) {
    ph15_config base, cfg;
    (void)unused;
    ph15_config_default(&base);
    assert_int_equal(ph15_config_validate(&base, NULL), PH15_OK);
    cfg = base;
    cfg.thermal_warn_c = cfg.thermal_max_c;
    expect_field(&cfg, "thermal_warn_c");
    cfg = base;
    cfg.thermal_ambient_c = cfg.thermal_warn_c;
    expect_field(&cfg, "thermal_warn_c");
    cfg = base;
    cfg.tau_cont[2] = cfg.tau_max[2] * PH15_R(1.01);
    expect_field(&cfg, "tau_cont");
    /* 0.5 N m on joint 2 forever: 7.9 W x 17.1 K/W = 136 K > 100 - 40 */
    cfg = base;
    cfg.tau_cont[1] = PH15_R(0.5);
    expect_field(&cfg, "tau_cont");
    /* the default's margin: 55.6 K of the 60 allowed; a 5 degC warmer ambient breaks it */
    cfg = base;
    cfg.thermal_ambient_c = PH15_R(45.0);
    expect_field(&cfg, "tau_cont");
    /* forward Euler over dt_stall_max = 0.25 s needs time constants >= about 2.5 s */
    cfg = base;
    cfg.thermal_tau_w = PH15_R(1.0);
    expect_field(&cfg, "thermal_tau_w");
    cfg = base;
    cfg.motor_kt = PH15_R(1e-30);
    cfg.motor_r = PH15_R(1e-30); /* finite rise, but r / (eta kt)^2 overflows in float */
    cfg.tau_cont[0] = cfg.tau_cont[1] = cfg.tau_cont[2] = PH15_R(1e-32);
#ifdef PH15_USE_FLOAT
    expect_field(&cfg, "motor_kt");
#else
    assert_int_equal(ph15_config_validate(&cfg, NULL), PH15_OK);
    cfg.motor_kt = PH15_R(1e-200);
    cfg.tau_cont[0] = cfg.tau_cont[1] = cfg.tau_cont[2] = PH15_R(1e-202);
    expect_field(&cfg, "motor_kt");
#endif
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_response_matches_the_rc_network),
        cmocka_unit_test(test_foldback_holds_the_winding_limit),
        cmocka_unit_test(test_stall_without_foldback_overheats),
        cmocka_unit_test(test_temperatures_survive_reset_and_init),
        cmocka_unit_test(test_holding_capacity),
        cmocka_unit_test(test_seeding),
        cmocka_unit_test(test_foldback_is_linear),
        cmocka_unit_test(test_config_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
