/* verify/trigf_sweep.c - accuracy sweeps of ph15_genf_sincos (generated/ph15_genf.c),
 * driven by verify/test_trigf.py. The generated file is included so that its static
 * functions are reachable; the reference is the host's double sin/cos (glibc: below 1 ulp
 * of double, i.e. below 2^-28 ulp of float, negligible against the measured errors).
 *
 *   trigf_sweep range LO HI STEP THREADS   every STEP-th bit pattern in [LO, HI)
 *   trigf_sweep random N SEED THREADS      N random finite floats with |x| >= 32, both signs
 *   trigf_sweep mirror LO HI THREADS       sincos(-x) == (-sin x, cos x) bit for bit
 *   trigf_sweep special                    bits of the results for special inputs
 *
 * Each sweep prints one line of key=value pairs: n, the max error of sin and cos in ulps
 * of the exact value (ulp(v) = 2^(floor(log2 |v|) - 23), at least 2^-149) with the bits
 * of its argument, the count of results that differ from the double result rounded to
 * float, and the largest such difference in units in the last place of float.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ph15_genf.c"

typedef struct {
  uint64_t lo, hi, step; /* range */
  uint64_t n_random, seed; /* random */
  int mode; /* 0 range, 1 random, 2 mirror */
  uint64_t n;
  double worst[2];
  uint32_t where[2];
  uint64_t not_cr[2];
  uint32_t max_dist[2];
  uint64_t mirror_bad;
  uint32_t mirror_first;
} job;

static double ulp_of(double v) {
  int e;
  double u;
  v = fabs(v);
  if (v == 0.0) return 0x1p-149;
  (void)frexp(v, &e);
  u = ldexp(1.0, e - 24);
  return u < 0x1p-149 ? 0x1p-149 : u;
}

static int64_t ordered(float f) {
  uint32_t u = ph15_genf_bits(f);
  return (u & 0x80000000u) ? -(int64_t)(u & 0x7fffffffu) : (int64_t)u;
}

static void check(job *j, float x) {
  const ph15_genf_sc r = ph15_genf_sincos(x);
  const double ref[2] = {sin((double)x), cos((double)x)};
  const float got[2] = {r.s, r.c};
  int k;
  j->n++;
  for (k = 0; k < 2; ++k) {
    const double err = fabs((double)got[k] - ref[k]) / ulp_of(ref[k]);
    const float cr = (float)ref[k];
    if (!(err <= j->worst[k])) { /* also catches NaN */
      j->worst[k] = isnan(err) ? INFINITY : err;
      j->where[k] = ph15_genf_bits(x);
    }
    if (got[k] != cr) {
      int64_t d = ordered(got[k]) - ordered(cr);
      uint32_t ad = (uint32_t)(d < 0 ? -d : d);
      j->not_cr[k]++;
      if (ad > j->max_dist[k]) j->max_dist[k] = ad;
    }
  }
}

static uint64_t next(uint64_t *s) { /* xorshift64* */
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return *s * 0x2545f4914f6cdd1dull;
}

static void *run(void *arg) {
  job *j = (job *)arg;
  uint64_t b, i;
  if (j->mode == 0) {
    for (b = j->lo; b < j->hi; b += j->step) check(j, ph15_genf_from_bits((uint32_t)b));
  } else if (j->mode == 1) {
    uint64_t s = j->seed * 0x9e3779b97f4a7c15ull + 1u;
    for (i = 0; i < j->n_random; ++i) {
      /* uniform over the bit patterns of the finite floats with |x| >= 32 */
      uint32_t u = 0x42000000u + (uint32_t)(next(&s) % (0x7f800000u - 0x42000000u));
      if (next(&s) & 1u) u |= 0x80000000u;
      check(j, ph15_genf_from_bits(u));
    }
  } else {
    for (b = j->lo; b < j->hi; ++b) {
      const float x = ph15_genf_from_bits((uint32_t)b);
      const ph15_genf_sc p = ph15_genf_sincos(x), m = ph15_genf_sincos(-x);
      j->n++;
      if (ph15_genf_bits(m.s) != ph15_genf_bits(-p.s) || ph15_genf_bits(m.c) != ph15_genf_bits(p.c)) {
        if (j->mirror_bad++ == 0) j->mirror_first = (uint32_t)b;
      }
    }
  }
  return NULL;
}

static int sweep(job *jobs, int nt) {
  pthread_t th[64];
  job total;
  int t, k;
  for (t = 0; t < nt; ++t)
    if (pthread_create(&th[t], NULL, run, &jobs[t]) != 0) return 1;
  memset(&total, 0, sizeof total);
  for (t = 0; t < nt; ++t) {
    pthread_join(th[t], NULL);
    total.n += jobs[t].n;
    total.mirror_bad += jobs[t].mirror_bad;
    if (jobs[t].mirror_bad && !total.mirror_first) total.mirror_first = jobs[t].mirror_first;
    for (k = 0; k < 2; ++k) {
      if (jobs[t].worst[k] > total.worst[k] || t == 0) {
        total.worst[k] = jobs[t].worst[k];
        total.where[k] = jobs[t].where[k];
      }
      total.not_cr[k] += jobs[t].not_cr[k];
      if (jobs[t].max_dist[k] > total.max_dist[k]) total.max_dist[k] = jobs[t].max_dist[k];
    }
  }
  printf("n=%llu sin_ulp=%.6f sin_at=0x%08x cos_ulp=%.6f cos_at=0x%08x "
         "sin_not_cr=%llu cos_not_cr=%llu sin_dist=%u cos_dist=%u mirror_bad=%llu "
         "mirror_first=0x%08x\n",
         (unsigned long long)total.n, total.worst[0], total.where[0], total.worst[1],
         total.where[1], (unsigned long long)total.not_cr[0],
         (unsigned long long)total.not_cr[1], total.max_dist[0], total.max_dist[1],
         (unsigned long long)total.mirror_bad, total.mirror_first);
  return 0;
}

int main(int argc, char **argv) {
  job jobs[64];
  int nt, t;
  memset(jobs, 0, sizeof jobs);
  if (argc == 6 && strcmp(argv[1], "range") == 0) {
    const uint64_t lo = strtoull(argv[2], NULL, 0), hi = strtoull(argv[3], NULL, 0);
    const uint64_t step = strtoull(argv[4], NULL, 0);
    nt = atoi(argv[5]);
    if (nt < 1 || nt > 64 || step == 0) return 2;
    for (t = 0; t < nt; ++t) {
      jobs[t].mode = 0;
      jobs[t].lo = lo + (uint64_t)t * step;
      jobs[t].hi = hi;
      jobs[t].step = step * (uint64_t)nt;
    }
    return sweep(jobs, nt);
  }
  if (argc == 5 && strcmp(argv[1], "random") == 0) {
    const uint64_t n = strtoull(argv[2], NULL, 0), seed = strtoull(argv[3], NULL, 0);
    nt = atoi(argv[4]);
    if (nt < 1 || nt > 64) return 2;
    for (t = 0; t < nt; ++t) {
      jobs[t].mode = 1;
      jobs[t].n_random = n / (uint64_t)nt + (t == 0 ? n % (uint64_t)nt : 0);
      jobs[t].seed = seed * 64u + (uint64_t)t;
    }
    return sweep(jobs, nt);
  }
  if (argc == 5 && strcmp(argv[1], "mirror") == 0) {
    const uint64_t lo = strtoull(argv[2], NULL, 0), hi = strtoull(argv[3], NULL, 0);
    const uint64_t chunk = (hi - lo) / (uint64_t)(nt = atoi(argv[4]));
    if (nt < 1 || nt > 64) return 2;
    for (t = 0; t < nt; ++t) {
      jobs[t].mode = 2;
      jobs[t].lo = lo + (uint64_t)t * chunk;
      jobs[t].hi = (t == nt - 1) ? hi : lo + (uint64_t)(t + 1) * chunk;
    }
    return sweep(jobs, nt);
  }
  if (argc == 2 && strcmp(argv[1], "special") == 0) {
    /* x bits -> sin bits, cos bits */
    static const uint32_t xs[] = {
      0x00000000u, 0x80000000u, 0x00000001u, 0x80000001u, 0x007fffffu, 0x00800000u,
      0x80800000u, 0x397fffffu, 0x39800000u, 0xb9800000u, 0x3f490fdbu, 0x41ffffffu,
      0x42000000u, 0xc2000000u, 0x4b800000u, 0x7f7fffffu, 0xff7fffffu, 0x7f800000u,
      0xff800000u, 0x7fc00000u, 0xffc00000u, 0x7f800001u};
    size_t i;
    for (i = 0; i < sizeof xs / sizeof xs[0]; ++i) {
      const ph15_genf_sc r = ph15_genf_sincos(ph15_genf_from_bits(xs[i]));
      printf("0x%08x 0x%08x 0x%08x\n", xs[i], ph15_genf_bits(r.s), ph15_genf_bits(r.c));
    }
    return 0;
  }
  fprintf(stderr, "usage: see the header of trigf_sweep.c\n");
  return 2;
}
