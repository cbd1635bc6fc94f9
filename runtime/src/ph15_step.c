/*
 * ph15_step.c - one servo cycle: validate, sense, evaluate the model, impedance law,
 * observer, compensation, walls, limits; or reject the sample; or run the latched fault's
 * safe reaction. Also reset and mode requests.
 *
 * Reactions (reliability.md (b)): R-REJECT holds the previous torque for at most
 * max_*_cycles consecutive bad samples; beyond that, or on a device error, a numeric
 * failure or a frozen encoder, the fault latches (first cause wins) and the configured
 * reaction runs: RAMP (torque to zero at the rate limit) or HOLD (gravity compensation of
 * the last valid state plus joint damping, rate limited). Only ph15_reset() clears it.
 */
#include <string.h>

#include "ph15_internal.h"

static int params_ok(const ph15_params *p) { return p != NULL && p->magic == PH15_PARAMS_MAGIC; }

static void latch(ph15_state *s, int32_t cause) {
    if (s->fault == PH15_CAUSE_NONE) {
        s->fault = cause;
    }
}

static int is_reference_cause(int32_t cause) {
    return cause == PH15_CAUSE_REF_NONFINITE || cause == PH15_CAUSE_REF_RANGE;
}

int32_t ph15_fault_reaction_of(const ph15_config *cfg, int32_t cause) {
    if (cfg == NULL) {
        return -1;
    }
    if (cause == PH15_CAUSE_DEVICE) {
        return PH15_REACT_RAMP; /* the device may not execute a hold correctly */
    }
    return is_reference_cause(cause) ? cfg->ref_fault_reaction : cfg->fault_reaction;
}

static void fill_common(const ph15_state *s, ph15_output *out) {
    out->ndob_mode = s->mode_active;
    out->fault = s->fault;
    out->cycles = s->cycles;
    out->rejected = s->rejected;
    out->dt_rejected = s->dt_rejected;
    out->skipped_ids = s->skipped_ids;
    out->time = s->time;
}

/* Velocity used this cycle: the host's, or a first-order low-pass of the backward
 * difference (cutoff qd_filter_cutoff_hz; see ph15_config_default for the default). */
static void velocity(const ph15_params *p, ph15_state *s, const ph15_input *in,
                     ph15_real dt_total, ph15_real qd[3], uint32_t *flags) {
    int i;
    if (p->cfg.use_host_qd && in->qd_valid) {
        ph15_copy3(in->qd, qd);
        ph15_copy3(in->qd, s->qd_filt);
        return;
    }
    {
        const ph15_real alpha = dt_total / (p->qd_filter_tau + dt_total);
        for (i = 0; i < 3; ++i) {
            const ph15_real raw = (in->q[i] - s->q_prev[i]) / dt_total;
            s->qd_filt[i] += alpha * (raw - s->qd_filt[i]);
            qd[i] = s->qd_filt[i];
        }
        *flags |= PH15_FLAG_QD_FILTERED;
    }
}

/* The time a sample that is not used (rejected, or unusable while a fault is latched) is
 * credited with: the held torque acted until the next sample, so this joins the next
 * accepted interval (dt_pending). Its own dt when finite and in (0, dt_stall_max]: up to
 * dt_max a plausible period, beyond it the measured time of a host stall (when a stall
 * was credited as one period, the next sample saw the arm's motion over the stall as if in
 * ~2 ms: a velocity estimate 15-50x too large and a spurious encoder_jump latch,
 * soak/RESULTS.md). A non-finite, non-positive or longer dt is unknown time: the nominal
 * period. */
static ph15_real held_interval(const ph15_config *cfg, ph15_real dt) {
    return (ph15_finite(dt) && dt > PH15_R(0.0) && dt <= cfg->dt_stall_max) ? dt
                                                                              : cfg->dt_nominal;
}

/* The latched fault's reaction. valid: this cycle's sample passed the checks. */
PH15_NOINLINE static ph15_status fault_reaction(const ph15_params *p, ph15_state *s,
                                                const ph15_input *in, int valid,
                                                uint32_t flags_in, ph15_output *out) {
    const ph15_config *cfg = &p->cfg;
    /* this sample's interval: its dt when valid, else the rule reject() applies to held
     * time (a stall while faulted is credited as the time it took) */
    const ph15_real dt_in = valid ? in->dt : held_interval(cfg, in->dt);
    /* time since the last accepted q (velocity, jump check); the torque may have changed in
     * the previous call, so the rate limit gets only this sample's interval (fuzz/RESULTS.md
     * finding F1: crediting dt_pending there too counted held time twice) */
    const ph15_real dt = dt_in + s->dt_pending;
    ph15_real target[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
    ph15_real qd[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
    ph15_real tau[3];
    uint32_t flags = flags_in; /* the thermal model's (step_impl) */
    int hold, i;
    /* a device error always ramps (the device cannot be trusted to execute a hold), also
     * one that arrives after another cause latched a HOLD: sticky until ph15_reset(), the
     * first cause stays the fault's (reliability.md row 14) */
    if (in->device_ok == 0) {
        s->ramp_forced = 1;
    }
    if (s->ramp_forced) {
        flags |= PH15_FLAG_RAMP_FORCED;
    }
    hold = !s->ramp_forced && ph15_fault_reaction_of(cfg, s->fault) == PH15_REACT_HOLD;
    if (valid) {
        velocity(p, s, in, dt, qd, &flags);
        if (!ph15_finite3(qd)) {
            /* the numeric fault may have come from the filter state: a non-finite velocity
             * must not reach the HOLD torque (nor the output); restart the filter at 0 */
            for (i = 0; i < 3; ++i) {
                qd[i] = PH15_R(0.0);
                s->qd_filt[i] = PH15_R(0.0);
            }
        }
        s->dt_pending = PH15_R(0.0);
        if (hold) {
            ph15_real g_model[3]; /* gravity only: the other outputs are not computed */
            (void)PH15_GEN_DYNAMICS(in->q, qd, p->pi_model, NULL, NULL, NULL, NULL, NULL,
                                    g_model);
            for (i = 0; i < 3; ++i) {
                const ph15_real g = cfg->gravity_off ? PH15_R(0.0) : g_model[i];
                if (ph15_finite(g)) {
                    s->g_hold[i] = g;
                }
            }
        }
        ph15_copy3(in->q, s->q_prev);
        s->last_id = in->sample_id;
    } else {
        s->dt_pending += dt_in;
    }
    if (hold) {
        for (i = 0; i < 3; ++i) {
            target[i] = s->g_hold[i] - cfg->hold_damping[i] * qd[i];
            if (!ph15_finite(target[i])) {
                /* the damping term overflowed (a huge hold_damping is a valid config): an
                 * infinite target would come out of ph15_limit_torque as Inf * 0 = NaN.
                 * Hold gravity alone (or nothing). Reproducer: fuzz/findings/F2_*.bin */
                target[i] = ph15_finite(s->g_hold[i]) ? s->g_hold[i] : PH15_R(0.0);
            }
        }
    }
    ph15_copy3(target, tau);
    /* a stall's credited time is no licence for a larger step: at most dt_rate_cap */
    ph15_limit_torque(p, s->tau_prev, ph15_min(dt_in, p->dt_rate_cap), s->tau_lim, tau, &flags);
    ph15_copy3(tau, s->tau_prev);
    memset(out, 0, sizeof(*out));
    ph15_copy3(tau, out->tau);
    ph15_copy3(qd, out->qd);
    out->flags = flags;
    fill_common(s, out);
    ph15_record_push(s, in, PH15_FAULTED, s->fault, flags, tau, s->tau_ndob_last);
    return PH15_FAULTED;
}

/* The cycle in which a fault latches: run the reaction (whose record entry is this
 * faulting cycle: status PH15_FAULTED, the cause, the torque actually output), then freeze
 * the record so it keeps the PH15_RECORD_LEN cycles that led to the fault. */
static ph15_status latched_reaction(const ph15_params *p, ph15_state *s, const ph15_input *in,
                                    int valid, uint32_t flags, ph15_output *out) {
    const ph15_status st = fault_reaction(p, s, in, valid, flags, out);
    s->record_frozen = 1;
    return st;
}

static ph15_status reject(const ph15_params *p, ph15_state *s, const ph15_input *in,
                          int32_t cause, uint32_t flags, ph15_output *out) {
    const ph15_config *cfg = &p->cfg;
    int32_t *run;
    int32_t limit;
    s->rejected += 1u;
    if (cause == PH15_CAUSE_DT) {
        s->dt_rejected += 1u;
        run = &s->dt_run;
        limit = cfg->max_dt_cycles;
    } else if (cause == PH15_CAUSE_STALE || cause == PH15_CAUSE_REORDERED) {
        run = &s->stale_run;
        limit = cfg->max_stale_cycles;
    } else {
        run = &s->invalid_run;
        limit = cfg->max_invalid_cycles;
    }
    *run += 1;
    if (*run > limit) {
        latch(s, cause);
        /* a reference fault leaves the state usable: q, qd and dt passed their checks */
        return latched_reaction(p, s, in, is_reference_cause(cause), flags, out);
    }
    /* the held torque keeps acting: its time joins the next accepted interval */
    s->dt_pending += held_interval(cfg, in->dt);
    memset(out, 0, sizeof(*out));
    ph15_copy3(s->tau_prev, out->tau);
    out->reject_cause = cause;
    out->flags = flags;
    fill_common(s, out);
    ph15_record_push(s, in, PH15_REJECTED, cause, flags, s->tau_prev, s->tau_ndob_last);
    return PH15_REJECTED;
}

/* 0 * v is +-0 for finite v and NaN for NaN or Inf: the sum over a set of values is finite
 * exactly when every value is (one isfinite instead of one per value; -O2 without
 * -ffast-math keeps the multiplications, and test_canary proves the build has no
 * -ffast-math). */
static ph15_real nonfinite_probe3(const ph15_real v[3]) {
    return PH15_R(0.0) * v[0] + PH15_R(0.0) * v[1] + PH15_R(0.0) * v[2];
}

/* The accepted-sample path. Results go straight into out (no second copy); returns
 * PH15_CAUSE_NONE, or the cause of a fault it detected (the caller runs the reaction, so
 * the fault path's stack frame is not stacked on this one). */
PH15_NOINLINE static int32_t run_cycle(const ph15_params *p, ph15_state *s,
                                       const ph15_input *in, uint32_t flags_in,
                                       ph15_output *out) {
    const ph15_config *cfg = &p->cfg;
    ph15_model_terms *const m = &s->model; /* work memory in the state, not the stack */
    ph15_real *const Jinv = s->Jinv;
    ph15_real tau[3];
    ph15_real dt, net, probe, time_old, comp_old;
    uint32_t flags = flags_in; /* the thermal model's (step_impl) */
    const int32_t id_step = (int32_t)(in->sample_id - s->last_id);
    int damped, frozen, i;

    if (id_step > 1) {
        flags |= PH15_FLAG_SAMPLE_GAP;
        s->skipped_ids += (uint32_t)(id_step - 1);
    }
    dt = in->dt + s->dt_pending;
    velocity(p, s, in, dt, out->qd, &flags);
    time_old = s->time;
    comp_old = s->time_comp;
    {
        /* compensated (Kahan) sum: a float build keeps the time since reset exact to about
         * one ulp instead of drifting by 0.17 s after 160 s (firmware/README.md) */
        const ph15_real y = dt - s->time_comp;
        const ph15_real t = s->time + y;
        s->time_comp = (t - s->time) - y;
        s->time = t;
    }

    ph15_model_eval(p, in->q, out->qd, m);
    out->det_J = ph15_det3(m->J);
    damped = ph15_jacobian_inverse(p, m->J, out->det_J, Jinv);
    if (damped) {
        flags |= PH15_FLAG_DLS | PH15_FLAG_FHAT_INVALID;
    }
    ph15_mv(m->J, out->qd, out->xd);
    ph15_reference_eval(p, s, in, dt, out->x_d, out->xd_d, out->xdd_d);
    ph15_law_eval(p, m, Jinv, out->qd, out->xd, out->x_d, out->xd_d, out->xdd_d,
                  out->tau_imp);

    if (s->dt_cached < PH15_R(0.0)) {
        /* first sample after reset (not s->cycles == 0: that counter wraps after 2^32
         * cycles, 49.7 days): no previous interval; the estimate z + Y qd starts at 0
         * (z = -Y qd), and this cycle's update, with u_prev = 0, then gives
         * tau_NDOB = (1 - e^{-L dt}) Y qd (ZOH; an audit measured 1.83e-4 N m at 2 rad/s) */
        for (i = 0; i < 3; ++i) {
            s->z[i] = -cfg->ndob_Y[i] * out->qd[i];
        }
    }
    ph15_ndob_update(p, s, dt, out->qd, out->tau_ndob);
    ph15_mtv(Jinv, out->tau_ndob, out->f_hat); /* f_hat = J^-T tau_NDOB */
    ph15_compensation(p, s, dt, m->J, out->tau_ndob, out->f_hat, !damped, out->tau_comp,
                      &flags);

    for (i = 0; i < 3; ++i) {
        tau[i] = out->tau_imp[i] - out->tau_comp[i];
    }
    ph15_walls(p, m, in->q, out->qd, out->xd, tau, &flags);

    /* Frozen encoder: q bit-identical while the impedance law itself (the torque beyond
     * gravity and beyond the disturbance compensation) pushes with more than frozen_tau.
     * A load carried by the NDOB or a tool at rest is not such a torque: a robot at rest
     * reads a constant q legitimately. Limits: a frozen encoder on a robot that should
     * stay still is not detectable without a second sensor (reliability.md). */
    frozen = (in->q[0] == s->q_prev[0]) & (in->q[1] == s->q_prev[1]) &
             (in->q[2] == s->q_prev[2]);
    net = PH15_R(0.0);
    for (i = 0; i < 3; ++i) {
        const ph15_real g = cfg->gravity_off ? PH15_R(0.0) : m->g[i];
        net = ph15_max(net, PH15_FABS(s->tau_prev[i] - g + s->comp_prev[i]));
    }
    s->frozen_t = (frozen && net > cfg->frozen_tau) ? s->frozen_t + dt : PH15_R(0.0);

    /* tau, the estimate, gravity (HOLD), f_hat (detector) and x (walls) must be finite */
    probe = nonfinite_probe3(tau) + nonfinite_probe3(out->tau_ndob) + nonfinite_probe3(m->g) +
            nonfinite_probe3(out->f_hat) + nonfinite_probe3(m->x);
    if (!ph15_finite(probe) || s->frozen_t > cfg->frozen_time) {
        s->time = time_old; /* the faulting sample is not an accepted cycle */
        s->time_comp = comp_old;
        return ph15_finite(probe) ? PH15_CAUSE_ENCODER_FROZEN : PH15_CAUSE_NUMERIC;
    }

    /* the true interval above, but at most dt_rate_cap for the rate limit (ph15_params) */
    ph15_limit_torque(p, s->tau_prev, ph15_min(dt, p->dt_rate_cap), s->tau_lim, tau, &flags);
    ph15_ndob_input(p, s, m, out->qd, tau);
    for (i = 0; i < 3; ++i) {
        s->g_hold[i] = cfg->gravity_off ? PH15_R(0.0) : m->g[i];
    }
    ph15_copy3(tau, s->tau_prev);
    ph15_copy3(out->tau_ndob, s->tau_ndob_last);
    ph15_copy3(in->q, s->q_prev);
    s->last_id = in->sample_id;
    s->dt_pending = PH15_R(0.0);
    s->cycles += 1u;
    s->invalid_run = 0;
    s->stale_run = 0;
    s->dt_run = 0;

    ph15_copy3(tau, out->tau);
    ph15_copy3(m->x, out->x);
    out->flags = flags;
    out->reject_cause = PH15_CAUSE_NONE;
    fill_common(s, out);
    ph15_record_push(s, in, PH15_OK, PH15_CAUSE_NONE, flags, tau, out->tau_ndob);
    return PH15_CAUSE_NONE;
}

/* The thermal model's outputs of this call (every path fills out first). */
static ph15_status thermal_out(const ph15_params *p, const ph15_state *s, ph15_status st,
                               ph15_output *out) {
    int i;
    for (i = 0; i < 3; ++i) {
        out->T_winding[i] = p->cfg.thermal_ambient_c + s->T_w[i];
        out->tau_limit[i] = s->tau_lim[i];
    }
    return st;
}

static ph15_status step_impl(const ph15_params *p, ph15_state *s, const ph15_input *in,
                             ph15_output *out) {
    int32_t cause = ph15_check_input(p, s, in);
    uint32_t flags = 0u;
    /* the torque of the previous call heated the windings over this sample's interval:
     * in->dt, or the time reject() credits to a held torque when in->dt is not plausible
     * (every path, faulted ones too); the limits of this cycle follow */
    ph15_thermal_update(p, s, held_interval(&p->cfg, in->dt), &flags);
    if (s->fault != PH15_CAUSE_NONE) {
        /* the reaction may use this sample's state (velocity for the HOLD damping, gravity
         * at q) when the state passed its checks: every check but the reference ones
         * (which come last in ph15_check_input's order) */
        return thermal_out(p, s,
                           fault_reaction(p, s, in,
                                          cause == PH15_CAUSE_NONE || is_reference_cause(cause),
                                          flags, out),
                           out);
    }
    if (cause == PH15_CAUSE_NONE) {
        cause = run_cycle(p, s, in, flags, out);
        if (cause == PH15_CAUSE_NONE) {
            return thermal_out(p, s, PH15_OK, out);
        }
        /* a fault found in the cycle (run_cycle took back the time it had advanced) */
    } else if (cause != PH15_CAUSE_DEVICE) {
        return thermal_out(p, s, reject(p, s, in, cause, flags, out), out);
    }
    latch(s, cause);
    return thermal_out(p, s, latched_reaction(p, s, in, 0, flags, out), out);
}

ph15_status ph15_step_pure(const ph15_params *params, const ph15_state *s_in,
                           const ph15_input *in, ph15_state *s_out, ph15_output *out) {
    if (params == NULL || s_in == NULL || in == NULL || s_out == NULL || out == NULL) {
        return PH15_ERR_NULL;
    }
    if (!params_ok(params) || s_in->magic != PH15_STATE_MAGIC) {
        return PH15_ERR_STATE;
    }
    if (s_out != s_in) {
        memcpy(s_out, s_in, sizeof(*s_out));
    }
    return step_impl(params, s_out, in, out);
}

ph15_status ph15_step(ph15_controller *c, const ph15_input *in, ph15_output *out) {
    if (c == NULL || in == NULL || out == NULL) {
        return PH15_ERR_NULL;
    }
    if (!params_ok(&c->params) || c->state.magic != PH15_STATE_MAGIC) {
        return PH15_ERR_STATE;
    }
    return step_impl(&c->params, &c->state, in, out);
}

ph15_status ph15_reset_pure(const ph15_params *params, const ph15_real q[3],
                            uint32_t sample_id, ph15_state *s) {
    const ph15_config *cfg;
    ph15_model_terms m;
    const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
    ph15_real Tw[3], Th[3];
    uint32_t flags = 0u;
    int i;
    if (params == NULL || q == NULL || s == NULL) {
        return PH15_ERR_NULL;
    }
    if (!params_ok(params)) {
        return PH15_ERR_STATE;
    }
    cfg = &params->cfg;
    if (!ph15_finite3(q)) {
        return PH15_ERR_ARG;
    }
    for (i = 0; i < 3; ++i) {
        if (q[i] < cfg->q_min[i] - cfg->q_plausible_margin ||
            q[i] > cfg->q_max[i] + cfg->q_plausible_margin) {
            return PH15_ERR_ARG;
        }
    }
    /* the motors do not cool because the controller restarts: a state that held a thermal
     * model keeps it (ph15_thermal_carry: shifted to this config's ambient, a corrupt
     * value replaced by the hottest state the foldback allows) */
    if (s->thermal_magic == PH15_THERMAL_MAGIC) {
        ph15_thermal_carry(cfg, s, Tw, Th);
    } else {
        for (i = 0; i < 3; ++i) {
            Tw[i] = PH15_R(0.0);
            Th[i] = PH15_R(0.0);
        }
    }
    memset(s, 0, sizeof(*s));
    ph15_model_eval(params, q, zero, &m);
    s->last_id = sample_id;
    s->mode_request = cfg->ndob_mode;
    /* AUTO starts ONLINE while its detector settles; OFFLINE has no estimate to hold yet:
     * ONLINE until the observer has settled, then the capture (ph15_compensation) */
    s->mode_active = (cfg->ndob_mode == PH15_NDOB_AUTO || cfg->ndob_mode == PH15_NDOB_OFFLINE)
                         ? PH15_NDOB_ONLINE
                         : cfg->ndob_mode;
    s->offline_capture = cfg->ndob_mode == PH15_NDOB_OFFLINE;
    s->hands_on = cfg->ndob_mode == PH15_NDOB_AUTO ? -1 : 0;
    s->fault = PH15_CAUSE_NONE;
    s->blend_t = cfg->blend_time; /* no blend pending */
    s->dt_cached = PH15_R(-1.0);
    for (i = 0; i < 3; ++i) {
        s->q_prev[i] = q[i];
        s->x_start[i] = m.x[i];
        s->x_filt[i] = m.x[i];
        s->g_hold[i] = cfg->gravity_off ? PH15_R(0.0) : m.g[i];
        s->T_w[i] = Tw[i];
        s->T_h[i] = Th[i];
    }
    s->thermal_magic = PH15_THERMAL_MAGIC;
    s->T_ambient_ref = cfg->thermal_ambient_c;
    ph15_thermal_update(params, s, PH15_R(0.0), &flags); /* the limits; tau_prev is 0 */
    s->magic = PH15_STATE_MAGIC;
    return PH15_OK;
}

ph15_status ph15_reset(ph15_controller *c, const ph15_real q[3], uint32_t sample_id) {
    if (c == NULL) {
        return PH15_ERR_NULL;
    }
    return ph15_reset_pure(&c->params, q, sample_id, &c->state);
}

ph15_status ph15_set_mode_pure(const ph15_params *params, ph15_state *s, int32_t mode) {
    if (params == NULL || s == NULL) {
        return PH15_ERR_NULL;
    }
    if (!params_ok(params) || s->magic != PH15_STATE_MAGIC) {
        return PH15_ERR_STATE;
    }
    if (mode < PH15_NDOB_OFF || mode > PH15_NDOB_AUTO) {
        return PH15_ERR_ARG;
    }
    s->mode_request = mode;
    s->offline_capture = mode == PH15_NDOB_OFFLINE; /* also when OFFLINE: capture anew */
    if (mode == PH15_NDOB_AUTO) {
        /* -1: the detector's baselines follow the estimate for handson_settle before it
         * detects (a static load present at the switch, or still being learnt by the
         * observer, is not a hand) */
        s->hands_on = -1;
        s->dwell = PH15_R(0.0);
    }
    return PH15_OK;
}

ph15_status ph15_set_mode(ph15_controller *c, int32_t mode) {
    if (c == NULL) {
        return PH15_ERR_NULL;
    }
    return ph15_set_mode_pure(&c->params, &c->state, mode);
}

ph15_status ph15_thermal_set_pure(const ph15_params *params, ph15_state *s,
                                  const ph15_real T_winding_c[3],
                                  const ph15_real T_housing_c[3]) {
    const ph15_config *cfg;
    uint32_t flags = 0u;
    int i;
    if (params == NULL || s == NULL || T_winding_c == NULL || T_housing_c == NULL) {
        return PH15_ERR_NULL;
    }
    if (!params_ok(params)) {
        return PH15_ERR_STATE;
    }
    cfg = &params->cfg;
    for (i = 0; i < 3; ++i) {
        /* never clamped: a value outside the model's range is the host's error */
        if (!ph15_thermal_rise_plausible(cfg, T_winding_c[i] - cfg->thermal_ambient_c) ||
            !ph15_thermal_rise_plausible(cfg, T_housing_c[i] - cfg->thermal_ambient_c)) {
            return PH15_ERR_ARG;
        }
    }
    for (i = 0; i < 3; ++i) {
        s->T_w[i] = T_winding_c[i] - cfg->thermal_ambient_c;
        s->T_h[i] = T_housing_c[i] - cfg->thermal_ambient_c;
    }
    s->thermal_magic = PH15_THERMAL_MAGIC;
    s->T_ambient_ref = cfg->thermal_ambient_c;
    ph15_thermal_update(params, s, PH15_R(0.0), &flags); /* the limits at these temperatures */
    return PH15_OK;
}

ph15_status ph15_thermal_set(ph15_controller *c, const ph15_real T_winding_c[3],
                             const ph15_real T_housing_c[3]) {
    if (c == NULL) {
        return PH15_ERR_NULL;
    }
    return ph15_thermal_set_pure(&c->params, &c->state, T_winding_c, T_housing_c);
}
