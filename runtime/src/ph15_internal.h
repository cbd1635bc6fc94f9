/*
 * ph15_internal.h - helpers shared by the runtime's translation units (not installed).
 *
 * Scalar math is routed through PH15_* macros so the float build calls sinf/cosf/... and
 * never promotes to double (-Wdouble-promotion is an error here).
 */
#ifndef PH15_INTERNAL_H
#define PH15_INTERNAL_H

#include <math.h>

#include "ph15/ph15.h"

#ifdef PH15_USE_FLOAT
#include "ph15_genf.h"
#define PH15_SIN sinf
#define PH15_COS cosf
#define PH15_SQRT sqrtf
#define PH15_FABS fabsf
#define PH15_EXPM1 expm1f
#define PH15_FMOD fmodf
#define PH15_COPYSIGN copysignf
#define PH15_GEN_LUMP ph15_genf_lump_eval
#define PH15_GEN_DYNAMICS ph15_genf_dynamics_eval
/* the float model's own sin/cos (generated/ph15_genf.h): no libm trig in the float build,
 * whose newlib sinf/cosf would put their large-argument reduction (a 416 B frame) on the
 * step's stack */
#define PH15_SINCOS ph15_genf_sincos_eval
#else
#include "ph15_gen.h"
#define PH15_SIN sin
#define PH15_COS cos
#define PH15_SQRT sqrt
#define PH15_FABS fabs
#define PH15_EXPM1 expm1
#define PH15_FMOD fmod
#define PH15_COPYSIGN copysign
#define PH15_GEN_LUMP ph15_gen_lump_eval
#define PH15_GEN_DYNAMICS ph15_gen_dynamics_eval
static inline void ph15_libm_sincos(double x, double *s, double *c) {
    *s = sin(x);
    *c = cos(x);
}
#define PH15_SINCOS ph15_libm_sincos
#endif

/* Keeps a function out of its caller so that sibling paths (the accepted cycle, the fault
 * reaction) do not stack their frames: the worst stack of ph15_step is the maximum of the
 * two, not the sum (firmware/budgets.toml stack_step). Other compilers: no effect on
 * correctness, only on the stack figure. */
#if defined(__GNUC__) || defined(__clang__)
#define PH15_NOINLINE __attribute__((noinline))
#else
#define PH15_NOINLINE
#endif

/** A constant in the build's scalar type (no double promotion in the float build). */
#define PH15_R(x) ((ph15_real)(x))

#define PH15_PARAMS_MAGIC 0x50483135u /* "PH15" */
#define PH15_STATE_MAGIC 0x53544154u  /* "STAT" */

/* isfinite is a macro in C99 <math.h>; the canary test proves the build keeps it. */
static inline int ph15_finite(ph15_real v) { return isfinite(v) ? 1 : 0; }

static inline int ph15_finite3(const ph15_real v[3]) {
    return ph15_finite(v[0]) & ph15_finite(v[1]) & ph15_finite(v[2]);
}

static inline ph15_real ph15_clamp(ph15_real v, ph15_real lo, ph15_real hi) {
    /* only for values already known finite: NaN must never reach a clamp */
    return v < lo ? lo : (v > hi ? hi : v);
}

static inline ph15_real ph15_max(ph15_real a, ph15_real b) { return a > b ? a : b; }
static inline ph15_real ph15_min(ph15_real a, ph15_real b) { return a < b ? a : b; }

/* 3-vectors and row-major 3x3 matrices. */
static inline void ph15_mv(const ph15_real A[9], const ph15_real v[3], ph15_real out[3]) {
    out[0] = A[0] * v[0] + A[1] * v[1] + A[2] * v[2];
    out[1] = A[3] * v[0] + A[4] * v[1] + A[5] * v[2];
    out[2] = A[6] * v[0] + A[7] * v[1] + A[8] * v[2];
}

static inline void ph15_mtv(const ph15_real A[9], const ph15_real v[3], ph15_real out[3]) {
    out[0] = A[0] * v[0] + A[3] * v[1] + A[6] * v[2];
    out[1] = A[1] * v[0] + A[4] * v[1] + A[7] * v[2];
    out[2] = A[2] * v[0] + A[5] * v[1] + A[8] * v[2];
}

static inline void ph15_copy3(const ph15_real a[3], ph15_real out[3]) {
    out[0] = a[0];
    out[1] = a[1];
    out[2] = a[2];
}

static inline ph15_real ph15_det3(const ph15_real A[9]) {
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

/* --- modules --------------------------------------------------------------------- */

/** Validate cfg and derive the constants into p (what ph15_init does to c->params). On
 *  failure p->magic is 0 and err names the field, exactly as ph15_init. */
ph15_status ph15_params_derive(ph15_params *p, const ph15_config *cfg, ph15_config_error *err);

void ph15_model_eval(const ph15_params *p, const ph15_real q[3], const ph15_real qd[3],
                     ph15_model_terms *m);

/** Damped inverse of J: Jinv = (J^T J + lambda^2 I)^-1 J^T; lambda^2 > 0 only when
 *  |det J| < dls_det_threshold. Returns 1 when damping is active (or when det A underflowed
 *  to 0: then Jinv = 0). */
int ph15_jacobian_inverse(const ph15_params *p, const ph15_real J[9], ph15_real det_J,
                          ph15_real Jinv[9]);

/** Impedance law (eqs. 3, 5, 6) -> tau_imp. */
void ph15_law_eval(const ph15_params *p, const ph15_model_terms *m, const ph15_real Jinv[9],
                   const ph15_real qd[3], const ph15_real xd[3], const ph15_real x_d[3],
                   const ph15_real xd_d[3], const ph15_real xdd_d[3], ph15_real tau[3]);

/** Reference generator: desired motion at time t (s) since reset. */
void ph15_reference_eval(const ph15_params *p, ph15_state *s, const ph15_input *in,
                         ph15_real dt, ph15_real x_d[3], ph15_real xd_d[3],
                         ph15_real xdd_d[3]);

/** Observer update over the last interval (eq. 8) and estimate tau_NDOB at this sample. */
void ph15_ndob_update(const ph15_params *p, ph15_state *s, ph15_real dt, const ph15_real qd[3],
                      ph15_real tau_ndob[3]);

/** Observer input of the interval that starts now: Shat qd + ghat - Y qd - tau_applied. */
void ph15_ndob_input(const ph15_params *p, ph15_state *s, const ph15_model_terms *m,
                     const ph15_real qd[3], const ph15_real tau_applied[3]);

/** Mode logic (explicit, hands-on detector) and bumpless blending -> tau_comp. J: this
 *  cycle's Jacobian (the CARTESIAN OFFLINE frame maps the captured tip force through J^T). */
void ph15_compensation(const ph15_params *p, ph15_state *s, ph15_real dt,
                       const ph15_real J[9], const ph15_real tau_ndob[3],
                       const ph15_real f_hat[3], int fhat_valid, ph15_real tau_comp[3],
                       uint32_t *flags);

/** Start a blend toward a new effective mode (captures the current compensation, in joint
 *  torque and as a tip force). */
void ph15_mode_switch(const ph15_params *p, ph15_state *s, int32_t new_active,
                      const ph15_real tau_ndob[3], const ph15_real f_hat[3], int fhat_valid);

/** Joint-limit walls, the speed limit near the joint limits and workspace walls added to tau. */
void ph15_walls(const ph15_params *p, const ph15_model_terms *m, const ph15_real q[3],
                const ph15_real qd[3], const ph15_real xd[3], ph15_real tau[3],
                uint32_t *flags);

/** Per-joint saturation (direction-preserving scaling) and rate limit, in place. */
void ph15_limit_torque(const ph15_params *p, const ph15_real tau_prev[3], ph15_real dt,
                       const ph15_real tau_lim[3], ph15_real tau[3], uint32_t *flags);
/* the motor thermal model over dt with the torque s->tau_prev, then s->tau_lim */
void ph15_thermal_update(const ph15_params *p, ph15_state *s, ph15_real dt, uint32_t *flags);
/* 1 when rise [K] above ambient is a temperature the thermal model can hold */
int ph15_thermal_rise_plausible(const ph15_config *cfg, ph15_real rise);
/* s's thermal rises carried into cfg (ph15_reset, ph15_update apply): Tw, Th (may alias
 * s->T_w, s->T_h) receive them above cfg's ambient */
void ph15_thermal_carry(const ph15_config *cfg, const ph15_state *s, ph15_real Tw[3],
                        ph15_real Th[3]);
#define PH15_THERMAL_MAGIC 0x54484552u /* "THER" */

/** Check one input sample; returns PH15_CAUSE_NONE when it may be used. */
int32_t ph15_check_input(const ph15_params *p, const ph15_state *s, const ph15_input *in);

/** Append one cycle to the fault record (no-op once frozen). */
void ph15_record_push(ph15_state *s, const ph15_input *in, int32_t status, int32_t cause,
                      uint32_t flags, const ph15_real tau[3], const ph15_real tau_ndob[3]);

#endif /* PH15_INTERNAL_H */
