/* Entry: dynamics_p(q, qd, p): the fused terms with lump(p) evaluated inside (double). */
#include "bench.h"
#include "ph15_gen.h"

double bench_dynamics_p(int k, double dep) {
  const bench_state* s = &bench_in[k & (BENCH_NSETS - 1)];
  double q[3], x[3], J[9], Jd[9], M[9], S[9], g[3];
  q[0] = s->q[0] + 0.0 * dep;
  q[1] = s->q[1];
  q[2] = s->q[2];
  ph15_gen_dynamics_p_eval(q, s->qd, bench_p, x, J, Jd, M, S, g);
  return x[0] + J[0] + Jd[0] + M[0] + S[0] + g[1];
}
