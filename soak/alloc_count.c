/*
 * alloc_count.c - heap-call counter linked into the soak binary with
 *   -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=aligned_alloc,
 *   --wrap=posix_memalign
 * Every reference to those functions from an object linked into the executable (soak.c,
 * the plant ph15sim.c, and every member of the static runtime libph15.a) is redirected to
 * the __wrap_ function below, which counts the call and forwards it to libc (__real_).
 * Calls made by libc itself (stdio buffers when the summary is printed) are not ours and
 * are not counted. soak.c reads the counter after init and after the loop: the difference
 * is the number of heap calls the control loop made (must be 0). The soak's own init
 * allocates its buffers through calloc, so init_calls >= 1 proves the shim is linked in.
 */
#include <stddef.h>
#include <stdint.h>

#include "alloc_count.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__real_aligned_alloc(size_t align, size_t n);
int __real_posix_memalign(void **p, size_t align, size_t n);

void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);
void *__wrap_aligned_alloc(size_t align, size_t n);
int __wrap_posix_memalign(void **p, size_t align, size_t n);

static uint64_t g_calls = 0u;
static uint64_t g_frees = 0u;

uint64_t soak_alloc_calls(void) { return g_calls; }
uint64_t soak_free_calls(void) { return g_frees; }

void *__wrap_malloc(size_t n) {
    ++g_calls;
    return __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t size) {
    ++g_calls;
    return __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t n) {
    ++g_calls;
    return __real_realloc(p, n);
}

void __wrap_free(void *p) {
    ++g_frees;
    __real_free(p);
}

void *__wrap_aligned_alloc(size_t align, size_t n) {
    ++g_calls;
    return __real_aligned_alloc(align, n);
}

int __wrap_posix_memalign(void **p, size_t align, size_t n) {
    ++g_calls;
    return __real_posix_memalign(p, align, n);
}
