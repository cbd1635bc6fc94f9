/*
 * ph15_sl.h - the ph15 runtime as pure, POD-only functions for Simulink (C Caller block,
 * C Function block, Legacy Code Tool) and any host that keeps the controller state itself.
 *
 * Every argument is a pointer to a plain struct of ph15.h (fixed arrays of ph15_real and
 * 32-bit integers; no unions, no pointers inside, no flexible arrays), so
 * Simulink.importExternalCTypes("ph15.h") turns them into bus types, or a flat array,
 * scalar or integer. Nothing is allocated, nothing is global: the state travels through the
 * model (a Unit Delay / Memory block holding a ph15_state bus), s_out = f(params, s_in, in).
 * Units SI, paper frame (ph15.h). See adapters/simulink/README.md.
 */
#ifndef PH15_SL_H
#define PH15_SL_H

#include "ph15/ph15.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Validate cfg and derive the parameters (ph15_init). PH15_OK or PH15_ERR_CONFIG (then
 *  params is left unusable: every step returns PH15_ERR_STATE). Uses about
 *  ph15_sizeof_controller() bytes of stack: call it at initialisation, not per sample. */
int32_t ph15_sl_init(const ph15_config *cfg, ph15_params *params);

/** Initial state at the measured joint angles q [rad] (ph15_reset_pure): the initial value
 *  of the Unit Delay, and the explicit recovery after a fault. */
int32_t ph15_sl_reset(const ph15_params *params, const ph15_real q[3], uint32_t sample_id,
                      ph15_state *s_out);

/** One sample: s_out = f(params, s_in, in), out = this cycle's output (ph15_step_pure).
 *  s_in and s_out may be the same object. Returns a ph15_status. */
int32_t ph15_sl_step(const ph15_params *params, const ph15_state *s_in, const ph15_input *in,
                     ph15_state *s_out, ph15_output *out);

/** The same with the per-sample signals as separate ports (no input/output buses):
 *  q [rad], reference x_d [m], xd_d [m/s], xdd_d [m/s^2] (used with PH15_REF_INPUT),
 *  device_ok (0 -> fault); outputs tau [N m], f_hat [N], flags (PH15_FLAG_*), fault
 *  (ph15_cause). qd comes from the runtime's filter (qd_valid = 0). Any output pointer may
 *  be NULL. Returns a ph15_status. */
int32_t ph15_sl_step_arrays(const ph15_params *params, const ph15_state *s_in,
                            ph15_state *s_out, uint32_t sample_id, ph15_real dt,
                            const ph15_real q[3], const ph15_real x_d[3],
                            const ph15_real xd_d[3], const ph15_real xdd_d[3],
                            int32_t device_ok, ph15_real tau[3], ph15_real f_hat[3],
                            uint32_t *flags, int32_t *fault);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* PH15_SL_H */
