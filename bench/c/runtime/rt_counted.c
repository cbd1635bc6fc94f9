/* The one function the spread driver's callgrind run collects (--toggle-collect) and dumps
 * after (--dump-after): one ph15_step. Its own translation unit, and the store after the
 * call keeps it from becoming a tail call, so each dump holds exactly one step (plus this
 * wrapper's few instructions). */
#include "rt_bench.h"

volatile int32_t bench_rt_counted_sink;

ph15_status bench_rt_counted(ph15_controller *c, const ph15_input *in, ph15_output *out);

ph15_status bench_rt_counted(ph15_controller *c, const ph15_input *in, ph15_output *out) {
    const ph15_status st = ph15_step(c, in, out);
    bench_rt_counted_sink = (int32_t)st;
    return st;
}
