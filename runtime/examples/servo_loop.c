/* Minimal 1 kHz servo loop around the ph15 runtime (the README shows this file).
 * read_encoders() and write_torques() stand for your host's I/O; here they are a
 * motionless fake so the example runs anywhere. */
#include <stdio.h>
#include <string.h>

#include "ph15/ph15.h"

static void read_encoders(ph15_real q[3]) { q[0] = 0; q[1] = 0; q[2] = 0; }
static void write_torques(const ph15_real tau[3]) { (void)tau; }

int main(void) {
    static ph15_controller ctl; /* caller-owned; static, stack or pool: no heap inside */
    ph15_config cfg;
    ph15_config_error err;
    ph15_input in;
    ph15_output out;
    ph15_real q[3];
    ph15_status st = PH15_OK;
    uint32_t k;

    if (!ph15_abi_compatible()) { /* e.g. -DPH15_USE_FLOAT here, the double library linked */
        fprintf(stderr, "ph15 library mismatch: %s, ABI %u\n", ph15_version_string(),
                (unsigned)ph15_abi_version());
        return 1;
    }
    ph15_config_default(&cfg);      /* Table I simulation column, law V2, NDOB online */
    cfg.reference = PH15_REF_INPUT; /* x_d from the input: here, where the tip is at reset */
    if (ph15_init(&ctl, &cfg, &err) != PH15_OK) {
        fprintf(stderr, "config rejected: %s: %s\n", err.field, err.reason);
        return 1;
    }
    read_encoders(q);
    if (ph15_reset(&ctl, q, 0u) != PH15_OK) { /* also the explicit recovery after a fault */
        fprintf(stderr, "reset refused: implausible joint angles\n");
        return 1; /* no step before a successful reset: it would write nothing */
    }

    memset(&in, 0, sizeof in);
    in.device_ok = 1;
    memcpy(in.x_d, ctl.state.x_start, sizeof in.x_d); /* hold the tip: x(q) at the reset */
    for (k = 1; k <= 1000; ++k) { /* your 1 kHz tick */
        in.sample_id = k;         /* strictly increasing per new encoder sample */
        in.dt = (ph15_real)1e-3;  /* measured period [s] */
        read_encoders(in.q);      /* [rad]; q only: velocity is filtered inside */
        st = ph15_step(&ctl, &in, &out);
        if (st < 0) { /* a programming error (not initialised or reset): out is not written */
            const ph15_real zero[3] = {0, 0, 0};
            write_torques(zero);
            return 1;
        }
        if (st == PH15_FAULTED) {
            /* out.tau is the safe reaction (ramp to zero); out.fault says why */
        }
        write_torques(out.tau); /* [N m], finite and limited for OK, REJECTED and FAULTED */
    }
    printf("tau = %g %g %g N m, status %s, fault %s\n", (double)out.tau[0],
           (double)out.tau[1], (double)out.tau[2], ph15_status_name(st),
           ph15_cause_name(out.fault));
    return 0;
}
