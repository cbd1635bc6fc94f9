/*
 * ph15sim.c - plant, integrators, sensors and the C closed loop (see ph15sim.h).
 */
#include "ph15sim.h"

#include <math.h>
#include <string.h>

#include "ph15_gen.h"

#define PH15SIM_MAGIC 0x504c4e54u /* "PLNT" */
#define TWO_PI 6.283185307179586
#define DEFAULT_MAX_STEPS 100000

/* --- small helpers -------------------------------------------------------------- */

static int finite_n(const double *v, int n) {
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static int plant_ok(const ph15sim_plant *s) { return s != NULL && s->magic == PH15SIM_MAGIC; }

/* --- PRNG: splitmix64 seeding, xoshiro256** (Blackman & Vigna), Box-Muller ------- */

static uint64_t splitmix64(uint64_t *x) {
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t xoshiro_next(uint64_t s[4]) {
    const uint64_t result = rotl(s[1] * 5u, 7) * 9u;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

/* uniform in (0, 1]: 53 random bits, never 0 (log-safe) */
static double uniform_open0(uint64_t s[4]) {
    return ((double)(xoshiro_next(s) >> 11) + 1.0) * 0x1.0p-53;
}

static double normal(ph15sim_plant *s) {
    double u1, u2, r;
    if (s->have_spare) {
        s->have_spare = 0;
        return s->spare;
    }
    u1 = uniform_open0(s->rng);
    u2 = uniform_open0(s->rng);
    r = sqrt(-2.0 * log(u1));
    s->spare = r * sin(TWO_PI * u2);
    s->have_spare = 1;
    return r * cos(TWO_PI * u2);
}

/* --- model pieces ----------------------------------------------------------------- */

/* The force at time t. Whether it acts is decided at t_window, not at t: an integration
 * piece passes one time for all its stages (ph15sim_plant_advance splits the interval at
 * t_on and t_off), so no stage sees the other side of a switching edge. */
static void tip_force(const ph15sim_force *f, double t, double t_window, const double x[3],
                      const double xd[3], double F[3]) {
    int i;
    F[0] = 0.0;
    F[1] = 0.0;
    F[2] = 0.0;
    if (f->kind == PH15SIM_FORCE_NONE || t_window < f->t_on || t_window >= f->t_off) {
        return;
    }
    if (f->kind == PH15SIM_FORCE_SINUSOID) {
        F[0] = f->amplitude[0] * sin(TWO_PI * t / f->period[0]);
        F[1] = f->amplitude[1] * sin(TWO_PI * t / f->period[1]);
        F[2] = f->amplitude[2] * cos(TWO_PI * t / f->period[2]);
    } else if (f->kind == PH15SIM_FORCE_HALF_SINE) {
        const double s = t - f->t_on;
        for (i = 0; i < 3; ++i) {
            F[i] = f->amplitude[i] * sin(TWO_PI * s / f->period[i]);
        }
    } else if (f->kind == PH15SIM_FORCE_HAND) {
        const double span = f->t_move_end - f->t_on;
        double frac = 1.0;
        if (span > 0.0 && t < f->t_move_end) {
            frac = (t - f->t_on) / span;
        }
        for (i = 0; i < 3; ++i) {
            const double anchor = f->hand_from[i] + frac * (f->hand_to[i] - f->hand_from[i]);
            F[i] = f->hand_k * (anchor - x[i]) - f->hand_d * xd[i];
        }
    }
}

/* Spring-damper beyond [lo, hi] acting on coordinate v (generalised force on v). */
static double stop_force(double v, double vd, double lo, double hi, double k, double d) {
    if (v < lo) {
        return k * (lo - v) - d * vd;
    }
    if (v > hi) {
        return k * (hi - v) - d * vd;
    }
    return 0.0;
}

/* Solve M a = b for symmetric positive definite M (row-major) by LDL^T. Returns 0 if a
 * pivot is not positive (M not positive definite: non-physical parameters). */
static int solve_spd3(const double M[9], const double b[3], double a[3]) {
    const double d0 = M[0];
    double r0, r1, r2, l10, l20, d1, l21, d2, y1, y2;
    if (!(d0 > 0.0)) {
        return 0;
    }
    r0 = 1.0 / d0;
    l10 = M[3] * r0;
    l20 = M[6] * r0;
    d1 = M[4] - l10 * M[3];
    if (!(d1 > 0.0)) {
        return 0;
    }
    r1 = 1.0 / d1;
    l21 = (M[7] - l20 * M[3]) * r1;
    d2 = M[8] - l20 * M[6] - l21 * l21 * d1;
    if (!(d2 > 0.0)) {
        return 0;
    }
    r2 = 1.0 / d2;
    /* L y = b, then D L^T a = y */
    y1 = b[1] - l10 * b[0];
    y2 = b[2] - l20 * b[0] - l21 * y1;
    a[2] = y2 * r2;
    a[1] = y1 * r1 - l21 * a[2];
    a[0] = b[0] * r0 - l10 * a[1] - l20 * a[2];
    return 1;
}

/* ydot = f(t, y) with the torque held at tau; the external force's on/off window is read at
 * t_window (tip_force). Non-physical M gives NaN (caught later). */
static void deriv(ph15sim_plant *s, double t, double t_window, const double tau[3],
                  const double y[6], double ydot[6]) {
    const ph15sim_plant_config *c = &s->cfg;
    const double *q = y;
    const double *qd = y + 3;
    double x[3], J[9], M[9], S[9], g[3], rhs[3], a[3];
    int i;
    s->n_evals += 1u;
    if (c->force.kind != PH15SIM_FORCE_NONE) {
        double xd[3], F[3];
        (void)ph15_gen_dynamics_eval(q, qd, s->pi, x, J, NULL, M, S, g);
        for (i = 0; i < 3; ++i) {
            xd[i] = J[3 * i] * qd[0] + J[3 * i + 1] * qd[1] + J[3 * i + 2] * qd[2];
        }
        tip_force(&c->force, t, t_window, x, xd, F);
        for (i = 0; i < 3; ++i) {
            rhs[i] = tau[i] + (J[i] * F[0] + J[3 + i] * F[1] + J[6 + i] * F[2]);
        }
    } else {
        (void)ph15_gen_dynamics_eval(q, qd, s->pi, NULL, NULL, NULL, M, S, g);
        for (i = 0; i < 3; ++i) {
            rhs[i] = tau[i];
        }
    }
    for (i = 0; i < 3; ++i) {
        rhs[i] -= S[3 * i] * qd[0] + S[3 * i + 1] * qd[1] + S[3 * i + 2] * qd[2];
        rhs[i] -= g[i];
    }
    if (c->friction) {
        for (i = 0; i < 3; ++i) {
            rhs[i] -= c->friction_viscous[i] * qd[i] +
                      c->friction_coulomb[i] * tanh(c->friction_tanh_gain * qd[i]);
        }
    }
    if (c->hard_stops) {
        double fc;
        for (i = 0; i < 3; ++i) {
            rhs[i] += stop_force(q[i], qd[i], c->joint_lower[i], c->joint_upper[i], c->stop_k,
                                 c->stop_d);
        }
        /* coupling c = q3 - q2: generalised force along dc/dq = (0, -1, 1) */
        fc = stop_force(q[2] - q[1], qd[2] - qd[1], c->coupling_lower, c->coupling_upper,
                        c->stop_k, c->stop_d);
        rhs[1] -= fc;
        rhs[2] += fc;
    }
    if (!solve_spd3(M, rhs, a)) {
        a[0] = NAN;
        a[1] = NAN;
        a[2] = NAN;
    }
    ydot[0] = qd[0];
    ydot[1] = qd[1];
    ydot[2] = qd[2];
    ydot[3] = a[0];
    ydot[4] = a[1];
    ydot[5] = a[2];
}

/* --- integrators ------------------------------------------------------------------ */

static int rk4(ph15sim_plant *s, double t0, double dt, double t_window, const double tau[3],
               double y[6]) {
    const int n = s->cfg.substeps;
    const double h = dt / (double)n;
    double k1[6], k2[6], k3[6], k4[6], yt[6];
    int step, i;
    for (step = 0; step < n; ++step) {
        const double t = t0 + (double)step * h;
        deriv(s, t, t_window, tau, y, k1);
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + 0.5 * h * k1[i];
        }
        deriv(s, t + 0.5 * h, t_window, tau, yt, k2);
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + 0.5 * h * k2[i];
        }
        deriv(s, t + 0.5 * h, t_window, tau, yt, k3);
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + h * k3[i];
        }
        deriv(s, t + h, t_window, tau, yt, k4);
        for (i = 0; i < 6; ++i) {
            y[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        s->n_steps += 1u;
    }
    return finite_n(y, 6) ? PH15SIM_OK : PH15SIM_ERR_NONFINITE;
}

/* Dormand & Prince (1980) RK5(4)7M, as in Hairer, Norsett & Wanner, Solving ODEs I, with
 * the PI step-size control of Hairer's DOPRI5 (beta = 0.04). The last stage is the first
 * stage of the next step (FSAL); each advance starts afresh because tau may jump there. */
static int dopri5(ph15sim_plant *s, double t0, double dt, double t_window, const double tau[3],
                  double y[6]) {
    static const double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 4.0 / 5.0, c5 = 8.0 / 9.0;
    static const double a21 = 1.0 / 5.0;
    static const double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
    static const double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
    static const double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0,
                        a53 = 64448.0 / 6561.0, a54 = -212.0 / 729.0;
    static const double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                        a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
    static const double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                        a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
    static const double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                        e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
    static const double beta = 0.04, safe = 0.9;
    static const double expo1 = 0.2 - 0.04 * 0.75; /* 0.2 - beta * 0.75 */
    static const double facc1 = 1.0 / 0.2, facc2 = 1.0 / 10.0;
    const double t_end = t0 + dt;
    const double rtol = s->cfg.rtol, atol = s->cfg.atol;
    const int32_t max_steps = s->cfg.max_steps > 0 ? s->cfg.max_steps : DEFAULT_MAX_STEPS;
    double k1[6], k2[6], k3[6], k4[6], k5[6], k6[6], k7[6], yt[6], y1[6];
    double t = t0;
    double h = s->h_next > 0.0 ? s->h_next : dt;
    int last_rejected = 0;
    int32_t steps = 0;
    int i;
    if (h > dt) {
        h = dt;
    }
    deriv(s, t, t_window, tau, y, k1);
    while (t < t_end) {
        double err = 0.0, fac11, fac, hnew;
        int last = 0;
        double h_try = h;
        if (++steps > max_steps) {
            return PH15SIM_ERR_STEP;
        }
        /* land exactly on the period boundary; avoid a sliver of a last step */
        if (t + 1.01 * h_try >= t_end) {
            h_try = t_end - t;
            last = 1;
        }
        if (!(h_try > 1e-14 * dt)) {
            return PH15SIM_ERR_STEP;
        }
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + h_try * a21 * k1[i];
        }
        deriv(s, t + c2 * h_try, t_window, tau, yt, k2);
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + h_try * (a31 * k1[i] + a32 * k2[i]);
        }
        deriv(s, t + c3 * h_try, t_window, tau, yt, k3);
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + h_try * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
        }
        deriv(s, t + c4 * h_try, t_window, tau, yt, k4);
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + h_try * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
        }
        deriv(s, t + c5 * h_try, t_window, tau, yt, k5);
        for (i = 0; i < 6; ++i) {
            yt[i] = y[i] + h_try * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] +
                                    a65 * k5[i]);
        }
        deriv(s, last ? t_end : t + h_try, t_window, tau, yt, k6);
        for (i = 0; i < 6; ++i) {
            y1[i] = y[i] + h_try * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] +
                                    a76 * k6[i]);
        }
        deriv(s, last ? t_end : t + h_try, t_window, tau, y1, k7);
        for (i = 0; i < 6; ++i) {
            const double ei = h_try * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] +
                                       e6 * k6[i] + e7 * k7[i]);
            const double sk = atol + rtol * fmax(fabs(y[i]), fabs(y1[i]));
            err += (ei / sk) * (ei / sk);
        }
        err = sqrt(err / 6.0);
        if (!isfinite(err)) {
            return PH15SIM_ERR_NONFINITE;
        }
        fac11 = pow(err, expo1);
        if (err <= 1.0) {
            /* accepted: PI control (Gustafsson), Hairer's form */
            fac = fac11 / pow(s->err_old, beta);
            fac = fmax(facc2, fmin(facc1, fac / safe));
            hnew = h_try / fac;
            if (last_rejected && hnew > h_try) {
                hnew = h_try;
            }
            s->err_old = fmax(err, 1e-4);
            memcpy(y, y1, sizeof(y1));
            memcpy(k1, k7, sizeof(k7));
            t = last ? t_end : t + h_try;
            s->n_steps += 1u;
            last_rejected = 0;
            /* a step shortened to land on the boundary: if it could have been longer,
             * keep the step that was planned (the short one says little about it) */
            if (last && h_try < h) {
                h = hnew >= h_try ? fmax(h, hnew) : hnew;
            } else {
                h = hnew;
            }
        } else {
            hnew = h_try / fmin(facc1, fac11 / safe);
            s->n_rejected += 1u;
            last_rejected = 1;
            h = hnew;
        }
    }
    s->h_next = h;
    return finite_n(y, 6) ? PH15SIM_OK : PH15SIM_ERR_NONFINITE;
}

/* --- public plant API -------------------------------------------------------------- */

uint32_t ph15sim_abi_version(void) { return PH15SIM_ABI_VERSION; }
size_t ph15sim_sizeof_plant(void) { return sizeof(ph15sim_plant); }
size_t ph15sim_sizeof_plant_config(void) { return sizeof(ph15sim_plant_config); }
size_t ph15sim_sizeof_log(void) { return sizeof(ph15sim_log); }
size_t ph15sim_sizeof_events(void) { return sizeof(ph15sim_events); }
size_t ph15sim_sizeof_run_info(void) { return sizeof(ph15sim_run_info); }
size_t ph15sim_sizeof_ph15_config(void) { return sizeof(ph15_config); }

static int config_ok(const ph15sim_plant_config *c) {
    const ph15sim_force *f = &c->force;
    int i;
    if (!finite_n(c->p, PH15_NP) || !finite_n(c->q0, 3)) {
        return 0;
    }
    if (c->p[PH15_P_PAYLOAD_MASS] < 0.0) {
        return 0;
    }
    if (c->integrator != PH15SIM_RK4 && c->integrator != PH15SIM_DOPRI5) {
        return 0;
    }
    if (c->integrator == PH15SIM_RK4 && c->substeps < 1) {
        return 0;
    }
    if (c->integrator == PH15SIM_DOPRI5 &&
        !(isfinite(c->rtol) && isfinite(c->atol) && c->rtol > 0.0 && c->atol > 0.0)) {
        return 0;
    }
    for (i = 0; i < 3; ++i) {
        if (!(isfinite(c->noise_std[i]) && c->noise_std[i] >= 0.0)) {
            return 0;
        }
        if (c->quantize && !(isfinite(c->resolution[i]) && c->resolution[i] > 0.0)) {
            return 0;
        }
        if (c->friction && !(isfinite(c->friction_viscous[i]) && isfinite(c->friction_coulomb[i]))) {
            return 0;
        }
        if (c->hard_stops && !(isfinite(c->joint_lower[i]) && isfinite(c->joint_upper[i]) &&
                               c->joint_lower[i] < c->joint_upper[i])) {
            return 0;
        }
    }
    if (c->friction && !isfinite(c->friction_tanh_gain)) {
        return 0;
    }
    if (c->hard_stops &&
        !(isfinite(c->coupling_lower) && isfinite(c->coupling_upper) &&
          c->coupling_lower < c->coupling_upper && isfinite(c->stop_k) && isfinite(c->stop_d))) {
        return 0;
    }
    if (f->kind < PH15SIM_FORCE_NONE || f->kind > PH15SIM_FORCE_HAND) {
        return 0;
    }
    if (f->kind != PH15SIM_FORCE_NONE) {
        if (isnan(f->t_on) || isnan(f->t_off) || !isfinite(f->t_on)) {
            return 0;
        }
        if (!finite_n(f->amplitude, 3)) {
            return 0;
        }
        if (f->kind != PH15SIM_FORCE_HAND) {
            for (i = 0; i < 3; ++i) {
                if (!(isfinite(f->period[i]) && f->period[i] > 0.0)) {
                    return 0;
                }
            }
        } else if (!finite_n(f->hand_from, 3) || !finite_n(f->hand_to, 3) ||
                   !isfinite(f->t_move_end) || !isfinite(f->hand_k) || !isfinite(f->hand_d)) {
            return 0;
        }
    }
    return 1;
}

int ph15sim_plant_init(ph15sim_plant *s, const ph15sim_plant_config *cfg) {
    uint64_t x;
    int i;
    if (s == NULL || cfg == NULL) {
        return PH15SIM_ERR_NULL;
    }
    memset(s, 0, sizeof(*s));
    if (!config_ok(cfg)) {
        return PH15SIM_ERR_CONFIG;
    }
    s->cfg = *cfg;
    memcpy(s->p, cfg->p, sizeof(s->p));
    (void)ph15_gen_lump_eval(s->p, s->pi);
    for (i = 0; i < 3; ++i) {
        s->q[i] = cfg->q0[i];
        s->qd[i] = 0.0;
    }
    s->h_next = 0.0;
    s->err_old = 1e-4;
    x = cfg->seed;
    for (i = 0; i < 4; ++i) {
        s->rng[i] = splitmix64(&x);
    }
    s->have_spare = 0;
    s->spare = 0.0;
    s->magic = PH15SIM_MAGIC;
    return PH15SIM_OK;
}

int ph15sim_plant_set_payload(ph15sim_plant *s, double mass) {
    if (s == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    if (!(isfinite(mass) && mass >= 0.0)) {
        return PH15SIM_ERR_CONFIG;
    }
    s->p[PH15_P_PAYLOAD_MASS] = mass;
    (void)ph15_gen_lump_eval(s->p, s->pi);
    return PH15SIM_OK;
}

int ph15sim_plant_set_state(ph15sim_plant *s, const double q[3], const double qd[3]) {
    if (s == NULL || q == NULL || qd == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    if (!finite_n(q, 3) || !finite_n(qd, 3)) {
        return PH15SIM_ERR_CONFIG;
    }
    memcpy(s->q, q, sizeof(s->q));
    memcpy(s->qd, qd, sizeof(s->qd));
    return PH15SIM_OK;
}

int ph15sim_plant_get_state(const ph15sim_plant *s, double q[3], double qd[3]) {
    if (s == NULL || q == NULL || qd == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    memcpy(q, s->q, sizeof(s->q));
    memcpy(qd, s->qd, sizeof(s->qd));
    return PH15SIM_OK;
}

int ph15sim_plant_measure(ph15sim_plant *s, double q_meas[3]) {
    const ph15sim_plant_config *c;
    int i;
    if (s == NULL || q_meas == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    c = &s->cfg;
    for (i = 0; i < 3; ++i) {
        q_meas[i] = s->q[i];
    }
    if (c->noise_std[0] > 0.0 || c->noise_std[1] > 0.0 || c->noise_std[2] > 0.0) {
        for (i = 0; i < 3; ++i) {
            q_meas[i] += c->noise_std[i] * normal(s); /* three draws per sample */
        }
    }
    if (c->quantize) {
        for (i = 0; i < 3; ++i) {
            q_meas[i] = c->resolution[i] * floor(q_meas[i] / c->resolution[i] + 0.5);
        }
    }
    return PH15SIM_OK;
}

int ph15sim_plant_tip(const ph15sim_plant *s, double x[3], double xd[3]) {
    double J[9];
    int i;
    if (s == NULL || x == NULL || xd == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    (void)ph15_gen_dynamics_eval(s->q, s->qd, s->pi, x, J, NULL, NULL, NULL, NULL);
    for (i = 0; i < 3; ++i) {
        xd[i] = J[3 * i] * s->qd[0] + J[3 * i + 1] * s->qd[1] + J[3 * i + 2] * s->qd[2];
    }
    return PH15SIM_OK;
}

int ph15sim_plant_force(const ph15sim_plant *s, double t, double f[3]) {
    double x[3], xd[3];
    int rc;
    if (s == NULL || f == NULL) {
        return PH15SIM_ERR_NULL;
    }
    rc = ph15sim_plant_tip(s, x, xd);
    if (rc != PH15SIM_OK) {
        return rc;
    }
    tip_force(&s->cfg.force, t, t, x, xd, f);
    return PH15SIM_OK;
}

int ph15sim_plant_kinetic(const ph15sim_plant *s, double *T) {
    double M[9], Mqd[3];
    int i;
    if (s == NULL || T == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    (void)ph15_gen_dynamics_eval(s->q, s->qd, s->pi, NULL, NULL, NULL, M, NULL, NULL);
    for (i = 0; i < 3; ++i) {
        Mqd[i] = M[3 * i] * s->qd[0] + M[3 * i + 1] * s->qd[1] + M[3 * i + 2] * s->qd[2];
    }
    *T = 0.5 * (s->qd[0] * Mqd[0] + s->qd[1] * Mqd[1] + s->qd[2] * Mqd[2]);
    return PH15SIM_OK;
}

int ph15sim_plant_deriv(ph15sim_plant *s, double t, const double tau[3], const double y[6],
                        double ydot[6]) {
    if (s == NULL || tau == NULL || y == NULL || ydot == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    deriv(s, t, t, tau, y, ydot);
    return finite_n(ydot, 6) ? PH15SIM_OK : PH15SIM_ERR_NONFINITE;
}

/* The force's switching edges t_on, t_off strictly inside (t0, t0 + dt), ascending, into
 * cut; returns their number (0..2). An edge within 1e-9 dt of an end is that end (the
 * tick grid k dt meets a t_on written as a decimal only to rounding): no sliver piece. */
static int switching_edges(const ph15sim_force *f, double t0, double dt, double cut[2]) {
    const double eps = 1e-9 * dt;
    const double edges[2] = {f->t_on, f->t_off};
    int n = 0, i;
    if (f->kind == PH15SIM_FORCE_NONE) {
        return 0;
    }
    for (i = 0; i < 2; ++i) {
        if (edges[i] > t0 + eps && edges[i] < t0 + dt - eps) {
            cut[n++] = edges[i];
        }
    }
    if (n == 2 && cut[1] < cut[0]) {
        const double tmp = cut[0];
        cut[0] = cut[1];
        cut[1] = tmp;
    }
    return n;
}

/* One sampling interval with tau held. A force switched on or off inside it is integrated
 * piecewise, each piece with the force's side of the edge (a single integration over the
 * jump would let some stages see the force on and others off: an O(h) error in the
 * impulse, and a force that seemed to end early when the last stage lies past t_off). */
int ph15sim_plant_advance(ph15sim_plant *s, double t0, double dt, const double tau[3]) {
    double y[6], cut[2];
    int rc, n_cut, piece;
    if (s == NULL || tau == NULL) {
        return PH15SIM_ERR_NULL;
    }
    if (!plant_ok(s)) {
        return PH15SIM_ERR_STATE;
    }
    if (!(isfinite(t0) && isfinite(dt) && dt > 0.0) || !finite_n(tau, 3)) {
        return PH15SIM_ERR_CONFIG;
    }
    memcpy(y, s->q, sizeof(s->q));
    memcpy(y + 3, s->qd, sizeof(s->qd));
    n_cut = switching_edges(&s->cfg.force, t0, dt, cut);
    for (piece = 0; piece <= n_cut; ++piece) {
        const double a = piece == 0 ? t0 : cut[piece - 1];
        const double b = piece == n_cut ? t0 + dt : cut[piece];
        const double h = n_cut == 0 ? dt : b - a; /* uncut: exactly dt, as the caller gave it */
        const double t_window = a + 0.5 * h; /* inside the piece: one side of every edge */
        if (s->cfg.integrator == PH15SIM_DOPRI5) {
            rc = dopri5(s, a, h, t_window, tau, y);
        } else {
            rc = rk4(s, a, h, t_window, tau, y);
        }
        if (rc != PH15SIM_OK) {
            return rc;
        }
    }
    memcpy(s->q, y, sizeof(s->q));
    memcpy(s->qd, y + 3, sizeof(s->qd));
    return PH15SIM_OK;
}

int ph15sim_plant_counts(const ph15sim_plant *s, uint64_t out[3]) {
    if (s == NULL || out == NULL) {
        return PH15SIM_ERR_NULL;
    }
    out[0] = s->n_evals;
    out[1] = s->n_steps;
    out[2] = s->n_rejected;
    return PH15SIM_OK;
}

/* --- closed loop -------------------------------------------------------------------- */

static void put3(double *dst, int32_t row, const double v[3]) {
    if (dst != NULL) {
        dst[3 * row] = v[0];
        dst[3 * row + 1] = v[1];
        dst[3 * row + 2] = v[2];
    }
}

static void log_row(const ph15sim_log *log, int32_t row, double t, const ph15sim_plant *s,
                    const double q_meas[3], const double x[3], const double xd[3],
                    const double f[3], int32_t status, const ph15_output *out) {
    if (log->t != NULL) {
        log->t[row] = t;
    }
    put3(log->q_true, row, s->q);
    put3(log->qd_true, row, s->qd);
    put3(log->x_true, row, x);
    put3(log->xd_true, row, xd);
    put3(log->q_meas, row, q_meas);
    put3(log->x_d, row, out->x_d);
    put3(log->xd_d, row, out->xd_d);
    put3(log->tau, row, out->tau);
    put3(log->tau_imp, row, out->tau_imp);
    put3(log->tau_ndob, row, out->tau_ndob);
    put3(log->tau_comp, row, out->tau_comp);
    put3(log->f_hat, row, out->f_hat);
    put3(log->f_ext, row, f);
    if (log->payload != NULL) {
        log->payload[row] = s->p[PH15_P_PAYLOAD_MASS];
    }
    if (log->status != NULL) {
        log->status[row] = status;
    }
    if (log->flags != NULL) {
        log->flags[row] = out->flags;
    }
    if (log->ndob_mode != NULL) {
        log->ndob_mode[row] = out->ndob_mode;
    }
    if (log->fault != NULL) {
        log->fault[row] = out->fault;
    }
}

static void fill_info(ph15sim_run_info *info, const ph15sim_plant *s) {
    info->n_evals = s->n_evals;
    info->n_steps = s->n_steps;
    info->n_rejected = s->n_rejected;
}

int ph15sim_run(const ph15sim_plant_config *pc, const ph15_config *cc,
                const ph15sim_events *ev, int32_t n_ticks, double dt, int32_t host_qd,
                const ph15sim_log *log, ph15sim_run_info *info) {
    ph15sim_plant plant;
    ph15_controller ctl;
    ph15_config_error cerr;
    ph15_input in;
    ph15_output out;
    const double zero[3] = {0.0, 0.0, 0.0};
    double q_meas[3];
    int32_t ip = 0, im = 0, k;
    int rc;
    ph15_status st;
    if (pc == NULL || cc == NULL || ev == NULL || log == NULL || info == NULL) {
        return PH15SIM_ERR_NULL;
    }
    memset(info, 0, sizeof(*info));
    info->error_field = "";
    info->error_reason = "";
    if (n_ticks < 0 || !(isfinite(dt) && dt > 0.0) || ev->n_payload < 0 || ev->n_modes < 0 ||
        (ev->n_payload > 0 && (ev->payload_tick == NULL || ev->payload_mass == NULL)) ||
        (ev->n_modes > 0 && (ev->mode_tick == NULL || ev->mode == NULL))) {
        return PH15SIM_ERR_CONFIG;
    }
    rc = ph15sim_plant_init(&plant, pc);
    if (rc != PH15SIM_OK) {
        return rc;
    }
    cerr.field = "";
    cerr.reason = "";
    st = ph15_init(&ctl, cc, &cerr);
    if (st != PH15_OK) {
        info->controller_status = (int32_t)st;
        info->error_field = cerr.field;
        info->error_reason = cerr.reason;
        return PH15SIM_ERR_CONTROLLER;
    }

    /* tick 0: payload events, the reset sample, mode events, first period at zero torque */
    while (ip < ev->n_payload && ev->payload_tick[ip] <= 0) {
        rc = ph15sim_plant_set_payload(&plant, ev->payload_mass[ip++]);
        if (rc != PH15SIM_OK) {
            return rc;
        }
    }
    (void)ph15sim_plant_measure(&plant, q_meas);
    st = ph15_reset(&ctl, q_meas, 0u);
    if (st != PH15_OK) {
        info->controller_status = (int32_t)st;
        return PH15SIM_ERR_CONTROLLER;
    }
    while (im < ev->n_modes && ev->mode_tick[im] <= 0) {
        st = ph15_set_mode(&ctl, ev->mode[im++]);
        if (st != PH15_OK) {
            info->controller_status = (int32_t)st;
            return PH15SIM_ERR_CONTROLLER;
        }
    }
    if (n_ticks > 0) {
        rc = ph15sim_plant_advance(&plant, 0.0, dt, zero);
        if (rc != PH15SIM_OK) {
            fill_info(info, &plant);
            return rc;
        }
    }

    memset(&in, 0, sizeof(in));
    in.device_ok = 1;
    in.qd_valid = host_qd ? 1 : 0;
    in.dt = dt;
    for (k = 1; k <= n_ticks; ++k) {
        const double t = (double)k * dt;
        double x[3], xd[3], f[3];
        while (ip < ev->n_payload && ev->payload_tick[ip] <= k) {
            rc = ph15sim_plant_set_payload(&plant, ev->payload_mass[ip++]);
            if (rc != PH15SIM_OK) {
                fill_info(info, &plant);
                return rc;
            }
        }
        (void)ph15sim_plant_measure(&plant, q_meas);
        while (im < ev->n_modes && ev->mode_tick[im] <= k) {
            st = ph15_set_mode(&ctl, ev->mode[im++]);
            if (st != PH15_OK) {
                info->controller_status = (int32_t)st;
                fill_info(info, &plant);
                return PH15SIM_ERR_CONTROLLER;
            }
        }
        in.sample_id = (uint32_t)k;
        memcpy(in.q, q_meas, sizeof(in.q));
        if (host_qd) {
            memcpy(in.qd, plant.qd, sizeof(in.qd));
        }
        st = ph15_step(&ctl, &in, &out);
        if ((int)st < 0) {
            info->controller_status = (int32_t)st;
            fill_info(info, &plant);
            return PH15SIM_ERR_CONTROLLER;
        }
        (void)ph15sim_plant_tip(&plant, x, xd);
        tip_force(&plant.cfg.force, t, t, x, xd, f);
        log_row(log, k - 1, t, &plant, q_meas, x, xd, f, (int32_t)st, &out);
        info->ticks_done = k;
        if (k < n_ticks) {
            rc = ph15sim_plant_advance(&plant, t, dt, out.tau);
            if (rc != PH15SIM_OK) {
                fill_info(info, &plant);
                return rc;
            }
        }
    }
    fill_info(info, &plant);
    return PH15SIM_OK;
}
