/*
 * ph15_safety.c - input plausibility, joint-limit and workspace walls, torque limits and
 * the fault record. Always on: nothing here can be disabled by configuration.
 *
 * Order of the input checks = order of precedence (the first cause wins). Every value is
 * tested with isfinite() before any arithmetic touches it, and nothing non-finite is ever
 * clamped (a clamp would turn NaN into a limit: ecosystem.md (c)).
 */
#include "ph15_internal.h"

#ifdef PH15_SELFCHECK
#include <stdlib.h> /* abort: test builds only */
#endif

static int32_t check_vec(const ph15_real v[3], ph15_real limit, int32_t nonfinite,
                         int32_t range) {
    int i;
    if (!ph15_finite3(v)) {
        return nonfinite;
    }
    for (i = 0; i < 3; ++i) {
        if (PH15_FABS(v[i]) > limit) {
            return range;
        }
    }
    return PH15_CAUSE_NONE;
}

/* The ordered checks: which cause a sample that failed usable() has (the first wins). */
static int32_t diagnose(const ph15_params *p, const ph15_state *s, const ph15_input *in) {
    const ph15_config *cfg = &p->cfg;
    const int32_t id_step = (int32_t)(in->sample_id - s->last_id); /* wrap-around safe */
    ph15_real dt_total;
    int i;
    int32_t cause;
    if (!in->device_ok) {
        return PH15_CAUSE_DEVICE;
    }
    if (!ph15_finite(in->dt) || in->dt < cfg->dt_min || in->dt > cfg->dt_max) {
        return PH15_CAUSE_DT;
    }
    if (id_step == 0) {
        return PH15_CAUSE_STALE;
    }
    if (id_step < 0) {
        return PH15_CAUSE_REORDERED;
    }
    if (!ph15_finite3(in->q)) {
        return PH15_CAUSE_Q_NONFINITE;
    }
    for (i = 0; i < 3; ++i) {
        if (in->q[i] < cfg->q_min[i] - cfg->q_plausible_margin ||
            in->q[i] > cfg->q_max[i] + cfg->q_plausible_margin) {
            return PH15_CAUSE_Q_RANGE;
        }
    }
    dt_total = in->dt + s->dt_pending;
    for (i = 0; i < 3; ++i) {
        if (PH15_FABS(in->q[i] - s->q_prev[i]) > cfg->v_max[i] * dt_total + cfg->jump_margin[i]) {
            return PH15_CAUSE_ENCODER_JUMP;
        }
    }
    if (cfg->use_host_qd && in->qd_valid) {
        if (!ph15_finite3(in->qd)) {
            return PH15_CAUSE_QD_NONFINITE;
        }
        for (i = 0; i < 3; ++i) {
            if (PH15_FABS(in->qd[i]) > cfg->v_max[i]) {
                return PH15_CAUSE_QD_RANGE;
            }
        }
    }
    if (cfg->reference == PH15_REF_INPUT) {
        cause = check_vec(in->x_d, cfg->ref_pos_limit, PH15_CAUSE_REF_NONFINITE,
                          PH15_CAUSE_REF_RANGE);
        if (cause == PH15_CAUSE_NONE && cfg->law != PH15_LAW_V3) {
            cause = check_vec(in->xd_d, cfg->ref_vel_limit, PH15_CAUSE_REF_NONFINITE,
                              PH15_CAUSE_REF_RANGE);
            if (cause == PH15_CAUSE_NONE) {
                cause = check_vec(in->xdd_d, cfg->ref_acc_limit, PH15_CAUSE_REF_NONFINITE,
                                  PH15_CAUSE_REF_RANGE);
            }
        }
        if (cause != PH15_CAUSE_NONE) {
            return cause;
        }
    }
    return PH15_CAUSE_NONE;
}

/* Every condition of diagnose() in one branch-free predicate, for the usual case of a
 * usable sample. Each comparison is false for NaN, and every bound is finite (ph15_init
 * rejects non-finite config values; q_prev is an accepted sample), so a range test also
 * rejects NaN and Inf: usable() is 1 exactly when diagnose() returns PH15_CAUSE_NONE, and
 * the cost of the ordered cause search (about 200 instructions) is paid only by rejected
 * samples. */
static int usable(const ph15_params *p, const ph15_state *s, const ph15_input *in) {
    const ph15_config *cfg = &p->cfg;
    const ph15_real m = cfg->q_plausible_margin;
    const ph15_real dt_total = in->dt + s->dt_pending;
    int ok = (in->device_ok != 0) & (in->dt >= cfg->dt_min) & (in->dt <= cfg->dt_max) &
             ((int32_t)(in->sample_id - s->last_id) > 0);
    int i;
    for (i = 0; i < 3; ++i) {
        ok &= (in->q[i] >= cfg->q_min[i] - m) & (in->q[i] <= cfg->q_max[i] + m) &
              (PH15_FABS(in->q[i] - s->q_prev[i]) <=
               cfg->v_max[i] * dt_total + cfg->jump_margin[i]);
    }
    if (cfg->use_host_qd && in->qd_valid) {
        for (i = 0; i < 3; ++i) {
            ok &= PH15_FABS(in->qd[i]) <= cfg->v_max[i];
        }
    }
    if (cfg->reference == PH15_REF_INPUT) {
        for (i = 0; i < 3; ++i) {
            ok &= PH15_FABS(in->x_d[i]) <= cfg->ref_pos_limit;
        }
        if (cfg->law != PH15_LAW_V3) {
            for (i = 0; i < 3; ++i) {
                ok &= (PH15_FABS(in->xd_d[i]) <= cfg->ref_vel_limit) &
                      (PH15_FABS(in->xdd_d[i]) <= cfg->ref_acc_limit);
            }
        }
    }
    return ok;
}

int32_t ph15_check_input(const ph15_params *p, const ph15_state *s, const ph15_input *in) {
#ifdef PH15_SELFCHECK
    /* test builds (sanitizers, coverage): the ordered diagnosis runs on every sample and
     * must agree with the fast predicate, so every test and the soak check the equivalence
     * the release build relies on */
    const int32_t cause = diagnose(p, s, in);
    if ((cause == PH15_CAUSE_NONE) != (usable(p, s, in) != 0)) {
        abort();
    }
    return cause;
#else
    return usable(p, s, in) ? PH15_CAUSE_NONE : diagnose(p, s, in);
#endif
}

/* Upper and lower walls of one coordinate: a spring-damper that only pushes back into the
 * allowed range, bounded by fmax. pen = lo - v (> 0 below the range) or hi - v (< 0 above
 * it), else 0; the force g = clamp(k pen - d vd, -fmax, fmax) acts only if it has the sign
 * of pen (the damping never pulls a coordinate out of its range; inside, pen = 0 and the
 * force is 0). This equals clamp(k pen - d vd, 0, fmax) below the range and
 * clamp(., -fmax, 0) above it, with one select instead of two. Branch-free min/max form:
 * the cost does not depend on whether a wall is touched. *depth accumulates the
 * penetration (> 0: some wall of the group acts). Inputs are finite here (validated q,
 * finite model; the step's numeric check covers x). */
static inline ph15_real wall(ph15_real v, ph15_real vd, ph15_real lo, ph15_real hi,
                             ph15_real k, ph15_real d, ph15_real fmax, ph15_real *depth) {
    const ph15_real under = ph15_max(lo - v, PH15_R(0.0));
    const ph15_real over = ph15_max(v - hi, PH15_R(0.0));
    const ph15_real pen = under - over;
    const ph15_real g = ph15_min(ph15_max(k * pen - d * vd, -fmax), fmax);
    *depth += under + over;
    return g * pen > PH15_R(0.0) ? g : PH15_R(0.0);
}

/* Speed limit near a coordinate's limits (reliability.md (b) row 9; libfranka limits the
 * commanded joint velocity by v_max(q) the same way): moving toward the limit ahead at
 * distance d, the coordinate can still stop with deceleration a if |vd| <= sqrt(2 a d);
 * any excess is braked by gain * excess, bounded by fmax, against the motion. Beyond the
 * limit d is 0, so every outward motion is braked (the wall pushes back in as well). One
 * sqrt per coordinate on every cycle: the cost does not depend on the state. *excess_sum
 * accumulates the excess (> 0: braking acts). */
static inline ph15_real brake(ph15_real v, ph15_real vd, ph15_real lo, ph15_real hi,
                              ph15_real a, ph15_real gain, ph15_real fmax,
                              ph15_real *excess_sum) {
    const ph15_real ahead = vd > PH15_R(0.0) ? hi - v : v - lo;
    const ph15_real v_allow = PH15_SQRT(PH15_R(2.0) * a * ph15_max(ahead, PH15_R(0.0)));
    const ph15_real excess = ph15_max(PH15_FABS(vd) - v_allow, PH15_R(0.0));
    *excess_sum += excess;
    /* against the motion; f >= 0, and f = 0 when vd = 0 (excess = 0) */
    return PH15_COPYSIGN(ph15_min(gain * excess, fmax), -vd);
}

void ph15_walls(const ph15_params *p, const ph15_model_terms *m, const ph15_real q[3],
                const ph15_real qd[3], const ph15_real xd[3], ph15_real tau[3],
                uint32_t *flags) {
    const ph15_config *cfg = &p->cfg;
    const ph15_real jk = cfg->joint_wall_k, jd = cfg->joint_wall_d;
    const ph15_real jmax = cfg->joint_wall_tau_max;
    const ph15_real ba = cfg->joint_brake_acc, bd = cfg->joint_brake_d;
    ph15_real joint = PH15_R(0.0), ws = PH15_R(0.0), fast = PH15_R(0.0);
    ph15_real F[3], tw[3], wc;
    int i;
    for (i = 0; i < 3; ++i) {
        tau[i] += wall(q[i], qd[i], cfg->q_min[i], cfg->q_max[i], jk, jd, jmax, &joint) +
                  brake(q[i], qd[i], cfg->q_min[i], cfg->q_max[i], ba, bd, jmax, &fast);
    }
    /* parallelogram coupling c = q3 - q2, generalised force along dc/dq = (0, -1, 1) */
    {
        const ph15_real c = q[2] - q[1], cd = qd[2] - qd[1];
        wc = wall(c, cd, cfg->coupling_min, cfg->coupling_max, jk, jd, jmax, &joint) +
             brake(c, cd, cfg->coupling_min, cfg->coupling_max, ba, bd, jmax, &fast);
    }
    tau[1] -= wc;
    tau[2] += wc;
    for (i = 0; i < 3; ++i) {
        F[i] = wall(m->x[i], xd[i], cfg->ws_min[i], cfg->ws_max[i], cfg->ws_wall_k,
                    cfg->ws_wall_d, cfg->ws_wall_f_max, &ws);
    }
    ph15_mtv(m->J, F, tw);
    for (i = 0; i < 3; ++i) {
        tau[i] += tw[i];
    }
    *flags |= (joint > PH15_R(0.0) ? PH15_FLAG_JOINT_WALL : 0u) |
              (ws > PH15_R(0.0) ? PH15_FLAG_WORKSPACE : 0u) |
              (fast > PH15_R(0.0) ? PH15_FLAG_SPEED_LIMIT : 0u);
}

/* Motor thermal model (phantom_model.md §5), per joint, temperature rises above ambient:
 *   C_w dT_w/dt = P - (T_w - T_h) / r_wh,   C_h dT_h/dt = (T_w - T_h) / r_wh - T_h / r_ha,
 * C_w = tau_w / r_wh and C_h = tau_h / r_ha (the datasheet's winding and motor time
 * constants read as each node's own RC), P = motor_r i^2 with i = tau / (gear_ratio kt)
 * for the torque tau_prev that was output at the previous call and acted over dt (zero-
 * order hold, as the amplifiers do). Forward Euler over dt (ph15_config_validate bounds
 * dt_stall_max against the time constants: factors <= 0.1, so the rises stay >= 0).
 * Then the foldback: the limit of joint i is tau_max while the winding is at or below
 * thermal_warn_c, tau_cont at thermal_max_c and beyond, linear between. Why it holds the
 * limit: at T_w = max - ambient with the housing no warmer than its equilibrium for that
 * winding, the winding loses (max - ambient) / (r_wh + r_ha) > P_cont (checked by
 * validation), so it cools; the rate limit may keep the torque above a falling limit for
 * a few cycles, but the limit itself moves at most (tau_max - tau_cont) / (max - warn) K^-1
 * times the winding's heating rate. Min/max and selects only: the cost does not depend on
 * the temperatures (bench/runtime_bench.py's spread study). */
void ph15_thermal_update(const ph15_params *p, ph15_state *s, ph15_real dt, uint32_t *flags) {
    const ph15_config *cfg = &p->cfg;
    const ph15_real warn = cfg->thermal_warn_c - cfg->thermal_ambient_c;
    const ph15_real span = cfg->thermal_max_c - cfg->thermal_warn_c;
    ph15_real hot = PH15_R(0.0);
    int i;
    for (i = 0; i < 3; ++i) {
        const ph15_real power = p->thermal_p_coef[i] * s->tau_prev[i] * s->tau_prev[i];
        const ph15_real flow = (s->T_w[i] - s->T_h[i]) / cfg->thermal_r_wh;
        const ph15_real out = s->T_h[i] / cfg->thermal_r_ha;
        ph15_real frac;
        s->T_w[i] += dt * p->thermal_cw_inv * (power - flow);
        s->T_h[i] += dt * p->thermal_ch_inv * (flow - out);
        frac = ph15_clamp((s->T_w[i] - warn) / span, PH15_R(0.0), PH15_R(1.0));
        /* exactly tau_max below the warning (0 * x = 0), at least tau_cont at the limit
         * (rounding may leave it an ulp above) */
        s->tau_lim[i] = ph15_max(cfg->tau_max[i] - frac * (cfg->tau_max[i] - cfg->tau_cont[i]),
                                 cfg->tau_cont[i]);
        hot += frac;
    }
    *flags |= hot > PH15_R(0.0) ? PH15_FLAG_THERMAL : 0u;
}

/* A temperature rise above ambient [K] the thermal model can hold: finite, >= 0 and at most
 * ten times the winding's allowed rise (far beyond any motor that still works). The rule
 * of a kept state (ph15_thermal_carry) and of a value seeded with ph15_thermal_set. */
int ph15_thermal_rise_plausible(const ph15_config *cfg, ph15_real rise) {
    return rise >= PH15_R(0.0) &&
           rise <= PH15_R(10.0) * (cfg->thermal_max_c - cfg->thermal_ambient_c);
}

/* The state's rises are above the ambient they were taken at (T_ambient_ref): shifted to
 * cfg's ambient so the absolute temperatures stay (a new thermal_ambient_c does not cool
 * the motors); a rise the shift takes below 0 is the new ambient. A joint whose stored
 * values (or the reference) are not plausible gets the hottest state the foldback's
 * invariant allows: the winding at the limit, the housing at its equilibrium for it; the
 * foldback then starts at tau_cont and the model cools from there. */
void ph15_thermal_carry(const ph15_config *cfg, const ph15_state *s, ph15_real Tw[3],
                        ph15_real Th[3]) {
    const ph15_real shift = s->T_ambient_ref - cfg->thermal_ambient_c;
    const ph15_real lim = cfg->thermal_max_c - cfg->thermal_ambient_c;
    int i;
    for (i = 0; i < 3; ++i) {
        const ph15_real w = s->T_w[i], h = s->T_h[i];
        /* plausible as kept, and still plausible shifted (max: finite here, no NaN) */
        const int ok = ph15_finite(shift) && ph15_thermal_rise_plausible(cfg, w) &&
                       ph15_thermal_rise_plausible(cfg, h) &&
                       ph15_thermal_rise_plausible(cfg, ph15_max(w + shift, PH15_R(0.0))) &&
                       ph15_thermal_rise_plausible(cfg, ph15_max(h + shift, PH15_R(0.0)));
        Tw[i] = ok ? ph15_max(w + shift, PH15_R(0.0)) : lim;
        Th[i] = ok ? ph15_max(h + shift, PH15_R(0.0))
                   : lim * cfg->thermal_r_ha / (cfg->thermal_r_wh + cfg->thermal_r_ha);
    }
}

void ph15_limit_torque(const ph15_params *p, const ph15_real tau_prev[3], ph15_real dt,
                       const ph15_real tau_lim[3], ph15_real tau[3], uint32_t *flags) {
    const ph15_config *cfg = &p->cfg;
    ph15_real scale = PH15_R(1.0);
    int i;
    /* per-joint limits (tau_max, or less under the thermal foldback) by scaling the whole
     * vector: the direction is preserved (sawSensablePhantom scales the Cartesian force by
     * its norm the same way) */
    for (i = 0; i < 3; ++i) {
        const ph15_real a = PH15_FABS(tau[i]);
        if (a > tau_lim[i]) {
            scale = ph15_min(scale, tau_lim[i] / a);
        }
    }
    if (scale < PH15_R(1.0)) {
        *flags |= PH15_FLAG_SATURATED;
        for (i = 0; i < 3; ++i) {
            tau[i] = ph15_clamp(tau[i] * scale, -tau_lim[i], tau_lim[i]);
        }
    }
    for (i = 0; i < 3; ++i) {
        const ph15_real step = cfg->dtau_max[i] * dt;
        const ph15_real lo = tau_prev[i] - step;
        const ph15_real hi = tau_prev[i] + step;
        if (tau[i] < lo || tau[i] > hi) {
            *flags |= PH15_FLAG_RATE_LIMITED;
            tau[i] = ph15_clamp(tau[i], lo, hi);
        }
    }
}

void ph15_record_push(ph15_state *s, const ph15_input *in, int32_t status, int32_t cause,
                      uint32_t flags, const ph15_real tau[3], const ph15_real tau_ndob[3]) {
    ph15_record *r;
    if (s->record_frozen) {
        return;
    }
    r = &s->record[s->record_head];
    r->sample_id = in->sample_id;
    r->status = status;
    r->cause = cause;
    r->flags = flags;
    r->dt = in->dt;
    ph15_copy3(in->q, r->q);
    ph15_copy3(tau, r->tau);
    ph15_copy3(tau_ndob, r->tau_ndob);
    /* no modulo: a division (or its multiply-shift) per cycle for a wrap once in 50 */
    s->record_head = s->record_head + 1 == PH15_RECORD_LEN ? 0 : s->record_head + 1;
    if (s->record_count < PH15_RECORD_LEN) {
        s->record_count += 1;
    }
}

int32_t ph15_record_copy(const ph15_state *s, ph15_record *out, int32_t max) {
    int32_t n, start, i;
    if (s == NULL || out == NULL || max <= 0) {
        return 0;
    }
    n = s->record_count < max ? s->record_count : max;
    /* oldest first: the newest n entries end just before record_head */
    start = (s->record_head - n + PH15_RECORD_LEN) % PH15_RECORD_LEN;
    for (i = 0; i < n; ++i) {
        out[i] = s->record[(start + i) % PH15_RECORD_LEN];
    }
    return n;
}
