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

/** fault output of ph15_sl_step_arrays on a negative status: no controller ran (not a
 *  ph15_cause; tau and f_hat are 0). */
#define PH15_SL_FAULT_NOT_RUNNING (-1)

/** Validate cfg and derive the parameters (ph15_init). PH15_OK or PH15_ERR_CONFIG (then
 *  params is left unusable: every step returns PH15_ERR_STATE); PH15_ERR_CONFIG as well
 *  when the library linked is not the one this file was compiled for (ph15_abi_version or
 *  ph15_sizeof_real/state/params differ: the double and float libraries export the same
 *  names). Uses about ph15_sizeof_controller() bytes of stack: call it at initialisation,
 *  not per sample. */
int32_t ph15_sl_init(const ph15_config *cfg, ph15_params *params);

/** State at the measured joint angles q [rad] (ph15_reset_pure): the initial value of the
 *  Unit Delay, and the explicit recovery after a fault. s_prev (NULL, or the state the
 *  model held until now, which may be s_out itself) carries its motor thermal model into
 *  s_out (a recovery does not cool the motors, ph15.h); with NULL the motors start at
 *  ambient unless s_out already holds a thermal model. */
int32_t ph15_sl_reset(const ph15_params *params, const ph15_state *s_prev, const ph15_real q[3],
                      uint32_t sample_id, ph15_state *s_out);

/** One sample: s_out = f(params, s_in, in), out = this cycle's output (ph15_step_pure).
 *  s_in and s_out may be the same object. Returns a ph15_status. On a negative one (no
 *  controller: params or s_in not initialised, or a NULL argument) out, if not NULL, is all
 *  zero (tau = 0: an output port must not keep the last torque) and s_out is not written. */
int32_t ph15_sl_step(const ph15_params *params, const ph15_state *s_in, const ph15_input *in,
                     ph15_state *s_out, ph15_output *out);

/** The same with the per-sample signals as separate ports (no input/output buses):
 *  q [rad], reference x_d [m], xd_d [m/s], xdd_d [m/s^2] (used with PH15_REF_INPUT),
 *  device_ok (0 -> fault); outputs tau [N m], f_hat [N], flags (PH15_FLAG_*), fault
 *  (ph15_cause). qd comes from the runtime's filter (qd_valid = 0). Any output pointer may
 *  be NULL. Returns a ph15_status; on a negative one tau = f_hat = 0, flags = 0 and
 *  fault = PH15_SL_FAULT_NOT_RUNNING. */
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
