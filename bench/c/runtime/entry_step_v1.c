/* Entry: one ph15_step on the nominal stream: law V1, NDOB ONLINE, q only (the built-in velocity filter runs). */
#include "rt_bench.h"

double bench_step_v1(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_STEP_V1];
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
