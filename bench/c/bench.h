/*
 * ph15 benchmark harness: shared declarations.
 *
 * Method (perf_anchors.md §4): every timed entry is a `double f(int k, double dep)` in its
 * own translation unit (no LTO, so nothing is inlined across the call). It loads input set
 * `k & (BENCH_NSETS - 1)`, makes q[0] depend on `dep` through `+ 0.0 * dep` (which the
 * compiler may not fold without -ffast-math), calls the implementation once and returns
 * one output element. Throughput mode passes dep = 0 and sums the results (independent
 * calls); latency mode feeds each result back as the next dep (dependent calls).
 */
#ifndef PH15_BENCH_H
#define PH15_BENCH_H

#include "ph15_gen_params.h"

#define BENCH_NSETS 1024 /* power of two: k & (BENCH_NSETS - 1) selects a set */

typedef struct {
  double q[3];
  double qd[3];
} bench_state;

typedef struct {
  float q[3];
  float qd[3];
} bench_statef;

/* Filled once by bench_inputs_load() (inputs.c); read-only afterwards. */
extern bench_state bench_in[BENCH_NSETS];
extern bench_statef bench_inf[BENCH_NSETS];
extern double bench_p[PH15_NP];
extern double bench_pi[PH15_NPI];
extern float bench_pf[PH15_NP];
extern float bench_pif[PH15_NPI];

/* Reads BENCH_NSETS x (q[3], qd[3]) then p[PH15_NP] as little-endian doubles; fills the
 * float copies and pi = lump(p) for both precisions. Returns 0 on success. */
int bench_inputs_load(const char* path);

typedef double (*bench_fn)(int k, double dep);

/* Entries, one translation unit each (entry_<name>.c). */
double bench_noop(int k, double dep);
double bench_trig(int k, double dep);
double bench_trigf(int k, double dep);
double bench_lump(int k, double dep);
double bench_dynamics(int k, double dep);
double bench_dynamics_p(int k, double dep);
double bench_fk(int k, double dep);
double bench_jac(int k, double dep);
double bench_jacdot(int k, double dep);
double bench_mass(int k, double dep);
double bench_coriolis(int k, double dep);
double bench_gravity(int k, double dep);
double bench_separate(int k, double dep);
double bench_dynamicsf(int k, double dep);
double bench_dynamics_pf(int k, double dep);

#endif /* PH15_BENCH_H */
