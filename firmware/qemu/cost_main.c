/*
 * cost_main.c - instructions executed per ph15_step on a Cortex-M target under QEMU
 * (-icount), for firmware/cost_qemu.py. Built for the M4F float build (mps2-an386) and the
 * M7 double build (mps2-an500) from the same recorded inputs as replay_main.c.
 *
 * Method: with `-icount shift=S` QEMU's virtual clock advances exactly 2^S ns per executed
 * guest instruction, so SysTick (processor clock source: the MPS2 25 MHz system clock)
 * counts 2^S * 0.025 ticks per instruction. Every figure is a difference of two reads of
 * SYST_CVR around one call, made by a timed harness (noipa: one copy of its code, whatever
 * the callee) that is also run with an empty callee (cost_null_*, cost_cal.S), so the
 * harness's own instructions cancel. The tick-to-instruction conversion is calibrated in
 * the same run on cost_loop2 / cost_loop5 (cost_cal.S), loops whose instructions per
 * iteration come from the image's disassembly: two iteration counts per loop, the slope
 * is ticks per iteration.
 *
 * Output (Arm semihosting, decimal, one line each):
 *   BEGIN <version> <float|double>
 *   CAL <loop2|loop5> <iterations> <ticks>          (each measured twice, 2 sizes)
 *   NULL <step|trig|dyn> <ticks>                    (each harness with its empty callee)
 *   K <k> <status> <step ticks> <trig ticks> <dyn ticks> <tau x3>   (per recorded cycle;
 *     tau as the hex digits of its ph15_real bits, for the check against the host build)
 *   END <cycles>
 * The trig floor: the build's own sin/cos of the cycle's three joint angles (the float
 * model's ph15_genf_sincos_eval on M4F, libm sin + cos on M7, as the runtime's PH15_SINCOS);
 * the dynamics: the fused generated call (x, J, Jdot, M, S, g) at the cycle's q, qd.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ph15/ph15.h"
#include "recorded_inputs.h"
#include "semihost.h"
#include "replay_common.h"

#ifdef PH15_USE_FLOAT
#include "ph15_genf.h"
typedef ph15_genf_real gen_real;
#define GEN_LUMP ph15_genf_lump_eval
#define GEN_DYNAMICS ph15_genf_dynamics_eval
#define COST_SCALAR "float"
#else
#include "ph15_gen.h"
typedef ph15_gen_real gen_real;
#define GEN_LUMP ph15_gen_lump_eval
#define GEN_DYNAMICS ph15_gen_dynamics_eval
#define COST_SCALAR "double"
#endif

/* SysTick (Armv7-M ARM B3.3): 24-bit down counter */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_MASK 0x00FFFFFFu
#define SYST_ENABLE_CPUCLK 0x5u /* ENABLE | CLKSOURCE (processor clock), no interrupt */

#define CAL_N1 1000u
#define CAL_N2 3000u

typedef ph15_status (*step_fn)(ph15_controller *, const ph15_input *, ph15_output *);
typedef void (*trig_fn)(const gen_real *, gen_real *, gen_real *);
typedef int (*dyn_fn)(const gen_real *, const gen_real *, const gen_real *, gen_real *,
                      gen_real *, gen_real *, gen_real *, gen_real *, gen_real *);
typedef void (*loop_fn)(uint32_t);

/* cost_cal.S */
void cost_loop2(uint32_t n);
void cost_loop5(uint32_t n);
ph15_status cost_null_step(ph15_controller *c, const ph15_input *in, ph15_output *out);
void cost_null_trig(const gen_real *q, gen_real *s, gen_real *c);
int cost_null_dyn(const gen_real *q, const gen_real *qd, const gen_real *pi, gen_real *x,
                  gen_real *J, gen_real *Jd, gen_real *M, gen_real *S, gen_real *g);

/* the trig floor: sin and cos of three angles, as the runtime computes them */
void cost_trig3(const gen_real *q, gen_real *s, gen_real *c) __attribute__((noinline));
void cost_trig3(const gen_real *q, gen_real *s, gen_real *c) {
    int i;
    for (i = 0; i < 3; ++i) {
#ifdef PH15_USE_FLOAT
        ph15_genf_sincos_eval(q[i], &s[i], &c[i]);
#else
        s[i] = sin(q[i]);
        c[i] = cos(q[i]);
#endif
    }
}

typedef struct dyn_args {
    gen_real q[3], qd[3], pi[PH15_NPI], x[3], J[9], Jd[9], M[9], S[9], g[3];
} dyn_args;

static ph15_controller g_ctl;
static dyn_args g_dyn;
static gen_real g_sin[3], g_cos[3];

#define TIMED __attribute__((noipa, noinline))
static uint32_t ticks_since(uint32_t t0, uint32_t t1) { return (t0 - t1) & SYST_MASK; }

static TIMED uint32_t time_loop(loop_fn f, uint32_t n) {
    const uint32_t t0 = SYST_CVR;
    f(n);
    return ticks_since(t0, SYST_CVR);
}

static TIMED uint32_t time_step(step_fn f, ph15_controller *c, const ph15_input *in,
                                ph15_output *out, ph15_status *st) {
    const uint32_t t0 = SYST_CVR;
    const ph15_status s = f(c, in, out);
    const uint32_t t1 = SYST_CVR;
    *st = s;
    return ticks_since(t0, t1);
}

static TIMED uint32_t time_trig(trig_fn f, const gen_real *q) {
    const uint32_t t0 = SYST_CVR;
    f(q, g_sin, g_cos);
    return ticks_since(t0, SYST_CVR);
}

static TIMED uint32_t time_dyn(dyn_fn f, dyn_args *a) {
    const uint32_t t0 = SYST_CVR;
    (void)f(a->q, a->qd, a->pi, a->x, a->J, a->Jd, a->M, a->S, a->g);
    return ticks_since(t0, SYST_CVR);
}

/* " <v>": a separator, then v in decimal */
static char *put_dec(char *p, uint32_t v) {
    *p++ = ' ';
    return rec_put_dec(p, v);
}

static char *put_real(char *p, ph15_real v) {
    static const char digits[] = "0123456789abcdef";
    unsigned char b[sizeof v];
    int i;
    memcpy(b, &v, sizeof v);
    *p++ = ' ';
    for (i = (int)sizeof v - 1; i >= 0; --i) { /* little endian: most significant last */
        *p++ = digits[b[i] >> 4];
        *p++ = digits[b[i] & 0xFu];
    }
    return p;
}

static void emit(char *line, char *end) {
    *end++ = '\n';
    *end = '\0';
    semihost_write0(line);
}

static void calibrate(char *line, const char *name, loop_fn f) {
    static const uint32_t sizes[4] = {CAL_N1, CAL_N2, CAL_N1, CAL_N2};
    int i;
    for (i = 0; i < 4; ++i) {
        char *p = rec_put_str(line, "CAL ");
        p = rec_put_str(p, name);
        p = put_dec(p, sizes[i]);
        p = put_dec(p, time_loop(f, sizes[i]));
        emit(line, p);
    }
}

int main(void) {
    ph15_config cfg;
    ph15_input in;
    ph15_output out;
    ph15_status st;
    uint32_t k;
    int i;
    char line[160];
    char *p;

    SYST_RVR = SYST_MASK;
    SYST_CVR = 0u; /* any write clears the counter; it reloads from RVR */
    SYST_CSR = SYST_ENABLE_CPUCLK;

    if (rec_start(&g_ctl, &cfg) != 0) {
        return 1;
    }
    (void)GEN_LUMP(cfg.p_model, g_dyn.pi);

    p = rec_put_str(line, "BEGIN ");
    p = rec_put_str(p, ph15_version_string());
    p = rec_put_str(p, " " COST_SCALAR);
    emit(line, p);
    calibrate(line, "loop2", cost_loop2);
    calibrate(line, "loop5", cost_loop5);
    for (i = 0; i < 2; ++i) {
        memset(&in, 0, sizeof in);
        p = put_dec(rec_put_str(line, "NULL step"), time_step(cost_null_step, &g_ctl, &in, &out, &st));
        emit(line, p);
        p = put_dec(rec_put_str(line, "NULL trig"), time_trig(cost_null_trig, g_dyn.q));
        emit(line, p);
        p = put_dec(rec_put_str(line, "NULL dyn"), time_dyn(cost_null_dyn, &g_dyn));
        emit(line, p);
    }

    memset(&in, 0, sizeof in);
    for (k = 0; k < REC_N; ++k) {
        const rec_row *r = &rec_rows[k];
        uint32_t t_step, t_trig, t_dyn;
        if (rec_input(&g_ctl, r, &in) != 0) {
            return 1;
        }
        t_step = time_step(ph15_step, &g_ctl, &in, &out, &st);

        rec_copy3(r->q, g_dyn.q);
        rec_copy3(r->qd, g_dyn.qd);
        t_trig = time_trig(cost_trig3, g_dyn.q);
        t_dyn = time_dyn(GEN_DYNAMICS, &g_dyn);

        p = put_dec(rec_put_str(line, "K"), k);
        p = put_dec(p, (uint32_t)st);
        p = put_dec(p, t_step);
        p = put_dec(p, t_trig);
        p = put_dec(p, t_dyn);
        p = put_real(p, out.tau[0]);
        p = put_real(p, out.tau[1]);
        p = put_real(p, out.tau[2]);
        emit(line, p);
    }
    p = put_dec(rec_put_str(line, "END"), REC_N);
    emit(line, p);
    return 0;
}
