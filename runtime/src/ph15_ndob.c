/*
 * ph15_ndob.c - the nonlinear disturbance observer (eq. 8) and the compensation modes.
 *
 * Observer (eq. 8, design_notes.md §2): L = Y Mhat^-1, p = Y qd,
 *   zdot = -L z + L (Shat qd + ghat - tau - p), tau_NDOB = z + p,
 * with diagonal Y and Mhat (Table I), so each axis is a scalar first-order system. The
 * input u = Shat qd + ghat - Y qd - tau is held over each sample interval (the torque truly
 * is: it is the zero-order-hold output; the state terms are sampled at the interval's
 * start), which makes the exact discretisation
 *   z+ = e^{-L dt} z + (1 - e^{-L dt}) u            (PH15_NDOB_ZOH, default)
 * and a constant disturbance is then estimated with exactly the continuous time constant
 * 1/L; forward Euler z+ = (1 - L dt) z + L dt u is the explicit alternative. tau is the
 * torque actually applied (after saturation and rate limiting) so the observer cannot
 * wind up (reliability.md lesson 4).
 *
 * Compensation (Fig. 1, Sec. IV): OFF -> 0; ONLINE -> tau_NDOB; OFFLINE -> a constant c
 * captured at the switch (offline_frame JOINT), or J(q)^T f_c with the tip force f_c
 * captured at the switch (CARTESIAN: "an appropriate constant gravity", Sec. IV, of a tool
 * is a constant force at the tip, whose joint torque changes as the pose does; a tip force
 * captured at a near-singular pose, where f_hat is invalid, is not used: offline_c is).
 * Every switch blends linearly from the compensation applied in the previous cycle to the
 * new target over blend_time (bumpless), and the torque-rate limit bounds the per-cycle
 * change in any case. An OFFLINE request captures at the switch, once the observer has
 * run handson_settle since the reset (ndob_mode = OFFLINE at reset: ONLINE until then);
 * a request while OFFLINE captures anew. AUTO runs the hands-on detector.
 */
#include "ph15_internal.h"

/* Recomputed every cycle (3 expm1): a cache keyed on dt made the step's cost depend on
 * the host's dt jitter (+175 instructions on a miss, bench/runtime_bench.py). */
static void ndob_factors(const ph15_params *p, ph15_state *s, ph15_real dt) {
    int i;
    for (i = 0; i < 3; ++i) {
        const ph15_real Ldt = p->ndob_L[i] * dt;
        /* Euler: 1 - L dt turns negative (an oscillating estimate, unstable beyond
         * L dt = 2) for an interval longer than 1/L, which a credited stall or held time
         * can make (ph15_init bounds only L dt_max < 1): clamped at 0, the dead-beat limit
         * of the exact factor e^{-L dt} (which tends to 0). The ZOH is exact for any dt. */
        s->ndob_a[i] = p->cfg.ndob_discretization == PH15_NDOB_EULER
                           ? ph15_max(PH15_R(1.0) - Ldt, PH15_R(0.0))
                           : PH15_R(1.0) + PH15_EXPM1(-Ldt);
    }
    s->dt_cached = dt;
}

void ph15_ndob_update(const ph15_params *p, ph15_state *s, ph15_real dt, const ph15_real qd[3],
                      ph15_real tau_ndob[3]) {
    int i;
    ndob_factors(p, s, dt);
    for (i = 0; i < 3; ++i) {
        const ph15_real a = s->ndob_a[i];
        s->z[i] = a * s->z[i] + (PH15_R(1.0) - a) * s->u_prev[i];
        tau_ndob[i] = s->z[i] + p->cfg.ndob_Y[i] * qd[i];
    }
}

void ph15_ndob_input(const ph15_params *p, ph15_state *s, const ph15_model_terms *m,
                     const ph15_real qd[3], const ph15_real tau_applied[3]) {
    ph15_real Sqd[3];
    int i;
    ph15_mv(m->S, qd, Sqd);
    for (i = 0; i < 3; ++i) {
        const ph15_real g = p->cfg.gravity_off ? PH15_R(0.0) : m->g[i];
        s->u_prev[i] = Sqd[i] + g - p->cfg.ndob_Y[i] * qd[i] - tau_applied[i];
    }
}

void ph15_mode_switch(const ph15_params *p, ph15_state *s, int32_t new_active,
                      const ph15_real tau_ndob[3], const ph15_real f_hat[3], int fhat_valid) {
    int i;
    if (new_active == PH15_NDOB_OFFLINE) {
        const int from_baseline = s->mode_request == PH15_NDOB_AUTO;
        /* the detector's baseline only follows valid estimates; an f_hat of a near-singular
         * pose (J^-T damped) is not the tip force, so it is not held as one */
        s->offline_f_valid = from_baseline || fhat_valid;
        for (i = 0; i < 3; ++i) {
            /* explicit OFFLINE: the estimate now (tool held still); AUTO: the estimate
             * before the hand was detected. Both frames are captured, so a parameter
             * update that changes offline_frame has both at hand. */
            s->offline_c[i] = from_baseline ? s->baseline_tau[i] : tau_ndob[i];
            s->offline_f[i] = from_baseline ? s->baseline[i] : f_hat[i];
        }
    }
    ph15_copy3(s->comp_prev, s->comp_from);
    s->blend_t = PH15_R(0.0);
    s->mode_active = new_active;
    s->offline_capture = 0;
    (void)p;
}

/* Hands-on detector (beyond the paper): deviation of f_hat from a slowly tracked baseline,
 * with hysteresis (on > off) and dwell times in both directions. The baseline follows
 * f_hat only while no hand is detected and the deviation is below the on-threshold, and
 * equals it while settling (hands_on = -1, handson_settle after a reset or a switch to
 * AUTO: a hand already present then is learnt as part of the static load). */
static void detector(const ph15_params *p, ph15_state *s, ph15_real dt,
                     const ph15_real tau_ndob[3], const ph15_real f_hat[3]) {
    const ph15_config *cfg = &p->cfg;
    ph15_real dev2 = PH15_R(0.0);
    ph15_real dev;
    int i;
    for (i = 0; i < 3; ++i) {
        const ph15_real d = f_hat[i] - s->baseline[i];
        dev2 += d * d;
    }
    dev = PH15_SQRT(dev2);
    if (s->hands_on < 0) {
        /* settling (after a reset or a switch to AUTO): the baselines follow the estimate
         * until the observer has converged on the static load (handson_settle = 5 / L).
         * Starting them from the first estimate instead took a tool the model does not know
         * for a hand as the estimate rose from 0 at reset: OFFLINE with the compensation 0,
         * for good (a 0.1 kg tool: 13 cm sag, test_static_load.py) */
        ph15_copy3(f_hat, s->baseline);
        ph15_copy3(tau_ndob, s->baseline_tau);
        s->dwell += dt;
        if (s->dwell >= p->handson_settle) {
            s->hands_on = 0;
            s->dwell = PH15_R(0.0);
        }
        return;
    }
    if (!s->hands_on) {
        if (dev > cfg->handson_on_N) {
            s->dwell += dt;
            if (s->dwell >= cfg->handson_dwell_on) {
                s->hands_on = 1;
                s->dwell = PH15_R(0.0);
            }
        } else {
            const ph15_real alpha = dt / (cfg->handson_baseline_tau + dt);
            s->dwell = PH15_R(0.0);
            for (i = 0; i < 3; ++i) {
                s->baseline[i] += alpha * (f_hat[i] - s->baseline[i]);
                s->baseline_tau[i] += alpha * (tau_ndob[i] - s->baseline_tau[i]);
            }
        }
    } else {
        if (dev < cfg->handson_off_N) {
            s->dwell += dt;
            if (s->dwell >= cfg->handson_dwell_off) {
                s->hands_on = 0;
                s->dwell = PH15_R(0.0);
            }
        } else {
            s->dwell = PH15_R(0.0);
        }
    }
}

void ph15_compensation(const ph15_params *p, ph15_state *s, ph15_real dt,
                       const ph15_real J[9], const ph15_real tau_ndob[3],
                       const ph15_real f_hat[3], int fhat_valid, ph15_real tau_comp[3],
                       uint32_t *flags) {
    const ph15_config *cfg = &p->cfg;
    /* the timers below advance by at most one normal interval per cycle: the dt of a
     * cycle after a stall includes the held time (dt_pending), and one sample must not
     * complete a dwell, a settling or a blend that promise persistence over samples */
    const ph15_real dt_c = ph15_min(dt, cfg->dt_max);
    int32_t want = s->mode_request;
    ph15_real target[3], offline[3];
    ph15_real w;
    int i;
    if (want == PH15_NDOB_AUTO) {
        if (fhat_valid) { /* near a singular pose the detector holds its decision */
            detector(p, s, dt_c, tau_ndob, f_hat);
        }
        want = s->hands_on > 0 ? PH15_NDOB_OFFLINE : PH15_NDOB_ONLINE;
        if (s->hands_on > 0) {
            *flags |= PH15_FLAG_HANDS_ON;
        }
    }
    if (s->ndob_age < p->handson_settle) {
        s->ndob_age += dt_c;
    }
    if (s->offline_capture && want == PH15_NDOB_OFFLINE) {
        /* an explicit OFFLINE request captures the estimate of a settled observer (5 / L
         * after the reset; before, the estimate is still rising from 0 and a capture would
         * hold part of the load for good): it waits in the mode in force; requested again
         * while OFFLINE, it captures anew (a new tool, held still) */
        if (s->ndob_age >= p->handson_settle) {
            ph15_mode_switch(p, s, PH15_NDOB_OFFLINE, tau_ndob, f_hat, fhat_valid);
        } else {
            want = s->mode_active;
        }
    }
    if (want != s->mode_active) {
        ph15_mode_switch(p, s, want, tau_ndob, f_hat, fhat_valid);
    }
    if (s->mode_active == PH15_NDOB_OFFLINE && cfg->offline_frame == PH15_OFFLINE_CARTESIAN &&
        s->offline_f_valid) {
        /* the captured tip force through this pose's J^T (well defined at any pose: only
         * J^-T, not J^T, degrades near a singularity): a tool's weight is a constant force
         * at the tip, and the joint torque that carries it changes with the pose */
        ph15_mtv(J, s->offline_f, offline);
    } else {
        ph15_copy3(s->offline_c, offline);
    }
    for (i = 0; i < 3; ++i) {
        target[i] = s->mode_active == PH15_NDOB_ONLINE    ? tau_ndob[i]
                    : s->mode_active == PH15_NDOB_OFFLINE ? offline[i]
                                                          : PH15_R(0.0);
    }
    w = cfg->blend_time > PH15_R(0.0) ? s->blend_t / cfg->blend_time : PH15_R(1.0);
    if (w < PH15_R(1.0)) {
        *flags |= PH15_FLAG_BLENDING;
        s->blend_t += dt_c;
    } else {
        w = PH15_R(1.0);
    }
    for (i = 0; i < 3; ++i) {
        tau_comp[i] = s->comp_from[i] + w * (target[i] - s->comp_from[i]);
    }
    ph15_copy3(tau_comp, s->comp_prev);
}
