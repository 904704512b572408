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
** guides, unless obstacle.rotates.
**
** A rotating body turns about its centre c_k = c_k(0) + D_k by Euler's
** law dL_k/dt = T_k - (c_k x F_k), T_k the fluid's torque about the
** origin (sph__body_force), L_k the angular momentum about c_k (gravity
** pulls at c_k, the uniform box's centre of mass, so it adds no torque
** there); the box of sides l has the principal moments I_a = M_k (l_b^2
** + l_c^2) / 12 about c_k, along its axes. The same symplectic Euler:
** L_k += dt (T_k - c_k x F_k), omega_k = R_k I^-1 R_k^T L_k with the
** orientation R_k of the step's start, then R_k turns by the angle
** |omega_k| dt about omega_k (a unit quaternion, normalised each step).
** In 2-D all of it is about z, theta += dt omega with omega = L / I_z:
** exactly the translation's scheme. Its contacts, with the container's
** walls and with every other obstacle, are impulses at box corners that
** turn it too, with Coulomb's friction where obstacle.friction is set
** (contact.c).
**
** Boundary particles do not push on each other, so contact is between
** boxes, after the step's move. Between two boxes neither of which
** turns, a box that overlaps another obstacle is pushed back along the
** axis of least overlap until the faces touch, and loses its speed
** towards the other along that axis (an inelastic contact): against a
** fixed or prescribed obstacle it takes that one's velocity there;
** against a floating one, both move apart in inverse proportion to their
** masses and take their common velocity, which keeps their momentum;
** with obstacle.friction, Coulomb's friction slows their sliding along
** the face (slide). The container's inside stops it last. Bodies are
** resolved in scene order, so the result does not depend on threads.
*/
#include "floating.h"
#include "boundary.h"
#include "contact.h"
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

int sph__rotating_any(const sph_scene *s)
{
    int32_t k;
    for (k = 0; k < s->obstacle_count; k++)
        if (s->obstacles[k].rotates)
            return 1;
    return 0;
}

void sph__floating_init(sph_world *w)
{
    int32_t k, a;
    for (k = 0; w->spins && k < w->nbodies; k++) { /* none turned yet */
        memset(&w->spins[k], 0, sizeof w->spins[k]);
        w->spins[k].q[0] = 1.0;
    }
    for (k = 1; w->floats && k < w->nbodies; k++) {
        const sph_scene_box *o = &w->scene.obstacles[k - 1];
        double volume = 1.0, l2[3] = {0.0, 0.0, 0.0};
        for (a = 0; a < w->p.dim; a++) {
            volume *= o->max[a] - o->min[a];
            l2[a] = (o->max[a] - o->min[a]) * (o->max[a] - o->min[a]);
        }
        memset(&w->floats[k], 0, sizeof w->floats[k]);
        w->floats[k].mass = o->density * volume;
        if (!w->spins || !o->rotates)
            continue;
        for (a = 0; a < 3; a++)
            w->spins[k].inertia[a] =
                w->floats[k].mass * (l2[(a + 1) % 3] + l2[(a + 2) % 3]) / 12.0;
        w->spins[k].omega[2] = o->spin;
        w->spins[k].L[2] = w->spins[k].inertia[2] * o->spin;
    }
}

/* The rotation matrix of the unit quaternion q = (w, x, y, z). */
static void quat_matrix(const double q[4], double R[3][3])
{
    const double qw = q[0], qx = q[1], qy = q[2], qz = q[3];
    R[0][0] = 1.0 - 2.0 * (qy * qy + qz * qz);
    R[0][1] = 2.0 * (qx * qy - qw * qz);
    R[0][2] = 2.0 * (qx * qz + qw * qy);
    R[1][0] = 2.0 * (qx * qy + qw * qz);
    R[1][1] = 1.0 - 2.0 * (qx * qx + qz * qz);
    R[1][2] = 2.0 * (qy * qz - qw * qx);
    R[2][0] = 2.0 * (qx * qz - qw * qy);
    R[2][1] = 2.0 * (qy * qz + qw * qx);
    R[2][2] = 1.0 - 2.0 * (qx * qx + qy * qy);
}

int sph__body_turns(const sph_world *w, int32_t body)
{
    return w->spins && w->spins[body].inertia[2] > 0.0;
}

int sph__body_rotation(const sph_world *w, int32_t body, double R[3][3],
                       double omega[3])
{
    static const double identity[4] = {1.0, 0.0, 0.0, 0.0};
    const sph_spin_body *s =
        sph__body_turns(w, body) ? &w->spins[body] : NULL;
    int32_t a;
    quat_matrix(s ? s->q : identity, R);
    for (a = 0; a < 3; a++)
        omega[a] = s ? s->omega[a] : 0.0;
    return s != NULL;
}

void sph__body_inverse_inertia(const sph_world *w, int32_t body,
                                const double v[3], double iv[3])
{
    const sph_spin_body *s = &w->spins[body];
    double R[3][3], omega[3], b[3];
    int32_t a, c;
    sph__body_rotation(w, body, R, omega);
    for (c = 0; c < 3; c++) { /* R^T v / I, along the box's axes */
        b[c] = 0.0;
        for (a = 0; a < 3; a++)
            b[c] += R[a][c] * v[a];
        b[c] = s->inertia[c] > 0.0 ? b[c] / s->inertia[c] : 0.0;
    }
    for (a = 0; a < 3; a++) {
        iv[a] = 0.0;
        for (c = 0; c < 3; c++)
            iv[a] += R[a][c] * b[c];
    }
}

void sph__body_centre(const sph_world *w, int32_t body, double c[3])
{
    const sph_scene_box *o = &w->scene.obstacles[body - 1];
    double d[3];
    int32_t a;
    sph__body_displacement(w, body, w->time, d);
    for (a = 0; a < 3; a++)
        c[a] = a < w->p.dim ? 0.5 * (o->min[a] + o->max[a]) + d[a] : 0.0;
}

/* Body j's box at time t (floating ones: as their state has it now; a
** turning one's bounding box, the half sides |R| l / 2 about its
** centre). */
static void box_at(const sph_world *w, int32_t j, double t, double lo[3],
                   double hi[3])
{
    const sph_scene_box *o = &w->scene.obstacles[j - 1];
    double d[3], R[3][3], omega[3];
    int32_t a, b;
    sph__body_displacement(w, j, t, d);
    for (a = 0; a < 3; a++) {
        lo[a] = o->min[a] + d[a];
        hi[a] = o->max[a] + d[a];
    }
    if (!sph__body_rotation(w, j, R, omega))
        return;
    for (a = 0; a < w->p.dim; a++) {
        double c = 0.5 * (lo[a] + hi[a]), half = 0.0;
        for (b = 0; b < w->p.dim; b++)
            half += 0.5 * fabs(R[a][b]) * (o->max[b] - o->min[b]);
        lo[a] = c - half;
        hi[a] = c + half;
    }
}

/* Turns rotating body k over dt by the torque T about the origin and the
** force F of the step's start (the comment at the top). */
static void turn(sph_world *w, int32_t k, const double force[3],
                 const double torque[3], double dt)
{
    sph_spin_body *s = &w->spins[k];
    double c[3], tc[3], angle = 0.0, norm, dq[4], q[4];
    int32_t a;
    sph__body_centre(w, k, c);
    tc[0] = torque[0] - (c[1] * force[2] - c[2] * force[1]);
    tc[1] = torque[1] - (c[2] * force[0] - c[0] * force[2]);
    tc[2] = torque[2] - (c[0] * force[1] - c[1] * force[0]);
    if (w->p.dim == 2)
        tc[0] = tc[1] = 0.0;
    for (a = 0; a < 3; a++)
        s->L[a] += dt * tc[a];
    sph__body_inverse_inertia(w, k, s->L, s->omega); /* the start's R */
    for (a = 0; a < 3; a++)
        angle += s->omega[a] * s->omega[a];
    angle = sqrt(angle) * dt;
    if (!(angle > 0.0))
        return;
    dq[0] = cos(0.5 * angle);
    for (a = 0; a < 3; a++)
        dq[a + 1] = sin(0.5 * angle) * s->omega[a] * dt / angle;
    memcpy(q, s->q, sizeof q); /* s->q = dq q */
    s->q[0] = dq[0] * q[0] - dq[1] * q[1] - dq[2] * q[2] - dq[3] * q[3];
    s->q[1] = dq[0] * q[1] + q[0] * dq[1] + dq[2] * q[3] - dq[3] * q[2];
    s->q[2] = dq[0] * q[2] + q[0] * dq[2] + dq[3] * q[1] - dq[1] * q[3];
    s->q[3] = dq[0] * q[3] + q[0] * dq[3] + dq[1] * q[2] - dq[2] * q[1];
    norm = sqrt(s->q[0] * s->q[0] + s->q[1] * s->q[1] + s->q[2] * s->q[2] +
                s->q[3] * s->q[3]);
    for (a = 0; a < 4; a++)
        s->q[a] /= norm;
}

/* Coulomb's friction of a contact across axis that stopped floating body
** k's approach to body j (0: the container's walls, at rest) at the
** speed `closing`: the two bodies' sliding along the other axes, v_k -
** v_j there, slows by mu closing at most, so the impulse along the face
** is at most mu times the one across it, and stops where it is slower
** (static friction). k takes the share share_k of that change, j the
** rest, as in the normal contact, which keeps their momentum; each also
** moves by dt times its change, as if friction had acted before the
** step's move, so that a box that static friction holds stays put rather
** than creep by g dt^2 a step (contact.c's slip_back). */
static void slide(sph_world *w, int32_t k, int32_t j, int32_t axis,
                  double closing, double share_k, const double vj[3],
                  double dt)
{
    const double mu = sph__contact_friction(w, k, j);
    sph_float_body *fk = &w->floats[k];
    sph_float_body *fj = j > 0 && w->floats[j].mass > 0.0 ? &w->floats[j]
                                                           : NULL;
    double slip[3] = {0.0, 0.0, 0.0}, speed = 0.0, cut;
    int32_t a;
    if (!(mu > 0.0))
        return;
    for (a = 0; a < w->p.dim; a++)
        if (a != axis) {
            slip[a] = fk->v[a] - vj[a];
            speed += slip[a] * slip[a];
        }
    speed = sqrt(speed);
    if (!(speed > 0.0))
        return;
    cut = mu * closing < speed ? mu * closing / speed : 1.0;
    for (a = 0; a < w->p.dim; a++) {
        const double change = -cut * slip[a];
        if (a == axis)
            continue;
        fk->v[a] += share_k * change;
        fk->d[a] += dt * share_k * change;
        if (fj) {
            fj->v[a] -= (1.0 - share_k) * change;
            fj->d[a] -= dt * (1.0 - share_k) * change;
        }
    }
}

/* Pushes floating body k out of body j along the axis of least overlap,
** if they overlap at time t, the step dt. */
static void separate(sph_world *w, int32_t k, int32_t j, double t,
                     double dt)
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
        const double closing = fabs(fk->v[axis] - vj[axis]);
        double common =
            fj ? share_k * vj[axis] + (1.0 - share_k) * fk->v[axis]
               : vj[axis];
        fk->v[axis] = common;
        if (fj)
            fj->v[axis] = common;
        slide(w, k, j, axis, closing, share_k, vj, dt);
    }
}

/* Holds floating body k inside the container's inside (the step dt). A
** turning body's walls took its velocity's part already, at its corners
** (contact.c): here it is only moved back inside. */
static void contain(sph_world *w, int32_t k, double t, double dt)
{
    static const double rest[3] = {0.0, 0.0, 0.0};
    sph_float_body *f = &w->floats[k];
    const int turns = sph__body_turns(w, k);
    double lo[3], hi[3];
    int32_t a;
    box_at(w, k, t, lo, hi);
    for (a = 0; a < w->p.dim; a++) {
        const double cmin = w->scene.container_min[a];
        const double cmax = w->scene.container_max[a];
        const double v = turns ? 0.0 : f->v[a];
        if (lo[a] < cmin) {
            f->d[a] += cmin - lo[a];
            if (v < 0.0) {
                f->v[a] = 0.0;
                slide(w, k, 0, a, -v, 1.0, rest, dt);
            }
        } else if (hi[a] > cmax) {
            f->d[a] -= hi[a] - cmax;
            if (v > 0.0) {
                f->v[a] = 0.0;
                slide(w, k, 0, a, v, 1.0, rest, dt);
            }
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
        if (sph__body_turns(w, k))
            turn(w, k, force, torque, dt); /* about c_k before it moves */
        for (a = 0; a < w->p.dim; a++) {
            f->acc[a] = f->v[a];
            f->v[a] += dt * (force[a] / f->mass + w->p.gravity[a]);
            f->d[a] += dt * f->v[a];
        }
    }
    sph__contact_impulses(w, t, dt); /* all together */
    for (k = 1; k < w->nbodies; k++) {
        if (!(w->floats[k].mass > 0.0))
            continue;
        for (j = 1; j < w->nbodies; j++)
            if (j != k && !sph__contact_part(w, k, j, t))
                separate(w, k, j, t, dt);
        contain(w, k, t, dt);
    }
    for (k = 1; k < w->nbodies; k++) {
        sph_float_body *f = &w->floats[k];
        for (a = 0; f->mass > 0.0 && a < w->p.dim; a++)
            f->acc[a] = (f->v[a] - f->acc[a]) / dt;
    }
}
