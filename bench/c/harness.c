/*
 * ph15 benchmark driver (perf_anchors.md §4).
 *
 *   ph15_bench -i inputs.bin [-n calls] [-w warmup] [-r rounds] [-s slices] [-m thr|lat]
 *              [-e a,b,...]
 *   ph15_bench -l            list the entries
 *
 * Compiled with -DBENCH_RUNTIME (bench/runtime_bench.py) it is the runtime benchmark's
 * driver instead: the entry table is runtime/rt_entries.inc, `-t streams.bin` names the
 * controller's input stream, every selected entry is prepared (and its stream validated)
 * by bench_rt_prepare() before the first timed call, and after the last one
 * bench_rt_report() prints each entry's status/flags summary; the driver exits with 3 if
 * any timed call did not return PH15_OK.
 *
 * Each round gives every selected entry `warmup` untimed calls, then `calls` timed calls
 * split into `slices` equal slices; the slices are interleaved round-robin over the
 * entries (slice 1 of every entry, then slice 2, ...), so a burst of other load on the
 * shared machine hits an entry and its baselines alike. Each slice is timed between two
 * CLOCK_MONOTONIC_RAW reads. Prints one line per (round, entry):
 *   ns <round> <entry> <median over slices of ns/call> <mean ns/call over all calls>
 * and finally `checksum <sum of all results>` (keeps every result observable).
 * Under callgrind run with -r 1 -w 0 -s 1: the inclusive cost of each bench_<entry>
 * function over `calls` calls is then what the caller reads.
 */
#define _POSIX_C_SOURCE 199309L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef CLOCK_MONOTONIC_RAW
#define CLOCK_MONOTONIC_RAW CLOCK_MONOTONIC
#endif

#include "bench.h"
#ifdef BENCH_RUNTIME
#include "rt_bench.h"
#endif

typedef struct {
  const char* name;
  bench_fn fn;
} entry;

#ifdef BENCH_RUNTIME
#include "rt_entries.inc"
#else
static const entry ENTRIES[] = {
    {"noop", bench_noop},
    {"trig", bench_trig},
    {"trigf", bench_trigf},
    {"lump", bench_lump},
    {"dynamics", bench_dynamics},
    {"dynamics_p", bench_dynamics_p},
    {"fk", bench_fk},
    {"jac", bench_jac},
    {"jacdot", bench_jacdot},
    {"mass", bench_mass},
    {"coriolis", bench_coriolis},
    {"gravity", bench_gravity},
    {"separate", bench_separate},
    {"dynamicsf", bench_dynamicsf},
    {"dynamics_pf", bench_dynamics_pf},
};
#endif
#define N_ENTRIES ((int)(sizeof ENTRIES / sizeof ENTRIES[0]))

static double now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC_RAW, &t);
  return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

/* Throughput: independent calls, results summed. */
static double run_thr(bench_fn f, long n) {
  double acc = 0.0;
  long i;
  for (i = 0; i < n; ++i) acc += f((int)(i & (BENCH_NSETS - 1)), 0.0);
  return acc;
}

/* Latency: each result enters the next call (as 0.0 * dep on q1). */
static double run_lat(bench_fn f, long n) {
  double dep = 0.0;
  long i;
  for (i = 0; i < n; ++i) dep = f((int)(i & (BENCH_NSETS - 1)), dep);
  return dep;
}

static void usage(void) {
  fprintf(stderr,
          "usage: ph15_bench -i inputs.bin [-n calls] [-w warmup] [-r rounds] [-s slices]"
          " [-m thr|lat] [-e entry,...] [-t streams.bin] | -l\n");
}

static int cmp_double(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

#define MAX_SLICES 1000

static int find_entry(const char* name) {
  int e;
  for (e = 0; e < N_ENTRIES; ++e)
    if (strcmp(ENTRIES[e].name, name) == 0) return e;
  return -1;
}

int main(int argc, char** argv) {
  const char* inputs = NULL;
  const char* streams = NULL;
  int rc = 0;
  long calls = 1000000L, warmup = 20000L;
  int rounds = 7, slices = 10, latency = 0, a, e, r, sl;
  int selected[N_ENTRIES], n_sel = 0;
  double checksum = 0.0;

  for (a = 1; a < argc; ++a) {
    const char* opt = argv[a];
    const char* val = a + 1 < argc ? argv[a + 1] : NULL;
    if (strcmp(opt, "-l") == 0) {
      for (e = 0; e < N_ENTRIES; ++e) printf("%s\n", ENTRIES[e].name);
      return 0;
    }
    if (!val) {
      usage();
      return 2;
    }
    ++a;
    if (strcmp(opt, "-i") == 0) {
      inputs = val;
    } else if (strcmp(opt, "-t") == 0) {
      streams = val;
    } else if (strcmp(opt, "-n") == 0) {
      calls = atol(val);
    } else if (strcmp(opt, "-w") == 0) {
      warmup = atol(val);
    } else if (strcmp(opt, "-r") == 0) {
      rounds = atoi(val);
    } else if (strcmp(opt, "-s") == 0) {
      slices = atoi(val);
    } else if (strcmp(opt, "-m") == 0) {
      if (strcmp(val, "lat") == 0) {
        latency = 1;
      } else if (strcmp(val, "thr") != 0) {
        usage();
        return 2;
      }
    } else if (strcmp(opt, "-e") == 0) {
      char buf[512];
      char* tok;
      strncpy(buf, val, sizeof buf - 1);
      buf[sizeof buf - 1] = '\0';
      for (tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        int idx = find_entry(tok);
        if (idx < 0 || n_sel == N_ENTRIES) {
          fprintf(stderr, "unknown or repeated entry list at '%s'\n", tok);
          return 2;
        }
        selected[n_sel++] = idx;
      }
    } else {
      usage();
      return 2;
    }
  }
  if (!inputs || warmup < 0 || rounds < 1 || slices < 1 || slices > MAX_SLICES ||
      calls < slices) {
    usage();
    return 2;
  }
  if (n_sel == 0)
    for (e = 0; e < N_ENTRIES; ++e) selected[n_sel++] = e;
  if (bench_inputs_load(inputs) != 0) return 1;
#ifdef BENCH_RUNTIME
  if (!streams || bench_rt_load(streams) != 0) {
    fprintf(stderr, "the runtime benchmark needs a valid -t streams.bin\n");
    return 1;
  }
  for (e = 0; e < n_sel; ++e)
    if (bench_rt_prepare(ENTRIES[selected[e]].name) != 0) return 1;
  fflush(stdout);
#else
  (void)streams;
#endif

  {
    static double slice_ns[N_ENTRIES][MAX_SLICES];
    const long per_slice = calls / slices;
    for (r = 0; r < rounds; ++r) {
      for (e = 0; e < n_sel; ++e) {
        bench_fn f = ENTRIES[selected[e]].fn;
        if (warmup > 0) checksum += latency ? run_lat(f, warmup) : run_thr(f, warmup);
      }
      for (sl = 0; sl < slices; ++sl) {
        for (e = 0; e < n_sel; ++e) {
          bench_fn f = ENTRIES[selected[e]].fn;
          double t0 = now_ns();
          checksum += latency ? run_lat(f, per_slice) : run_thr(f, per_slice);
          slice_ns[e][sl] = (now_ns() - t0) / (double)per_slice;
        }
      }
      for (e = 0; e < n_sel; ++e) {
        double sum = 0.0, med;
        for (sl = 0; sl < slices; ++sl) sum += slice_ns[e][sl];
        qsort(slice_ns[e], (size_t)slices, sizeof slice_ns[e][0], cmp_double);
        med = slices % 2 ? slice_ns[e][slices / 2]
                         : 0.5 * (slice_ns[e][slices / 2 - 1] + slice_ns[e][slices / 2]);
        printf("ns %d %s %.4f %.4f\n", r, ENTRIES[selected[e]].name, med, sum / slices);
      }
      fflush(stdout);
    }
  }
#ifdef BENCH_RUNTIME
  if (bench_rt_report() != 0) rc = 3;
#endif
  printf("checksum %.17g\n", checksum);
  return rc;
}
