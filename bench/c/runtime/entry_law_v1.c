/* Entry: the law code path (rt_lawpath.c: dynamics + law arithmetic, no safety layer), V1. */
#include "rt_bench.h"

double bench_law_v1(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_LAW_V1];
    ph15_input in;
    (void)k;
    bench_rt_next(c, dep, &in);
    return bench_rt_law_path(c, &in);
}
