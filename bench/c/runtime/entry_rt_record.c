/* Entry: one fault-record push alone (ph15_record_push), as ph15_step does every cycle. */
#include "rt_bench.h"

double bench_rt_record(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_RECORD];
    ph15_state *s = &c->ctl.state;
    ph15_input in;
    (void)k;
    bench_rt_next(c, dep, &in);
    ph15_record_push(s, &in, PH15_OK, PH15_CAUSE_NONE, 0u, in.qd, in.xd_d);
    return in.q[0] + s->record[0].q[0];
}
