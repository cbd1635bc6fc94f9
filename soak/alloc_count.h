/* alloc_count.h - the soak's heap-call counter (alloc_count.c, linked with --wrap). */
#ifndef SOAK_ALLOC_COUNT_H
#define SOAK_ALLOC_COUNT_H

#include <stdint.h>

/** malloc + calloc + realloc + aligned_alloc + posix_memalign calls so far. */
uint64_t soak_alloc_calls(void);
/** free calls so far. */
uint64_t soak_free_calls(void);

#endif /* SOAK_ALLOC_COUNT_H */
