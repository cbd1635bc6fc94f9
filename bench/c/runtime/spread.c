/*
 * ph15 runtime benchmark: the instruction-count spread driver (bench/runtime_bench.py).
 *
 *   ph15_rt_spread -t streams.bin
 *
 * For every stream of the file: ph15_config_default() with the header's overrides,
 * ph15_init, ph15_reset at the first sample's q with sample id 0, then one ph15_step per
 * sample (sample ids accumulate the file's id steps; a mode request, when present, is
 * made with ph15_set_mode before its step). Samples i >= preroll with (i - preroll) a
 * multiple of stride are stepped through bench_rt_counted(), which the callgrind run
 * collects and dumps after, one dump per step, in order; every other sample is stepped
 * directly (not collected). One line per counted step:
 *   c <stream> <sample> <status> <flags hex> <reject_cause> <fault> <det_J> <finite>
 * (finite: every output field finite). Nothing is timed here.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rt_bench.h"

ph15_status bench_rt_counted(ph15_controller *c, const ph15_input *in, ph15_output *out);

static int finite_n(const ph15_real *v, int n) {
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int output_finite(const ph15_output *o) {
    return finite_n(o->tau, 3) && finite_n(o->tau_imp, 3) && finite_n(o->tau_ndob, 3) &&
           finite_n(o->tau_comp, 3) && finite_n(o->f_hat, 3) && finite_n(o->x, 3) &&
           finite_n(o->xd, 3) && finite_n(o->x_d, 3) && finite_n(o->xd_d, 3) &&
           finite_n(o->xdd_d, 3) && finite_n(o->qd, 3) && isfinite(o->det_J);
}

int main(int argc, char **argv) {
    static ph15_controller ctl;
    bench_rt_stream *st = NULL;
    const char *path = NULL;
    int ns, s, a;
    for (a = 1; a + 1 < argc; a += 2)
        if (strcmp(argv[a], "-t") == 0) path = argv[a + 1];
    if (!path) {
        fprintf(stderr, "usage: ph15_rt_spread -t streams.bin\n");
        return 2;
    }
    ns = bench_rt_load_streams(path, &st);
    if (ns < 1) return 1;
    for (s = 0; s < ns; ++s) {
        const bench_rt_stream *x = &st[s];
        const int preroll = (int)x->hdr[RT_H_PREROLL];
        const int stride = x->hdr[RT_H_STRIDE] >= 1 ? (int)x->hdr[RT_H_STRIDE] : 1;
        ph15_config cfg;
        ph15_config_error err;
        ph15_input in;
        ph15_output out;
        uint32_t id = 0u;
        int i;
        bench_rt_stream_config(x, &cfg);
        if (ph15_init(&ctl, &cfg, &err) != PH15_OK) {
            fprintf(stderr, "stream %d: ph15_init: %s: %s\n", s, err.field, err.reason);
            return 1;
        }
        if (ph15_reset(&ctl, x->in[0].q, 0u) != PH15_OK) {
            fprintf(stderr, "stream %d: ph15_reset refused the first pose\n", s);
            return 1;
        }
        for (i = 0; i < x->n; ++i) {
            ph15_status r;
            in = x->in[i];
            id += in.sample_id;
            in.sample_id = id;
            if (x->set_mode[i] >= 0) ph15_set_mode(&ctl, x->set_mode[i]);
            if (i < preroll || (i - preroll) % stride != 0) {
                ph15_step(&ctl, &in, &out);
                continue;
            }
            r = bench_rt_counted(&ctl, &in, &out);
            printf("c %d %d %d %x %d %d %.17g %d\n", s, i, (int)r, out.flags,
                   (int)out.reject_cause, (int)out.fault, out.det_J, output_finite(&out));
        }
    }
    return 0;
}
