/* Entry: the fused hot path dynamics(q, qd, pi), single precision (ph15_genf). */
#include "bench.h"
#include "ph15_genf.h"

double bench_dynamicsf(int k, double dep) {
  const bench_statef* s = &bench_inf[k & (BENCH_NSETS - 1)];
  float q[3], x[3], J[9], Jd[9], M[9], S[9], g[3];
  q[0] = s->q[0] + 0.0f * (float)dep;
  q[1] = s->q[1];
  q[2] = s->q[2];
  ph15_genf_dynamics_eval(q, s->qd, bench_pif, x, J, Jd, M, S, g);
  return (double)(x[0] + J[0] + Jd[0] + M[0] + S[0] + g[1]);
}
