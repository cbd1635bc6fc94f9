/*
 * ph15 runtime benchmark: shared declarations (bench/runtime_bench.py drives it).
 *
 * Same method as the model benchmark (bench.h, perf_anchors.md §4): every timed entry is a
 * `double f(int k, double dep)` in its own translation unit, no LTO, timed by harness.c
 * (compiled with -DBENCH_RUNTIME, which selects the entry table rt_entries.inc). The
 * runtime itself is the CMake target `ph15` (libph15.a, Release = -O2), linked as is.
 *
 * The controller is stateful, so a step entry cannot use the harness's k (it restarts at 0
 * in every slice, which would be an encoder jump): each entry keeps its own cursor into
 * the 1024-sample closed path (bench_rt_in) and its own sample id, so every call gets the
 * next sample of one continuous, valid stream (strictly increasing id, dt = 1 ms, q on a
 * smooth closed loop inside the box, references within limits). dep enters q[0] as
 * `+ 0.0 * dep`, as in bench.h.
 *
 * The samples are a prescribed motion (no plant closes the loop), so with NDOB ONLINE the
 * observer integrates whatever residual the law leaves, and over the millions of timed
 * calls the estimate would drift into saturation. The stream is therefore made exactly
 * periodic: bench_rt_prepare() runs four laps of the path, snapshots the state at the
 * start of the fourth, and from then on every wrap of the cursor (once per BENCH_NSETS
 * calls) restores that snapshot (with last_id kept current), so every timed lap repeats
 * the fourth lap bit for bit (q[0] + 0.0 * dep is q[0] exactly). Cost: one predictable
 * branch per call and one state copy per 1024 calls (bench_rt_restore, < 1 instr/call).
 *
 * Validity: bench_rt_prepare() steps each selected entry's own context over those four
 * laps outside any timed loop and checks every status (PH15_OK) and every output
 * (finite), so the lap every timed call replays has been checked call by call; during the
 * timed calls each entry also ORs the status and flags into its context (two
 * instructions), which bench_rt_report() prints after the runs.
 */
#ifndef PH15_RT_BENCH_H
#define PH15_RT_BENCH_H

#include <stdint.h>

#include "bench.h"
#include "ph15/ph15.h"
#include "ph15_internal.h"

/* ---- stream files (written by bench/runtime_bench.py; little-endian doubles) ---- */

#define BENCH_RT_MAGIC 1347564883.0 /* file header: magic, version, number of streams */
#define BENCH_RT_VERSION 1.0
#define BENCH_RT_HDR 16    /* doubles per stream header */
#define BENCH_RT_SAMPLE 20 /* doubles per sample */

/* Stream header (0 or -1 = keep the ph15_config_default value). */
enum {
    RT_H_N = 0,          /* samples */
    RT_H_PREROLL = 1,    /* leading samples stepped but not counted (spread driver) */
    RT_H_LAW = 2,        /* ph15_law */
    RT_H_MODE = 3,       /* initial ph15_ndob_mode (-1 default) */
    RT_H_REFERENCE = 4,  /* ph15_reference (-1 default) */
    RT_H_K = 5,          /* K = k I (0 default) */
    RT_H_D = 6,          /* D = d I (0 default) */
    RT_H_WS_HALF = 7,    /* workspace box +-w on every axis (0 default) */
    RT_H_REF_POS = 8,    /* ref_pos_limit (0 default) */
    RT_H_REACTION = 9,   /* ph15_fault_reaction (-1 default) */
    RT_H_BLEND = 10,     /* blend_time (-1 default) */
    RT_H_STRIDE = 11     /* spread driver: count every stride-th sample after the preroll */
};

/* Sample: id step, dt, qd_valid, device_ok, set_mode (-1: none), q, qd, x_d, xd_d, xdd_d. */
typedef struct bench_rt_stream {
    double hdr[BENCH_RT_HDR];
    int n;
    ph15_input *in;    /* n inputs; sample_id holds the id step (the driver accumulates) */
    int32_t *set_mode; /* n mode requests before the step (-1: none) */
} bench_rt_stream;

/* Reads every stream of the file (heap: this is the harness, not the runtime). Returns the
 * number of streams, or -1 (message on stderr). */
int bench_rt_load_streams(const char *path, bench_rt_stream **streams);
/* The configuration a stream header asks for. */
void bench_rt_stream_config(const bench_rt_stream *s, ph15_config *cfg);

/* ---- timed entries ---- */

/* The nominal stream: a closed path of BENCH_NSETS samples (stream 0 of the file). */
extern ph15_input bench_rt_in[BENCH_NSETS];

typedef struct bench_rt_ctx {
    ph15_controller ctl;
    ph15_state alt; /* second state for the copying ph15_step_pure */
    uint32_t cursor, id, flip, host_qd;
    uint32_t status_or, flags_or; /* over every call since bench_rt_prepare() */
    uint32_t has_snap;            /* snap holds the state at the start of a lap */
    ph15_state snap;
} bench_rt_ctx;

enum {
    BENCH_RT_INPUT,
    BENCH_RT_STEP_V1,
    BENCH_RT_STEP_V2,
    BENCH_RT_STEP_V2_HOSTQD,
    BENCH_RT_STEP_V3,
    BENCH_RT_STEP_PURE,
    BENCH_RT_STEP_PURE_INPLACE,
    BENCH_RT_LAW_V1,
    BENCH_RT_LAW_V2,
    BENCH_RT_LAW_V3,
    BENCH_RT_CHECK,
    BENCH_RT_WALLS,
    BENCH_RT_LIMIT,
    BENCH_RT_RECORD,
    BENCH_RT_NCTX
};
extern bench_rt_ctx bench_rt_ctx_tab[BENCH_RT_NCTX];

/* Per-sample data of the piece entries, filled by bench_rt_prepare(): */
extern ph15_model_terms bench_rt_m[BENCH_NSETS]; /* rt_walls: model terms along the path */
extern ph15_real bench_rt_xd[BENCH_NSETS][3];    /* rt_walls: J qd along the path */
extern ph15_real bench_rt_tau[BENCH_NSETS][3];   /* rt_limit: the V2 step's torques */
extern ph15_real bench_rt_tau_prev[BENCH_NSETS][3]; /* rt_limit: its tau_prev at each */

/* Restores the lap-start snapshot (rt_setup.c); a no-op before it was taken. */
void bench_rt_restore(bench_rt_ctx *c);

/* The next sample of the context's stream (see the header comment). */
static inline void bench_rt_next(bench_rt_ctx *c, double dep, ph15_input *in) {
    if ((c->cursor & (BENCH_NSETS - 1)) == 0u) bench_rt_restore(c);
    *in = bench_rt_in[c->cursor & (BENCH_NSETS - 1)];
    c->cursor += 1u;
    c->id += 1u;
    in->sample_id = c->id;
    in->qd_valid = (int32_t)c->host_qd;
    in->q[0] += 0.0 * dep;
}

/* ph15_step_pure from one state into the other (the two alternate), so every call copies. */
static inline ph15_status bench_rt_pure_step(bench_rt_ctx *c, const ph15_input *in,
                                             ph15_output *out) {
    const ph15_state *s_in = c->flip ? &c->alt : &c->ctl.state;
    ph15_state *s_out = c->flip ? &c->ctl.state : &c->alt;
    c->flip ^= 1u;
    return ph15_step_pure(&c->ctl.params, s_in, in, s_out, out);
}

/* Loads the stream file (stream 0 = the nominal path). 0 on success. */
int bench_rt_load(const char *path);
/* Initialise one entry's context and run the validation pass. 0 on success. */
int bench_rt_prepare(const char *entry_name);
/* After the timed runs: one `rtcheck` line per prepared entry. Returns 0 when all OK. */
int bench_rt_report(void);

/* The law code path without validation, walls, record or bookkeeping (rt_lawpath.c). */
double bench_rt_law_path(bench_rt_ctx *c, const ph15_input *in);
/* Harness overhead of the step entries: an external call taking the input. */
double bench_rt_sink(const ph15_input *in, ph15_output *out);

double bench_rt_input(int k, double dep);
double bench_step_v1(int k, double dep);
double bench_step_v2(int k, double dep);
double bench_step_v2_hostqd(int k, double dep);
double bench_step_v3(int k, double dep);
double bench_step_pure(int k, double dep);
double bench_step_pure_inplace(int k, double dep);
double bench_law_v1(int k, double dep);
double bench_law_v2(int k, double dep);
double bench_law_v3(int k, double dep);
double bench_rt_check(int k, double dep);
double bench_rt_walls(int k, double dep);
double bench_rt_limit(int k, double dep);
double bench_rt_record(int k, double dep);

#endif /* PH15_RT_BENCH_H */
