/*
 * replay_common.h - what the two QEMU images (replay_main.c, cost_main.c) share: the
 * controller started as record_inputs.py recorded it, one recorded row turned into a
 * ph15_input, and the decimal/string formatting of their output lines (no printf on the
 * target). static inline: each image uses what it needs without unused-function warnings.
 * Needs recorded_inputs.h and semihost.h before it.
 */
#ifndef PH15_REPLAY_COMMON_H
#define PH15_REPLAY_COMMON_H

#include <stdint.h>
#include <string.h>

#include "ph15/ph15.h"

/* the recording stores float; the double build widens exactly */
static inline void rec_copy3(const float in[3], ph15_real out[3]) {
    out[0] = (ph15_real)in[0];
    out[1] = (ph15_real)in[1];
    out[2] = (ph15_real)in[2];
}

/* default config + the recorded overrides, init, reset at the recorded pose; 0 on success,
 * else the failure is printed and 1 returned (the image's exit status) */
static inline int rec_start(ph15_controller *c, ph15_config *cfg) {
    ph15_config_error err;
    ph15_real q0[3];
    ph15_config_default(cfg);
    REC_APPLY_CONFIG(cfg);
    if (ph15_init(c, cfg, &err) != PH15_OK) {
        semihost_write0("FAIL: config rejected: ");
        semihost_write0(err.field);
        semihost_write0("\n");
        return 1;
    }
    rec_copy3(rec_q0, q0);
    if (ph15_reset(c, q0, 0u) != PH15_OK) {
        semihost_write0("FAIL: reset\n");
        return 1;
    }
    return 0;
}

/* the recorded row's mode request (if any) and its sample as the step's input; 0 on success */
static inline int rec_input(ph15_controller *c, const rec_row *r, ph15_input *in) {
    if (r->mode >= 0 && ph15_set_mode(c, r->mode) != PH15_OK) {
        semihost_write0("FAIL: set_mode\n");
        return 1;
    }
    in->sample_id = r->sample_id;
    in->qd_valid = r->qd_valid;
    in->device_ok = 1;
    in->dt = (ph15_real)r->dt;
    rec_copy3(r->q, in->q);
    rec_copy3(r->qd, in->qd);
    rec_copy3(r->x_d, in->x_d);
    rec_copy3(r->xd_d, in->xd_d);
    rec_copy3(r->xdd_d, in->xdd_d);
    return 0;
}

static inline char *rec_put_str(char *p, const char *s) {
    while (*s != '\0') {
        *p++ = *s++;
    }
    return p;
}

/* v in decimal, no separator */
static inline char *rec_put_dec(char *p, uint32_t v) {
    char tmp[11];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    while (n > 0) {
        *p++ = tmp[--n];
    }
    return p;
}

#endif /* PH15_REPLAY_COMMON_H */
