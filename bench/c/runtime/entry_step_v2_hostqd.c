/* Entry: one ph15_step on the nominal stream: law V2, NDOB ONLINE, host velocity (qd_valid = 1: no filter). */
#include "rt_bench.h"

double bench_step_v2_hostqd(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_STEP_V2_HOSTQD];
    ph15_input in;
    ph15_output out;
    ph15_status st;
    (void)k;
    bench_rt_next(c, dep, &in);
    st = ph15_step(&c->ctl, &in, &out);
    c->status_or |= (uint32_t)st;
    c->flags_or |= out.flags;
    return out.tau[0] + out.tau[1] + out.tau[2];
}
