/* Entry: the input validation alone (ph15_check_input) on the nominal stream, with the
 * state's last id and previous q kept as ph15_step keeps them. */
#include "rt_bench.h"

double bench_rt_check(int k, double dep) {
    bench_rt_ctx *c = &bench_rt_ctx_tab[BENCH_RT_CHECK];
    ph15_state *s = &c->ctl.state;
    ph15_input in;
    int32_t cause;
    (void)k;
    bench_rt_next(c, dep, &in);
    cause = ph15_check_input(&c->ctl.params, s, &in);
    s->last_id = in.sample_id;
    ph15_copy3(in.q, s->q_prev);
    c->status_or |= (uint32_t)cause;
    return in.q[0] + (double)cause;
}
