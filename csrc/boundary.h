/*
** boundary.h - placing the boundary particles. Fixed walls are binned by
** cell once; while an obstacle moves (obstacle.velocity up to
** obstacle.move_until, obstacle.amplitude) the boundary is moved to the
** current time from its initial state and binned again each step, so
** where it is depends on the time alone (restarts and thread counts give
** the same bits).
*/
#ifndef SPH_BOUNDARY_H
#define SPH_BOUNDARY_H

#include "world.h"

#include <math.h>

/* After sph__geometry_fill (the boundary in creation order, at t = 0):
** bins the boundary and computes its volumes; if a body moves, keeps that
** state instead, for sph__boundary_place (sph__world_rebin) to place and
** bin. Returns 0 when out of memory. */
SPH_INTERNAL int sph__boundary_init(sph_world *w);
/* Moves the boundary to w->time and bins it again, when a body moves;
** otherwise does nothing. */
SPH_INTERNAL void sph__boundary_place(sph_world *w);
/* Whether body k moves at time t or will later: a translation not yet
** over, an oscillation, or a floating body (0 for the container's
** walls). */
SPH_INTERNAL int sph__body_moves(const sph_world *w, int32_t body, double t);
/* Displacement of body k from its place at t = 0, at time t [m] (a
** floating body's: its state now, whatever t). */
SPH_INTERNAL void sph__body_displacement(const sph_world *w, int32_t body,
                                         double t, double d[3]);
/* Velocity of body k at time t [m/s] (0 for the container's walls). */
SPH_INTERNAL void sph__body_velocity(const sph_world *w, int32_t body,
                                     double t, double v[3]);
/* Acceleration of body k at time t [m/s^2]: its oscillation's (0 for the
** container's walls and for translations). */
SPH_INTERNAL void sph__body_acceleration(const sph_world *w, int32_t body,
                                         double t, double acc[3]);
/* The whole periods to subtract from x on periodic axis a so that it
** lies in [lo, hi): where a moving body's particles go, and its box's
** centre (sph_world_body_box). */
static inline double sph__period_shift(const sph_params *p, int32_t a,
                                       double x)
{
    double len = p->hi[a] - p->lo[a];
    return len * floor((x - p->lo[a]) / len);
}

#endif /* SPH_BOUNDARY_H */
