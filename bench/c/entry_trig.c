/* Entry: the trigonometric floor, sin and cos of q1, q2, q3 through libm (double).
 * GCC merges each sin/cos pair of one argument into one sincos call, as in the model. */
#include <math.h>

#include "bench.h"

double bench_trig(int k, double dep) {
  const bench_state* s = &bench_in[k & (BENCH_NSETS - 1)];
  const double q0 = s->q[0] + 0.0 * dep;
  const double q1 = s->q[1];
  const double q2 = s->q[2];
  return sin(q0) + cos(q0) + sin(q1) + cos(q1) + sin(q2) + cos(q2);
}
