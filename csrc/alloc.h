/*
** alloc.h - the world's allocator: every byte goes through the function the
** caller gave in sph_world_def (Lua's lua_Alloc contract).
*/
#ifndef SPH_ALLOC_H
#define SPH_ALLOC_H

#include "config.h"
#include "sph.h"

typedef struct sph_allocator {
    sph_alloc_fn fn;
    void *ud;
} sph_allocator;

/* Sets fn/ud, using malloc/free when fn is NULL. */
SPH_INTERNAL void sph__allocator_init(sph_allocator *a, sph_alloc_fn fn,
                                      void *ud);
/* 64-byte aligned block of bytes (> 0), or NULL. */
SPH_INTERNAL void *sph__alloc(sph_allocator *a, size_t bytes);
/* Same, zero-filled. */
SPH_INTERNAL void *sph__calloc(sph_allocator *a, size_t count, size_t size);
/* Frees a block from sph__alloc; NULL is a no-op. */
SPH_INTERNAL void sph__free(sph_allocator *a, void *p);
/* Frees *p and sets it to NULL. */
#define SPH_FREE(a, p) (sph__free((a), (p)), (p) = NULL)

#endif /* SPH_ALLOC_H */
