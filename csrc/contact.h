/*
** contact.h - contacts of turning bodies: inelastic impulses at box
** corners, with Coulomb's friction, shared by projected Gauss-Seidel
** (contact.c).
*/
#ifndef SPH_CONTACT_H
#define SPH_CONTACT_H

#include "world.h"

/* After the floating bodies' move over the step dt to time t: the
** impulses of all their contacts with the container's walls (those that
** turn) and with every obstacle where either of the two turns, solved
** together. */
SPH_INTERNAL void sph__contact_impulses(sph_world *w, double t, double dt);
/* How many contacts w->contacts holds (sph__contact_size() bytes each):
** all that the bodies can have, or ROOM (contact.c), at least one body's
** all. */
SPH_INTERNAL int32_t sph__contact_room(const sph_world *w);
SPH_INTERNAL size_t sph__contact_size(void);
/* Coulomb's coefficient of a contact of floating body k with body j (0:
** the container's walls): the larger obstacle.friction of the two, the
** walls' 0. */
SPH_INTERNAL double sph__contact_friction(const sph_world *w, int32_t k,
                                          int32_t j);
/* Then parts floating body k from body j (>= 1) along their deepest
** contact, if either turns; returns 0 if neither does (the boxes' own
** contact is floating.c's). */
SPH_INTERNAL int sph__contact_part(sph_world *w, int32_t k, int32_t j,
                                   double t);

#endif /* SPH_CONTACT_H */
