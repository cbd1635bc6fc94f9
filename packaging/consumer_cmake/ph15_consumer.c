/* Consumer of an installed ph15: one controller, one ph15_step, results printed as
 * "name value..." lines (hexadecimal floats, exact) for packaging/tests to check.
 * Built both by CMake (find_package(ph15), ph15::ph15 / ph15::ph15f) and by
 *   cc ph15_consumer.c $(pkg-config --cflags --libs ph15)
 * Exit status 0 only if the library and this translation unit agree on the ABI and the
 * real type, and the step was accepted (PH15_OK) with a finite torque. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ph15/ph15.h"

static void print3(const char *name, const ph15_real v[3]) {
    printf("%s %a %a %a\n", name, (double)v[0], (double)v[1], (double)v[2]);
}

int main(void) {
    static ph15_controller ctl; /* caller-owned */
    ph15_config cfg;
    ph15_config_error err;
    ph15_input in;
    ph15_output out;
    const ph15_real q0[3] = {(ph15_real)0.1, (ph15_real)0.2, (ph15_real)0.3};
    ph15_status st;
    int i;

    if (ph15_abi_version() != PH15_ABI_VERSION || ph15_sizeof_real() != sizeof(ph15_real) ||
        ph15_sizeof_controller() != sizeof(ph15_controller) ||
        ph15_sizeof_input() != sizeof(ph15_input) ||
        ph15_sizeof_output() != sizeof(ph15_output)) {
        fprintf(stderr, "ABI mismatch: library %u real %u, header %u real %u\n",
                (unsigned)ph15_abi_version(), (unsigned)ph15_sizeof_real(),
                (unsigned)PH15_ABI_VERSION, (unsigned)sizeof(ph15_real));
        return 2;
    }
    ph15_config_default(&cfg);
    if (ph15_init(&ctl, &cfg, &err) != PH15_OK) {
        fprintf(stderr, "config rejected: %s: %s\n", err.field, err.reason);
        return 3;
    }
    if (ph15_reset(&ctl, q0, 0u) != PH15_OK) {
        fprintf(stderr, "reset refused\n");
        return 4;
    }
    memset(&in, 0, sizeof in);
    in.sample_id = 1u;
    in.device_ok = 1;
    in.dt = (ph15_real)1e-3;
    memcpy(in.q, q0, sizeof in.q);
    in.x_d[0] = (ph15_real)0.01; /* reference source INPUT (the default) */
    st = ph15_step(&ctl, &in, &out);

    printf("version %s\n", ph15_version_string());
    printf("real %u\n", (unsigned)sizeof(ph15_real));
    printf("status %d %s\n", (int)st, ph15_status_name(st));
    print3("tau", out.tau);
    print3("tau_imp", out.tau_imp);
    print3("x", out.x);
    printf("det_J %a\n", (double)out.det_J);
    printf("flags %u\n", (unsigned)out.flags);
    printf("cycles %u\n", (unsigned)out.cycles);
    if (st != PH15_OK) {
        return 5;
    }
    for (i = 0; i < 3; ++i) {
        if (!isfinite(out.tau[i])) {
            return 6;
        }
    }
    return 0;
}
