/*
** integrate.h - symplectic Euler (report algorithm 2, lines 14-17) and the
** time step: fixed, or adaptive under CFL bounds.
*/
#ifndef SPH_INTEGRATE_H
#define SPH_INTEGRATE_H

#include "world.h"

/* The step to take now: the fixed step, or the adaptive one from the last
** force pass's largest acceleration and the current largest speed. */
SPH_INTERNAL double sph__time_step(const sph_world *w);
/* v += dt a, then x += dt v; wraps periodic axes; writes the kinetic and
** potential energy, momentum, largest speed and first stray particle
** partials of each block. dt = 0 only measures. */
SPH_INTERNAL void sph__integrate(sph_world *w, double dt);

#endif /* SPH_INTEGRATE_H */
