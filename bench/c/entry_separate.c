/* Entry: the six per-term functions fk, jac, jacdot, mass, coriolis, gravity (each from p)
 * called back to back: what a caller without the fused function pays (double). */
#include "bench.h"
#include "ph15_gen.h"

double bench_separate(int k, double dep) {
  const bench_state* s = &bench_in[k & (BENCH_NSETS - 1)];
  double q[3], x[3], J[9], Jd[9], M[9], S[9], g[3];
  q[0] = s->q[0] + 0.0 * dep;
  q[1] = s->q[1];
  q[2] = s->q[2];
  ph15_gen_fk_eval(q, bench_p, x);
  ph15_gen_jac_eval(q, bench_p, J);
  ph15_gen_jacdot_eval(q, s->qd, bench_p, Jd);
  ph15_gen_mass_eval(q, bench_p, M);
  ph15_gen_coriolis_eval(q, s->qd, bench_p, S);
  ph15_gen_gravity_eval(q, bench_p, g);
  return x[0] + J[0] + Jd[0] + M[0] + S[0] + g[1];
}
