/*
** geometry.h - sampling the scene's shapes into particles on the lattice of
** spacing h: fluid blocks, single particles, the container's walls and the
** obstacles.
*/
#ifndef SPH_GEOMETRY_H
#define SPH_GEOMETRY_H

#include "scene.h"

/* Upper bounds of the particle counts without enumerating them (safe for
** absurd scenes); as doubles so that nothing overflows. */
SPH_INTERNAL void sph__geometry_bound(const sph_scene *s, double *n_fluid,
                                      double *n_boundary);
/* Exact counts (call only when the bounds are reasonable). */
SPH_INTERNAL void sph__geometry_count(const sph_scene *s, int64_t *n_fluid,
                                      int64_t *n_boundary);
/* Writes positions and velocities of the fluid, and positions of the
** boundary particles, into arrays sized by sph__geometry_count. */
SPH_INTERNAL void sph__geometry_fill(const sph_scene *s, sph_real *const x[3],
                                     sph_real *const v[3],
                                     sph_real *const bx[3]);
/* The box a fluid particle must stay in: the container with its walls;
** on periodic axes the container itself. */
SPH_INTERNAL void sph__geometry_outer_box(const sph_scene *s, double lo[3],
                                          double hi[3]);

#endif /* SPH_GEOMETRY_H */
