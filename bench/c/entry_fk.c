/* Entry: fk (one of the six per-term functions; takes p) (double). */
#include "bench.h"
#include "ph15_gen.h"

double bench_fk(int k, double dep) {
  const bench_state* s = &bench_in[k & (BENCH_NSETS - 1)];
  double q[3], x[3];
  q[0] = s->q[0] + 0.0 * dep;
  q[1] = s->q[1];
  q[2] = s->q[2];
  ph15_gen_fk_eval(q, bench_p, x);
  return x[0];
}
