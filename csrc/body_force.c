/*
** body_force.c - the force of the fluid on each solid body (sph.h): the
** container's walls and each obstacle, from the current state. The pair
** sum is wcsph's (sph__body_force); here the bodies' particle ranges and
** the checks of the public call.
*/
#include "wcsph.h"

int32_t sph_world_body_count(const sph_world *w)
{
    return w && (w->status == SPH_OK || w->status == SPH_ERROR_UNSTABLE)
               ? w->nbodies
               : 0;
}

int32_t sph_world_body_force(sph_world *w, int32_t body, double force[3],
                             double torque[3])
{
    double spare[3];
    if (!w)
        return SPH_ERROR_ARGUMENT;
    if (w->status != SPH_OK && w->status != SPH_ERROR_UNSTABLE)
        return SPH_ERROR_STATE;
    if (!force)
        return sph__world_fail(w, SPH_ERROR_ARGUMENT,
                               "sph_world_body_force: force is NULL");
    if (body < 0 || body >= w->nbodies)
        return sph__world_fail(w, SPH_ERROR_ARGUMENT,
                               "sph_world_body_force: body %d is not one of "
                               "the world's %d (0 the container, 1 to %d "
                               "its obstacles)",
                               body, w->nbodies, w->nbodies - 1);
    sph__body_force(w, w->body_start[body], w->body_start[body + 1], force,
                    torque ? torque : spare);
    return SPH_OK;
}
