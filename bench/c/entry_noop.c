/* Entry: harness overhead (load one input set, the 0.0 * dep term, return). */
#include "bench.h"

double bench_noop(int k, double dep) {
  const bench_state* s = &bench_in[k & (BENCH_NSETS - 1)];
  return s->q[0] + 0.0 * dep;
}
