/* Entry: ph15_step_pure with s_in != s_out (two states used alternately, so every call
 * copies the whole ph15_state, fault record included), law V2, q only. */
#include "rt_bench.h"

double bench_step_pure(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_STEP_PURE];
    ph15_input in;
    ph15_output out;
    ph15_status st;
    (void)k;
    bench_rt_next(c, dep, &in);
    st = bench_rt_pure_step(c, &in, &out);
    c->status_or |= (uint32_t)st;
    c->flags_or |= out.flags;
    return out.tau[0] + out.tau[1] + out.tau[2];
}
