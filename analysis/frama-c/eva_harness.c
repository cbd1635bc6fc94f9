/*
 * eva_harness.c - Frama-C Eva entry points over the generated model (generated/ph15_gen.c,
 * and generated/ph15_genf.c with -DEVA_FLOAT), with the declared input intervals:
 *
 *   q   in the device joint box ([device] joint_lower_rad .. joint_upper_rad),
 *   qd  in [-10, 10] rad/s per joint,
 *   p   each entry within +-30 % of a real parameter set (cavusoglu2002 or mahi_cad; zero
 *       entries stay 0), pi = lump(p) (so the pi ranges are derived from the p ranges),
 *
 * read from build/analysis/ph15_ranges.h, which fuzz/gen_ranges.py writes from the
 * parameter file. One entry point per set (eva_c02, eva_mahi); each calls every generated
 * function once over the whole box. Eva's default -warn-special-float non-finite makes a
 * possibly infinite or NaN result an alarm, so "0 alarms" means: no undefined behaviour
 * and every output finite, for every input in the box (a sound over-approximation).
 * Run by analysis/lint.py.
 */
#include "__fc_builtin.h"
#include "ph15_ranges.h"

#ifdef EVA_FLOAT
#include "ph15_genf.h"
typedef float R;
#define GEN(f) ph15_genf_##f##_eval
#define IVAL(lo, hi) Frama_C_float_interval((float)(lo), (float)(hi))
#else
#include "ph15_gen.h"
typedef double R;
#define GEN(f) ph15_gen_##f##_eval
#define IVAL(lo, hi) Frama_C_double_interval((lo), (hi))
#endif

static R q[3], qd[3], p[PH15_NP], pi[PH15_NPI];
static R x[3], J[9], Jd[9], M[9], S[9], g[3];

/* EVA_CANARY: every p entry over [-1e300, 1e300] (float: [-1e30, 1e30]) instead - the
 * analysis must then report alarms (products overflow to non-finite values), which shows
 * that this setup can fail (analysis/lint.py checks it) */
#if defined(EVA_CANARY) && defined(EVA_FLOAT)
#define P_WIDEN(a, b) a = -1e30, b = 1e30 /* within float range; products overflow */
#elif defined(EVA_CANARY)
#define P_WIDEN(a, b) a = -1e300, b = 1e300
#else
#define P_WIDEN(a, b) (void)0
#endif

static void inputs(int set) {
    int i;
    /*@ loop unroll 3; */
    for (i = 0; i < 3; ++i) {
        q[i] = IVAL(ph15r_q_lo[i], ph15r_q_hi[i]);
        qd[i] = IVAL(-PH15R_QD_MAX, PH15R_QD_MAX);
    }
    /*@ loop unroll PH15_NP; */
    for (i = 0; i < PH15_NP; ++i) {
        const double v = ph15r_p_nominal[set][i];
        double a = v * (1.0 - PH15R_P_REL);
        double b = v * (1.0 + PH15R_P_REL);
        P_WIDEN(a, b);
        p[i] = IVAL(a < b ? a : b, a < b ? b : a);
    }
}

static void all_functions(void) {
    (void)GEN(lump)(p, pi);
    (void)GEN(dynamics)(q, qd, pi, x, J, Jd, M, S, g);
    (void)GEN(dynamics_p)(q, qd, p, x, J, Jd, M, S, g);
    (void)GEN(fk)(q, p, x);
    (void)GEN(jac)(q, p, J);
    (void)GEN(jacdot)(q, qd, p, Jd);
    (void)GEN(mass)(q, p, M);
    (void)GEN(coriolis)(q, qd, p, S);
    (void)GEN(gravity)(q, p, g);
    /* the ranges Eva computed (printed as "Frama_C_show_each_...": reported by lint.py) */
    Frama_C_show_each_M_diag(M[0], M[4], M[8]);
    Frama_C_show_each_g(g[0], g[1], g[2]);
    Frama_C_show_each_x(x[0], x[1], x[2]);
}

void eva_c02(void) {
    inputs(0);
    all_functions();
}

void eva_mahi(void) {
    inputs(1);
    all_functions();
}
