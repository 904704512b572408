/*
** contact.c - contacts of turning bodies (contact.h): a rotating floating
** obstacle against the container's walls and the other obstacles, and a
** floating one against a rotating one.
**
** Each body is a box: centre c, orientation R, half sides h. A contact is
** a corner of one box inside the other (or, for the walls, past a wall's
** face), with the normal n from the other body to this one and its depth
** along n. Between two boxes n is the one of the separating axis test:
** of the faces' normals of both boxes, the one along which they overlap
** least (Gottschalk, Lin & Manocha, OBBTree, SIGGRAPH 1996, without the
** edges' axes), so that a box resting on another with their corners in
** line is held up, not pushed sideways off a corner that lies on both
** faces. Where the two bodies' points there approach, u = (v_k(p) -
** v_j(p)).n < 0 with v(p) = V + omega x r, the contact takes the
** inelastic impulse lambda n that stops the approach: lambda = -u / (m_k
** + m_j), each body's inverse mass along n at its arm r, m = 1/M + (r x
** n).I^-1 (r x n) with I^-1 = R I^-1 R^T, and 0 for a fixed or prescribed
** body, which is infinitely heavy here (a collision of restitution 0:
** Baraff, Rigid Body Simulation II: Nonpenetration Constraints, SIGGRAPH
** 2001 course notes). V += lambda n / M and L += r x lambda n, opposite
** on the other body, so the two keep their momentum and angular momentum
** and lose energy. With obstacle.friction, Coulomb's law adds an impulse
** f along the face, |f| <= mu lambda, that stops the points' sliding
** where it can (rub, below). Contacts that act together (a face resting
** on a face, a corner in a wall, a stack) share their impulses by
** projected Gauss-Seidel over all the floating bodies' contacts at once,
** each pair's once (Catto, Iterative Dynamics with Temporal Coherence,
** GDC 2005): each sweep moves a contact's accumulated impulse towards
** the one that stops its approach, and never below 0, so an impulse that
** went too far in an earlier sweep is taken back; the sweeps go on until no impulse changes by more than SETTLED of
** the largest, at most SWEEPS. Then the deepest contact with each body
** parts them along its normal, shared by their inverse masses, and the
** container's inside holds the box (floating.c).
**
** A corner within CONTACT_MARGIN of a face counts as touching it, so a
** face that rests on a face keeps its corners in contact. A face that
** lies on a wall of the container (a block's foot on the floor) takes no
** corner: nothing comes through the wall, and a corner sliding along the
** floor into the block would otherwise be pushed down, not back. Edge on
** edge in 3-D, no corner of either box inside the other, goes unseen.
*/
#include "contact.h"
#include "boundary.h"
#include "floating.h"

#include <math.h>
#include <string.h>

#define CONTACT_MARGIN 1e-6 /* spacings */
#define SWEEPS 256          /* at most: until the impulses settle */
#define SETTLED 1e-13       /* the largest change of an impulse in a sweep,
                               over the largest impulse */
#define BATCH 64            /* one body's contacts with another, at most */
#define ROOM 65536          /* contacts resolved together, at most */

/* A body as the contacts see it at time t: its box's centre c,
** orientation R and half sides, velocity, angular velocity, 1/M (0:
** fixed, prescribed or the container) and whether it turns. */
typedef struct rigid {
    double c[3], R[3][3], half[3], v[3], omega[3], inv_mass;
    int turns;
} rigid;

typedef struct contact {
    int32_t k;             /* the floating body that n pushes */
    int32_t j;             /* the other body, 0: the container's walls */
    double p[3], n[3];     /* where, and the normal from j to k */
    double depth, lambda;  /* under the face [m]; accumulated impulse */
    double mu, f[3];       /* friction: coefficient, accumulated impulse */
} contact;

static rigid rigid_of(const sph_world *w, int32_t k, double t)
{
    rigid b;
    double d[3];
    int32_t a;
    memset(&b, 0, sizeof b);
    b.turns = sph__body_rotation(w, k, b.R, b.omega);
    if (k == 0)
        return b; /* the container: at rest, infinitely heavy */
    sph__body_displacement(w, k, t, d);
    sph__body_velocity(w, k, t, b.v);
    for (a = 0; a < w->p.dim; a++) {
        const sph_scene_box *o = &w->scene.obstacles[k - 1];
        b.c[a] = 0.5 * (o->min[a] + o->max[a]) + d[a];
        b.half[a] = 0.5 * (o->max[a] - o->min[a]);
    }
    if (w->floats && w->floats[k].mass > 0.0)
        b.inv_mass = 1.0 / w->floats[k].mass;
    return b;
}

static void cross(const double x[3], const double y[3], double out[3])
{
    out[0] = x[1] * y[2] - x[2] * y[1];
    out[1] = x[2] * y[0] - x[0] * y[2];
    out[2] = x[0] * y[1] - x[1] * y[0];
}

/* Corner `corner` (bit b: + or - along the box's axis b) of box b. */
static void corner_of(int32_t dim, const rigid *b, int32_t corner,
                      double x[3])
{
    int32_t a, e;
    for (a = 0; a < 3; a++) {
        x[a] = b->c[a];
        for (e = 0; a < dim && e < dim; e++)
            x[a] += b->R[a][e] * b->half[e] * ((corner >> e) & 1 ? 1.0 : -1.0);
    }
}

/* Whether the face of box b along its axis e, on the side s (+-1), lies
** on or past a wall of the container (a block standing on the floor:
** its foot), where nothing can come through it. */
static int walled(const sph_world *w, const rigid *b, int32_t e, double s,
                  double margin)
{
    int32_t a;
    for (a = 0; a < w->p.dim; a++) {
        const double n = s * b->R[a][e];
        const double face = b->c[a] + n * b->half[e];
        if (n == -1.0 && face <= w->scene.container_min[a] + margin)
            return 1;
        if (n == 1.0 && face >= w->scene.container_max[a] - margin)
            return 1;
    }
    return 0;
}

/* Box b's half extent along the unit vector u, sum_e h_e |R_e . u|. */
static double reach(int32_t dim, const rigid *b, const double u[3])
{
    double r = 0.0;
    int32_t a, e;
    for (e = 0; e < dim; e++) {
        double along = 0.0;
        for (a = 0; a < dim; a++)
            along += b->R[a][e] * u[a];
        r += b->half[e] * fabs(along);
    }
    return r;
}

/* The separating axis test of boxes k and j over their faces' normals:
** the normal n (from j to k) of the one along which they overlap least,
** faces against a container wall left out. Returns that overlap [m]; <
** -margin: they are apart along some axis. */
static double least_overlap(const sph_world *w, const rigid *bk,
                            const rigid *bj, double margin, double n[3])
{
    const int32_t dim = w->p.dim;
    const rigid *boxes[2];
    double best = HUGE_VAL;
    int32_t x, e, a;
    boxes[0] = bk, boxes[1] = bj;
    for (x = 0; x < 2; x++)
        for (e = 0; e < dim; e++) {
            double u[3] = {0.0, 0.0, 0.0}, s = 0.0, overlap, side;
            for (a = 0; a < dim; a++) {
                u[a] = boxes[x]->R[a][e];
                s += (bk->c[a] - bj->c[a]) * u[a];
            }
            overlap = reach(dim, bk, u) + reach(dim, bj, u) - fabs(s);
            if (overlap < -margin)
                return overlap;
            side = s < 0.0 ? -1.0 : 1.0;
            /* j's face towards k, or k's face towards j */
            if (x == 1 ? walled(w, bj, e, side, margin)
                       : walled(w, bk, e, -side, margin))
                continue;
            if (overlap < best) {
                best = overlap;
                for (a = 0; a < 3; a++)
                    n[a] = side * u[a];
            }
        }
    return best;
}

/* Appends the corners of box `in` inside box `of` (within margin) to
** out, with the pair's normal n (from j to k) and the other body j; `in`
** is k for sign 1, j for sign -1. The depth is the corner's along n past
** the other box's face across n. Returns the new count. */
static int32_t corners_inside(const sph_world *w, double margin,
                              const rigid *in, const rigid *of, int32_t j,
                              double sign, const double n[3], contact *out,
                              int32_t count)
{
    const int32_t dim = w->p.dim;
    const double face = reach(dim, of, n);
    int32_t corner, a, b;
    for (corner = 0; corner < (1 << dim); corner++) {
        double x[3], local[3] = {0.0, 0.0, 0.0}, depth = face;
        corner_of(dim, in, corner, x);
        for (b = 0; b < dim; b++) /* R^T (x - c) */
            for (a = 0; a < dim; a++)
                local[b] += of->R[a][b] * (x[a] - of->c[a]);
        for (b = 0; b < dim; b++)
            if (!(of->half[b] - fabs(local[b]) > -margin))
                break; /* outside */
        if (b < dim)
            continue;
        for (a = 0; a < dim; a++)
            depth -= sign * (x[a] - of->c[a]) * n[a];
        memset(&out[count], 0, sizeof out[count]);
        out[count].j = j;
        memcpy(out[count].p, x, sizeof x);
        memcpy(out[count].n, n, sizeof out[count].n);
        out[count++].depth = depth > 0.0 ? depth : 0.0;
    }
    return count;
}

/* Appends body k's corners past the container's inside (within margin),
** the normal the wall's, into the container; returns the new count. */
static int32_t wall_contacts(const sph_world *w, const rigid *bk,
                             double margin, contact *out, int32_t count)
{
    const int32_t dim = w->p.dim;
    int32_t corner, a, b;
    for (corner = 0; corner < (1 << dim); corner++) {
        double x[3];
        corner_of(dim, bk, corner, x);
        for (a = 0; a < dim; a++) {
            const double lo = w->scene.container_min[a] - x[a];
            const double hi = x[a] - w->scene.container_max[a];
            if (!(lo > -margin) && !(hi > -margin))
                continue;
            memset(&out[count], 0, sizeof out[count]);
            for (b = 0; b < 3; b++)
                out[count].p[b] = x[b];
            out[count].n[a] = lo > -margin ? 1.0 : -1.0;
            out[count++].depth = fmax(lo > -margin ? lo : hi, 0.0);
        }
    }
    return count;
}

/* Whether body j takes part in floating body k's turning contacts. */
static int pairs(const sph_world *w, int32_t k, int32_t j)
{
    return j != k &&
           (sph__body_turns(w, k) || (j > 0 && sph__body_turns(w, j)));
}

/* The most contacts a body has with one other, or with the walls: the
** corners of both boxes, or each corner past d walls. */
static int32_t each_most(int32_t dim)
{
    return dim << dim > 2 << dim ? dim << dim : 2 << dim;
}

/* Body k's contacts with bodies [*from, ...) (0: the walls first, when k
** turns), as many whole bodies' as fit in room; *from moves past them.
** With `once`, floating bodies before k are left out: their pair with k
** is theirs. Returns how many. */
static int32_t gather(const sph_world *w, int32_t k, double t,
                      int32_t *from, contact *out, int32_t room, int once)
{
    const double margin = CONTACT_MARGIN * w->p.dx;
    const int32_t each = each_most(w->p.dim);
    const rigid bk = rigid_of(w, k, t);
    int32_t count = 0;
    for (; *from < w->nbodies && count + each <= room; (*from)++) {
        const int32_t j = *from, first = count;
        const double mu = sph__contact_friction(w, k, j);
        int32_t c;
        rigid bj;
        if (j == 0) {
            if (sph__body_turns(w, k))
                count = wall_contacts(w, &bk, margin, out, count);
        } else if (once && j < k && w->floats[j].mass > 0.0) {
            continue;
        } else if (pairs(w, k, j)) {
            double n[3], overlap;
            bj = rigid_of(w, j, t);
            overlap = least_overlap(w, &bk, &bj, margin, n);
            if (overlap < -margin || overlap == HUGE_VAL)
                continue; /* apart, or only walled faces between */
            count = corners_inside(w, margin, &bk, &bj, j, 1.0, n, out,
                                   count);
            count = corners_inside(w, margin, &bj, &bk, j, -1.0, n, out,
                                   count);
        }
        for (c = first; c < count; c++)
            out[c].k = k, out[c].mu = mu;
    }
    return count;
}

/* The contacts of floating bodies [*body, ...) with the walls and the
** bodies they pair with, each pair once, as many whole bodies' as fit in
** room; *body moves past them. Returns how many. */
static int32_t collect(const sph_world *w, double t, int32_t *body,
                       contact *out, int32_t room)
{
    const int32_t most = each_most(w->p.dim) * w->nbodies;
    int32_t count = 0;
    for (; *body < w->nbodies; (*body)++) {
        int32_t from = 0;
        if (!(w->floats[*body].mass > 0.0))
            continue;
        if (count > 0 && count + most > room)
            break;
        count += gather(w, *body, t, &from, out + count, room - count, 1);
    }
    return count;
}

/* Body j's inverse mass along n at the arm r, 1/M + (r x n).I^-1 (r x
** n); rn gets r x n. */
static double inverse_mass_at(const sph_world *w, int32_t j, const rigid *b,
                              const double r[3], const double n[3],
                              double rn[3])
{
    double irn[3];
    cross(r, n, rn);
    if (!b->turns)
        return b->inv_mass;
    sph__body_inverse_inertia(w, j, rn, irn);
    return b->inv_mass + rn[0] * irn[0] + rn[1] * irn[1] + rn[2] * irn[2];
}

/* The impulse lambda n on body j at its arm r (rn = r x n). */
static void push_body(sph_world *w, int32_t j, const rigid *b,
                      const double n[3], const double rn[3], double lambda)
{
    int32_t a;
    for (a = 0; b->inv_mass > 0.0 && a < 3; a++)
        w->floats[j].v[a] += lambda * n[a] * b->inv_mass;
    if (!b->turns)
        return;
    for (a = 0; a < 3; a++)
        w->spins[j].L[a] += lambda * rn[a];
    sph__body_inverse_inertia(w, j, w->spins[j].L, w->spins[j].omega);
}

/* The velocity of body k's point p less body j's, at the arms rk, rj. */
static void relative_velocity(const rigid *bk, const rigid *bj,
                              const double p[3], double rk[3], double rj[3],
                              double u[3])
{
    double wk[3], wj[3];
    int32_t a;
    for (a = 0; a < 3; a++) {
        rk[a] = p[a] - bk->c[a];
        rj[a] = p[a] - bj->c[a];
    }
    cross(bk->omega, rk, wk);
    cross(bj->omega, rj, wj);
    for (a = 0; a < 3; a++)
        u[a] = bk->v[a] + wk[a] - bj->v[a] - wj[a];
}

/* Friction's impulse J on body j (>= 1) at its arm r. */
static void push_along(sph_world *w, int32_t j, const rigid *b,
                       const double r[3], const double J[3])
{
    double rj[3];
    int32_t a;
    for (a = 0; b->inv_mass > 0.0 && a < 3; a++)
        w->floats[j].v[a] += J[a] * b->inv_mass;
    if (!b->turns)
        return;
    cross(r, J, rj);
    for (a = 0; a < 3; a++)
        w->spins[j].L[a] += rj[a];
    sph__body_inverse_inertia(w, j, w->spins[j].L, w->spins[j].omega);
}

/* Coulomb's friction at contact x, after its normal impulse: moves its
** accumulated impulse f along the face by the one that stops the sliding
** there, -u_t / m_t with m_t the two bodies' inverse mass along u_t, then
** back onto the disc |f| <= mu lambda (Catto 2005's friction, with the
** sliding direction as the tangent). Returns the largest change of f. */
static double rub(sph_world *w, double t, contact *x)
{
    const int32_t k = x->k;
    const rigid bk = rigid_of(w, k, t), bj = rigid_of(w, x->j, t);
    const double cap = x->mu * x->lambda;
    double rk[3], rj[3], u[3], f[3], df[3], tdir[3], rn[3];
    double un = 0.0, slip = 0.0, size = 0.0;
    int32_t a;
    relative_velocity(&bk, &bj, x->p, rk, rj, u);
    for (a = 0; a < 3; a++)
        un += u[a] * x->n[a];
    for (a = 0; a < 3; a++) {
        u[a] -= un * x->n[a];
        slip += u[a] * u[a];
    }
    slip = sqrt(slip);
    memcpy(f, x->f, sizeof f);
    if (slip > 0.0) {
        double m;
        for (a = 0; a < 3; a++)
            tdir[a] = u[a] / slip;
        m = inverse_mass_at(w, k, &bk, rk, tdir, rn) +
            inverse_mass_at(w, x->j, &bj, rj, tdir, rn);
        for (a = 0; a < 3; a++)
            f[a] -= slip / m * tdir[a];
    }
    for (a = 0; a < 3; a++)
        size += f[a] * f[a];
    size = sqrt(size);
    for (a = 0; size > cap && a < 3; a++)
        f[a] *= cap / size;
    for (a = 0; a < 3; a++)
        df[a] = f[a] - x->f[a];
    if (df[0] == 0.0 && df[1] == 0.0 && df[2] == 0.0)
        return 0.0;
    push_along(w, k, &bk, rk, df);
    for (a = 0; a < 3; a++)
        df[a] = -df[a];
    if (x->j > 0)
        push_along(w, x->j, &bj, rj, df);
    memcpy(x->f, f, sizeof f);
    return fmax(fabs(df[0]), fmax(fabs(df[1]), fabs(df[2])));
}

/* One projected Gauss-Seidel pass over the contacts cs: each contact's
** normal impulse, then its friction. Returns the largest change
** of an impulse over the largest impulse (0: none changed). */
static double sweep(sph_world *w, double t, contact *cs, int32_t count)
{
    double moved = 0.0, most = 0.0;
    int32_t c, a;
    for (c = 0; c < count; c++) {
        contact *x = &cs[c];
        const int32_t k = x->k;
        const rigid bk = rigid_of(w, k, t), bj = rigid_of(w, x->j, t);
        double rk[3], rj[3], uv[3], rnk[3], rnj[3], back[3];
        double u = 0.0, lambda;
        relative_velocity(&bk, &bj, x->p, rk, rj, uv);
        for (a = 0; a < 3; a++)
            u += uv[a] * x->n[a];
        lambda = x->lambda - u / (inverse_mass_at(w, k, &bk, rk, x->n, rnk) +
                                  inverse_mass_at(w, x->j, &bj, rj, x->n,
                                                  rnj));
        if (lambda < 0.0)
            lambda = 0.0; /* contacts push, never pull */
        if (lambda != x->lambda) {
            moved = fmax(moved, fabs(lambda - x->lambda));
            push_body(w, k, &bk, x->n, rnk, lambda - x->lambda);
            for (a = 0; a < 3; a++)
                back[a] = -x->n[a], rnj[a] = -rnj[a];
            if (x->j > 0)
                push_body(w, x->j, &bj, back, rnj, lambda - x->lambda);
            x->lambda = lambda;
        }
        if (x->mu > 0.0)
            moved = fmax(moved, rub(w, t, x));
        most = fmax(most, x->lambda);
    }
    return moved > 0.0 ? moved / most : 0.0;
}

/* After the sweeps, friction's impulse f of each contact also moves its
** bodies by dt f / M, as if it had acted before the step's move, so that
** a box that static friction holds stays put rather than creep by its
** step's slide, g dt^2 a step on a slope (the parting push out of the
** other body does as much across the face). That move changes the
** bodies' angular momentum about the origin by dt f x (V_k - V_j), of
** the order of the step. */
static void slip_back(sph_world *w, double dt, const contact *cs,
                      int32_t count)
{
    int32_t c, a;
    for (c = 0; c < count; c++) {
        const contact *x = &cs[c];
        sph_float_body *fk = &w->floats[x->k];
        sph_float_body *fj = x->j > 0 ? &w->floats[x->j] : NULL;
        if (!(x->mu > 0.0))
            continue;
        for (a = 0; a < w->p.dim; a++) {
            fk->d[a] += dt * x->f[a] / fk->mass;
            if (fj && fj->mass > 0.0)
                fj->d[a] -= dt * x->f[a] / fj->mass;
        }
    }
}

int32_t sph__contact_room(const sph_world *w)
{
    const int64_t one = (int64_t)each_most(w->p.dim) * w->nbodies;
    const int64_t all = one * w->nbodies;
    return (int32_t)(all < ROOM ? all : one > ROOM ? one : ROOM);
}

size_t sph__contact_size(void)
{
    return sizeof(contact);
}

void sph__contact_impulses(sph_world *w, double t, double dt)
{
    contact *cs = (contact *)w->contacts;
    int32_t body = 1, count, s;
    while (cs && body < w->nbodies) {
        count = collect(w, t, &body, cs, w->contact_room);
        for (s = 0; s < SWEEPS && count > 0; s++)
            if (!(sweep(w, t, cs, count) > SETTLED))
                break;
        slip_back(w, dt, cs, count);
    }
}

double sph__contact_friction(const sph_world *w, int32_t k, int32_t j)
{
    const double mk = w->scene.obstacles[k - 1].friction;
    const double mj = j > 0 ? w->scene.obstacles[j - 1].friction : 0.0;
    return mk > mj ? mk : mj;
}

int sph__contact_part(sph_world *w, int32_t k, int32_t j, double t)
{
    contact cs[BATCH];
    int32_t from = j, count, c, a, deep = -1;
    double deepest = 0.0, share_k;
    rigid bk, bj;
    if (j == 0 || !pairs(w, k, j))
        return 0;
    count = gather(w, k, t, &from, cs, BATCH, 0);
    for (c = 0; c < count && cs[c].j == j; c++)
        if (cs[c].depth > deepest)
            deepest = cs[c].depth, deep = c;
    if (deep < 0)
        return 1;
    bk = rigid_of(w, k, t);
    bj = rigid_of(w, j, t);
    share_k = bk.inv_mass / (bk.inv_mass + bj.inv_mass);
    for (a = 0; a < w->p.dim; a++) {
        w->floats[k].d[a] += share_k * deepest * cs[deep].n[a];
        if (bj.inv_mass > 0.0)
            w->floats[j].d[a] -= (1.0 - share_k) * deepest * cs[deep].n[a];
    }
    return 1;
}
