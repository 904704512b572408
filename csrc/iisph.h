/*
** iisph.h - implicit incompressible SPH (Ihmsen et al. 2014, "Implicit
** Incompressible SPH", IEEE TVCG 20(3):426-435; Koschier et al. 2022,
** the survey's IISPH):
** the pressure that makes the density predicted for the end of the step
** rho0, solved by relaxed Jacobi, so that the time step is bounded by the
** flow speed instead of the speed of sound.
*/
#ifndef SPH_IISPH_H
#define SPH_IISPH_H

#include "world.h"

/* On entry w->a holds the non-pressure accelerations (viscosity and
** gravity: the force pass with the state equation off) and w->rho the
** densities at the current positions. Solves for the pressure of a step of
** dt, adds its acceleration to w->a and its wall force to the partials,
** and writes w->press, w->iterations and w->solver_error. Returns
** SPH_ERROR_NOMEM (with the world's message set, the state unchanged)
** when the pair list cannot grow, else SPH_OK. */
SPH_INTERNAL int32_t sph__iisph_solve(sph_world *w, double dt);
/* Pairs a particle is given room for at creation: the lattice's
** neighbours within the support, with room for compression. */
SPH_INTERNAL double sph__iisph_pairs_per_particle(const sph_params *p);
/* The real arrays a pair takes (w->pair_g): 1 for compact pairs (3-D
** without a periodic axis, set at creation), else one per dimension. */
SPH_INTERNAL int32_t sph__iisph_pair_arrays(const sph_world *w);

#endif /* SPH_IISPH_H */
