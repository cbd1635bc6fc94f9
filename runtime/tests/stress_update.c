/*
 * stress_update.c - concurrent parameter update under load (reliability.md (b) row 21:
 * "TSan clean; RT side never blocks; no torn parameter sets (version counter)").
 *
 * A writer thread publishes configurations through a ph15_update_mailbox as fast as it
 * can (tag = version mod NTAGS encoded in the gains K and D; every 97th attempt an invalid
 * config, which must be refused and publish nothing), while the reader (the "RT loop")
 * steps a controller on a moving joint trajectory and calls ph15_update_apply between
 * every two steps. Checks:
 *   - every set the reader takes is bit-identical (memcmp of the whole ph15_params) to
 *     ph15_init's params of the config with that version's tag: no torn set;
 *   - versions taken strictly increase; the writer's versions are 1, 2, 3, ... (refused
 *     configs consume none); the acknowledged version seen by the writer never goes back
 *     and never passes the published one;
 *   - the reader ends on the last version published; every step returns PH15_OK.
 * Built and run by ctest natively (stress_update_ph15, _ph15f) and under ThreadSanitizer
 * with clang (stress_update_tsan: runtime/tests/run_tsan_stress.sh), where any data race
 * is a failure (TSAN_OPTIONS halt_on_error=1).
 *
 *   stress_update [--publications N (200000)] [--quiet]
 *
 * Prints one summary line with the counts and the measured apply latencies (wall clock
 * around each call: they include preemption of the RT thread by the OS, which a real RT
 * thread would not suffer; the code path itself has no loop and no lock).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ph15/ph15.h"
#include "ph15/ph15_update.h"

#define NTAGS 8u

static ph15_update_mailbox g_mb;
static ph15_controller g_rt;            /* the reader's controller */
static ph15_controller g_ref_c[NTAGS];  /* ph15_init's params per tag (read-only once built) */
static uint32_t g_n_pub = 200000u;
static uint32_t g_done;                 /* writer finished (atomic) */

typedef struct writer_result {
    uint32_t published, refused, errors, ack_regressions, ack_ahead;
} writer_result;

static void tagged_cfg(ph15_config *cfg, uint32_t tag) {
    int i;
    ph15_config_default(cfg);
    for (i = 0; i < 9; i += 4) {
        cfg->K[i] = (ph15_real)(5.0f + 0.5f * (float)tag);
        cfg->D[i] = (ph15_real)(3.0f + 0.25f * (float)tag);
    }
    /* a field the state depends on, too: Y (and Mhat, keeping L) alternate with the tag */
    for (i = 0; i < 3; ++i) {
        const ph15_real s = (tag & 1u) ? (ph15_real)2.0f : (ph15_real)1.0f;
        cfg->ndob_Y[i] *= s;
        cfg->ndob_Mhat[i] *= s;
    }
}

static void *writer(void *arg) {
    writer_result *r = (writer_result *)arg;
    uint32_t attempt = 0u, last_ack = 0u;
    memset(r, 0, sizeof(*r));
    while (r->published < g_n_pub) {
        ph15_config cfg;
        ph15_config_error err;
        uint32_t v = 0u, ack;
        ph15_status st;
        attempt += 1u;
        if (attempt % 97u == 0u) {
            const uint32_t before = ph15_update_published_version(&g_mb);
            tagged_cfg(&cfg, 0u);
            cfg.D[4] = (ph15_real)-1.0f; /* invalid: D not PSD */
            st = ph15_update_publish(&g_mb, &cfg, &err, &v);
            if (st != PH15_ERR_CONFIG || strcmp(err.field, "D") != 0 || v != 0u ||
                ph15_update_published_version(&g_mb) != before) {
                r->errors += 1u;
            }
            r->refused += 1u;
            continue;
        }
        tagged_cfg(&cfg, (r->published + 1u) % NTAGS);
        st = ph15_update_publish(&g_mb, &cfg, &err, &v);
        if (st != PH15_OK || v != r->published + 1u) {
            r->errors += 1u;
        }
        r->published += 1u;
        ack = ph15_update_applied_version(&g_mb);
        if ((int32_t)(ack - last_ack) < 0) {
            r->ack_regressions += 1u;
        }
        if ((int32_t)(ack - v) > 0) {
            r->ack_ahead += 1u;
        }
        last_ack = ack;
    }
    __atomic_store_n(&g_done, 1u, __ATOMIC_RELEASE);
    return NULL;
}

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    pthread_t th;
    writer_result wr;
    ph15_input in;
    ph15_output out;
    ph15_config cfg;
    const double q0[3] = {0.2, 0.3, 0.5};
    uint32_t last_v = 0u, takes = 0u, torn = 0u, regressions = 0u, bad_steps = 0u, k = 0u;
    uint32_t tag, i, unexpected = 0u;
    double max_taken = 0.0, max_none = 0.0, sum_none = 0.0, sum_taken = 0.0;
    uint64_t n_none = 0u;
    int quiet = 0, a, failed;

    for (a = 1; a < argc; ++a) {
        if (strcmp(argv[a], "--publications") == 0 && a + 1 < argc) {
            g_n_pub = (uint32_t)strtoul(argv[++a], NULL, 10);
        } else if (strcmp(argv[a], "--quiet") == 0) {
            quiet = 1;
        } else {
            fprintf(stderr, "stress_update: unknown option %s\n", argv[a]);
            return 2;
        }
    }
    if (ph15_sizeof_real() != sizeof(ph15_real)) {
        fprintf(stderr, "stress_update: library and test disagree on ph15_real\n");
        return 2;
    }
    for (tag = 0u; tag < NTAGS; ++tag) {
        tagged_cfg(&cfg, tag);
        if (ph15_init(&g_ref_c[tag], &cfg, NULL) != PH15_OK) {
            fprintf(stderr, "stress_update: tag %u config invalid\n", (unsigned)tag);
            return 2;
        }
    }
    tagged_cfg(&cfg, 0u);
    if (ph15_update_init(&g_mb) != PH15_OK || ph15_init(&g_rt, &cfg, NULL) != PH15_OK) {
        return 2;
    }
    memset(&in, 0, sizeof(in));
    for (i = 0u; i < 3u; ++i) {
        in.q[i] = (ph15_real)q0[i];
    }
    if (ph15_reset(&g_rt, in.q, 0u) != PH15_OK) {
        return 2;
    }
    in.device_ok = 1;
    in.dt = (ph15_real)1e-3f;
    in.x_d[0] = g_rt.state.x_start[0];
    in.x_d[1] = g_rt.state.x_start[1];
    in.x_d[2] = g_rt.state.x_start[2];

    /* the mailbox and the reference params are complete before the writer starts */
    if (pthread_create(&th, NULL, writer, &wr) != 0) {
        fprintf(stderr, "stress_update: pthread_create failed\n");
        return 2;
    }
    for (;;) {
        uint32_t v = 0u;
        int32_t r;
        double t0, dt_ns;
        const uint32_t done = __atomic_load_n(&g_done, __ATOMIC_ACQUIRE);
        /* RT cycle: step (a slow joint sinusoid, 0.05 rad at ~1.6 Hz), then apply */
        k += 1u;
        in.sample_id = k;
        for (i = 0u; i < 3u; ++i) {
            in.q[i] = (ph15_real)(q0[i] + 0.05 * (1.0 - cos(1e-2 * (double)k)));
        }
        if (ph15_step(&g_rt, &in, &out) != PH15_OK) {
            bad_steps += 1u;
        }
        t0 = now_ns();
        r = ph15_update_apply(&g_rt, &g_mb, &v);
        dt_ns = now_ns() - t0;
        if (r == PH15_UPDATE_TAKEN) {
            takes += 1u;
            max_taken = dt_ns > max_taken ? dt_ns : max_taken;
            sum_taken += dt_ns;
            if ((int32_t)(v - last_v) <= 0) {
                regressions += 1u;
            }
            last_v = v;
            if (memcmp(&g_rt.params, &g_ref_c[v % NTAGS].params, sizeof(ph15_params)) != 0) {
                torn += 1u;
            }
        } else if (r == PH15_UPDATE_NONE) {
            n_none += 1u;
            sum_none += dt_ns;
            max_none = dt_ns > max_none ? dt_ns : max_none;
        } else {
            unexpected += 1u;
        }
        if (done && last_v == g_n_pub) {
            break;
        }
        if (done && r != PH15_UPDATE_TAKEN) {
            unexpected += 1u; /* writer done, nothing (valid) left, not on the last version */
            break;
        }
        if (k == UINT32_MAX) {
            unexpected += 1u; /* watchdog: never spin forever on a broken mailbox */
            break;
        }
    }
    pthread_join(th, NULL);
    failed = torn || regressions || bad_steps || unexpected || wr.errors || wr.ack_regressions ||
             wr.ack_ahead || takes == 0u || last_v != g_n_pub ||
             ph15_update_applied_version(&g_mb) != g_n_pub;
    if (!quiet || failed) {
        printf("stress_update (%s): publications %u, refused %u, writer errors %u, ack "
               "regressions %u, ack ahead %u; RT cycles %u, sets taken %u (newest skips "
               "the rest), torn %u, version regressions %u, bad steps %u, unexpected %u; "
               "apply wall time: taken mean %.0f ns max %.0f ns, none mean %.0f ns max %.0f ns "
               "-> %s\n",
               sizeof(ph15_real) == 4u ? "float" : "double", (unsigned)wr.published,
               (unsigned)wr.refused, (unsigned)wr.errors, (unsigned)wr.ack_regressions,
               (unsigned)wr.ack_ahead, (unsigned)k, (unsigned)takes, (unsigned)torn,
               (unsigned)regressions, (unsigned)bad_steps, (unsigned)unexpected,
               takes ? sum_taken / (double)takes : 0.0, max_taken,
               n_none ? sum_none / (double)n_none : 0.0, max_none, failed ? "FAIL" : "PASS");
    }
    return failed ? 1 : 0;
}
