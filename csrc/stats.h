/*
** stats.h - per-step figures from the block partials, summed in block order
** so that they are the same for any thread count.
*/
#ifndef SPH_STATS_H
#define SPH_STATS_H

#include "world.h"

/* Fills w->stats (and w->v2_max, w->a2_max) from the partials of the last
** density, force and integration passes. */
SPH_INTERNAL void sph__stats_reduce(sph_world *w);
/* The lowest id of a fluid particle that the last integration left astray
** (NaN, or outside the container), or -1. */
SPH_INTERNAL int32_t sph__stats_stray(const sph_world *w);

#endif /* SPH_STATS_H */
