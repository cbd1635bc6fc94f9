/*
 * fuzz_driver.h - steps one ph15_controller through a sequence of ph15_input records
 * decoded from fuzz bytes, carrying the state across the whole sequence, and checks the
 * runtime's documented output contract after every call (ph15.h):
 *
 *   P1  ph15_step on an initialised and reset controller returns PH15_OK, PH15_REJECTED or
 *       PH15_FAULTED (never a negative status, never a crash or sanitizer report);
 *   P2  for those statuses out->tau is finite and |tau_i| <= tau_max_i;
 *   P3  per-cycle change |tau_i - tau_prev_i| <= dtau_max_i * dt, where dt is the time since
 *       the previous torque change: the sum of the sample intervals of the cycles since then
 *       (each cycle's interval = in.dt when finite and in (0, dt_stall_max], else dt_nominal
 *       - the rule ph15_step.c's reject() applies to the time of a held torque), but at most
 *       dt_max (1 + the largest of max_dt/stale/invalid_cycles): a stall's credited time
 *       allows no larger step than a tolerated run of rejections could before. The same
 *       rule for every status, FAULTED cycles included (fuzz/RESULTS.md, finding F1: the
 *       fault path once credited max(interval, dt_nominal) plus the time held before the
 *       latch, and a lenient default rule kept the fuzz runs on the other properties until
 *       the fix landed; the fix is in ph15_step.c, so the lenient rule is gone);
 *   P4  PH15_REJECTED holds the previous torque bit for bit and names a cause
 *       (out->reject_cause in 1..PH15_CAUSE_COUNT-1); PH15_FAULTED names the latched cause
 *       (out->fault in 1..COUNT-1); PH15_OK has neither;
 *   P5  a stream of only valid samples since the last reset (finite, in range, fresh ids,
 *       dt in [dt_min, dt_max], |dq| <= v_max dt, device ok) never faults, except for the
 *       documented frozen-encoder detection (q bit-identical under torque);
 *   P6  ph15_set_mode returns PH15_OK for the four modes and PH15_ERR_ARG otherwise;
 *       ph15_reset returns PH15_OK for a plausible q;
 *   P7  for those statuses every real of ph15_output is finite, whatever the input held
 *       (an input value the runtime does not validate must reach no output: V3 once
 *       reported a NaN xd_d from a PH15_OK cycle);
 *   P8  the thermal foldback: out->tau_limit_i is the foldback of the reported winding
 *       temperature (computed here: tau_max below thermal_warn_c, tau_cont at and beyond
 *       thermal_max_c, linear between), and |tau_i| is within it, or, when the limit fell
 *       below the previous torque, not larger than |tau_prev_i| (the rate limit walks it
 *       down). An audit's mutant that never folded back passed P1..P7 (P2 bounds only by the
 *       static tau_max); fuzz_step's header bits h5 1..6 seed hot windings to reach it.
 *   P9  a FAULTED cycle whose reaction is RAMP (ph15_fault_reaction_of the fault, or the
 *       flag PH15_FLAG_RAMP_FORCED) never grows |tau_i| nor changes its sign, the latching
 *       cycle included (an audit's mutant that ramped one step past zero passed P1..P8).
 * P4 also requires a FAULTED cycle to name the same cause as the first fault since the last
 * reset (the latched cause is sticky until ph15_reset).
 *
 * Record layout (RANGED, FZ_REC bytes): sel, aux, dt(2), dq(3x2), qd(3x2), x_d(3x2),
 * xd_d(3x2), xdd_d(3x2). sel % 32 picks the kind: 0..15 a valid sample; 16..26 one injected
 * fault (NaN/Inf/out-of-range q, encoder jump, stale id, reordered id, bad dt, device error,
 * bad host qd, bad reference: x_d NaN or out of range, or a NaN/Inf/huge xd_d or xdd_d);
 * 22 a sample-id gap (valid); 27 set_mode; 28 reset; 29 subnormal q offsets (valid); 30 dt
 * at an exact bound (valid); 31 a frozen (bit-identical) q (valid).
 * RAW records are sizeof(ph15_input) bytes copied into the input as they are.
 */
#ifndef PH15_FUZZ_DRIVER_H
#define PH15_FUZZ_DRIVER_H

#include <float.h>

#include "fuzz_common.h"
#include "ph15/ph15.h"

#ifdef PH15_USE_FLOAT
#define FZ_TAU_TOL 2e-6 /* float rounding of tau_prev +- dtau_max dt and of the dt sums */
#define FZ_THERMAL_TOL 1e-4 /* float: T_winding = ambient + rise rounds by ~1e-5 K / K */
#define FZ_REAL_MIN FLT_MIN
#define FZ_REAL_MAX FLT_MAX
#else
#define FZ_TAU_TOL 1e-12
#define FZ_THERMAL_TOL 1e-9
#define FZ_REAL_MIN DBL_MIN
#define FZ_REAL_MAX DBL_MAX
#endif

#define FZ_REC 34
#define FZ_MAX_RECORDS 256

typedef struct fz_drv {
    ph15_controller *c;
    const ph15_config *cfg;
    ph15_real q[3];     /* last q the driver considers the true reading */
    uint32_t id;        /* last id the controller used */
    double tau_prev[3]; /* last torque output (the driver's own copy) */
    double pending;     /* time since the last torque change, without this cycle */
    int valid_stream;   /* only valid samples since the last reset */
    int check_p5;       /* assert P5 (off for fuzzed configurations: see fuzz_init.c) */
    int steps;
    int oks, rejects, faults;
    int32_t fault_cause; /* first fault cause since the last reset (NONE: none yet) */
} fz_drv;

static inline double fz_credit(const ph15_config *cfg, double dt) {
    return (isfinite(dt) && dt > 0.0 && dt <= (double)cfg->dt_stall_max)
               ? dt
               : (double)cfg->dt_nominal;
}

/* P3's cap on the interval of one torque change (computed here from the config, not read
 * from ph15_params.dt_rate_cap) */
static inline double fz_rate_cap(const ph15_config *cfg) {
    int32_t run = cfg->max_dt_cycles;
    run = cfg->max_stale_cycles > run ? cfg->max_stale_cycles : run;
    run = cfg->max_invalid_cycles > run ? cfg->max_invalid_cycles : run;
    return (double)cfg->dt_max * (1.0 + (double)run);
}

static inline void fz_drv_reset_oracle(fz_drv *d) {
    d->tau_prev[0] = d->tau_prev[1] = d->tau_prev[2] = 0.0;
    d->pending = 0.0;
    d->valid_stream = 1;
    d->fault_cause = PH15_CAUSE_NONE;
}

/* P8's oracle: the foldback of a winding at T [degC] (ph15_safety.c's rule, written here) */
static inline double fz_foldback(const ph15_config *cfg, int i, double T) {
    const double warn = (double)cfg->thermal_warn_c, max = (double)cfg->thermal_max_c;
    double frac = (T - warn) / (max - warn);
    double lim;
    frac = frac < 0.0 ? 0.0 : (frac > 1.0 ? 1.0 : frac);
    lim = (double)cfg->tau_max[i] - frac * (double)(cfg->tau_max[i] - cfg->tau_cont[i]);
    return lim > (double)cfg->tau_cont[i] ? lim : (double)cfg->tau_cont[i];
}

/* check P1..P5 and P7 for one ph15_step result */
static inline void fz_check_step(fz_drv *d, const ph15_input *in, ph15_status st,
                                 const ph15_output *out, int valid_kind, int kind) {
    const ph15_config *cfg = d->cfg;
    const double credit = d->pending + fz_credit(cfg, (double)in->dt);
    int i;
    FZ_CHECK(st == PH15_OK || st == PH15_REJECTED || st == PH15_FAULTED,
             "step %d (kind %d): status %d", d->steps, kind, (int)st);
    for (i = 0; i < 3; ++i) {
        const double t = (double)out->tau[i];
        const double lim = (double)cfg->tau_max[i];
        FZ_CHECK(isfinite(t), "step %d (kind %d, %s): tau[%d] = %g not finite", d->steps, kind,
                 ph15_status_name(st), i, t);
        FZ_CHECK(fabs(t) <= lim * (1.0 + FZ_TAU_TOL) + FZ_TAU_TOL,
                 "step %d (kind %d, %s): |tau[%d]| = %.17g > tau_max %.17g", d->steps, kind,
                 ph15_status_name(st), i, t, lim);
    }
    for (i = 0; i < 3; ++i) { /* P8 */
        const double lim = (double)out->tau_limit[i];
        const double want = fz_foldback(cfg, i, (double)out->T_winding[i]);
        const double t = fabs((double)out->tau[i]);
        FZ_CHECK(fabs(lim - want) <= FZ_THERMAL_TOL * (double)cfg->tau_max[i],
                 "step %d (kind %d, %s): tau_limit[%d] = %.17g, the foldback of T_winding "
                 "%.9g degC is %.17g", d->steps, kind, ph15_status_name(st), i, lim,
                 (double)out->T_winding[i], want);
        FZ_CHECK(t <= lim * (1.0 + FZ_TAU_TOL) + FZ_TAU_TOL ||
                     t <= fabs(d->tau_prev[i]) * (1.0 + FZ_TAU_TOL) + FZ_TAU_TOL,
                 "step %d (kind %d, %s): |tau[%d]| = %.17g above the folded-back limit %.17g "
                 "and above |tau_prev| %.17g", d->steps, kind, ph15_status_name(st), i, t, lim,
                 fabs(d->tau_prev[i]));
    }
    {
        /* P7: the reals of ph15_output are its leading members, up to flags */
        const ph15_real *r = (const ph15_real *)(const void *)out;
        const size_t n = offsetof(ph15_output, flags) / sizeof(ph15_real);
        size_t k;
        for (k = 0; k < n; ++k) {
            FZ_CHECK(isfinite(r[k]), "step %d (kind %d, %s): output real #%u = %g not finite",
                     d->steps, kind, ph15_status_name(st), (unsigned)k, (double)r[k]);
        }
    }
    if (st == PH15_REJECTED) {
        FZ_CHECK(out->reject_cause > PH15_CAUSE_NONE && out->reject_cause < PH15_CAUSE_COUNT,
                 "step %d: REJECTED with cause %d", d->steps, (int)out->reject_cause);
        for (i = 0; i < 3; ++i) {
            FZ_CHECK(out->tau[i] == (ph15_real)d->tau_prev[i],
                     "step %d: REJECTED did not hold tau[%d]: %.17g -> %.17g", d->steps, i,
                     d->tau_prev[i], (double)out->tau[i]);
        }
        d->pending = credit;
        d->rejects += 1;
    } else {
        const double cap = fz_rate_cap(cfg);
        const double allowed = credit < cap ? credit : cap;
        for (i = 0; i < 3; ++i) {
            const double step = (double)cfg->dtau_max[i] * allowed;
            const double dtau = fabs((double)out->tau[i] - d->tau_prev[i]);
            FZ_CHECK(dtau <= step * (1.0 + 1e-9) + FZ_TAU_TOL * (1.0 + fabs(d->tau_prev[i])),
                     "step %d (kind %d, %s, fault %s): |dtau[%d]| = %.17g > dtau_max dt = "
                     "%.17g (dt since the last change %.17g s, allowed %.17g s, this in.dt %.17g)",
                     d->steps, kind, ph15_status_name(st), ph15_cause_name(out->fault), i,
                     dtau, step, credit, allowed, (double)in->dt);
        }
        if (st == PH15_FAULTED) {
            FZ_CHECK(out->fault > PH15_CAUSE_NONE && out->fault < PH15_CAUSE_COUNT,
                     "step %d: FAULTED with fault %d", d->steps, (int)out->fault);
            if (d->fault_cause == PH15_CAUSE_NONE) {
                d->fault_cause = out->fault;
            }
            FZ_CHECK(out->fault == d->fault_cause,
                     "step %d: FAULTED names %s, but %s latched first since the reset",
                     d->steps, ph15_cause_name(out->fault), ph15_cause_name(d->fault_cause));
            if (ph15_fault_reaction_of(cfg, out->fault) == PH15_REACT_RAMP ||
                (out->flags & PH15_FLAG_RAMP_FORCED) != 0u) { /* P9 */
                for (i = 0; i < 3; ++i) {
                    const double t = (double)out->tau[i], p = d->tau_prev[i];
                    FZ_CHECK(fabs(t) <= fabs(p) * (1.0 + FZ_TAU_TOL) + FZ_TAU_TOL && t * p >= 0.0,
                             "step %d: RAMP (%s) moved tau[%d] from %.17g to %.17g", d->steps,
                             ph15_cause_name(out->fault), i, p, t);
                }
            }
            d->faults += 1;
        } else {
            FZ_CHECK(out->fault == PH15_CAUSE_NONE && out->reject_cause == PH15_CAUSE_NONE,
                     "step %d: OK with fault %d / cause %d", d->steps, (int)out->fault,
                     (int)out->reject_cause);
            d->oks += 1;
        }
        for (i = 0; i < 3; ++i) {
            d->tau_prev[i] = (double)out->tau[i];
        }
        d->pending = 0.0;
    }
    if (!valid_kind) {
        d->valid_stream = 0;
    }
    if (d->check_p5 && d->valid_stream && valid_kind) {
        FZ_CHECK(st == PH15_OK || (st == PH15_FAULTED && out->fault == PH15_CAUSE_ENCODER_FROZEN),
                 "step %d (kind %d): valid sample stream gave %s (reject %s, fault %s)",
                 d->steps, kind, ph15_status_name(st), ph15_cause_name(out->reject_cause),
                 ph15_cause_name(out->fault));
    }
    if (st == PH15_FAULTED) {
        d->valid_stream = 0; /* nothing more is promised until the next reset */
    }
}

static inline ph15_real fz_clampr(ph15_real v, ph15_real lo, ph15_real hi) {
    return v < lo ? lo : (v > hi ? hi : v);
}

static const double k_bad_dt[8] = {0.0, -1.0e-3, 2.0e-3, 10.0e-3, 1.0e300, 4.9e-324, 0.2e-3, 0.0};

/* one ranged record; returns 0 when the input is exhausted */
static inline int fz_drv_ranged(fz_drv *d, fz_reader *r) {
    const ph15_config *cfg = d->cfg;
    ph15_input in;
    ph15_output out;
    ph15_status st;
    uint8_t sel, aux;
    int kind, j, i, valid_kind = 1, ref_rate_only = 0;
    double dt, a;
    if (fz_left(r) < 2) {
        return 0;
    }
    sel = fz_u8(r);
    aux = fz_u8(r);
    kind = sel % 32;
    j = aux % 3;
    memset(&in, 0, sizeof in);
    in.device_ok = 1;
    dt = fz_range16(r, (double)cfg->dt_min, (double)cfg->dt_max);
    in.dt = (ph15_real)dt;
    in.dt = fz_clampr(in.dt, cfg->dt_min, cfg->dt_max);
    if (kind == 30) { /* dt at an exact bound (valid); before q, whose step depends on it */
        in.dt = (aux & 8) ? cfg->dt_min : cfg->dt_max;
        dt = (double)in.dt;
    }
    in.sample_id = d->id + 1u;
    for (i = 0; i < 3; ++i) {
        /* |dq| <= v_max dt (a 1e-6 margin for rounding) */
        const double vm = (double)cfg->v_max[i] * (double)in.dt * (1.0 - 1e-6);
        ph15_real qn = (ph15_real)((double)d->q[i] + fz_sym16(r, vm));
        in.q[i] = fz_clampr(qn, cfg->q_min[i], cfg->q_max[i]);
    }
    in.qd_valid = (aux >> 2) & 1;
    for (i = 0; i < 3; ++i) {
        in.qd[i] = (ph15_real)fz_sym16(r, (double)cfg->v_max[i]);
    }
    for (i = 0; i < 3; ++i) {
        in.x_d[i] = (ph15_real)fz_sym16(r, (double)cfg->ref_pos_limit);
    }
    for (i = 0; i < 3; ++i) {
        in.xd_d[i] = (ph15_real)fz_sym16(r, (double)cfg->ref_vel_limit);
    }
    for (i = 0; i < 3; ++i) {
        in.xdd_d[i] = (ph15_real)fz_sym16(r, (double)cfg->ref_acc_limit);
    }
    switch (kind) {
    case 16: /* NaN / signalling-NaN q */
        in.q[j] = (aux & 8) ? (ph15_real)NAN : (ph15_real)(-(double)NAN);
        valid_kind = 0;
        break;
    case 17:
        in.q[j] = (aux & 8) ? (ph15_real)INFINITY : (ph15_real)-INFINITY;
        valid_kind = 0;
        break;
    case 18: /* beyond limits + plausibility margin */
        a = (double)cfg->q_plausible_margin + 1e-3 + (double)(aux >> 4) * 0.5;
        in.q[j] = (aux & 8) ? (ph15_real)((double)cfg->q_max[j] + a)
                            : (ph15_real)((double)cfg->q_min[j] - a);
        valid_kind = 0;
        break;
    case 19: /* encoder jump: beyond v_max dt_total + margin */
        a = (double)cfg->v_max[j] * (d->pending + dt) * 1.01 + (double)cfg->jump_margin[j] +
            1e-3 * (double)(1 + (aux >> 4));
        in.q[j] = (ph15_real)((double)d->q[j] + ((aux & 8) ? a : -a));
        valid_kind = 0;
        break;
    case 20: /* stale (repeated id) */
        in.sample_id = d->id;
        valid_kind = 0;
        break;
    case 21: /* reordered */
        in.sample_id = d->id - 1u - (uint32_t)(aux >> 3);
        valid_kind = 0;
        break;
    case 22: /* id gap: valid */
        in.sample_id = d->id + 2u + (uint32_t)(aux >> 3) * 97u;
        break;
    case 23: /* bad dt */
        in.dt = (aux & 8) ? (ph15_real)NAN : (ph15_real)k_bad_dt[(aux >> 4) & 7];
        if ((aux >> 4) == 7) {
            in.dt = (ph15_real)INFINITY;
        }
        valid_kind = 0;
        break;
    case 24:
        in.device_ok = 0;
        valid_kind = 0;
        break;
    case 25: /* bad host qd (only looked at when use_host_qd && qd_valid) */
        in.qd_valid = 1;
        in.qd[j] = (aux & 8) ? (ph15_real)NAN
                             : (ph15_real)((double)cfg->v_max[j] * (1.0 + 1e-3 * (1 + aux)));
        valid_kind = 0;
        break;
    case 26: /* bad reference (only looked at with PH15_REF_INPUT) */
        if (aux & 16) {
            /* a non-finite or huge velocity or acceleration reference: V3 does not read
             * them (ph15.h PH15_LAW_V3), so there they are a valid sample that must reach
             * no output (P7) */
            const ph15_real v = (aux & 64) ? (ph15_real)NAN
                                : (aux & 128) ? (ph15_real)((aux & 8) ? -INFINITY : INFINITY)
                                              : (ph15_real)FZ_REAL_MAX;
            if (aux & 32) {
                in.xdd_d[j] = v;
            } else {
                in.xd_d[j] = v;
            }
            ref_rate_only = 1;
        } else if (aux & 8) {
            in.x_d[j] = (ph15_real)NAN;
        } else {
            in.xd_d[j] = (ph15_real)((double)cfg->ref_vel_limit * 1.5);
            in.x_d[j] = (ph15_real)((double)cfg->ref_pos_limit * 1.5);
        }
        valid_kind = 0;
        break;
    case 27: {
        const int32_t mode = (int32_t)(aux % 6) - 1;
        st = ph15_set_mode(d->c, mode);
        FZ_CHECK(st == ((mode >= PH15_NDOB_OFF && mode <= PH15_NDOB_AUTO) ? PH15_OK
                                                                            : PH15_ERR_ARG),
                 "set_mode(%d) -> %d", (int)mode, (int)st);
        return 1;
    }
    case 28:
        st = ph15_reset(d->c, d->q, d->id + (uint32_t)(aux >> 4));
        FZ_CHECK(st == PH15_OK, "reset at a plausible q -> %d", (int)st);
        d->id += (uint32_t)(aux >> 4);
        fz_drv_reset_oracle(d);
        return 1;
    case 29: /* subnormal offsets: valid input */
        for (i = 0; i < 3; ++i) {
            in.q[i] = fz_clampr(d->q[i] + (ph15_real)FZ_REAL_MIN * (ph15_real)0.25 *
                                              (ph15_real)(aux & 3),
                                cfg->q_min[i], cfg->q_max[i]);
        }
        break;
    case 30: /* set above */
        break;
    case 31:
        for (i = 0; i < 3; ++i) {
            in.q[i] = d->q[i];
        }
        break;
    default:
        break;
    }
    if (kind == 26 && (cfg->reference != PH15_REF_INPUT ||
                       (ref_rate_only && cfg->law == PH15_LAW_V3))) {
        valid_kind = 1; /* the reference fields are not read (or not these, by V3) */
    }
    if (!(cfg->use_host_qd && in.qd_valid) && kind == 25) {
        valid_kind = 1;
    }
    st = ph15_step(d->c, &in, &out);
    d->steps += 1;
    fz_check_step(d, &in, st, &out, valid_kind, kind);
    if (st == PH15_OK) {
        for (i = 0; i < 3; ++i) {
            d->q[i] = in.q[i];
        }
        d->id = in.sample_id;
    }
    return 1;
}

/* one raw record (a whole ph15_input from the bytes); returns 0 when exhausted */
static inline int fz_drv_raw(fz_drv *d, fz_reader *r) {
    ph15_input in;
    ph15_output out;
    ph15_status st;
    if (fz_left(r) < 1) {
        return 0;
    }
    fz_bytes(r, &in, sizeof in);
    st = ph15_step(d->c, &in, &out);
    d->steps += 1;
    fz_check_step(d, &in, st, &out, 0, -1);
    return 1;
}

static inline void fz_drv_run(fz_drv *d, fz_reader *r, int raw) {
    int n;
    for (n = 0; n < FZ_MAX_RECORDS; ++n) {
        if (!(raw ? fz_drv_raw(d, r) : fz_drv_ranged(d, r))) {
            break;
        }
    }
}

#endif /* PH15_FUZZ_DRIVER_H */
