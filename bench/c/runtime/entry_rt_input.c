/* Entry: harness overhead of the step entries: next sample (struct copy, id, dep) and one
 * external call taking the input and an output struct, as ph15_step does. */
#include "rt_bench.h"

double bench_rt_input(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_INPUT];
    ph15_input in;
    ph15_output out;
    (void)k;
    bench_rt_next(c, dep, &in);
    return bench_rt_sink(&in, &out);
}
