/*
** floating.c - obstacles free to translate (obstacle.density > 0).
**
** Body k, a box of volume |B_k| (an area per metre of depth in 2-D) and
** density rho_k, has the mass M_k = rho_k |B_k| and moves by Newton's
** second law, M_k dV_k/dt = F_k + M_k g, F_k the fluid's force on its
** boundary particles (sph__body_force: minus the boundary terms of the
** fluid particles' accelerations, so fluid and bodies together change
** momentum only by gravity and the container's walls). It is integrated
** with the fluid's symplectic Euler (report 2.5), F_k from the state at
** the step's start: V_k += dt (F_k / M_k + g), D_k += dt V_k. The body
** does not turn (its torque is reported, not applied), as if held by
** guides.
**
** Boundary particles do not push on each other, so contact is between
** boxes, after the step's move: a box that overlaps another obstacle is
** pushed back along the axis of least overlap until the faces touch,
** and loses its speed towards the other along that axis (an inelastic
** contact): against a fixed or prescribed obstacle it takes that one's
** velocity there; against a floating one, both move apart in inverse
** proportion to their masses and take their common velocity, which keeps
** their momentum. The container's inside stops it last. Bodies are
** resolved in scene order, so the result does not depend on threads.
*/
#include "floating.h"
#include "boundary.h"
#include "wcsph.h"

#include <math.h>
#include <string.h>

int sph__floating_any(const sph_scene *s)
{
    int32_t k;
    for (k = 0; k < s->obstacle_count; k++)
        if (s->obstacles[k].density > 0.0)
            return 1;
    return 0;
}

void sph__floating_init(sph_world *w)
{
    int32_t k, a;
    for (k = 1; w->floats && k < w->nbodies; k++) {
        const sph_scene_box *o = &w->scene.obstacles[k - 1];
        double volume = 1.0;
        for (a = 0; a < w->p.dim; a++)
            volume *= o->max[a] - o->min[a];
        memset(&w->floats[k], 0, sizeof w->floats[k]);
        w->floats[k].mass = o->density * volume;
    }
}

/* Body j's box at time t (floating ones: as their state has it now). */
static void box_at(const sph_world *w, int32_t j, double t, double lo[3],
                   double hi[3])
{
    const sph_scene_box *o = &w->scene.obstacles[j - 1];
    double d[3];
    int32_t a;
    sph__body_displacement(w, j, t, d);
    for (a = 0; a < 3; a++) {
        lo[a] = o->min[a] + d[a];
        hi[a] = o->max[a] + d[a];
    }
}

/* Pushes floating body k out of body j along the axis of least overlap,
** if they overlap at time t. */
static void separate(sph_world *w, int32_t k, int32_t j, double t)
{
    sph_float_body *fk = &w->floats[k];
    sph_float_body *fj = w->floats[j].mass > 0.0 ? &w->floats[j] : NULL;
    double klo[3], khi[3], jlo[3], jhi[3], vj[3], depth = HUGE_VAL;
    double share_k = 1.0, side = 0.0;
    int32_t a, axis = -1;
    box_at(w, k, t, klo, khi);
    box_at(w, j, t, jlo, jhi);
    for (a = 0; a < w->p.dim; a++) {
        double below = khi[a] - jlo[a], above = jhi[a] - klo[a];
        if (!(below > 0.0 && above > 0.0))
            return; /* apart, or faces touching, along a */
        if (below < depth) {
            depth = below, axis = a, side = -1.0;
        }
        if (above < depth) {
            depth = above, axis = a, side = 1.0;
        }
    }
    sph__body_velocity(w, j, t, vj);
    if (fj)
        share_k = fj->mass / (fk->mass + fj->mass);
    fk->d[axis] += side * depth * share_k;
    if (fj)
        fj->d[axis] -= side * depth * (1.0 - share_k);
    /* side -1: k lies below j along axis, so it closes while v_k > v_j */
    if (side * (fk->v[axis] - vj[axis]) < 0.0) {
        double common =
            fj ? share_k * vj[axis] + (1.0 - share_k) * fk->v[axis]
               : vj[axis];
        fk->v[axis] = common;
        if (fj)
            fj->v[axis] = common;
    }
}

/* Holds floating body k inside the container's inside. */
static void contain(sph_world *w, int32_t k, double t)
{
    sph_float_body *f = &w->floats[k];
    double lo[3], hi[3];
    int32_t a;
    box_at(w, k, t, lo, hi);
    for (a = 0; a < w->p.dim; a++) {
        const double cmin = w->scene.container_min[a];
        const double cmax = w->scene.container_max[a];
        if (lo[a] < cmin) {
            f->d[a] += cmin - lo[a];
            if (f->v[a] < 0.0)
                f->v[a] = 0.0;
        } else if (hi[a] > cmax) {
            f->d[a] -= hi[a] - cmax;
            if (f->v[a] > 0.0)
                f->v[a] = 0.0;
        }
    }
}

/* The step's acceleration of each floating body is its change of
** velocity over dt, contacts included (a box resting on the floor: 0),
** as extrapolated walls take it (sph__body_acceleration); acc holds the
** velocity before the step until then. */
void sph__floating_advance(sph_world *w, double dt)
{
    const double t = w->time + dt; /* where the step ends */
    int32_t k, j, a;
    for (k = 1; k < w->nbodies; k++) {
        sph_float_body *f = &w->floats[k];
        double force[3], torque[3];
        if (!(f->mass > 0.0))
            continue;
        sph__body_force(w, w->body_start[k], w->body_start[k + 1], force,
                        torque);
        for (a = 0; a < w->p.dim; a++) {
            f->acc[a] = f->v[a];
            f->v[a] += dt * (force[a] / f->mass + w->p.gravity[a]);
            f->d[a] += dt * f->v[a];
        }
    }
    for (k = 1; k < w->nbodies; k++) {
        if (!(w->floats[k].mass > 0.0))
            continue;
        for (j = 1; j < w->nbodies; j++)
            if (j != k)
                separate(w, k, j, t);
        contain(w, k, t);
    }
    for (k = 1; k < w->nbodies; k++) {
        sph_float_body *f = &w->floats[k];
        for (a = 0; f->mass > 0.0 && a < w->p.dim; a++)
            f->acc[a] = (f->v[a] - f->acc[a]) / dt;
    }
}
