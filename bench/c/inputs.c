/* ph15 benchmark harness: input sets (written by bench/model_bench.py) and pi = lump(p). */
#include <stdio.h>

#include "bench.h"
#include "ph15_gen.h"
#include "ph15_genf.h"

bench_state bench_in[BENCH_NSETS];
bench_statef bench_inf[BENCH_NSETS];
double bench_p[PH15_NP];
double bench_pi[PH15_NPI];
float bench_pf[PH15_NP];
float bench_pif[PH15_NPI];

int bench_inputs_load(const char* path) {
  FILE* f = fopen(path, "rb");
  double buf[6];
  int k, i;
  if (!f) {
    perror(path);
    return 1;
  }
  for (k = 0; k < BENCH_NSETS; ++k) {
    if (fread(buf, sizeof buf[0], 6, f) != 6) {
      fprintf(stderr, "%s: short read at set %d\n", path, k);
      fclose(f);
      return 1;
    }
    for (i = 0; i < 3; ++i) {
      bench_in[k].q[i] = buf[i];
      bench_in[k].qd[i] = buf[3 + i];
      bench_inf[k].q[i] = (float)buf[i];
      bench_inf[k].qd[i] = (float)buf[3 + i];
    }
  }
  if (fread(bench_p, sizeof bench_p[0], PH15_NP, f) != PH15_NP || fgetc(f) != EOF) {
    fprintf(stderr, "%s: expected %d sets and %d parameters exactly\n", path, BENCH_NSETS,
            PH15_NP);
    fclose(f);
    return 1;
  }
  fclose(f);
  for (i = 0; i < PH15_NP; ++i) bench_pf[i] = (float)bench_p[i];
  ph15_gen_lump_eval(bench_p, bench_pi);
  ph15_genf_lump_eval(bench_pf, bench_pif);
  return 0;
}
