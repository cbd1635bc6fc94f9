/*
 * plant.h - header-only test helpers for the runtime's cmocka tests: a simulated PHANToM
 * (the generated rigid-body model integrated with RK4 at 0.25 ms substeps between the
 * 1 ms servo ticks), a closed-loop harness around ph15_step, and tolerance helpers.
 *
 * Everything is `static inline` so a test file that does not use a helper gets no
 * unused-function warning (-Werror), and no extra CMake line is needed.
 *
 * The plant solves M(q) qdd = tau - S(q, qd) qd - g(q) with the model terms of
 * PH15_GEN_DYNAMICS (the build's scalar type) for lumped parameters pi, which are either
 * the controller's own (c->params.pi_model: a perfect model) or computed with
 * PH15_GEN_LUMP from a plant-specific parameter vector p (e.g. an unknown payload).
 */
#ifndef PH15_TEST_PLANT_H
#define PH15_TEST_PLANT_H

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ph15/ph15.h"
#include "ph15_internal.h"

#ifdef PH15_USE_FLOAT
#define T_EPS ((double)FLT_EPSILON)
#define T_BIG 3.0e38f /* finite but implausible */
#else
#define T_EPS DBL_EPSILON
#define T_BIG 1e308
#endif

#define T_DT PH15_R(1.0e-3)   /* servo period */
#define T_SUBSTEP 0.25e-3     /* plant substep [s] */

/* --- values ------------------------------------------------------------------- */

static inline ph15_real t_qnan(void) {
#ifdef PH15_USE_FLOAT
    const uint32_t bits = 0x7FC00000u;
#else
    const uint64_t bits = 0x7FF8000000000000ull;
#endif
    ph15_real v;
    memcpy(&v, &bits, sizeof(v));
    return v;
}

/* signalling NaN: quiet bit clear, payload 1 (built from its bit pattern: a literal or
 * an arithmetic result would be quiet) */
static inline ph15_real t_snan(void) {
#ifdef PH15_USE_FLOAT
    const uint32_t bits = 0x7F800001u;
#else
    const uint64_t bits = 0x7FF0000000000001ull;
#endif
    ph15_real v;
    memcpy(&v, &bits, sizeof(v));
    return v;
}

/* negative quiet NaN with a payload */
static inline ph15_real t_neg_nan(void) {
#ifdef PH15_USE_FLOAT
    const uint32_t bits = 0xFFC00123u;
#else
    const uint64_t bits = 0xFFF8000000000123ull;
#endif
    ph15_real v;
    memcpy(&v, &bits, sizeof(v));
    return v;
}

static inline ph15_real t_inf(void) { return (ph15_real)HUGE_VAL; }

/* smallest positive subnormal */
static inline ph15_real t_subnormal_min(void) {
#ifdef PH15_USE_FLOAT
    return nextafterf(0.0f, 1.0f);
#else
    return nextafter(0.0, 1.0);
#endif
}

/* the largest subnormal (just below the smallest normal) */
static inline ph15_real t_subnormal_max(void) {
#ifdef PH15_USE_FLOAT
    return nextafterf(FLT_MIN, 0.0f);
#else
    return nextafter(DBL_MIN, 0.0);
#endif
}

static inline int t_bits_equal3(const ph15_real a[3], const ph15_real b[3]) {
    return memcmp(a, b, 3 * sizeof(ph15_real)) == 0;
}

static inline double t_abs(ph15_real v) { return fabs((double)v); }

static inline double t_max3abs(const ph15_real v[3]) {
    double m = 0.0;
    int i;
    for (i = 0; i < 3; ++i) {
        if (t_abs(v[i]) > m) {
            m = t_abs(v[i]);
        }
    }
    return m;
}

static inline int t_finite3(const ph15_real v[3]) {
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* every real of an output is finite (the API promises finite torque; the rest is
 * checked as well because the host logs it) */
static inline int t_output_finite(const ph15_output *o) {
    return t_finite3(o->tau) && t_finite3(o->tau_imp) && t_finite3(o->tau_ndob) &&
           t_finite3(o->tau_comp) && t_finite3(o->f_hat) && t_finite3(o->x) &&
           t_finite3(o->xd) && t_finite3(o->x_d) && t_finite3(o->xd_d) &&
           t_finite3(o->xdd_d) && t_finite3(o->qd) && isfinite(o->det_J) && isfinite(o->time);
}

/* |b - a| <= dtau_max dt per joint, with a few ulps of slack for the rounding of
 * tau_prev +- step inside the limiter */
static inline int t_rate_ok(const ph15_config *cfg, const ph15_real a[3], const ph15_real b[3],
                            double dt) {
    int i;
    for (i = 0; i < 3; ++i) {
        const double step = (double)cfg->dtau_max[i] * dt;
        const double mag = fabs((double)a[i]) + fabs((double)b[i]) + step;
        if (fabs((double)b[i] - (double)a[i]) > step + 8.0 * T_EPS * mag) {
            return 0;
        }
    }
    return 1;
}

static inline int t_within_limits(const ph15_config *cfg, const ph15_real tau[3]) {
    int i;
    for (i = 0; i < 3; ++i) {
        if (!(t_abs(tau[i]) <= (double)cfg->tau_max[i])) {
            return 0;
        }
    }
    return 1;
}

/* true if some joint's torque equals one of its limits exactly */
static inline int t_at_a_limit(const ph15_config *cfg, const ph15_real tau[3]) {
    int i;
    for (i = 0; i < 3; ++i) {
        if (tau[i] == cfg->tau_max[i] || tau[i] == -cfg->tau_max[i]) {
            return 1;
        }
    }
    return 0;
}

/* --- model --------------------------------------------------------------------- */

static inline void t_model(const ph15_real pi[PH15_NPI], const ph15_real q[3],
                           const ph15_real qd[3], ph15_model_terms *m) {
    (void)PH15_GEN_DYNAMICS(q, qd, pi, m->x, m->J, m->Jdot, m->M, m->S, m->g);
}

static inline void t_lump(const ph15_real p[PH15_NP], ph15_real pi[PH15_NPI]) {
    (void)PH15_GEN_LUMP(p, pi);
}

/* Solve A x = b (3x3, row-major) by Gaussian elimination with partial pivoting. */
static inline void t_solve3(const ph15_real A_in[9], const ph15_real b_in[3], ph15_real x[3]) {
    ph15_real A[9], b[3];
    int col, r, k;
    memcpy(A, A_in, sizeof(A));
    memcpy(b, b_in, sizeof(b));
    for (col = 0; col < 3; ++col) {
        int piv = col;
        for (r = col + 1; r < 3; ++r) {
            if (PH15_FABS(A[3 * r + col]) > PH15_FABS(A[3 * piv + col])) {
                piv = r;
            }
        }
        if (piv != col) {
            ph15_real t;
            for (k = 0; k < 3; ++k) {
                t = A[3 * col + k];
                A[3 * col + k] = A[3 * piv + k];
                A[3 * piv + k] = t;
            }
            t = b[col];
            b[col] = b[piv];
            b[piv] = t;
        }
        for (r = col + 1; r < 3; ++r) {
            const ph15_real f = A[3 * r + col] / A[3 * col + col];
            for (k = col; k < 3; ++k) {
                A[3 * r + k] -= f * A[3 * col + k];
            }
            b[r] -= f * b[col];
        }
    }
    for (r = 2; r >= 0; --r) {
        ph15_real acc = b[r];
        for (k = r + 1; k < 3; ++k) {
            acc -= A[3 * r + k] * x[k];
        }
        x[r] = acc / A[3 * r + r];
    }
}

/* --- plant --------------------------------------------------------------------- */

typedef struct plant {
    ph15_real q[3];
    ph15_real qd[3];
    ph15_real pi[PH15_NPI]; /* the plant's true lumped parameters */
    int blocked;            /* 1: the arm is held fixed (blocked by an obstacle) */
} plant;

static inline void plant_init(plant *pl, const ph15_real pi[PH15_NPI], const ph15_real q0[3]) {
    memset(pl, 0, sizeof(*pl));
    memcpy(pl->pi, pi, sizeof(pl->pi));
    ph15_copy3(q0, pl->q);
}

/* qdd = M^-1 (tau - S qd - g) */
static inline void plant_accel(const plant *pl, const ph15_real q[3], const ph15_real qd[3],
                               const ph15_real tau[3], ph15_real qdd[3]) {
    ph15_model_terms m;
    ph15_real Sqd[3], rhs[3];
    int i;
    t_model(pl->pi, q, qd, &m);
    ph15_mv(m.S, qd, Sqd);
    for (i = 0; i < 3; ++i) {
        rhs[i] = tau[i] - Sqd[i] - m.g[i];
    }
    t_solve3(m.M, rhs, qdd);
}

/* Advance by dt [s] under the constant (zero-order-hold) torque tau: RK4 at substeps of
 * at most 0.25 ms. */
static inline void plant_advance(plant *pl, const ph15_real tau[3], ph15_real dt) {
    int n = (int)ceil((double)dt / T_SUBSTEP - 1e-9);
    ph15_real h;
    int s, i;
    if (pl->blocked) {
        pl->qd[0] = pl->qd[1] = pl->qd[2] = PH15_R(0.0);
        return;
    }
    if (n < 1) {
        n = 1;
    }
    h = dt / (ph15_real)n;
    for (s = 0; s < n; ++s) {
        ph15_real k1q[3], k1v[3], k2q[3], k2v[3], k3q[3], k3v[3], k4q[3], k4v[3];
        ph15_real qt[3], vt[3];
        ph15_copy3(pl->qd, k1q);
        plant_accel(pl, pl->q, pl->qd, tau, k1v);
        for (i = 0; i < 3; ++i) {
            qt[i] = pl->q[i] + PH15_R(0.5) * h * k1q[i];
            vt[i] = pl->qd[i] + PH15_R(0.5) * h * k1v[i];
        }
        ph15_copy3(vt, k2q);
        plant_accel(pl, qt, vt, tau, k2v);
        for (i = 0; i < 3; ++i) {
            qt[i] = pl->q[i] + PH15_R(0.5) * h * k2q[i];
            vt[i] = pl->qd[i] + PH15_R(0.5) * h * k2v[i];
        }
        ph15_copy3(vt, k3q);
        plant_accel(pl, qt, vt, tau, k3v);
        for (i = 0; i < 3; ++i) {
            qt[i] = pl->q[i] + h * k3q[i];
            vt[i] = pl->qd[i] + h * k3v[i];
        }
        ph15_copy3(vt, k4q);
        plant_accel(pl, qt, vt, tau, k4v);
        for (i = 0; i < 3; ++i) {
            const ph15_real w = h / PH15_R(6.0);
            pl->q[i] += w * (k1q[i] + PH15_R(2.0) * (k2q[i] + k3q[i]) + k4q[i]);
            pl->qd[i] += w * (k1v[i] + PH15_R(2.0) * (k2v[i] + k3v[i]) + k4v[i]);
        }
    }
}

/* --- closed-loop harness ------------------------------------------------------- */

/* Reference fed through ph15_input (PH15_REF_INPUT): a fixed point x0, or a circle of
 * radius R and angular rate w in the x-y plane through x0 (started at x0 with zero
 * velocity-jump-free phase: x = x0 + R (sin wt, cos wt - 1, 0)). */
typedef struct sim {
    ph15_controller c;
    plant pl;
    ph15_input in;
    ph15_output out;
    ph15_output prev;   /* output of the previous tick */
    uint32_t id;        /* last sample id sent */
    ph15_real dt;       /* true elapsed time per tick (plant) */
    ph15_real t;        /* true time since the start */
    int host_qd;        /* 1: send the plant's qd as the host velocity (qd_valid) */
    ph15_real enc_res[3]; /* encoder resolution for the measurement (0: exact) */
    ph15_real x0[3];    /* reference centre */
    ph15_real ref_R, ref_w; /* circle (R = 0: fixed point) */
    /* test-side log of every cycle since the last reset, to check the fault record */
    ph15_record log[128];
    uint32_t n_log;     /* cycles logged since reset (log index = n_log % 128) */
    ph15_real ndob_ok[3]; /* out.tau_ndob of the last PH15_OK cycle since reset (0 if none):
                             what ph15.h says the record keeps for a rejected/faulted cycle */
    ph15_real q_valid[3]; /* the "last valid state" whose gravity PH15_REACT_HOLD holds
                             (ph15.h): the reset q, then the q of every PH15_OK cycle and of
                             every cycle under a latched HOLD fault whose sample passed the
                             state checks (all but the reference ones) */
} sim;

#define SIM_LOG_LEN 128u

static inline void sim_reference(const sim *s, ph15_real t, ph15_real x_d[3], ph15_real xd_d[3],
                                 ph15_real xdd_d[3]) {
    const ph15_real R = s->ref_R, w = s->ref_w;
    const ph15_real sn = PH15_SIN(w * t), cs = PH15_COS(w * t);
    x_d[0] = s->x0[0] + R * sn;
    x_d[1] = s->x0[1] + R * (cs - PH15_R(1.0));
    x_d[2] = s->x0[2];
    xd_d[0] = R * w * cs;
    xd_d[1] = -R * w * sn;
    xd_d[2] = PH15_R(0.0);
    xdd_d[0] = -R * w * w * sn;
    xdd_d[1] = -R * w * w * cs;
    xdd_d[2] = PH15_R(0.0);
}

static inline void sim_measure(const sim *s, ph15_real q[3]) {
    int i;
    for (i = 0; i < 3; ++i) {
        const ph15_real r = s->enc_res[i];
        q[i] = r > PH15_R(0.0) ? (ph15_real)(floor((double)(s->pl.q[i] / r) + 0.5)) * r
                               : s->pl.q[i];
    }
}

/* Controller from cfg, plant at rest at q0 with true parameters pi_plant (NULL: the
 * controller's own model), reference = the fixed point x(q0). Returns ph15_init's status. */
static inline ph15_status sim_init(sim *s, const ph15_config *cfg, const ph15_real q0[3],
                                   const ph15_real *pi_plant) {
    ph15_model_terms m;
    const ph15_real zero[3] = {PH15_R(0.0), PH15_R(0.0), PH15_R(0.0)};
    ph15_status st;
    memset(s, 0, sizeof(*s));
    st = ph15_init(&s->c, cfg, NULL);
    if (st != PH15_OK) {
        return st;
    }
    plant_init(&s->pl, pi_plant != NULL ? pi_plant : s->c.params.pi_model, q0);
    s->id = 100u;
    s->dt = T_DT;
    t_model(s->c.params.pi_model, q0, zero, &m);
    ph15_copy3(m.x, s->x0);
    ph15_copy3(q0, s->q_valid);
    return ph15_reset(&s->c, q0, s->id);
}

/* Explicit recovery: ph15_reset at the measured q with the last sample id. */
static inline ph15_status sim_reset(sim *s) {
    ph15_real q[3];
    sim_measure(s, q);
    s->n_log = 0u;
    memset(s->ndob_ok, 0, sizeof(s->ndob_ok));
    ph15_copy3(q, s->q_valid);
    memset(&s->out, 0, sizeof(s->out));
    return ph15_reset(&s->c, q, s->id);
}

/* Fill s->in for the next tick from the plant (the test may then corrupt it). */
static inline void sim_prepare(sim *s) {
    memset(&s->in, 0, sizeof(s->in));
    s->in.sample_id = s->id + 1u;
    s->in.device_ok = 1;
    s->in.dt = s->dt;
    sim_measure(s, s->in.q);
    s->in.qd_valid = s->host_qd;
    if (s->host_qd) {
        ph15_copy3(s->pl.qd, s->in.qd);
    }
    sim_reference(s, s->t + s->dt, s->in.x_d, s->in.xd_d, s->in.xdd_d);
}

/* Step the controller with s->in, then advance the plant by s->dt under the output
 * torque (zero-order hold until the next sample). */
static inline ph15_status sim_commit(sim *s) {
    const int hold = s->c.state.fault != PH15_CAUSE_NONE &&
                     ph15_fault_reaction_of(&s->c.params.cfg, s->c.state.fault) ==
                         PH15_REACT_HOLD;
    const int32_t c_in = ph15_check_input(&s->c.params, &s->c.state, &s->in);
    const int state_ok = c_in == PH15_CAUSE_NONE || c_in == PH15_CAUSE_REF_NONFINITE ||
                         c_in == PH15_CAUSE_REF_RANGE;
    ph15_status st;
    ph15_record *r;
    s->prev = s->out;
    st = ph15_step(&s->c, &s->in, &s->out);
    if (st == PH15_OK || (st == PH15_FAULTED && hold && state_ok)) {
        ph15_copy3(s->in.q, s->q_valid);
    }
    s->id = s->in.sample_id;
    if (st == PH15_OK || st == PH15_REJECTED || st == PH15_FAULTED) {
        r = &s->log[s->n_log % SIM_LOG_LEN];
        memset(r, 0, sizeof(*r));
        r->sample_id = s->in.sample_id;
        r->status = (int32_t)st;
        r->cause = st == PH15_FAULTED ? s->out.fault : s->out.reject_cause;
        r->flags = s->out.flags;
        r->dt = s->in.dt;
        ph15_copy3(s->in.q, r->q);
        ph15_copy3(s->out.tau, r->tau);
        if (st == PH15_OK) {
            ph15_copy3(s->out.tau_ndob, s->ndob_ok);
        }
        ph15_copy3(s->ndob_ok, r->tau_ndob);
        s->n_log += 1u;
    }
    s->t += s->dt;
    plant_advance(&s->pl, s->out.tau, s->dt);
    return st;
}

static inline ph15_status sim_tick(sim *s) {
    sim_prepare(s);
    return sim_commit(s);
}

/* n normal ticks; returns the number that did not return PH15_OK */
static inline int sim_run(sim *s, int n) {
    int k, bad = 0;
    for (k = 0; k < n; ++k) {
        if (sim_tick(s) != PH15_OK) {
            bad += 1;
        }
    }
    return bad;
}

/* The generic test pose: inside every limit (coupling q3 - q2 = 0.2), tip inside the
 * workspace box, far from both branches of det J = 0, gravity on joints 2 and 3. */
static inline const ph15_real *t_pose(void) {
    static const ph15_real q0[3] = {PH15_R(0.2), PH15_R(0.3), PH15_R(0.5)};
    return q0;
}

#endif /* PH15_TEST_PLANT_H */
