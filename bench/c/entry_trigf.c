/* Entry: the single-precision trigonometric floor, sinf and cosf of q1, q2, q3 (libm). */
#include <math.h>

#include "bench.h"

double bench_trigf(int k, double dep) {
  const bench_statef* s = &bench_inf[k & (BENCH_NSETS - 1)];
  const float q0 = s->q[0] + 0.0f * (float)dep;
  const float q1 = s->q[1];
  const float q2 = s->q[2];
  return (double)(sinf(q0) + cosf(q0) + sinf(q1) + cosf(q1) + sinf(q2) + cosf(q2));
}
