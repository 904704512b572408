/*
** floating.h - obstacles free to translate (obstacle.density > 0): moved
** each step by gravity and the fluid's force, stopped by the walls and
** the other obstacles.
*/
#ifndef SPH_FLOATING_H
#define SPH_FLOATING_H

#include "world.h"

/* Whether any obstacle floats; the state array is then w->floats. */
SPH_INTERNAL int sph__floating_any(const sph_scene *s);
/* The bodies' masses, at rest where the scene puts them. */
SPH_INTERNAL void sph__floating_init(sph_world *w);
/* After the step's forces (and iisph's pressures), before the fluid
** moves: advances each floating body over dt from the fluid's force on
** it now, then resolves its contacts. */
SPH_INTERNAL void sph__floating_advance(sph_world *w, double dt);

#endif /* SPH_FLOATING_H */
