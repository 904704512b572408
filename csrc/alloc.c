/*
** alloc.c - aligned blocks over the caller's allocator.
**
** Each block carries a small header in front of the aligned address with the
** raw pointer and the size asked of the allocator, so frees can pass the
** old size as the Lua contract wants.
*/
#include "alloc.h"

#include <stdlib.h>
#include <string.h>

#define SPH_ALIGN 64

typedef struct block_header {
    void *raw;
    size_t size;
} block_header;

static void *default_alloc(void *ud, void *ptr, size_t old_size,
                           size_t new_size)
{
    (void)ud;
    (void)old_size;
    if (new_size == 0) {
        free(ptr);
        return NULL;
    }
    return realloc(ptr, new_size);
}

void sph__allocator_init(sph_allocator *a, sph_alloc_fn fn, void *ud)
{
    a->fn = fn ? fn : default_alloc;
    a->ud = fn ? ud : NULL;
}

void *sph__alloc(sph_allocator *a, size_t bytes)
{
    size_t total;
    char *raw, *p;
    block_header *h;

    if (bytes == 0)
        bytes = 1;
    if (bytes > (size_t)-1 - SPH_ALIGN - sizeof(block_header))
        return NULL;
    total = bytes + SPH_ALIGN + sizeof(block_header);
    raw = (char *)a->fn(a->ud, NULL, 0, total);
    if (!raw)
        return NULL;
    p = raw + sizeof(block_header);
    p += (SPH_ALIGN - (uintptr_t)p % SPH_ALIGN) % SPH_ALIGN;
    h = (block_header *)(void *)(p - sizeof(block_header));
    h->raw = raw;
    h->size = total;
    return p;
}

void *sph__calloc(sph_allocator *a, size_t count, size_t size)
{
    void *p;
    if (size != 0 && count > (size_t)-1 / size)
        return NULL;
    p = sph__alloc(a, count * size);
    if (p)
        memset(p, 0, count * size);
    return p;
}

void sph__free(sph_allocator *a, void *p)
{
    block_header *h;
    if (!p)
        return;
    h = (block_header *)(void *)((char *)p - sizeof(block_header));
    a->fn(a->ud, h->raw, h->size, 0);
}
