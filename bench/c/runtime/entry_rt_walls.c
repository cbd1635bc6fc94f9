/* Entry: the joint-limit and workspace walls alone (ph15_walls) along the nominal path,
 * with the model terms and J qd precomputed outside the timed loop. */
#include "rt_bench.h"

double bench_rt_walls(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_WALLS];
    const uint32_t i = c->cursor++ & (BENCH_NSETS - 1);
    const ph15_input *in = &bench_rt_in[i];
    ph15_real tau[3];
    uint32_t flags = 0u;
    (void)k;
    tau[0] = 0.0 * dep;
    tau[1] = 0.0;
    tau[2] = 0.0;
    ph15_walls(&c->ctl.params, &bench_rt_m[i], in->q, in->qd, bench_rt_xd[i], tau, &flags);
    c->flags_or |= flags;
    return tau[0] + tau[1] + tau[2];
}
