/*
 * fuzz_common.h - byte reader and range mapping shared by the libFuzzer targets.
 *
 * Two ways to turn fuzz bytes into numbers:
 *   - "ranged": a 16- or 64-bit unsigned read from the input mapped affinely onto a closed
 *     interval [lo, hi] (both end points reachable, the mid-point of a 16-bit read exact);
 *   - "raw": the bytes copied into the scalar as they are (every double/float bit pattern:
 *     NaN with payloads, +-Inf, subnormals, +-DBL_MAX).
 * When the input runs out, reads return 0 (a finite, deterministic tail).
 */
#ifndef PH15_FUZZ_COMMON_H
#define PH15_FUZZ_COMMON_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct fz_reader {
    const uint8_t *data;
    size_t size;
    size_t pos;
} fz_reader;

static inline void fz_init(fz_reader *r, const uint8_t *data, size_t size) {
    r->data = data;
    r->size = size;
    r->pos = 0;
}

static inline size_t fz_left(const fz_reader *r) { return r->size - r->pos; }

static inline void fz_bytes(fz_reader *r, void *out, size_t n) {
    size_t k = fz_left(r) < n ? fz_left(r) : n;
    memset(out, 0, n);
    if (k > 0) {
        memcpy(out, r->data + r->pos, k);
        r->pos += k;
    }
}

static inline uint8_t fz_u8(fz_reader *r) {
    uint8_t v;
    fz_bytes(r, &v, 1);
    return v;
}

static inline uint16_t fz_u16(fz_reader *r) {
    uint16_t v;
    fz_bytes(r, &v, sizeof v);
    return v;
}

static inline uint32_t fz_u32(fz_reader *r) {
    uint32_t v;
    fz_bytes(r, &v, sizeof v);
    return v;
}

static inline uint64_t fz_u64(fz_reader *r) {
    uint64_t v;
    fz_bytes(r, &v, sizeof v);
    return v;
}

static inline double fz_raw_double(fz_reader *r) {
    double v;
    fz_bytes(r, &v, sizeof v);
    return v;
}

static inline float fz_raw_float(fz_reader *r) {
    float v;
    fz_bytes(r, &v, sizeof v);
    return v;
}

/* lo + f (hi - lo), also when hi - lo overflows; clamped to [lo, hi]; never NaN for finite
 * lo <= hi. */
static inline double fz_lerp(double lo, double hi, double f) {
    double v = lo + f * (hi - lo);
    if (!isfinite(v)) {
        v = (1.0 - f) * lo + f * hi;
    }
    if (!(v >= lo)) { /* also NaN */
        v = lo;
    }
    return v > hi ? hi : v;
}

/* [lo, hi] from 53 random bits: u mod (2^53 + 1) / 2^53 reaches both 0 and 1 exactly. */
static inline double fz_range64(fz_reader *r, double lo, double hi) {
    const uint64_t m = (UINT64_C(1) << 53) + 1u;
    return fz_lerp(lo, hi, (double)(fz_u64(r) % m) / 9007199254740992.0);
}

/* [-a, a] from 16 bits; 32768 maps to exactly 0, 0 to -a, 65535 to +a (a (32767/32768)). */
static inline double fz_sym16(fz_reader *r, double a) {
    const int32_t u = (int32_t)fz_u16(r) - 32768;
    return a * ((double)u / 32768.0);
}

/* [lo, hi] from 16 bits (both end points reachable). */
static inline double fz_range16(fz_reader *r, double lo, double hi) {
    return fz_lerp(lo, hi, (double)fz_u16(r) / 65535.0);
}

/* A property failed: print it and abort (libFuzzer keeps the input as a crash). */
#define FZ_CHECK(cond, ...)                                                              \
    do {                                                                                  \
        if (!(cond)) {                                                                    \
            fprintf(stderr, "FUZZ PROPERTY VIOLATED at %s:%d: %s\n  ", __FILE__, __LINE__, \
                    #cond);                                                               \
            fprintf(stderr, __VA_ARGS__);                                                 \
            fprintf(stderr, "\n");                                                        \
            abort();                                                                      \
        }                                                                                 \
    } while (0)

/* splitmix64: deterministic perturbations from one seed byte string */
static inline uint64_t fz_splitmix(uint64_t *s) {
    uint64_t z = (*s += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

/* uniform in [-1, 1] */
static inline double fz_unit(uint64_t *s) {
    return ((double)(fz_splitmix(s) >> 11) / 9007199254740992.0) * 2.0 - 1.0;
}

#endif /* PH15_FUZZ_COMMON_H */
