/*
 * soak.c - the closed-loop soak of reliability.md (b) row 20: the ph15 runtime (static
 * double library, the firmware's code) steering the simulated PHANToM of sim/c/ph15sim.c
 * for N servo cycles with sensor noise and quantisation, friction, hard stops, random tip
 * pushes, NDOB mode switches, payload steps and random injections from the fault table,
 * with explicit operator recovery (ph15_init + ph15_reset) after every latched fault.
 *
 *   soak [--steps N] [--seed S] [--rate R] [--id0 ID] [--reaction ramp|hold|mixed]
 *        [--host-qd] [--no-disturb] [--trig-floor] [--alloc-canary] [--json PATH]
 *        [--bounds] [--quiet] [--param-writer US] [--param-log PATH] [--param-replay PATH]
 *
 * --rate R: probability per cycle that an injection starts while the loop is idle (no
 * injection, no fault, cool-down of 300 ms over). --id0: sample id of the reset sample
 * (default 2^32 - 5000, so the 32-bit id wraps early in every run). --reaction mixed
 * alternates RAMP and HOLD at each recovery (the host swaps configurations between steps:
 * ph15_init of the new config, then ph15_reset). --trig-floor also evaluates sin and cos of
 * q1..q3 once per cycle in soak_trig_floor() (the bench's trig floor, for the callgrind
 * budget). --alloc-canary makes one malloc inside the loop (proves the counter sees loop
 * allocations). --bounds prints the model maxima the bounds of soak/run_soak.py need.
 *
 * Row 21 (concurrent parameter update, include/ph15/ph15_update.h): --param-writer US starts
 * a non-RT writer thread that publishes a new configuration every US microseconds of wall
 * time (0: as fast as it can) through a ph15_update_mailbox: version v's set is a
 * deterministic function of v (gains K, D, blend time, fault reaction; writer_cfg()), and
 * every 50th attempt is an invalid config that must be refused. The RT loop calls
 * ph15_update_apply at every cycle boundary (before the cycle's sample, also while a fault
 * is latched), checks that each set it takes is bit-identical to writer_cfg(version) as
 * ph15_init derives it (no torn set) and that versions strictly increase, and logs (cycle,
 * version) of every take. The writer is asynchronous, so the output hash of such a run is
 * not a function of the seed alone; it is a function of the seed and that apply schedule:
 * --param-log PATH writes the schedule, --param-replay PATH runs without any thread and
 * publishes + applies the logged versions at the logged cycles, and must reproduce the
 * threaded run's hash bit for bit (soak/run_soak.py). The plain replay check (two runs,
 * same seed, no writer) is unchanged.
 *
 * Every cycle is checked here (counts in the JSON summary; soak/tests/test_soak.py
 * asserts them): every real of ph15_output finite; |tau_i| <= tau_max_i; |tau - tau_prev|
 * <= dtau_max dt_eff (dt_eff = in.dt + dt_pending for a usable sample, else the time the
 * runtime credits the sample with: in.dt if finite and in (0, dt_stall_max], else
 * dt_nominal; at most dt_max (1 + the largest max_*_cycles), the rate limit's cap); a
 * rejected sample holds the previous torque bit for bit; a RAMP reaction
 * never grows |tau_i| nor changes its sign; each injection's outcome cycle by cycle (the
 * expected status and cause, detection and latch latency); every latched fault's record
 * (ph15_record_copy) equals the soak's own log of the last min(50, cycles since reset)
 * cycles and is still unchanged at recovery; no rejection or fault without an injection.
 * The output stream is hashed (FNV-1a 64 over the bytes of every ph15_output and the
 * status) for the bit-identical replay check.
 */
#define _POSIX_C_SOURCE 200809L /* pthreads, nanosleep (the --param-writer thread) */

#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alloc_count.h"
#include "ph15/ph15.h"
#include "ph15/ph15_update.h"
#include "ph15_gen.h"
#include "ph15_internal.h" /* ph15_check_input: which samples the runtime will use */
#include "ph15sim.h"

#define DT 1.0e-3
#define COOLDOWN_TICKS 300
#define SHADOW_LEN 64
#define MAX_MSGS 25

/* --- plant and device data ----------------------------------------------------------- */
/* Transcribed from params/phantom_premium_1_5a.toml [device] (phantom_model.md §1.4, §5);
 * soak/tests/test_soak.py compares every value with derive.params.load_robot(). */
static const double k_joint_lower[3] = {-1.5708, -1.07, -0.40};
static const double k_joint_upper[3] = {1.5708, 1.97, 2.92};
static const double k_coupling_lower = -0.93;
static const double k_coupling_upper = 0.95;
static const double k_stop_k = 10.0;
static const double k_stop_d = 0.1;
static const double k_fric_visc[3] = {5e-4, 5e-4, 5e-4};
static const double k_fric_coul[3] = {0.01, 0.01, 0.01};
static const double k_fric_gain = 10.0;
static const double k_gear[3] = {13.3, 11.2, 11.2};
static const double k_counts = 4096.0;
/* the plant is the MAHI CAD set (the controller's model is Cavusoglu 2002: model error) */
static const double k_plant_p[PH15_NP] = PH15_P_SET_MAHI_CAD;
static const double k_q_home[3] = {0.2, 0.3, 0.5}; /* runtime/tests/plant.h t_pose() */
#define PLANT_PAYLOAD0 0.05                        /* [kg] unknown to the model */
#define PAYLOAD_STEP 0.3                            /* [kg] row 13: +-300 g */
#define NOISE_STD 2.0e-5                            /* [rad] before quantisation */

/* --- PRNG: xoshiro256** seeded by splitmix64 (decisions; the plant has its own) ---------- */

typedef struct rng {
    uint64_t s[4];
} rng;

static uint64_t splitmix64(uint64_t *x) {
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t rng_next(rng *r) {
    uint64_t *s = r->s;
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

static void rng_seed(rng *r, uint64_t seed) {
    int i;
    for (i = 0; i < 4; ++i) {
        r->s[i] = splitmix64(&seed);
    }
}

static double unif(rng *r) { return (double)(rng_next(r) >> 11) * 0x1.0p-53; }
static double unif_ab(rng *r, double a, double b) { return a + (b - a) * unif(r); }
static int pick(rng *r, int n) { return (int)(unif(r) * (double)n); }
static double normal01(rng *r) {
    const double u1 = ((double)(rng_next(r) >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = unif(r);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* --- FNV-1a 64 ------------------------------------------------------------------------ */

static uint64_t fnv1a(uint64_t h, const void *data, size_t n) {
    const unsigned char *p = (const unsigned char *)data;
    size_t i;
    for (i = 0; i < n; ++i) {
        h ^= (uint64_t)p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

/* --- the trig floor (bench/c/entry_trig.c): sin + cos of q1..q3 through libm ------------- */

double soak_trig_floor(const double q[3]);
__attribute__((noinline)) double soak_trig_floor(const double q[3]) {
    return sin(q[0]) + cos(q[0]) + sin(q[1]) + cos(q[1]) + sin(q[2]) + cos(q[2]);
}

/* --- injections ------------------------------------------------------------------------ */

enum {
    INJ_Q_NAN_1, INJ_Q_NAN_P, INJ_Q_RANGE_1, INJ_Q_RANGE_P,
    INJ_QD_NAN_1, INJ_QD_NAN_P, INJ_QD_RANGE_1, INJ_QD_RANGE_P,
    INJ_REF_NAN_1, INJ_REF_NAN_P, INJ_REF_RANGE_1, INJ_REF_RANGE_P,
    INJ_DT_1, INJ_DT_P, INJ_STALE, INJ_REORDER, INJ_JUMP_1, INJ_JUMP_P,
    INJ_FROZEN, INJ_DEVICE, INJ_STALL, INJ_SEU, INJ_PAYLOAD,
    INJ_COUNT
};

static const char *const k_inj_name[INJ_COUNT] = {
    "q_nonfinite_1", "q_nonfinite_persistent", "q_range_1", "q_range_persistent",
    "qd_nonfinite_1", "qd_nonfinite_persistent", "qd_range_1", "qd_range_persistent",
    "ref_nonfinite_1", "ref_nonfinite_persistent", "ref_range_1", "ref_range_persistent",
    "dt_1", "dt_persistent", "stale_k", "reordered", "encoder_jump_1",
    "encoder_jump_persistent", "encoder_frozen", "device_error", "stall",
    "state_corruption", "payload_step"};

/* fault-table row of each injection (docs/fault_table.md); 0: beyond the table */
static const int k_inj_row[INJ_COUNT] = {1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2,
                                          7, 7, 4, 5, 3, 3, 6, 14, 7, 0, 13};

typedef struct injection {
    int type;
    int j;            /* joint / axis */
    int len;          /* injected cycles (frozen/stall: + post window) */
    int i;            /* cycles of it done (1-based index of the current one) */
    int latch_at;     /* injected cycle at which the fault must latch (0: never) */
    int32_t cause;    /* expected cause */
    double value;     /* injected value / offset */
    int n_old;        /* reorder: samples delivered late */
    int latched;      /* a fault latched during it */
    int detect_i;     /* first non-OK cycle (0: none yet) */
    int latch_i;      /* cycle that latched */
} injection;

typedef struct inj_stats {
    uint64_t count;
    uint64_t latched;
    uint64_t wrong;           /* a cycle whose status/cause differed from the expectation */
    int32_t detect_min, detect_max; /* cycles from the first injected cycle to detection */
    int32_t latch_min, latch_max;   /* index of the latching cycle (1 = first injected) */
    uint64_t outcome[5];      /* frozen/stall: 0 no fault, 1 frozen, 2 jump, 3 q range, 4 other */
    double max_qd_true;       /* largest plant |qd_i| during it, before any fault [rad/s] */
    double max_tau;           /* largest |tau_i| during it [N m] */
} inj_stats;

/* --- the soak state --------------------------------------------------------------------- */

typedef struct options {
    uint64_t steps;
    uint64_t seed;
    double rate;
    uint32_t id0;
    int reaction; /* 0 ramp, 1 hold, 2 mixed */
    int host_qd;
    int disturb;
    int trig_floor;
    int alloc_canary;
    int quiet;
    const char *json;
    int param_writer;          /* 1: a writer thread publishes configurations (row 21) */
    double param_period_us;    /* its period [us of wall time]; 0: as fast as it can */
    const char *param_log;     /* write the apply schedule (cycle, version) here */
    const char *param_replay;  /* apply this schedule, single-threaded */
} options;

typedef struct shadow {
    ph15_record r[SHADOW_LEN];
    uint64_t n; /* entries since reset */
    ph15_real ndob_ok[3]; /* out.tau_ndob of the last PH15_OK cycle since reset (0 if none) */
} shadow;

typedef struct counters {
    uint64_t status[3];
    uint64_t reject_cause[PH15_CAUSE_COUNT];
    uint64_t fault_cause[PH15_CAUSE_COUNT];
    uint64_t nonfinite, tau_limit_viol, rate_viol, hold_viol, ramp_viol;
    uint64_t foldback_viol; /* tau_limit not the foldback of T_winding, or tau above it and growing */
    uint64_t spurious_reject, spurious_fault, wrong_cause;
    uint64_t records_checked, records_bad, records_changed, dropped;
    uint64_t recoveries, ramp_recoveries, hold_recoveries, reset_fail;
    uint64_t fault_ticks, mode_switches, pushes, payload_steps, id_wraps;
    uint64_t flag_sat, flag_rate, flag_dls, flag_wall, flag_ws, flag_gap, flag_handson;
    uint64_t flag_speed; /* SPEED_LIMIT: braking near a joint limit (row 9) */
    uint64_t flag_thermal; /* THERMAL: a winding past thermal_warn_c, limit folded back */
    double max_T_winding; /* [degC] hottest modelled winding over every cycle */
    double max_tau[3], max_tau_ndob[3], max_tau_comp[3], max_qd_used[3], max_f_hat;
    double max_qd_true[3], q_true_min[3], q_true_max[3], min_abs_detJ;
    double ctl_q_min[3], ctl_q_max[3], ctl_qd_max[3]; /* plant state, no fault and no injection */
    double acc_q_min[3], acc_q_max[3];                /* q of the samples the runtime used */
    double max_track_err; /* |x - x_d| on OK cycles with the blend over [m] */
    double max_sag;       /* |x - x_d| within 2 s after a payload step [m] */
    double max_dtau_step[3];
} counters;

static counters C;
static inj_stats S[INJ_COUNT];
static shadow SH;
static ph15_record g_rec_latch[PH15_RECORD_LEN];
static int32_t g_rec_latch_n;
static int g_msgs;
static volatile double g_sink;

static void msg(const char *fmt, uint64_t k, const char *a, int i, int st, int cause) {
    if (g_msgs < MAX_MSGS) {
        fprintf(stderr, fmt, k, a, i, st, cause);
        ++g_msgs;
    }
}

static void upd_max3(double m[3], const ph15_real v[3]) {
    int i;
    for (i = 0; i < 3; ++i) {
        const double a = fabs((double)v[i]);
        if (a > m[i]) {
            m[i] = a;
        }
    }
}

static int output_finite(const ph15_output *o) {
    const ph15_real *r = (const ph15_real *)(const void *)o;
    const size_t n = offsetof(ph15_output, flags) / sizeof(ph15_real);
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(r[i])) {
            return 0;
        }
    }
    return 1;
}

/* --- reference: a Lissajous figure around the home tip, blended in after every reset ---- */

typedef struct reference {
    double home[3], amp[3], w[3], phase[3];
    double x_reset[3], t_reset, t_blend;
} reference;

static void ref_eval(const reference *r, double t, double x[3], double xd[3], double xdd[3]) {
    double tau = (t - r->t_reset) / r->t_blend;
    double s, s1, s2;
    int i;
    if (tau > 1.0) {
        tau = 1.0;
    }
    s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    s1 = (30.0 * tau * tau - 60.0 * tau * tau * tau + 30.0 * tau * tau * tau * tau) / r->t_blend;
    s2 = (60.0 * tau - 180.0 * tau * tau + 120.0 * tau * tau * tau) / (r->t_blend * r->t_blend);
    if (tau >= 1.0) {
        s = 1.0;
        s1 = 0.0;
        s2 = 0.0;
    }
    for (i = 0; i < 3; ++i) {
        const double ph = r->w[i] * t + r->phase[i];
        const double xt = r->home[i] + r->amp[i] * sin(ph);
        const double vt = r->amp[i] * r->w[i] * cos(ph);
        const double at = -r->amp[i] * r->w[i] * r->w[i] * sin(ph);
        const double e = xt - r->x_reset[i];
        x[i] = r->x_reset[i] + s * e;
        xd[i] = s * vt + s1 * e;
        xdd[i] = s * at + 2.0 * s1 * vt + s2 * e;
    }
}

static void model_x(const ph15_controller *c, const double q[3], double x[3]) {
    const double zero[3] = {0.0, 0.0, 0.0};
    (void)ph15_gen_dynamics_eval(q, zero, c->params.pi_model, x, NULL, NULL, NULL, NULL, NULL);
}

/* --- model maxima for the bounds (--bounds) ------------------------------------------- */

/* Over the plausible box q_i in [q_min_i - m, q_max_i + m] of the controller's model:
 * max |g_i| and max sum_jk |Gamma_ijk| V_j V_k, where (S(q, qd) qd)_i = qd^T Gamma_i(q) qd
 * (polarisation: 6 evaluations per q) and V = the velocity bound. M, S, g do not depend on
 * q1 (rotation about the vertical axis); checked here at random points. Grid h = 0.005 rad
 * over (q2, q3). */
static int print_bounds(const ph15_controller *c, FILE *f) {
    const ph15_config *cfg = &c->params.cfg;
    const double m = cfg->q_plausible_margin;
    const double h = 0.005;
    double V[3], gmax[3] = {0, 0, 0}, smax[3] = {0, 0, 0};
    double q1_dev = 0.0;
    int n2, n3, a, b, i, j, k;
    rng r;
    for (i = 0; i < 3; ++i) {
        V[i] = cfg->v_max[i] + cfg->jump_margin[i] / cfg->dt_min;
    }
    n2 = (int)ceil((cfg->q_max[1] - cfg->q_min[1] + 2.0 * m) / h);
    n3 = (int)ceil((cfg->q_max[2] - cfg->q_min[2] + 2.0 * m) / h);
    for (a = 0; a <= n2; ++a) {
        for (b = 0; b <= n3; ++b) {
            double q[3], qd[3], x[3], J[9], Jd[9], M[9], Sm[9], g[3];
            double hh[3][3]; /* hh[unit or pair][i] */
            double G[3][3][3];
            const double zero[3] = {0.0, 0.0, 0.0};
            q[0] = 0.0;
            q[1] = cfg->q_min[1] - m + (cfg->q_max[1] - cfg->q_min[1] + 2.0 * m) * a / n2;
            q[2] = cfg->q_min[2] - m + (cfg->q_max[2] - cfg->q_min[2] + 2.0 * m) * b / n3;
            (void)ph15_gen_dynamics_eval(q, zero, c->params.pi_model, x, J, Jd, M, Sm, g);
            for (i = 0; i < 3; ++i) {
                if (fabs(g[i]) > gmax[i]) {
                    gmax[i] = fabs(g[i]);
                }
            }
            for (j = 0; j < 3; ++j) { /* unit vectors: Gamma_ijj */
                for (k = 0; k < 3; ++k) {
                    qd[k] = (k == j) ? 1.0 : 0.0;
                }
                (void)ph15_gen_dynamics_eval(q, qd, c->params.pi_model, x, J, Jd, M, Sm, g);
                for (i = 0; i < 3; ++i) {
                    hh[j][i] = Sm[3 * i] * qd[0] + Sm[3 * i + 1] * qd[1] + Sm[3 * i + 2] * qd[2];
                    G[i][j][j] = hh[j][i];
                }
            }
            for (j = 0; j < 3; ++j) {
                for (k = j + 1; k < 3; ++k) {
                    int l;
                    for (l = 0; l < 3; ++l) {
                        qd[l] = (l == j || l == k) ? 1.0 : 0.0;
                    }
                    (void)ph15_gen_dynamics_eval(q, qd, c->params.pi_model, x, J, Jd, M, Sm, g);
                    for (i = 0; i < 3; ++i) {
                        const double s = Sm[3 * i] * qd[0] + Sm[3 * i + 1] * qd[1] +
                                         Sm[3 * i + 2] * qd[2];
                        G[i][j][k] = 0.5 * (s - hh[j][i] - hh[k][i]);
                        G[i][k][j] = G[i][j][k];
                    }
                }
            }
            for (i = 0; i < 3; ++i) {
                double acc = 0.0;
                for (j = 0; j < 3; ++j) {
                    for (k = 0; k < 3; ++k) {
                        acc += fabs(G[i][j][k]) * V[j] * V[k];
                    }
                }
                if (acc > smax[i]) {
                    smax[i] = acc;
                }
            }
        }
    }
    rng_seed(&r, 12345u);
    for (a = 0; a < 64; ++a) { /* q1 invariance of g and S qd */
        double q[3], qa[3], qd[3], x[3], J[9], Jd[9], M[9], Sm[9], g[3], Sb[9], gb[3];
        for (i = 0; i < 3; ++i) {
            q[i] = unif_ab(&r, cfg->q_min[i] - m, cfg->q_max[i] + m);
            qd[i] = unif_ab(&r, -V[i], V[i]);
        }
        memcpy(qa, q, sizeof(q));
        qa[0] = 0.0;
        (void)ph15_gen_dynamics_eval(q, qd, c->params.pi_model, x, J, Jd, M, Sm, g);
        (void)ph15_gen_dynamics_eval(qa, qd, c->params.pi_model, x, J, Jd, M, Sb, gb);
        for (i = 0; i < 3; ++i) {
            double d = fabs(g[i] - gb[i]);
            for (j = 0; j < 3; ++j) {
                d += fabs(Sm[3 * i + j] - Sb[3 * i + j]);
            }
            if (d > q1_dev) {
                q1_dev = d;
            }
        }
    }
    fprintf(f, "{\"grid_h\": %.17g, \"grid_points\": %d, \"V\": [%.17g, %.17g, %.17g],\n",
            h, (n2 + 1) * (n3 + 1), V[0], V[1], V[2]);
    fprintf(f, " \"g_max\": [%.17g, %.17g, %.17g],\n", gmax[0], gmax[1], gmax[2]);
    fprintf(f, " \"Sqd_max\": [%.17g, %.17g, %.17g],\n", smax[0], smax[1], smax[2]);
    fprintf(f, " \"q1_invariance_dev\": %.17g}\n", q1_dev);
    return 0;
}

/* --- the soak --------------------------------------------------------------------------- */

static int parse(int argc, char **argv, options *o) {
    int a;
    o->steps = 100000u;
    o->seed = 1u;
    o->rate = 1.0e-3;
    o->id0 = 0xFFFFFFFFu - 5000u;
    o->reaction = 2;
    o->host_qd = 0;
    o->disturb = 1;
    o->trig_floor = 0;
    o->alloc_canary = 0;
    o->quiet = 0;
    o->json = NULL;
    o->param_writer = 0;
    o->param_period_us = 0.0;
    o->param_log = NULL;
    o->param_replay = NULL;
    for (a = 1; a < argc; ++a) {
        const char *s = argv[a];
        const char *v = a + 1 < argc ? argv[a + 1] : NULL;
        if (strcmp(s, "--steps") == 0 && v) {
            o->steps = strtoull(v, NULL, 10);
            ++a;
        } else if (strcmp(s, "--seed") == 0 && v) {
            o->seed = strtoull(v, NULL, 10);
            ++a;
        } else if (strcmp(s, "--rate") == 0 && v) {
            o->rate = strtod(v, NULL);
            ++a;
        } else if (strcmp(s, "--id0") == 0 && v) {
            o->id0 = (uint32_t)strtoul(v, NULL, 10);
            ++a;
        } else if (strcmp(s, "--reaction") == 0 && v) {
            o->reaction = strcmp(v, "ramp") == 0 ? 0 : strcmp(v, "hold") == 0 ? 1 : 2;
            ++a;
        } else if (strcmp(s, "--json") == 0 && v) {
            o->json = v;
            ++a;
        } else if (strcmp(s, "--param-writer") == 0 && v) {
            o->param_writer = 1;
            o->param_period_us = strtod(v, NULL);
            ++a;
        } else if (strcmp(s, "--param-log") == 0 && v) {
            o->param_log = v;
            ++a;
        } else if (strcmp(s, "--param-replay") == 0 && v) {
            o->param_replay = v;
            ++a;
        } else if (strcmp(s, "--host-qd") == 0) {
            o->host_qd = 1;
        } else if (strcmp(s, "--no-disturb") == 0) {
            o->disturb = 0;
        } else if (strcmp(s, "--trig-floor") == 0) {
            o->trig_floor = 1;
        } else if (strcmp(s, "--alloc-canary") == 0) {
            o->alloc_canary = 1;
        } else if (strcmp(s, "--quiet") == 0) {
            o->quiet = 1;
        } else if (strcmp(s, "--bounds") == 0) {
            o->steps = 0u;
            o->rate = -1.0; /* marker */
        } else {
            fprintf(stderr, "soak: unknown or incomplete option %s\n", s);
            return 0;
        }
    }
    if (!(o->rate >= 0.0 && o->rate <= 1.0) && o->rate != -1.0) {
        fprintf(stderr, "soak: --rate must be in [0, 1]\n");
        return 0;
    }
    if (o->param_writer && (o->param_replay != NULL || !(o->param_period_us >= 0.0 &&
                                                         o->param_period_us <= 1e6))) {
        fprintf(stderr, "soak: --param-writer needs a period in [0, 1e6] us and no --param-replay\n");
        return 0;
    }
    return 1;
}

static void controller_config(ph15_config *cfg, int reaction) {
    ph15_config_default(cfg);
    cfg->fault_reaction = reaction ? PH15_REACT_HOLD : PH15_REACT_RAMP;
}

/* --- row 21: the parameter writer -------------------------------------------------------- */

#define PW_LOG_CAP (1u << 20)   /* apply schedule entries kept (one take per ~20 cycles) */
#define PW_REFUSE_EVERY 50u     /* every 50th attempt publishes an invalid config */

/* Version v's configuration: gains K in [5, 10] N/m, D in [4, 7] N s/m, blend time in
 * [30, 80] ms, fault reaction by parity. Fields the soak's bounds depend on (Y, limits,
 * v_max, tau_max, reject counters) are the defaults' in every set. */
static void writer_cfg(ph15_config *cfg, uint32_t v) {
    int i;
    controller_config(cfg, (int)(v & 1u));
    for (i = 0; i < 9; i += 4) {
        cfg->K[i] = 5.0 + 0.5 * (double)(v % 11u);
        cfg->D[i] = 4.0 + 0.5 * (double)(v % 7u);
    }
    cfg->blend_time = 0.03 + 0.01 * (double)(v % 6u);
}

typedef struct pw_writer_stats { /* the writer thread's own counts (read after join) */
    uint64_t attempts, published, refused, errors, ack_regressions;
} pw_writer_stats;

typedef struct pw_reader_stats { /* the RT loop's counts */
    uint64_t applied, applied_in_fault, torn, regressions, apply_errors, replay_errors;
    uint32_t last_version, max_gap;
    uint32_t sched_n, sched_i;
    uint64_t sched_dropped;
} pw_reader_stats;

static ph15_update_mailbox g_mb;
static uint32_t g_pw_stop; /* atomic: the RT loop has finished */
static double g_pw_period_us;
static pw_writer_stats g_pww;
static pw_reader_stats g_pwr;
static uint32_t g_sched_k[PW_LOG_CAP], g_sched_v[PW_LOG_CAP];
static ph15_params g_pw_check; /* the RT loop's scratch for the torn-set check */

static void *param_writer(void *arg) {
    uint32_t next = 1u, last_ack = 0u;
    (void)arg;
    while (!__atomic_load_n(&g_pw_stop, __ATOMIC_ACQUIRE)) {
        ph15_config cfg;
        ph15_config_error err;
        uint32_t v = 0u, ack;
        g_pww.attempts += 1u;
        writer_cfg(&cfg, next);
        if (g_pww.attempts % PW_REFUSE_EVERY == 0u) {
            cfg.K[4] = -1.0; /* not PSD: refused, nothing published */
            if (ph15_update_publish(&g_mb, &cfg, &err, &v) != PH15_ERR_CONFIG ||
                strcmp(err.field, "K") != 0 || v != 0u) {
                g_pww.errors += 1u;
            }
            g_pww.refused += 1u;
        } else if (ph15_update_publish(&g_mb, &cfg, &err, &v) != PH15_OK || v != next) {
            g_pww.errors += 1u;
        } else {
            g_pww.published += 1u;
            next += 1u;
        }
        ack = ph15_update_applied_version(&g_mb); /* which set the RT side runs */
        if ((int32_t)(ack - last_ack) < 0) {
            g_pww.ack_regressions += 1u;
        }
        last_ack = ack;
        if (g_pw_period_us > 0.0) {
            struct timespec ts;
            ts.tv_sec = (time_t)(g_pw_period_us / 1e6);
            ts.tv_nsec = (long)(fmod(g_pw_period_us, 1e6) * 1e3);
            (void)nanosleep(&ts, NULL);
        }
    }
    return NULL;
}

static int read_schedule(const char *path) {
    FILE *f = fopen(path, "r");
    unsigned long k, v;
    if (f == NULL) {
        fprintf(stderr, "soak: cannot read %s\n", path);
        return 0;
    }
    while (fscanf(f, "%lu %lu", &k, &v) == 2) {
        if (g_pwr.sched_n >= PW_LOG_CAP || v == 0u) {
            fclose(f);
            fprintf(stderr, "soak: bad or too long schedule %s\n", path);
            return 0;
        }
        g_sched_k[g_pwr.sched_n] = (uint32_t)k;
        g_sched_v[g_pwr.sched_n] = (uint32_t)v;
        g_pwr.sched_n += 1u;
    }
    fclose(f);
    return 1;
}

/* The cycle boundary of cycle k: take a new set if there is one (threaded run), or the
 * logged one (replay); check it and log it. */
static void param_cycle_boundary(const options *o, ph15_controller *ctl, uint64_t k,
                                 int faulted) {
    uint32_t v = 0u;
    int32_t r = PH15_UPDATE_NONE;
    if (o->param_replay != NULL) {
        if (g_pwr.sched_i < g_pwr.sched_n && g_sched_k[g_pwr.sched_i] == (uint32_t)k) {
            ph15_config cfg;
            v = g_sched_v[g_pwr.sched_i];
            g_pwr.sched_i += 1u;
            writer_cfg(&cfg, v);
            if (ph15_update_publish(&g_mb, &cfg, NULL, NULL) != PH15_OK ||
                ph15_update_apply(ctl, &g_mb, NULL) != PH15_UPDATE_TAKEN) {
                g_pwr.replay_errors += 1u;
                return;
            }
            r = PH15_UPDATE_TAKEN;
        }
    } else {
        r = ph15_update_apply(ctl, &g_mb, &v);
    }
    if (r < 0) {
        g_pwr.apply_errors += 1u;
    }
    if (r != PH15_UPDATE_TAKEN) {
        return;
    }
    {
        ph15_config cfg;
        const uint32_t gap = v - g_pwr.last_version;
        g_pwr.applied += 1u;
        g_pwr.applied_in_fault += faulted ? 1u : 0u;
        if ((int32_t)gap <= 0) {
            g_pwr.regressions += 1u;
        } else if (gap > g_pwr.max_gap) {
            g_pwr.max_gap = gap;
        }
        g_pwr.last_version = v;
        writer_cfg(&cfg, v); /* what version v must be, bit for bit */
        if (ph15_params_derive(&g_pw_check, &cfg, NULL) != PH15_OK ||
            memcmp(&g_pw_check, &ctl->params, sizeof(g_pw_check)) != 0) {
            g_pwr.torn += 1u;
        }
        if (o->param_replay == NULL) {
            if (g_pwr.sched_n < PW_LOG_CAP) {
                g_sched_k[g_pwr.sched_n] = (uint32_t)k;
                g_sched_v[g_pwr.sched_n] = v;
                g_pwr.sched_n += 1u;
            } else {
                g_pwr.sched_dropped += 1u;
            }
        }
    }
}

static void shadow_push(const ph15_input *in, ph15_status st, const ph15_output *out) {
    ph15_record *r = &SH.r[SH.n % SHADOW_LEN];
    memset(r, 0, sizeof(*r));
    r->sample_id = in->sample_id;
    r->status = (int32_t)st;
    r->cause = st == PH15_OK ? PH15_CAUSE_NONE : st == PH15_REJECTED ? out->reject_cause : out->fault;
    r->flags = out->flags; /* a rejected cycle reports the thermal model's flag too */
    r->dt = in->dt;
    memcpy(r->q, in->q, sizeof(r->q));
    memcpy(r->tau, out->tau, sizeof(r->tau));
    /* ph15.h ph15_record: the cycle's estimate; for a rejected or faulted cycle (no
     * observer update) the last accepted cycle's, taken here from the outputs */
    if (st == PH15_OK) {
        memcpy(SH.ndob_ok, out->tau_ndob, sizeof(SH.ndob_ok));
    }
    memcpy(r->tau_ndob, SH.ndob_ok, sizeof(r->tau_ndob));
    SH.n += 1u;
}

/* row 22: the record at the latch = the last min(50, cycles since reset) cycles */
static int record_matches(const ph15_controller *c) {
    ph15_record rec[PH15_RECORD_LEN + 2];
    const int32_t n = ph15_record_copy(&c->state, rec, PH15_RECORD_LEN + 2);
    const uint64_t want = SH.n < PH15_RECORD_LEN ? SH.n : PH15_RECORD_LEN;
    int32_t i;
    g_rec_latch_n = n;
    memcpy(g_rec_latch, rec, sizeof(g_rec_latch));
    if ((uint64_t)n != want) {
        C.dropped += 1u;
        return 0;
    }
    for (i = 0; i < n; ++i) {
        const ph15_record *e = &SH.r[(SH.n - (uint64_t)n + (uint64_t)i) % SHADOW_LEN];
        if (memcmp(&rec[i], e, sizeof(*e)) != 0) {
            return 0;
        }
    }
    return n > 0 && rec[n - 1].status == PH15_FAULTED && rec[n - 1].cause == c->state.fault;
}

static int record_unchanged(const ph15_controller *c) {
    ph15_record rec[PH15_RECORD_LEN];
    const int32_t n = ph15_record_copy(&c->state, rec, PH15_RECORD_LEN);
    return n == g_rec_latch_n && memcmp(rec, g_rec_latch, (size_t)n * sizeof(rec[0])) == 0;
}

static double qnan_value(rng *r) {
    static const uint64_t bits[4] = {0x7FF8000000000000ull, 0x7FF0000000000001ull,
                                     0xFFF8000000000123ull, 0x7FF0000000000000ull};
    const int k = pick(r, 5);
    double v;
    if (k == 4) {
        return -HUGE_VAL;
    }
    memcpy(&v, &bits[k], sizeof(v)); /* qNaN, sNaN, -NaN with payload, +Inf */
    return v;
}

static void start_injection(injection *inj, int type, rng *r, const ph15_config *cfg,
                            const double q_meas[3]) {
    const int j = pick(r, 3);
    memset(inj, 0, sizeof(*inj));
    inj->type = type;
    inj->j = j;
    inj->len = 1;
    switch (type) {
    case INJ_Q_NAN_1:
    case INJ_Q_NAN_P:
        inj->cause = PH15_CAUSE_Q_NONFINITE;
        inj->value = qnan_value(r);
        break;
    case INJ_Q_RANGE_1:
    case INJ_Q_RANGE_P: {
        const int k = pick(r, 3);
        inj->cause = PH15_CAUSE_Q_RANGE;
        inj->value = k == 0 ? 1e308 : k == 1 ? -1e308
                     : (pick(r, 2) ? cfg->q_max[j] + cfg->q_plausible_margin + unif_ab(r, 1e-3, 1.0)
                                   : cfg->q_min[j] - cfg->q_plausible_margin - unif_ab(r, 1e-3, 1.0));
        break;
    }
    case INJ_QD_NAN_1:
    case INJ_QD_NAN_P:
        inj->cause = PH15_CAUSE_QD_NONFINITE;
        inj->value = qnan_value(r);
        break;
    case INJ_QD_RANGE_1:
    case INJ_QD_RANGE_P:
        inj->cause = PH15_CAUSE_QD_RANGE;
        inj->value = (pick(r, 2) ? 1.0 : -1.0) * cfg->v_max[j] * unif_ab(r, 1.001, 1e6);
        break;
    case INJ_REF_NAN_1:
    case INJ_REF_NAN_P:
        inj->cause = PH15_CAUSE_REF_NONFINITE;
        inj->value = qnan_value(r);
        inj->n_old = pick(r, 3); /* which of x_d, xd_d, xdd_d */
        break;
    case INJ_REF_RANGE_1:
    case INJ_REF_RANGE_P: {
        const int which = pick(r, 3);
        const double lim = which == 0 ? cfg->ref_pos_limit
                           : which == 1 ? cfg->ref_vel_limit : cfg->ref_acc_limit;
        inj->cause = PH15_CAUSE_REF_RANGE;
        inj->n_old = which;
        inj->value = (pick(r, 2) ? 1.0 : -1.0) * lim * unif_ab(r, 1.001, 100.0);
        break;
    }
    case INJ_DT_1:
    case INJ_DT_P: {
        static const double bad[8] = {0.0, -1e-3, 2e-3, 10e-3, 0.4e-3, 1e9, 0.0, 0.0};
        const int k = pick(r, 8);
        inj->cause = PH15_CAUSE_DT;
        inj->value = k < 6 ? bad[k] : (k == 6 ? qnan_value(r) : HUGE_VAL);
        break;
    }
    case INJ_STALE:
        inj->cause = PH15_CAUSE_STALE;
        inj->len = 1 + pick(r, 6); /* k = 1..6 read failures */
        inj->latch_at = inj->len > cfg->max_stale_cycles ? cfg->max_stale_cycles + 1 : 0;
        break;
    case INJ_REORDER:
        inj->cause = PH15_CAUSE_REORDERED;
        inj->n_old = 1 + pick(r, 3); /* late samples 1..3 */
        inj->len = 1 + inj->n_old;
        inj->latch_at = inj->n_old > cfg->max_stale_cycles ? cfg->max_stale_cycles + 2 : 0;
        break;
    case INJ_JUMP_1:
    case INJ_JUMP_P: {
        const double mid = 0.5 * (cfg->q_min[j] + cfg->q_max[j]);
        const double sgn = q_meas[j] < mid ? 1.0 : -1.0; /* toward the middle: stays plausible */
        inj->cause = PH15_CAUSE_ENCODER_JUMP;
        inj->value = sgn * (type == INJ_JUMP_1
                                ? unif_ab(r, 1.2, 40.0) * (cfg->v_max[j] * DT + cfg->jump_margin[j])
                                : unif_ab(r, 0.05, 0.25));
        break;
    }
    case INJ_FROZEN:
        inj->cause = PH15_CAUSE_ENCODER_FROZEN;
        inj->n_old = 50 + pick(r, 400); /* frozen cycles */
        inj->len = inj->n_old + 3;      /* + release window */
        break;
    case INJ_DEVICE:
        inj->cause = PH15_CAUSE_DEVICE;
        inj->latch_at = 1;
        break;
    case INJ_STALL: {
        static const double stall[3] = {5e-3, 30e-3, 100e-3};
        inj->cause = PH15_CAUSE_DT;
        inj->value = stall[pick(r, 3)];
        inj->len = 4; /* the stalled sample + 3 release cycles */
        /* 1: the runtime credits the stall as the time it took (dt <= dt_stall_max) */
        inj->n_old = inj->value <= cfg->dt_stall_max;
        break;
    }
    case INJ_SEU:
        inj->cause = PH15_CAUSE_NUMERIC;
        inj->n_old = pick(r, 2); /* 0: observer state z, 1: velocity filter state */
        inj->value = qnan_value(r);
        inj->latch_at = 1;
        break;
    case INJ_PAYLOAD:
        inj->cause = PH15_CAUSE_NONE;
        inj->len = 2000; /* watch 2 s for sag and spurious reactions */
        break;
    default:
        break;
    }
    if (type == INJ_Q_NAN_P || type == INJ_Q_RANGE_P || type == INJ_QD_NAN_P ||
        type == INJ_QD_RANGE_P || type == INJ_REF_NAN_P || type == INJ_REF_RANGE_P ||
        type == INJ_JUMP_P) {
        inj->len = 2 + pick(r, 50);
        inj->latch_at = cfg->max_invalid_cycles + 1;
    }
    if (type == INJ_DT_P) {
        inj->len = cfg->max_dt_cycles + 1 + pick(r, 20);
        inj->latch_at = cfg->max_dt_cycles + 1;
    }
}

/* the counters of one finished injection */
static void finish_injection(const injection *inj, int first_bad, int32_t fault_cause) {
    inj_stats *ss = &S[inj->type];
    if (inj->detect_i > 0) {
        const int32_t d = inj->detect_i - first_bad;
        ss->detect_min = d < ss->detect_min ? d : ss->detect_min;
        ss->detect_max = d > ss->detect_max ? d : ss->detect_max;
    }
    if (inj->latched) {
        const int32_t l = inj->latch_i - first_bad + 1;
        ss->latched += 1u;
        ss->latch_min = l < ss->latch_min ? l : ss->latch_min;
        ss->latch_max = l > ss->latch_max ? l : ss->latch_max;
    } else if (inj->latch_at) {
        ss->wrong += 1u; /* a fault was due and did not latch */
    }
    if (inj->type == INJ_FROZEN || inj->type == INJ_STALL) {
        const int32_t fc = inj->latched ? fault_cause : PH15_CAUSE_NONE;
        ss->outcome[fc == PH15_CAUSE_NONE ? 0 : fc == PH15_CAUSE_ENCODER_FROZEN ? 1
                    : fc == PH15_CAUSE_ENCODER_JUMP ? 2 : fc == PH15_CAUSE_Q_RANGE ? 3 : 4] += 1u;
    }
}

/* The time the runtime credits a sample it does not use with (ph15_step.c reject(),
 * fault_reaction()), written out here from the documented rule: in.dt if finite and in
 * (0, dt_stall_max] (a stall: the held torque acted that long), else dt_nominal. */
static double held_interval(const ph15_config *cfg, double dt) {
    return (isfinite(dt) && dt > 0.0 && dt <= cfg->dt_stall_max) ? dt : cfg->dt_nominal;
}

/* The longest interval the runtime's torque-rate limit is given (ph15.h, ph15_params
 * dt_rate_cap), from the config: dt_max (1 + the largest tolerated rejection run). */
static double rate_cap(const ph15_config *cfg) {
    int32_t run = cfg->max_dt_cycles;
    run = cfg->max_stale_cycles > run ? cfg->max_stale_cycles : run;
    run = cfg->max_invalid_cycles > run ? cfg->max_invalid_cycles : run;
    return cfg->dt_max * (1.0 + (double)run);
}

/* Is (st, cause) what injection cycle i of inj must give? */
static int outcome_ok(const injection *inj, int i, ph15_status st, const ph15_output *out) {
    const int rej = st == PH15_REJECTED, flt = st == PH15_FAULTED;
    switch (inj->type) {
    case INJ_FROZEN: /* frozen: not detectable while the law does not push */
        if (i <= inj->n_old) {
            return st == PH15_OK || (flt && out->fault == PH15_CAUSE_ENCODER_FROZEN);
        }
        /* release: the arm moved (it may have run away out of the plausible box while
         * the observer wound up the torque): a jump, or q out of range */
        return st == PH15_OK ||
               (rej && (out->reject_cause == PH15_CAUSE_ENCODER_JUMP ||
                        out->reject_cause == PH15_CAUSE_Q_RANGE)) ||
               (flt && (out->fault == PH15_CAUSE_ENCODER_JUMP ||
                        out->fault == PH15_CAUSE_Q_RANGE));
    case INJ_STALL:
        if (i == 1) {
            return rej && out->reject_cause == PH15_CAUSE_DT;
        }
        if (inj->n_old) {
            /* credited stall: the next sample sees the arm's motion over the true interval,
             * within the jump bound v_max dt: fresh torque at once, no encoder_jump */
            return st == PH15_OK;
        }
        /* a stall beyond dt_stall_max is credited one period: the motion may exceed the
         * jump bound */
        return st == PH15_OK || (rej && out->reject_cause == PH15_CAUSE_ENCODER_JUMP) ||
               (flt && out->fault == PH15_CAUSE_ENCODER_JUMP);
    case INJ_PAYLOAD:
        return st == PH15_OK;
    case INJ_REORDER:
        if (i == 1) {
            return st == PH15_OK;
        }
        break;
    default:
        break;
    }
    if (inj->latch_at && i >= inj->latch_at) {
        return flt && out->fault == inj->cause;
    }
    return rej && out->reject_cause == inj->cause;
}

int main(int argc, char **argv) {
    options o;
    ph15sim_plant_config pc;
    static ph15sim_plant plant;
    static ph15_controller ctl;
    ph15_config cfg;
    ph15_config_error cerr;
    ph15_input in, last_in;
    ph15_output out, prev_out;
    reference ref;
    injection inj;
    rng rr;
    double q_meas[3], t = 0.0, F[3] = {0, 0, 0}, F_peak[3] = {0, 0, 0};
    double push_t0 = 0.0, push_T = 0.0, held_apply[3] = {0, 0, 0};
    uint64_t k, cool = COOLDOWN_TICKS, fault_since = 0u, rest_ticks = 0u;
    uint64_t hash = 0xcbf29ce484222325ull, plant_hash = 0xcbf29ce484222325ull;
    uint64_t alloc0, alloc1, free0, free1, alloc_init;
    uint32_t dev_id;
    int active = 0, faulted = 0, reaction, push_on = 0, i, bag[INJ_COUNT], bag_n = 0;
    int32_t fault_cause = PH15_CAUSE_NONE;
    unsigned char *scratch;
    FILE *jf;
    pthread_t pw_thread;

    if (!parse(argc, argv, &o)) {
        return 2;
    }
    /* init ------------------------------------------------------------------------------ */
    scratch = (unsigned char *)calloc(4096u, 1u); /* the soak's own buffer: proves the shim */
    if (scratch == NULL) {
        return 3;
    }
    memset(&C, 0, sizeof(C));
    memset(S, 0, sizeof(S));
    memset(&SH, 0, sizeof(SH));
    for (i = 0; i < INJ_COUNT; ++i) {
        S[i].detect_min = S[i].latch_min = INT32_MAX;
        S[i].detect_max = S[i].latch_max = -1;
    }
    for (i = 0; i < 3; ++i) {
        C.q_true_min[i] = C.ctl_q_min[i] = C.acc_q_min[i] = HUGE_VAL;
        C.q_true_max[i] = C.ctl_q_max[i] = C.acc_q_max[i] = -HUGE_VAL;
    }
    C.min_abs_detJ = HUGE_VAL;
    rng_seed(&rr, o.seed ^ 0x5eed5eed5eedull);
    reaction = o.reaction == 1 ? 1 : 0;
    controller_config(&cfg, reaction);
    if (ph15_init(&ctl, &cfg, &cerr) != PH15_OK) {
        fprintf(stderr, "soak: ph15_init: %s %s\n", cerr.field, cerr.reason);
        return 3;
    }
    if (o.rate == -1.0) {
        free(scratch);
        return print_bounds(&ctl, stdout);
    }
    memset(&pc, 0, sizeof(pc));
    memcpy(pc.p, k_plant_p, sizeof(pc.p));
    pc.p[PH15_P_PAYLOAD_MASS] = PLANT_PAYLOAD0;
    memcpy(pc.q0, k_q_home, sizeof(pc.q0));
    pc.friction = 1;
    pc.hard_stops = 1;
    pc.quantize = 1;
    pc.integrator = PH15SIM_RK4;
    pc.substeps = 4;
    pc.seed = o.seed;
    memcpy(pc.friction_viscous, k_fric_visc, sizeof(pc.friction_viscous));
    memcpy(pc.friction_coulomb, k_fric_coul, sizeof(pc.friction_coulomb));
    pc.friction_tanh_gain = k_fric_gain;
    memcpy(pc.joint_lower, k_joint_lower, sizeof(pc.joint_lower));
    memcpy(pc.joint_upper, k_joint_upper, sizeof(pc.joint_upper));
    pc.coupling_lower = k_coupling_lower;
    pc.coupling_upper = k_coupling_upper;
    pc.stop_k = k_stop_k;
    pc.stop_d = k_stop_d;
    for (i = 0; i < 3; ++i) {
        pc.noise_std[i] = NOISE_STD;
        pc.resolution[i] = 6.283185307179586 / (k_counts * k_gear[i]);
    }
    pc.rtol = 1e-8;
    pc.atol = 1e-10;
    if (ph15sim_plant_init(&plant, &pc) != PH15SIM_OK) {
        fprintf(stderr, "soak: plant init failed\n");
        return 3;
    }
    for (i = 0; i < 3; ++i) {
        ref.amp[i] = i == 2 ? 0.015 : 0.02;
        ref.phase[i] = unif_ab(&rr, 0.0, 6.283185307179586);
    }
    ref.w[0] = 6.283185307179586 * 0.13;
    ref.w[1] = 6.283185307179586 * 0.21;
    ref.w[2] = 6.283185307179586 * 0.17;
    model_x(&ctl, k_q_home, ref.home);
    ref.t_blend = 1.0;

    dev_id = o.id0;
    (void)ph15sim_plant_measure(&plant, q_meas);
    if (ph15_reset(&ctl, q_meas, dev_id) != PH15_OK) {
        fprintf(stderr, "soak: ph15_reset failed\n");
        return 3;
    }
    model_x(&ctl, q_meas, ref.x_reset);
    ref.t_reset = 0.0;
    memset(&in, 0, sizeof(in));
    memset(&last_in, 0, sizeof(last_in));
    memset(&out, 0, sizeof(out));
    memset(&prev_out, 0, sizeof(prev_out));
    memset(&inj, 0, sizeof(inj));
    if (ph15sim_plant_advance(&plant, 0.0, DT, held_apply) != PH15SIM_OK) {
        return 3;
    }
    t = DT;
    if (ph15_update_init(&g_mb) != PH15_OK) {
        return 3;
    }
    memset(&g_pwr, 0, sizeof(g_pwr));
    memset(&g_pww, 0, sizeof(g_pww));
    g_pw_period_us = o.param_period_us;
    if (o.param_replay != NULL && !read_schedule(o.param_replay)) {
        return 3;
    }
    if (o.param_writer && pthread_create(&pw_thread, NULL, param_writer, NULL) != 0) {
        fprintf(stderr, "soak: cannot start the parameter writer thread\n");
        return 3;
    }
    alloc_init = soak_alloc_calls();
    alloc0 = soak_alloc_calls();
    free0 = soak_free_calls();

    /* the loop ---------------------------------------------------------------------------- */
    for (k = 1; k <= o.steps; ++k) {
        ph15_input good;
        ph15_status st;
        double tau_apply[3], q_true[3], qd_true[3], dt_eff, pending, sample_dt = DT;
        int valid, i_inj = 0, first_bad, rej, flt;
        const uint32_t prev_id = dev_id;

        if (o.param_writer || o.param_replay != NULL) {
            param_cycle_boundary(&o, &ctl, k, faulted); /* row 21: a cycle boundary */
        }
        if (o.alloc_canary && k == o.steps / 2u + 1u) {
            void *p = malloc(16u); /* deliberate: the counter must report exactly 1 */
            g_sink += p != NULL ? 1.0 : 0.0;
            free(p);
        }
        /* disturbances: tip pushes (half-sine, 0.2..1.5 N, 0.1..1 s), mode switches --------- */
        if (o.disturb) {
            if (!push_on && !faulted && unif(&rr) < 5e-4) {
                double nrm = 0.0;
                for (i = 0; i < 3; ++i) {
                    F_peak[i] = normal01(&rr);
                    nrm += F_peak[i] * F_peak[i];
                }
                nrm = unif_ab(&rr, 0.2, 1.5) / sqrt(nrm);
                for (i = 0; i < 3; ++i) {
                    F_peak[i] *= nrm;
                }
                push_on = 1;
                push_t0 = t;
                push_T = unif_ab(&rr, 0.1, 1.0);
                C.pushes += 1u;
            }
            if (!faulted && unif(&rr) < 2e-4) {
                static const int32_t modes[10] = {0, 1, 1, 1, 1, 2, 2, 3, 3, 3};
                if (ph15_set_mode(&ctl, modes[pick(&rr, 10)]) == PH15_OK) {
                    C.mode_switches += 1u;
                }
            }
        }
        if (push_on) {
            const double s = (t - push_t0) / push_T;
            if (s >= 1.0 || faulted) { /* a hand lets go of a limp arm */
                push_on = 0;
                F[0] = F[1] = F[2] = 0.0;
            } else {
                const double env = sin(3.141592653589793 * s);
                for (i = 0; i < 3; ++i) {
                    F[i] = F_peak[i] * env;
                }
            }
        }

        /* start an injection (before the sample: a stall delays it, a payload is on it) ---- */
        if (!active && !faulted && cool == 0u && o.rate > 0.0 && unif(&rr) < o.rate) {
            if (bag_n == 0) { /* shuffle bag: every type once per INJ_COUNT injections */
                for (i = 0; i < INJ_COUNT; ++i) {
                    bag[i] = i;
                }
                for (i = INJ_COUNT - 1; i > 0; --i) {
                    const int r = pick(&rr, i + 1), tmp = bag[i];
                    bag[i] = bag[r];
                    bag[r] = tmp;
                }
                bag_n = INJ_COUNT;
            }
            start_injection(&inj, bag[--bag_n], &rr, &ctl.params.cfg, plant.q);
            if (inj.type == INJ_SEU && o.host_qd) {
                inj.n_old = 0; /* the host's qd overwrites the filter state */
            }
            active = 1;
            S[inj.type].count += 1u;
            if (inj.type == INJ_PAYLOAD) {
                double pm = plant.p[PH15_P_PAYLOAD_MASS];
                pm = pm < PLANT_PAYLOAD0 + 1e-9 ? pm + PAYLOAD_STEP : pm - PAYLOAD_STEP;
                (void)ph15sim_plant_set_payload(&plant, pm);
                C.payload_steps += 1u;
            } else if (inj.type == INJ_STALL) {
                /* the loop thread stalls: the plant runs on under the held torque */
                if (ph15sim_plant_advance(&plant, t, inj.value - DT, held_apply) != PH15SIM_OK) {
                    fprintf(stderr, "soak: plant failed in a stall at cycle %" PRIu64 "\n", k);
                    return 4;
                }
                t += inj.value - DT;
                sample_dt = inj.value;
            } else if (inj.type == INJ_REORDER) {
                dev_id += (uint32_t)inj.n_old; /* the newest sample overtakes n_old others */
            }
        }

        /* the sample ------------------------------------------------------------------ */
        (void)ph15sim_plant_measure(&plant, q_meas);
        (void)ph15sim_plant_get_state(&plant, q_true, qd_true);
        dev_id += 1u;
        if (dev_id < prev_id) {
            C.id_wraps += 1u;
        }
        memset(&good, 0, sizeof(good));
        good.sample_id = dev_id;
        good.device_ok = 1;
        good.dt = sample_dt;
        memcpy(good.q, q_meas, sizeof(good.q));
        good.qd_valid = o.host_qd;
        if (o.host_qd) {
            memcpy(good.qd, qd_true, sizeof(good.qd));
        }
        ref_eval(&ref, t, good.x_d, good.xd_d, good.xdd_d);
        in = good;
        first_bad = 1;
        if (active) {
            inj.i += 1;
            i_inj = inj.i;
            switch (inj.type) {
            case INJ_Q_NAN_1: case INJ_Q_NAN_P: case INJ_Q_RANGE_1: case INJ_Q_RANGE_P:
                in.q[inj.j] = inj.value;
                break;
            case INJ_QD_NAN_1: case INJ_QD_NAN_P: case INJ_QD_RANGE_1: case INJ_QD_RANGE_P:
                in.qd_valid = 1;
                memcpy(in.qd, qd_true, sizeof(in.qd));
                in.qd[inj.j] = inj.value;
                break;
            case INJ_REF_NAN_1: case INJ_REF_NAN_P: case INJ_REF_RANGE_1: case INJ_REF_RANGE_P:
                (inj.n_old == 0 ? in.x_d : inj.n_old == 1 ? in.xd_d : in.xdd_d)[inj.j] = inj.value;
                break;
            case INJ_DT_1: case INJ_DT_P:
                in.dt = inj.value;
                break;
            case INJ_STALE: /* row 15, read failure: the host hands over its last sample */
                in = last_in;
                break;
            case INJ_REORDER: /* ids 4, 1, 2, 3 (libfranka's pattern): late ones older */
                first_bad = 2;
                if (inj.i >= 2) {
                    in.sample_id = good.sample_id - (uint32_t)(inj.n_old + 1);
                }
                break;
            case INJ_JUMP_1: case INJ_JUMP_P:
                in.q[inj.j] += inj.value;
                break;
            case INJ_FROZEN:
                if (inj.i <= inj.n_old) {
                    memcpy(in.q, last_in.q, sizeof(in.q));
                }
                break;
            case INJ_DEVICE:
                in.device_ok = 0;
                break;
            case INJ_SEU: /* a bit flip turns one state value into NaN / Inf */
                if (inj.n_old == 0) {
                    ctl.state.z[inj.j] = inj.value;
                } else {
                    ctl.state.qd_filt[inj.j] = inj.value;
                }
                break;
            default:
                break;
            }
        }

        /* step --------------------------------------------------------------------------- */
        pending = (double)ctl.state.dt_pending;
        valid = ph15_check_input(&ctl.params, &ctl.state, &in) == PH15_CAUSE_NONE;
        dt_eff = valid ? in.dt + pending : held_interval(&ctl.params.cfg, in.dt);
        dt_eff = fmin(dt_eff, rate_cap(&ctl.params.cfg));
        prev_out = out;
        if (o.trig_floor) {
            g_sink += soak_trig_floor(in.q);
        }
        st = ph15_step(&ctl, &in, &out);
        if ((int)st < 0) {
            fprintf(stderr, "soak: ph15_step returned %d at cycle %" PRIu64 "\n", (int)st, k);
            return 4;
        }
        rej = st == PH15_REJECTED;
        flt = st == PH15_FAULTED;
        hash = fnv1a(hash, &out, sizeof(out));
        {
            const int32_t st32 = (int32_t)st;
            hash = fnv1a(hash, &st32, sizeof(st32));
        }
        plant_hash = fnv1a(plant_hash, q_true, sizeof(q_true));
        C.status[st] += 1u;
        shadow_push(&in, st, &out);
        if (!(active && inj.type == INJ_STALE)) {
            last_in = in; /* the last sample handed over (a frozen q stays frozen) */
        }

        /* per-cycle invariants ------------------------------------------------------------ */
        if (!output_finite(&out)) {
            C.nonfinite += 1u;
        }
        for (i = 0; i < 3; ++i) {
            const double lim = (double)ctl.params.cfg.tau_max[i];
            const double step = (double)ctl.params.cfg.dtau_max[i] * dt_eff;
            const double d = fabs((double)out.tau[i] - (double)prev_out.tau[i]);
            if (!(fabs((double)out.tau[i]) <= lim)) {
                C.tau_limit_viol += 1u;
            }
            if (!(d <= step * (1.0 + 1e-12) + 1e-15)) {
                C.rate_viol += 1u;
            }
            if (d > C.max_dtau_step[i]) {
                C.max_dtau_step[i] = d;
            }
        }
        if (rej && memcmp(out.tau, prev_out.tau, sizeof(out.tau)) != 0) {
            C.hold_viol += 1u;
        }
        for (i = 0; i < 3; ++i) {
            /* the thermal foldback (ph15_safety.c's rule, written here from the reported
             * winding temperature): tau_max below thermal_warn_c, tau_cont at thermal_max_c,
             * linear between; the torque within it, or walking down to a limit that fell
             * below it (an audit's never-folding-back mutant passed every other check) */
            const ph15_config *fc = &ctl.params.cfg;
            const double warn = (double)fc->thermal_warn_c, tmax = (double)fc->thermal_max_c;
            double frac = ((double)out.T_winding[i] - warn) / (tmax - warn), want;
            frac = frac < 0.0 ? 0.0 : (frac > 1.0 ? 1.0 : frac);
            want = (double)fc->tau_max[i] - frac * (double)(fc->tau_max[i] - fc->tau_cont[i]);
            want = want > (double)fc->tau_cont[i] ? want : (double)fc->tau_cont[i];
            if (!(fabs((double)out.tau_limit[i] - want) <= 1e-9 * (double)fc->tau_max[i]) ||
                !(fabs((double)out.tau[i]) <= (double)out.tau_limit[i] * (1.0 + 1e-12) + 1e-15 ||
                  fabs((double)out.tau[i]) <= fabs((double)prev_out.tau[i]) * (1.0 + 1e-12) + 1e-15)) {
                C.foldback_viol += 1u;
            }
        }
        upd_max3(C.max_tau, out.tau);
        for (i = 0; i < 3; ++i) {
            C.max_T_winding = fmax(C.max_T_winding, (double)out.T_winding[i]);
        }
        upd_max3(C.max_tau_ndob, out.tau_ndob);
        upd_max3(C.max_tau_comp, out.tau_comp);
        upd_max3(C.max_qd_used, out.qd);
        for (i = 0; i < 3; ++i) {
            if (fabs(qd_true[i]) > C.max_qd_true[i]) {
                C.max_qd_true[i] = fabs(qd_true[i]);
            }
            if (q_true[i] < C.q_true_min[i]) {
                C.q_true_min[i] = q_true[i];
            }
            if (q_true[i] > C.q_true_max[i]) {
                C.q_true_max[i] = q_true[i];
            }
            if (active && !faulted) {
                inj_stats *ss = &S[inj.type];
                ss->max_qd_true = fabs(qd_true[i]) > ss->max_qd_true ? fabs(qd_true[i]) : ss->max_qd_true;
                ss->max_tau = fabs((double)out.tau[i]) > ss->max_tau ? fabs((double)out.tau[i])
                                                                     : ss->max_tau;
            }
            if (!faulted && !flt && !active) {
                C.ctl_q_min[i] = q_true[i] < C.ctl_q_min[i] ? q_true[i] : C.ctl_q_min[i];
                C.ctl_q_max[i] = q_true[i] > C.ctl_q_max[i] ? q_true[i] : C.ctl_q_max[i];
                C.ctl_qd_max[i] = fabs(qd_true[i]) > C.ctl_qd_max[i] ? fabs(qd_true[i])
                                                                    : C.ctl_qd_max[i];
            }
            if (valid) {
                C.acc_q_min[i] = in.q[i] < C.acc_q_min[i] ? in.q[i] : C.acc_q_min[i];
                C.acc_q_max[i] = in.q[i] > C.acc_q_max[i] ? in.q[i] : C.acc_q_max[i];
            }
            if (fabs((double)out.f_hat[i]) > C.max_f_hat) {
                C.max_f_hat = fabs((double)out.f_hat[i]);
            }
        }
        if (st == PH15_OK) {
            double e2 = 0.0;
            for (i = 0; i < 3; ++i) {
                e2 += (out.x[i] - out.x_d[i]) * (out.x[i] - out.x_d[i]);
            }
            if (t - ref.t_reset > ref.t_blend) {
                if (sqrt(e2) > C.max_track_err) {
                    C.max_track_err = sqrt(e2);
                }
                if (active && inj.type == INJ_PAYLOAD && sqrt(e2) > C.max_sag) {
                    C.max_sag = sqrt(e2);
                }
            }
            if (fabs((double)out.det_J) < C.min_abs_detJ) {
                C.min_abs_detJ = fabs((double)out.det_J);
            }
            C.flag_sat += (out.flags & PH15_FLAG_SATURATED) ? 1u : 0u;
            C.flag_rate += (out.flags & PH15_FLAG_RATE_LIMITED) ? 1u : 0u;
            C.flag_dls += (out.flags & PH15_FLAG_DLS) ? 1u : 0u;
            C.flag_wall += (out.flags & PH15_FLAG_JOINT_WALL) ? 1u : 0u;
            C.flag_ws += (out.flags & PH15_FLAG_WORKSPACE) ? 1u : 0u;
            C.flag_gap += (out.flags & PH15_FLAG_SAMPLE_GAP) ? 1u : 0u;
            C.flag_handson += (out.flags & PH15_FLAG_HANDS_ON) ? 1u : 0u;
            C.flag_speed += (out.flags & PH15_FLAG_SPEED_LIMIT) ? 1u : 0u;
            C.flag_thermal += (out.flags & PH15_FLAG_THERMAL) ? 1u : 0u;
        } else if (rej) {
            C.reject_cause[out.reject_cause] += 1u;
        }
        if (faulted) {
            C.fault_ticks += 1u;
            if (!flt || out.fault != fault_cause) {
                C.wrong_cause += 1u;
                msg("cycle %" PRIu64 ": %s %d: fault not sticky (status %d, cause %d)\n", k,
                    "fault", 0, (int)st, (int)out.fault);
            }
        }
        if (flt) {
            /* RAMP never grows |tau_i| nor changes its sign: every FAULTED cycle, the latching
             * one included (an audit found it skipped), and also when a device error forced
             * a HOLD to ramp (PH15_FLAG_RAMP_FORCED) */
            const int32_t cause = faulted ? fault_cause : out.fault;
            if (ph15_fault_reaction_of(&ctl.params.cfg, cause) == PH15_REACT_RAMP ||
                (out.flags & PH15_FLAG_RAMP_FORCED) != 0u) {
                for (i = 0; i < 3; ++i) {
                    if (fabs((double)out.tau[i]) > fabs((double)prev_out.tau[i]) ||
                        (double)out.tau[i] * (double)prev_out.tau[i] < 0.0) {
                        C.ramp_viol += 1u;
                    }
                }
            }
        }

        /* the injection's expected outcome, cycle by cycle --------------------------------- */
        if (active) {
            if (!faulted && (rej || flt) && inj.detect_i == 0) {
                inj.detect_i = i_inj;
            }
            if (!outcome_ok(&inj, i_inj, st, &out)) {
                S[inj.type].wrong += 1u;
                msg("cycle %" PRIu64 ": %s cycle %d: status %d cause %d unexpected\n", k,
                    k_inj_name[inj.type], i_inj, (int)st, flt ? (int)out.fault : (int)out.reject_cause);
            }
            if (flt && !faulted) {
                inj.latched = 1;
                inj.latch_i = i_inj;
            }
            if (i_inj >= inj.len || (flt && !inj.latch_at)) {
                finish_injection(&inj, first_bad, flt ? out.fault : PH15_CAUSE_NONE);
                active = 0;
                cool = COOLDOWN_TICKS;
            }
        } else if (!faulted && st != PH15_OK) {
            if (rej) {
                C.spurious_reject += 1u;
            } else {
                C.spurious_fault += 1u;
            }
            msg("cycle %" PRIu64 ": %s %d: status %d cause %d without an injection\n", k,
                "spurious", 0, (int)st, flt ? (int)out.fault : (int)out.reject_cause);
        }

        /* a fault latched this cycle: the record (row 22) ---------------------------------- */
        if (flt && !faulted) {
            faulted = 1;
            fault_cause = out.fault;
            fault_since = k;
            rest_ticks = 0u;
            C.fault_cause[out.fault] += 1u;
            C.records_checked += 1u;
            if (!record_matches(&ctl)) {
                C.records_bad += 1u;
                msg("cycle %" PRIu64 ": %s %d: record mismatch (status %d cause %d)\n", k,
                    "record", 0, (int)st, (int)out.fault);
            }
        }

        /* the plant over the next period (torque held, + the push J^T F) ------------------- */
        memcpy(tau_apply, out.tau, sizeof(tau_apply));
        if (push_on) {
            double x[3], J[9];
            (void)ph15_gen_dynamics_eval(plant.q, plant.qd, plant.pi, x, J, NULL, NULL, NULL, NULL);
            for (i = 0; i < 3; ++i) {
                tau_apply[i] += J[i] * F[0] + J[3 + i] * F[1] + J[6 + i] * F[2];
            }
        }
        memcpy(held_apply, tau_apply, sizeof(held_apply));
        if (ph15sim_plant_advance(&plant, t, DT, tau_apply) != PH15SIM_OK) {
            fprintf(stderr, "soak: plant failed at cycle %" PRIu64 "\n", k);
            return 4;
        }
        t += DT;
        if (cool > 0u && !faulted) {
            cool -= 1u;
        }

        /* operator: explicit recovery once the arm is at rest (or after 3 s) -------------- */
        if (faulted && !active) {
            const double speed = fabs(plant.qd[0]) + fabs(plant.qd[1]) + fabs(plant.qd[2]);
            rest_ticks = speed < 0.05 ? rest_ticks + 1u : 0u;
            /* at rest for 20 ms, or after 1 s once slower than 1 rad/s, or after 5 s */
            if ((k - fault_since >= 100u && rest_ticks >= 20u) ||
                (k - fault_since >= 1000u && speed < 1.0) || k - fault_since >= 5000u) {
                double qr[3];
                const double zero[3] = {0.0, 0.0, 0.0};
                int plausible = 1;
                (void)ph15sim_plant_measure(&plant, qr);
                for (i = 0; i < 3; ++i) {
                    const ph15_config *cc = &ctl.params.cfg;
                    plausible &= qr[i] >= cc->q_min[i] - cc->q_plausible_margin &&
                                 qr[i] <= cc->q_max[i] + cc->q_plausible_margin;
                }
                if (!plausible) {
                    /* the arm rests beyond the plausible box (on a soft hard stop):
                     * ph15_reset would refuse it; the operator waits for the next sample */
                    C.reset_fail += 1u;
                    continue;
                }
                if (!record_unchanged(&ctl)) {
                    C.records_changed += 1u;
                }
                if (o.reaction == 2) {
                    reaction = pick(&rr, 2);
                }
                controller_config(&cfg, reaction); /* the host swaps configs between steps */
                if (ph15_init(&ctl, &cfg, &cerr) != PH15_OK) {
                    return 3;
                }
                dev_id += 1u;
                if (ph15_reset(&ctl, qr, dev_id) != PH15_OK) {
                    fprintf(stderr, "soak: ph15_reset refused q at cycle %" PRIu64 "\n", k);
                    return 4;
                }
                if (ph15sim_plant_advance(&plant, t, DT, zero) != PH15SIM_OK) {
                    return 4;
                }
                t += DT;
                memset(held_apply, 0, sizeof(held_apply));
                model_x(&ctl, qr, ref.x_reset);
                for (i = 0; i < 3; ++i) { /* a valid reference starts inside its box */
                    const double lim = 0.9 * (double)ctl.params.cfg.ref_pos_limit;
                    ref.x_reset[i] = ref.x_reset[i] > lim ? lim : ref.x_reset[i] < -lim ? -lim
                                                                                        : ref.x_reset[i];
                }
                ref.t_reset = t;
                SH.n = 0u;
                memset(SH.ndob_ok, 0, sizeof(SH.ndob_ok));
                memset(&out, 0, sizeof(out));
                faulted = 0;
                fault_cause = PH15_CAUSE_NONE;
                cool = COOLDOWN_TICKS;
                C.recoveries += 1u;
                if (reaction) {
                    C.hold_recoveries += 1u;
                } else {
                    C.ramp_recoveries += 1u;
                }
            }
        }
    }
    alloc1 = soak_alloc_calls();
    free1 = soak_free_calls();
    if (o.param_writer) {
        __atomic_store_n(&g_pw_stop, 1u, __ATOMIC_RELEASE);
        (void)pthread_join(pw_thread, NULL);
    }
    if (o.param_log != NULL) {
        FILE *lf = fopen(o.param_log, "w");
        uint32_t n;
        if (lf == NULL) {
            fprintf(stderr, "soak: cannot write %s\n", o.param_log);
            return 5;
        }
        for (n = 0u; n < g_pwr.sched_n; ++n) {
            fprintf(lf, "%u %u\n", (unsigned)g_sched_k[n], (unsigned)g_sched_v[n]);
        }
        fclose(lf);
    }

    /* summary ------------------------------------------------------------------------------ */
    jf = o.json ? fopen(o.json, "w") : stdout;
    if (jf == NULL) {
        fprintf(stderr, "soak: cannot write %s\n", o.json);
        return 5;
    }
    fprintf(jf, "{\n \"steps\": %" PRIu64 ", \"seed\": %" PRIu64 ", \"rate\": %.17g, \"id0\": %u,\n",
            o.steps, o.seed, o.rate, (unsigned)o.id0);
    fprintf(jf, " \"simulated_time_s\": %.17g, \"host_qd\": %d, \"disturb\": %d, \"reaction\": \"%s\",\n",
            t, o.host_qd, o.disturb, o.reaction == 0 ? "ramp" : o.reaction == 1 ? "hold" : "mixed");
    fprintf(jf, " \"hash\": \"%016" PRIx64 "\", \"plant_hash\": \"%016" PRIx64 "\",\n", hash, plant_hash);
    fprintf(jf, " \"allocs_init\": %" PRIu64 ", \"allocs_loop\": %" PRIu64 ", \"frees_loop\": %" PRIu64 ",\n",
            alloc_init, alloc1 - alloc0, free1 - free0);
    fprintf(jf, " \"status\": {\"ok\": %" PRIu64 ", \"rejected\": %" PRIu64 ", \"faulted\": %" PRIu64 "},\n",
            C.status[0], C.status[1], C.status[2]);
    fprintf(jf, " \"rejects_by_cause\": {");
    for (i = 1; i < PH15_CAUSE_COUNT; ++i) {
        fprintf(jf, "%s\"%s\": %" PRIu64, i > 1 ? ", " : "", ph15_cause_name(i), C.reject_cause[i]);
    }
    fprintf(jf, "},\n \"faults_by_cause\": {");
    for (i = 1; i < PH15_CAUSE_COUNT; ++i) {
        fprintf(jf, "%s\"%s\": %" PRIu64, i > 1 ? ", " : "", ph15_cause_name(i), C.fault_cause[i]);
    }
    fprintf(jf, "},\n \"injections\": {\n");
    for (i = 0; i < INJ_COUNT; ++i) {
        const inj_stats *s = &S[i];
        fprintf(jf, "  \"%s\": {\"row\": %d, \"count\": %" PRIu64 ", \"latched\": %" PRIu64
                    ", \"wrong\": %" PRIu64 ", \"detect_cycles\": [%d, %d], \"latch_index\": [%d, %d]",
                k_inj_name[i], k_inj_row[i], s->count, s->latched, s->wrong,
                s->detect_max < 0 ? -1 : s->detect_min, s->detect_max,
                s->latch_max < 0 ? -1 : s->latch_min, s->latch_max);
        fprintf(jf, ", \"max_abs_qd_true\": %.17g, \"max_abs_tau\": %.17g", s->max_qd_true,
                s->max_tau);
        if (i == INJ_FROZEN || i == INJ_STALL) {
            fprintf(jf, ", \"outcomes\": {\"no_fault\": %" PRIu64 ", \"encoder_frozen\": %" PRIu64
                        ", \"encoder_jump\": %" PRIu64 ", \"q_range\": %" PRIu64
                        ", \"other\": %" PRIu64 "}",
                    s->outcome[0], s->outcome[1], s->outcome[2], s->outcome[3], s->outcome[4]);
        }
        fprintf(jf, "}%s\n", i + 1 < INJ_COUNT ? "," : "");
    }
    fprintf(jf, " },\n");
    fprintf(jf, " \"checks\": {\"nonfinite_outputs\": %" PRIu64 ", \"tau_limit_violations\": %" PRIu64
                ", \"rate_violations\": %" PRIu64 ", \"reject_hold_violations\": %" PRIu64
                ", \"ramp_violations\": %" PRIu64 ", \"spurious_rejects\": %" PRIu64
                ", \"spurious_faults\": %" PRIu64 ", \"fault_not_sticky\": %" PRIu64
                ", \"foldback_violations\": %" PRIu64 "},\n",
            C.nonfinite, C.tau_limit_viol, C.rate_viol, C.hold_viol, C.ramp_viol,
            C.spurious_reject, C.spurious_fault, C.wrong_cause, C.foldback_viol);
    fprintf(jf, " \"records\": {\"checked\": %" PRIu64 ", \"mismatched\": %" PRIu64
                ", \"changed_before_recovery\": %" PRIu64 ", \"dropped\": %" PRIu64 "},\n",
            C.records_checked, C.records_bad, C.records_changed, C.dropped);
    fprintf(jf, " \"recoveries\": %" PRIu64 ", \"ramp_recoveries\": %" PRIu64
                ", \"hold_recoveries\": %" PRIu64 ", \"fault_cycles\": %" PRIu64
                ", \"reset_deferred\": %" PRIu64 ",\n",
            C.recoveries, C.ramp_recoveries, C.hold_recoveries, C.fault_ticks, C.reset_fail);
    fprintf(jf, " \"param_update\": {\"writer\": %d, \"replay\": %d, \"period_us\": %.17g, "
                "\"attempts\": %" PRIu64 ", \"published\": %" PRIu64 ", \"refused\": %" PRIu64
                ", \"writer_errors\": %" PRIu64 ", \"ack_regressions\": %" PRIu64
                ", \"applied\": %" PRIu64 ", \"applied_in_fault\": %" PRIu64
                ", \"torn\": %" PRIu64 ", \"version_regressions\": %" PRIu64
                ", \"apply_errors\": %" PRIu64 ", \"replay_errors\": %" PRIu64
                ", \"last_version\": %u, \"acknowledged\": %u, \"max_version_gap\": %u"
                ", \"schedule_len\": %u, \"schedule_used\": %u, \"schedule_dropped\": %" PRIu64 "},\n",
            o.param_writer, o.param_replay != NULL, o.param_period_us, g_pww.attempts,
            g_pww.published, g_pww.refused, g_pww.errors, g_pww.ack_regressions, g_pwr.applied,
            g_pwr.applied_in_fault, g_pwr.torn, g_pwr.regressions, g_pwr.apply_errors,
            g_pwr.replay_errors, (unsigned)g_pwr.last_version,
            (unsigned)ph15_update_applied_version(&g_mb), (unsigned)g_pwr.max_gap,
            (unsigned)g_pwr.sched_n, (unsigned)g_pwr.sched_i, g_pwr.sched_dropped);
    fprintf(jf, " \"disturbances\": {\"pushes\": %" PRIu64 ", \"mode_switches\": %" PRIu64
                ", \"payload_steps\": %" PRIu64 ", \"id_wraps\": %" PRIu64 "},\n",
            C.pushes, C.mode_switches, C.payload_steps, C.id_wraps);
    fprintf(jf, " \"flags_ok_cycles\": {\"saturated\": %" PRIu64 ", \"rate_limited\": %" PRIu64
                ", \"dls\": %" PRIu64 ", \"joint_wall\": %" PRIu64 ", \"workspace\": %" PRIu64
                ", \"sample_gap\": %" PRIu64 ", \"hands_on\": %" PRIu64
                ", \"speed_limit\": %" PRIu64 ", \"thermal\": %" PRIu64 "},\n",
            C.flag_sat, C.flag_rate, C.flag_dls, C.flag_wall, C.flag_ws, C.flag_gap, C.flag_handson,
            C.flag_speed, C.flag_thermal);
    fprintf(jf, " \"max_T_winding\": %.17g,\n \"thermal_max_c\": %.17g,\n", C.max_T_winding,
            (double)ctl.params.cfg.thermal_max_c);
#define J3(name, v) fprintf(jf, " \"%s\": [%.17g, %.17g, %.17g],\n", name, (v)[0], (v)[1], (v)[2])
    J3("max_abs_tau", C.max_tau);
    J3("max_abs_tau_ndob", C.max_tau_ndob);
    J3("max_abs_tau_comp", C.max_tau_comp);
    J3("max_abs_qd_used", C.max_qd_used);
    J3("max_abs_qd_true", C.max_qd_true);
    J3("q_true_min", C.q_true_min);
    J3("q_true_max", C.q_true_max);
    J3("max_dtau_per_cycle", C.max_dtau_step);
    J3("controlled_q_true_min", C.ctl_q_min);
    J3("controlled_q_true_max", C.ctl_q_max);
    J3("controlled_max_abs_qd_true", C.ctl_qd_max);
    J3("used_q_min", C.acc_q_min);
    J3("used_q_max", C.acc_q_max);
    J3("tau_max", ctl.params.cfg.tau_max);
    J3("dtau_max", ctl.params.cfg.dtau_max);
    J3("ndob_Y", ctl.params.cfg.ndob_Y);
    J3("v_max", ctl.params.cfg.v_max);
    J3("jump_margin", ctl.params.cfg.jump_margin);
    J3("q_min", ctl.params.cfg.q_min);
    J3("q_max", ctl.params.cfg.q_max);
    fprintf(jf, " \"max_abs_f_hat\": %.17g, \"min_abs_det_J\": %.17g, \"max_track_err\": %.17g,\n \"max_track_err_payload\": %.17g,\n",
            C.max_f_hat, C.min_abs_detJ, C.max_track_err, C.max_sag);
    fprintf(jf, " \"q_plausible_margin\": %.17g, \"dt_min\": %.17g,\n",
            (double)ctl.params.cfg.q_plausible_margin, (double)ctl.params.cfg.dt_min);
    fprintf(jf, " \"plant\": {\"p\": [");
    for (i = 0; i < PH15_NP; ++i) {
        fprintf(jf, "%s%.17g", i ? ", " : "", k_plant_p[i]);
    }
    fprintf(jf, "], \"payload0\": %.17g, \"joint_lower\": [%.17g, %.17g, %.17g], "
                "\"joint_upper\": [%.17g, %.17g, %.17g], \"coupling\": [%.17g, %.17g], "
                "\"stop_k\": %.17g, \"stop_d\": %.17g, \"friction_viscous\": [%.17g, %.17g, %.17g], "
                "\"friction_coulomb\": [%.17g, %.17g, %.17g], \"friction_tanh_gain\": %.17g, "
                "\"resolution\": [%.17g, %.17g, %.17g], \"noise_std\": %.17g, \"substeps\": %d}\n}\n",
            PLANT_PAYLOAD0, k_joint_lower[0], k_joint_lower[1], k_joint_lower[2], k_joint_upper[0],
            k_joint_upper[1], k_joint_upper[2], k_coupling_lower, k_coupling_upper, k_stop_k,
            k_stop_d, k_fric_visc[0], k_fric_visc[1], k_fric_visc[2], k_fric_coul[0],
            k_fric_coul[1], k_fric_coul[2], k_fric_gain, pc.resolution[0], pc.resolution[1],
            pc.resolution[2], NOISE_STD, pc.substeps);
    if (jf != stdout) {
        fclose(jf);
    }
    free(scratch);
    if (!o.quiet) {
        fprintf(stderr, "soak: %" PRIu64 " steps, hash %016" PRIx64 "\n", o.steps, hash);
    }
    return 0;
}
