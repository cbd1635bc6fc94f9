/* ph15 runtime benchmark: stream files (format in rt_bench.h, written by runtime_bench.py). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rt_bench.h"

static int read_doubles(FILE *f, double *buf, size_t n, const char *path) {
    if (fread(buf, sizeof buf[0], n, f) != n) {
        fprintf(stderr, "%s: short read\n", path);
        return 1;
    }
    return 0;
}

int bench_rt_load_streams(const char *path, bench_rt_stream **streams) {
    FILE *f = fopen(path, "rb");
    double head[3], rec[BENCH_RT_SAMPLE];
    bench_rt_stream *st;
    int ns, s, i, j;
    if (!f) {
        perror(path);
        return -1;
    }
    if (read_doubles(f, head, 3, path) || head[0] != BENCH_RT_MAGIC ||
        head[1] != BENCH_RT_VERSION || head[2] < 1 || head[2] > 10000) {
        fprintf(stderr, "%s: not a stream file of version %g\n", path, BENCH_RT_VERSION);
        fclose(f);
        return -1;
    }
    ns = (int)head[2];
    st = calloc((size_t)ns, sizeof *st);
    if (!st) {
        fclose(f);
        return -1;
    }
    for (s = 0; s < ns; ++s) {
        bench_rt_stream *x = &st[s];
        if (read_doubles(f, x->hdr, BENCH_RT_HDR, path)) {
            fclose(f);
            return -1;
        }
        x->n = (int)x->hdr[RT_H_N];
        x->in = calloc((size_t)x->n, sizeof *x->in);
        x->set_mode = calloc((size_t)x->n, sizeof *x->set_mode);
        if (x->n < 1 || !x->in || !x->set_mode) {
            fprintf(stderr, "%s: stream %d: bad length\n", path, s);
            fclose(f);
            return -1;
        }
        for (i = 0; i < x->n; ++i) {
            ph15_input *in = &x->in[i];
            if (read_doubles(f, rec, BENCH_RT_SAMPLE, path)) {
                fclose(f);
                return -1;
            }
            memset(in, 0, sizeof *in);
            in->sample_id = (uint32_t)rec[0];
            in->dt = (ph15_real)rec[1];
            in->qd_valid = (int32_t)rec[2];
            in->device_ok = (int32_t)rec[3];
            x->set_mode[i] = (int32_t)rec[4];
            for (j = 0; j < 3; ++j) {
                in->q[j] = (ph15_real)rec[5 + j];
                in->qd[j] = (ph15_real)rec[8 + j];
                in->x_d[j] = (ph15_real)rec[11 + j];
                in->xd_d[j] = (ph15_real)rec[14 + j];
                in->xdd_d[j] = (ph15_real)rec[17 + j];
            }
        }
    }
    if (fgetc(f) != EOF) {
        fprintf(stderr, "%s: trailing data\n", path);
        fclose(f);
        return -1;
    }
    fclose(f);
    *streams = st;
    return ns;
}

void bench_rt_stream_config(const bench_rt_stream *s, ph15_config *cfg) {
    const double *h = s->hdr;
    int i;
    ph15_config_default(cfg);
    if (h[RT_H_LAW] > 0) cfg->law = (int32_t)h[RT_H_LAW];
    if (h[RT_H_MODE] >= 0) cfg->ndob_mode = (int32_t)h[RT_H_MODE];
    if (h[RT_H_REFERENCE] >= 0) cfg->reference = (int32_t)h[RT_H_REFERENCE];
    if (h[RT_H_K] > 0)
        for (i = 0; i < 3; ++i) cfg->K[4 * i] = (ph15_real)h[RT_H_K];
    if (h[RT_H_D] > 0)
        for (i = 0; i < 3; ++i) cfg->D[4 * i] = (ph15_real)h[RT_H_D];
    if (h[RT_H_WS_HALF] > 0)
        for (i = 0; i < 3; ++i) {
            cfg->ws_min[i] = (ph15_real)-h[RT_H_WS_HALF];
            cfg->ws_max[i] = (ph15_real)h[RT_H_WS_HALF];
        }
    if (h[RT_H_REF_POS] > 0) cfg->ref_pos_limit = (ph15_real)h[RT_H_REF_POS];
    if (h[RT_H_REACTION] >= 0) cfg->fault_reaction = (int32_t)h[RT_H_REACTION];
    if (h[RT_H_BLEND] >= 0) cfg->blend_time = (ph15_real)h[RT_H_BLEND];
}
