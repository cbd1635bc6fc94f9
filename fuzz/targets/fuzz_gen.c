/*
 * fuzz_gen.c - libFuzzer target over every generated model function (generated/ph15_gen.c,
 * or generated/ph15_genf.c when built with -DFUZZ_FLOAT).
 *
 * Input: byte 0 selects the function (mod 9: lump, dynamics, dynamics_p, fk, jac, jacdot,
 * mass, coriolis, gravity); byte 1 selects the mode:
 *   bit 0 = 0  RANGED: q in the device joint box, qd in [-10, 10] rad/s, p within +-30 % of a
 *              real parameter set (bit 1: cavusoglu2002 or mahi_cad), pi = lump(p). Asserted:
 *              every output finite, and each separate function equal to the fused
 *              dynamics_p term it duplicates (relative 1e-9 double, 1e-4 float).
 *   bit 0 = 1  RAW: every input scalar is raw bytes (NaN, Inf, subnormal, huge), pi too;
 *              bits 2..7 replace individual output pointers by NULL (documented "NULL: not
 *              computed"). Asserted: no crash and no sanitizer report (ASan, UBSan incl.
 *              float-divide-by-zero and float-cast-overflow) - nothing about the values.
 * The ranges come from build/fuzz/ph15_ranges.h, written by fuzz/gen_ranges.py from the
 * parameter file.
 */
#include "fuzz_common.h"
#include "ph15_ranges.h"

#ifdef FUZZ_FLOAT
#include "ph15_genf.h"
typedef float R;
#define GEN(f) ph15_genf_##f##_eval
#define TOL 1e-4
#define RAW_SCALAR fz_raw_float
#else
#include "ph15_gen.h"
typedef double R;
#define GEN(f) ph15_gen_##f##_eval
#define TOL 1e-9
#define RAW_SCALAR fz_raw_double
#endif

enum { F_LUMP, F_DYN, F_DYN_P, F_FK, F_JAC, F_JACDOT, F_MASS, F_CORIOLIS, F_GRAVITY, F_COUNT };
static const char *const k_names[F_COUNT] = {"lump", "dynamics", "dynamics_p", "fk", "jac",
                                             "jacdot", "mass", "coriolis", "gravity"};

static volatile double g_sink; /* keeps raw-mode results alive */

static int all_finite(const R *v, int n) {
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static void sink(const R *v, int n) {
    double acc = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        acc += (double)v[i];
    }
    g_sink = acc;
}

/* |a - b| <= TOL * (1 + max |b|) entry-wise over n entries */
static void same(const char *what, const R *a, const R *b, int n) {
    double scale = 1.0;
    int i;
    for (i = 0; i < n; ++i) {
        const double m = fabs((double)b[i]);
        scale = m > scale ? m : scale;
    }
    for (i = 0; i < n; ++i) {
        FZ_CHECK(fabs((double)a[i] - (double)b[i]) <= TOL * scale,
                 "%s[%d]: separate %.17g vs fused %.17g", what, i, (double)a[i], (double)b[i]);
    }
}

static void ranged(int fn, int set, fz_reader *r) {
    R q[3], qd[3], p[PH15_NP], pi[PH15_NPI];
    R x[3], J[9], Jd[9], M[9], S[9], g[3];       /* outputs of the function under test */
    R rx[3], rJ[9], rJd[9], rM[9], rS[9], rg[3]; /* fused reference dynamics_p */
    int i;
    for (i = 0; i < 3; ++i) {
        q[i] = (R)fz_range64(r, ph15r_q_lo[i], ph15r_q_hi[i]);
    }
    for (i = 0; i < 3; ++i) {
        q[i] = q[i] < (R)ph15r_q_lo[i] ? (R)ph15r_q_lo[i] : q[i]; /* float rounding */
        q[i] = q[i] > (R)ph15r_q_hi[i] ? (R)ph15r_q_hi[i] : q[i];
        qd[i] = (R)fz_range64(r, -PH15R_QD_MAX, PH15R_QD_MAX);
    }
    for (i = 0; i < PH15_NP; ++i) {
        const double v = ph15r_p_nominal[set][i];
        const double a = v * (1.0 - PH15R_P_REL);
        const double b = v * (1.0 + PH15R_P_REL);
        p[i] = (R)fz_range16(r, a < b ? a : b, a < b ? b : a);
    }
    (void)GEN(lump)(p, pi);
    FZ_CHECK(all_finite(pi, PH15_NPI), "lump(p) not finite");
    (void)GEN(dynamics_p)(q, qd, p, rx, rJ, rJd, rM, rS, rg);
    switch (fn) {
    case F_LUMP:
        return; /* checked above */
    case F_DYN:
        (void)GEN(dynamics)(q, qd, pi, x, J, Jd, M, S, g);
        break;
    case F_DYN_P:
        memcpy(x, rx, sizeof x);
        memcpy(J, rJ, sizeof J);
        memcpy(Jd, rJd, sizeof Jd);
        memcpy(M, rM, sizeof M);
        memcpy(S, rS, sizeof S);
        memcpy(g, rg, sizeof g);
        break;
    case F_FK:
        (void)GEN(fk)(q, p, x);
        FZ_CHECK(all_finite(x, 3), "fk not finite");
        same("fk", x, rx, 3);
        return;
    case F_JAC:
        (void)GEN(jac)(q, p, J);
        FZ_CHECK(all_finite(J, 9), "jac not finite");
        same("jac", J, rJ, 9);
        return;
    case F_JACDOT:
        (void)GEN(jacdot)(q, qd, p, Jd);
        FZ_CHECK(all_finite(Jd, 9), "jacdot not finite");
        same("jacdot", Jd, rJd, 9);
        return;
    case F_MASS:
        (void)GEN(mass)(q, p, M);
        FZ_CHECK(all_finite(M, 9), "mass not finite");
        same("mass", M, rM, 9);
        return;
    case F_CORIOLIS:
        (void)GEN(coriolis)(q, qd, p, S);
        FZ_CHECK(all_finite(S, 9), "coriolis not finite");
        same("coriolis", S, rS, 9);
        return;
    default:
        (void)GEN(gravity)(q, p, g);
        FZ_CHECK(all_finite(g, 3), "gravity not finite");
        same("gravity", g, rg, 3);
        return;
    }
    FZ_CHECK(all_finite(x, 3) && all_finite(J, 9) && all_finite(Jd, 9) && all_finite(M, 9) &&
                 all_finite(S, 9) && all_finite(g, 3),
             "%s: non-finite output for in-range input", k_names[fn]);
    if (fn == F_DYN) { /* fused from pi vs fused from p: the same graph after lumping */
        same("dynamics.x", x, rx, 3);
        same("dynamics.J", J, rJ, 9);
        same("dynamics.Jdot", Jd, rJd, 9);
        same("dynamics.M", M, rM, 9);
        same("dynamics.S", S, rS, 9);
        same("dynamics.g", g, rg, 3);
    }
}

static void raw(int fn, unsigned nullmask, fz_reader *r) {
    R q[3], qd[3], p[PH15_NP], pi[PH15_NPI];
    R x[3], J[9], Jd[9], M[9], S[9], g[3], lp[PH15_NPI];
    R *ox = (nullmask & 1u) ? NULL : x;
    R *oJ = (nullmask & 2u) ? NULL : J;
    R *oJd = (nullmask & 4u) ? NULL : Jd;
    R *oM = (nullmask & 8u) ? NULL : M;
    R *oS = (nullmask & 16u) ? NULL : S;
    R *og = (nullmask & 32u) ? NULL : g;
    int i;
    for (i = 0; i < 3; ++i) {
        q[i] = RAW_SCALAR(r);
    }
    for (i = 0; i < 3; ++i) {
        qd[i] = RAW_SCALAR(r);
    }
    for (i = 0; i < PH15_NP; ++i) {
        p[i] = RAW_SCALAR(r);
    }
    for (i = 0; i < PH15_NPI; ++i) {
        pi[i] = RAW_SCALAR(r);
    }
    memset(x, 0, sizeof x);
    memset(J, 0, sizeof J);
    memset(Jd, 0, sizeof Jd);
    memset(M, 0, sizeof M);
    memset(S, 0, sizeof S);
    memset(g, 0, sizeof g);
    memset(lp, 0, sizeof lp);
    switch (fn) {
    case F_LUMP:
        (void)GEN(lump)(p, (nullmask & 1u) ? NULL : lp);
        break;
    case F_DYN:
        (void)GEN(dynamics)(q, qd, pi, ox, oJ, oJd, oM, oS, og);
        break;
    case F_DYN_P:
        (void)GEN(dynamics_p)(q, qd, p, ox, oJ, oJd, oM, oS, og);
        break;
    case F_FK:
        (void)GEN(fk)(q, p, ox);
        break;
    case F_JAC:
        (void)GEN(jac)(q, p, oJ);
        break;
    case F_JACDOT:
        (void)GEN(jacdot)(q, qd, p, oJd);
        break;
    case F_MASS:
        (void)GEN(mass)(q, p, oM);
        break;
    case F_CORIOLIS:
        (void)GEN(coriolis)(q, qd, p, oS);
        break;
    default:
        (void)GEN(gravity)(q, p, og);
        break;
    }
    sink(x, 3);
    sink(J, 9);
    sink(Jd, 9);
    sink(M, 9);
    sink(S, 9);
    sink(g, 3);
    sink(lp, PH15_NPI);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    fz_reader r;
    int fn;
    unsigned mode;
    if (size < 2) {
        return 0;
    }
    fz_init(&r, data, size);
    fn = (int)(fz_u8(&r) % F_COUNT);
    mode = fz_u8(&r);
    if (mode & 1u) {
        raw(fn, mode >> 2, &r);
    } else {
        ranged(fn, (int)((mode >> 1) & 1u) % PH15R_NSETS, &r);
    }
    return 0;
}
