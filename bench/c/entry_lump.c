/* Entry: pi = lump(p) (once per parameter change in a controller; shown for scale). */
#include "bench.h"
#include "ph15_gen.h"

double bench_lump(int k, double dep) {
  double pi[PH15_NPI];
  ph15_gen_lump_eval(bench_p, pi);
  return pi[k % PH15_NPI] + 0.0 * dep;
}
