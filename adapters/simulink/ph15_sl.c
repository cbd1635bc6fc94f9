/* ph15_sl.c - pure POD wrappers of the ph15 runtime for Simulink (see ph15_sl.h). */
#include "ph15_sl.h"

#include <string.h>

int32_t ph15_sl_init(const ph15_config *cfg, ph15_params *params) {
    ph15_controller c; /* params are derived inside a controller; its state is not used */
    ph15_status st;
    if (cfg == NULL || params == NULL) {
        return PH15_ERR_NULL;
    }
    if (ph15_abi_version() != PH15_ABI_VERSION || ph15_sizeof_real() != sizeof(ph15_real) ||
        ph15_sizeof_state() != sizeof(ph15_state) ||
        ph15_sizeof_params() != sizeof(ph15_params)) {
        memset(params, 0, sizeof *params); /* a library built for other structs: unusable */
        return PH15_ERR_CONFIG;
    }
    memset(&c.params, 0, sizeof c.params);
    st = ph15_init(&c, cfg, NULL);
    if (st == PH15_OK) {
        *params = c.params;
    } else {
        memset(params, 0, sizeof *params); /* no magic: unusable */
    }
    return st;
}

int32_t ph15_sl_reset(const ph15_params *params, const ph15_state *s_prev, const ph15_real q[3],
                      uint32_t sample_id, ph15_state *s_out) {
    if (s_out == NULL) {
        return PH15_ERR_NULL;
    }
    if (s_prev != NULL && s_prev != s_out) {
        /* ph15_reset_pure keeps the thermal model of the state it resets (and initialises
         * everything else): start from the state the model held */
        memcpy(s_out, s_prev, sizeof *s_out);
    }
    return ph15_reset_pure(params, q, sample_id, s_out);
}

int32_t ph15_sl_step(const ph15_params *params, const ph15_state *s_in, const ph15_input *in,
                     ph15_state *s_out, ph15_output *out) {
    const int32_t st = ph15_step_pure(params, s_in, in, s_out, out);
    if (st < 0 && out != NULL) {
        memset(out, 0, sizeof *out); /* no controller: zero torque, not the port's last */
    }
    return st;
}

static void copy3(ph15_real dst[3], const ph15_real src[3]) {
    dst[0] = src[0];
    dst[1] = src[1];
    dst[2] = src[2];
}

/* the array outputs of a call in which no controller ran (negative status) */
static int32_t not_running(int32_t st, ph15_real tau[3], ph15_real f_hat[3], uint32_t *flags,
                           int32_t *fault) {
    const ph15_real zero[3] = {(ph15_real)0, (ph15_real)0, (ph15_real)0};
    if (tau != NULL) {
        copy3(tau, zero);
    }
    if (f_hat != NULL) {
        copy3(f_hat, zero);
    }
    if (flags != NULL) {
        *flags = 0u;
    }
    if (fault != NULL) {
        *fault = PH15_SL_FAULT_NOT_RUNNING;
    }
    return st;
}

int32_t ph15_sl_step_arrays(const ph15_params *params, const ph15_state *s_in,
                            ph15_state *s_out, uint32_t sample_id, ph15_real dt,
                            const ph15_real q[3], const ph15_real x_d[3],
                            const ph15_real xd_d[3], const ph15_real xdd_d[3],
                            int32_t device_ok, ph15_real tau[3], ph15_real f_hat[3],
                            uint32_t *flags, int32_t *fault) {
    ph15_input in;
    ph15_output out;
    ph15_status st;
    if (q == NULL || x_d == NULL || xd_d == NULL || xdd_d == NULL) {
        return not_running(PH15_ERR_NULL, tau, f_hat, flags, fault);
    }
    memset(&in, 0, sizeof in);
    in.sample_id = sample_id;
    in.qd_valid = 0;
    in.device_ok = device_ok;
    in.dt = dt;
    copy3(in.q, q);
    copy3(in.x_d, x_d);
    copy3(in.xd_d, xd_d);
    copy3(in.xdd_d, xdd_d);
    st = ph15_step_pure(params, s_in, &in, s_out, &out);
    if (st < 0) {
        return not_running(st, tau, f_hat, flags, fault);
    }
    if (tau != NULL) {
        copy3(tau, out.tau);
    }
    if (f_hat != NULL) {
        copy3(f_hat, out.f_hat);
    }
    if (flags != NULL) {
        *flags = out.flags;
    }
    if (fault != NULL) {
        *fault = out.fault;
    }
    return st;
}
