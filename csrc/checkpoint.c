/*
** checkpoint.c - a world's state in a file and back (sph_world_save,
** sph_world_restore).
**
** A step reads only what the last one left: the fluid's positions,
** velocities and creation ids in their slot order (the order of the last
** binning, which fixes the order of every sum), iisph's pressures (the
** next solve's start), the block partials of the last passes (the next
** step's size comes from their largest speed and acceleration), time,
** step and the last solve's figures, and the floating obstacles' state
** (floating.c). Densities, wall pressures and the
** grid follow from the positions, so a world built from the same scene
** that is given these, then binned and summed again, steps on exactly as
** the saved one would, for any thread count.
**
** The file, in the machine's byte order:
**     "SPHCKPT1"                        magic and format version
**     int32  sizeof(sph_real), dim, solver, n, nb, nblocks
**     uint64 fingerprint                of the settings a step uses
**     uint64 boundary                   FNV-1a of the boundary positions
**     double time, dt_last, solver_error;  int64 step;  int32 iterations
**     sph_real x[dim][n], v[dim][n];  int32 id[n];  sph_real press[n]
**                                       (iisph only)
**     double floats[nbodies][10]        mass, displacement, velocity and
**                                       acceleration of each body (with
**                                       a floating obstacle only)
**     double spins[nbodies][13]         moments of inertia, orientation,
**                                       angular momentum and velocity
**                                       (with a rotating obstacle only)
**     double partial[nblocks][RED_COUNT]
**     uint64 FNV-1a of everything before
** It is written to PATH.tmp and renamed over PATH, so PATH is always a
** whole checkpoint.
*/
#include "stats.h"
#include "world.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define MAGIC "SPHCKPT1"
#define MAGIC_LEN 8
#define FNV_START 14695981039346656037ULL

static uint64_t fnv(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

/* The settings a step reads, as numbers: two worlds with the same
** fingerprint and boundary step alike. simulation.end_time, threads and
** [output] are not among them, so a restarted run may go on longer. */
static uint64_t fingerprint(const sph_params *p)
{
    double v[40];
    int k = 0, a;
    v[k++] = p->dim;
    v[k++] = p->dx;
    v[k++] = p->h;
    v[k++] = p->mass;
    v[k++] = p->rho0;
    v[k++] = p->k;
    v[k++] = p->gamma;
    v[k++] = p->clamp;
    v[k++] = p->wall_pressure;
    v[k++] = p->dynamic_wall;
    v[k++] = p->nu;
    v[k++] = p->nu_b;
    v[k++] = p->visc_scale;
    v[k++] = p->dt;
    v[k++] = p->adaptive;
    v[k++] = p->cfl;
    v[k++] = p->solver;
    v[k++] = p->tolerance;
    v[k++] = p->max_iterations;
    if (p->correction) /* after 1.7.0: its checkpoints lack it */
        v[k++] = p->correction;
    if (p->extrapolated_wall) /* after 1.8.0; 3, not 1, unlike the above */
        v[k++] = SPH_WALL_EXTRAPOLATED;
    for (a = 0; a < 3; a++) {
        v[k++] = p->gravity[a];
        v[k++] = p->lo[a];
        v[k++] = p->hi[a];
        v[k++] = p->periodic[a];
    }
    return fnv(FNV_START, v, (size_t)k * sizeof *v);
}

/* The walls and obstacles: where they are, or, while obstacles move,
** where they started and how they move (boundary.c places them from
** that and the time). */
static uint64_t boundary_hash(const sph_world *w)
{
    uint64_t h = FNV_START;
    int32_t a, k;
    for (a = 0; a < w->p.dim; a++)
        h = fnv(h, w->b0x[a] ? w->b0x[a] : w->bx[a],
                (size_t)w->nb * sizeof(sph_real));
    for (k = 0; w->b0x[0] && k < w->scene.obstacle_count; k++) {
        const sph_scene_box *o = &w->scene.obstacles[k];
        h = fnv(h, o->velocity, sizeof o->velocity);
        h = fnv(h, &o->move_until, sizeof o->move_until);
        if (o->period > 0.0 || o->move_from > 0.0) {
            /* keys after 1.5.0: its checkpoints hash only the above */
            h = fnv(h, &o->move_from, sizeof o->move_from);
            h = fnv(h, o->amplitude, sizeof o->amplitude);
            h = fnv(h, &o->period, sizeof o->period);
        }
        if (o->ramp > 0.0) /* after 1.6.0 */
            h = fnv(h, &o->ramp, sizeof o->ramp);
        if (o->density > 0.0) /* after 1.10.0 */
            h = fnv(h, &o->density, sizeof o->density);
        if (o->rotates) { /* after 1.12.0 */
            h = fnv(h, &o->rotates, sizeof o->rotates);
            h = fnv(h, &o->spin, sizeof o->spin);
        }
        if (o->friction > 0.0) /* after 1.13.0 */
            h = fnv(h, &o->friction, sizeof o->friction);
    }
    return h;
}

typedef struct header {
    int32_t real_size, dim, solver, n, nb, nblocks;
    uint64_t fingerprint, boundary;
    double time, dt_last, solver_error;
    int64_t step;
    int32_t iterations;
} header;

/* The header's fields one by one (no padding in the file). */
#define HEADER_FIELDS(X)                                                     \
    X(real_size) X(dim) X(solver) X(n) X(nb) X(nblocks) X(fingerprint)       \
    X(boundary) X(time) X(dt_last) X(solver_error) X(step) X(iterations)

static size_t header_bytes(void)
{
    size_t n = MAGIC_LEN;
    header h;
#define SIZE_(f) n += sizeof h.f;
    HEADER_FIELDS(SIZE_)
#undef SIZE_
    return n;
}

static void world_header(const sph_world *w, header *h)
{
    h->real_size = (int32_t)sizeof(sph_real);
    h->dim = w->p.dim;
    h->solver = w->p.solver;
    h->n = w->n;
    h->nb = w->nb;
    h->nblocks = w->nblocks;
    h->fingerprint = fingerprint(&w->p);
    h->boundary = boundary_hash(w);
    h->time = w->time;
    h->dt_last = w->dt_last;
    h->solver_error = w->solver_error;
    h->step = w->step;
    h->iterations = w->iterations;
}

/* The arrays after the header, in the file's order, and their bytes:
** the one list that writing and reading follow. Returns their count. */
#define MAX_ARRAYS 11
static int state_arrays(const sph_world *w, void **ptr, size_t *bytes)
{
    const size_t n = (size_t)w->n, reals = n * sizeof(sph_real);
    int k = 0, a;
    for (a = 0; a < w->p.dim; a++, k++) {
        ptr[k] = w->x[a];
        bytes[k] = reals;
    }
    for (a = 0; a < w->p.dim; a++, k++) {
        ptr[k] = w->v[a];
        bytes[k] = reals;
    }
    ptr[k] = w->id;
    bytes[k++] = n * sizeof(int32_t);
    if (w->p.solver == SPH_SOLVER_IISPH) {
        ptr[k] = w->press;
        bytes[k++] = reals;
    }
    if (w->floats) {
        ptr[k] = w->floats;
        bytes[k++] = (size_t)w->nbodies * sizeof *w->floats;
    }
    if (w->spins) {
        ptr[k] = w->spins;
        bytes[k++] = (size_t)w->nbodies * sizeof *w->spins;
    }
    ptr[k] = w->partial;
    bytes[k++] = (size_t)w->nblocks * RED_COUNT * sizeof(double);
    return k;
}

/* Bytes of the arrays after the header. */
static size_t body_bytes(const sph_world *w)
{
    void *ptr[MAX_ARRAYS];
    size_t bytes[MAX_ARRAYS], sum = 0;
    int k, count = state_arrays(w, ptr, bytes);
    for (k = 0; k < count; k++)
        sum += bytes[k];
    return sum;
}

/* ---- writing ----------------------------------------------------------- */

typedef struct writer {
    FILE *f;
    uint64_t hash;
    int ok;
} writer;

static void put(writer *o, const void *data, size_t n)
{
    if (o->ok && n > 0 && fwrite(data, 1, n, o->f) != n)
        o->ok = 0;
    o->hash = fnv(o->hash, data, n);
}

int32_t sph_world_save(sph_world *w, const char *path)
{
    char tmp[1024];
    writer o;
    header h;
    void *ptr[MAX_ARRAYS];
    size_t bytes[MAX_ARRAYS];
    int k, count, err = 0;
    if (!w || !path)
        return SPH_ERROR_ARGUMENT;
    if (w->status != SPH_OK)
        return SPH_ERROR_STATE;
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
        return sph__world_fail(w, SPH_ERROR_ARGUMENT,
                               "sph_world_save: path too long: %s", path);
    o.f = fopen(tmp, "wb");
    if (!o.f)
        return sph__world_fail(w, SPH_ERROR_IO, "%s: cannot write: %s", tmp,
                               strerror(errno));
    o.hash = FNV_START;
    o.ok = 1;
    world_header(w, &h);
    put(&o, MAGIC, MAGIC_LEN);
#define PUT_(f) put(&o, &h.f, sizeof h.f);
    HEADER_FIELDS(PUT_)
#undef PUT_
    count = state_arrays(w, ptr, bytes);
    for (k = 0; k < count; k++)
        put(&o, ptr[k], bytes[k]);
    {
        uint64_t sum = o.hash;
        put(&o, &sum, sizeof sum);
    }
    if (!o.ok || fflush(o.f) != 0)
        err = errno ? errno : EIO;
    if (fclose(o.f) != 0 && !err)
        err = errno ? errno : EIO;
    if (!err && rename(tmp, path) != 0)
        err = errno ? errno : EIO;
    if (err) {
        remove(tmp);
        return sph__world_fail(w, SPH_ERROR_IO, "%s: cannot write: %s",
                               path, strerror(err));
    }
    return SPH_OK;
}

/* ---- reading ----------------------------------------------------------- */

typedef struct reader {
    const unsigned char *p, *end;
} reader;

static void take(reader *r, void *out, size_t n)
{
    if (n > 0) /* an empty array may have no block */
        memcpy(out, r->p, n);
    r->p += n;
}

/* x with its four bytes in the other order. */
static int32_t swapped(int32_t x)
{
    uint32_t u = (uint32_t)x;
    return (int32_t)((u >> 24) | ((u >> 8) & 0xff00u) |
                     ((u & 0xff00u) << 8) | (u << 24));
}

/* Checks the file's header against the world's; SPH_OK when they match. */
static int32_t check_header(sph_world *w, const char *path, const header *f,
                            size_t size)
{
    header h;
    size_t whole;
    world_header(w, &h);
    if (f->real_size != h.real_size && swapped(f->real_size) == h.real_size)
        return sph__world_fail(w, SPH_ERROR_VALUE,
                               "%s: written on a machine of the other byte "
                               "order (a checkpoint is for the machine and "
                               "build that wrote it)", path);
    if (f->real_size != h.real_size)
        return sph__world_fail(w, SPH_ERROR_VALUE,
                               "%s: written by a libsph of %d-byte reals, "
                               "this one has %d", path, f->real_size,
                               h.real_size);
    if (f->dim != h.dim || f->n != h.n || f->nb != h.nb ||
        f->solver != h.solver || f->nblocks != h.nblocks)
        return sph__world_fail(
            w, SPH_ERROR_VALUE,
            "%s: a %d-D world of %d fluid and %d boundary particles (%s), "
            "this scene's is %d-D with %d and %d (%s)", path, f->dim, f->n,
            f->nb, f->solver == SPH_SOLVER_IISPH ? "iisph" : "wcsph", h.dim,
            h.n, h.nb, h.solver == SPH_SOLVER_IISPH ? "iisph" : "wcsph");
    if (f->fingerprint != h.fingerprint || f->boundary != h.boundary)
        return sph__world_fail(
            w, SPH_ERROR_VALUE,
            "%s: written by a world whose %s differ from this scene's "
            "(only simulation.end_time, simulation.threads and [output] may "
            "change on a restart)", path,
            f->fingerprint != h.fingerprint
                ? "[simulation], [fluid] or [container] settings"
                : "walls or obstacles");
    whole = header_bytes() + body_bytes(w) + sizeof(uint64_t);
    if (size != whole)
        return sph__world_fail(w, SPH_ERROR_VALUE,
                               "%s: %zu bytes, a whole checkpoint of this "
                               "world has %zu", path, size, whole);
    if (!(f->time >= 0 && isfinite(f->time) && isfinite(f->dt_last)) ||
        f->step < 0)
        return sph__world_fail(w, SPH_ERROR_VALUE,
                               "%s: bad time %g or step %lld", path, f->time,
                               (long long)f->step);
    return SPH_OK;
}

/* Every position inside the fluid's box (as a step leaves them: the grid
** indexes them), every velocity and pressure finite. body: the arrays as
** in the file, x[dim][n], v[dim][n], id[n], press[n] (not aligned: read
** by memcpy). */
static int32_t check_values(sph_world *w, const char *path,
                            const unsigned char *body, int iisph)
{
    const size_t n = (size_t)w->n, dim = (size_t)w->p.dim;
    const size_t press_at = 2 * dim * n * sizeof(sph_real) +
                            n * sizeof(int32_t);
    size_t a, i;
    for (a = 0; a < 2 * dim + (iisph ? 1 : 0); a++)
        for (i = 0; i < n; i++) {
            sph_real v;
            const unsigned char *at =
                a < 2 * dim ? body + (a * n + i) * sizeof v
                            : body + press_at + i * sizeof v;
            int ok;
            memcpy(&v, at, sizeof v);
            ok = a < dim ? (double)v >= w->p.lo[a] && (double)v <= w->p.hi[a]
                         : isfinite((double)v);
            if (!ok)
                return sph__world_fail(
                    w, SPH_ERROR_VALUE, "%s: %s of slot %zu is %g%s", path,
                    a < dim       ? "a position"
                    : a < 2 * dim ? "a velocity"
                                  : "a pressure",
                    i, (double)v, a < dim ? ", outside the container" : "");
        }
    return SPH_OK;
}

/* Where the array ptr starts among the file's arrays. */
static size_t array_at(const sph_world *w, const void *array)
{
    void *ptr[MAX_ARRAYS];
    size_t bytes[MAX_ARRAYS], at = 0;
    int k, count = state_arrays(w, ptr, bytes);
    for (k = 0; k < count && ptr[k] != array; k++)
        at += bytes[k];
    return at;
}

/* Each floating body's saved state finite, its mass the scene's; each
** rotating one's moments of inertia the scene's, its orientation a unit
** quaternion. body: the arrays as in the file. */
static int32_t check_floats(sph_world *w, const char *path,
                            const unsigned char *body)
{
    int32_t j, a;
    for (j = 0; w->floats && j < w->nbodies; j++) {
        sph_float_body f;
        int ok = 1;
        memcpy(&f, body + array_at(w, w->floats) + (size_t)j * sizeof f,
               sizeof f);
        for (a = 0; a < 3; a++)
            ok &= isfinite(f.d[a]) && isfinite(f.v[a]) && isfinite(f.acc[a]);
        if (!ok || f.mass != w->floats[j].mass)
            return sph__world_fail(w, SPH_ERROR_VALUE,
                                   "%s: body %d's %s", path, j,
                                   ok ? "mass differs from this scene's"
                                      : "state is not finite");
    }
    for (j = 0; w->spins && j < w->nbodies; j++) {
        sph_spin_body f;
        double q2 = 0.0;
        int ok = 1, same = 1;
        memcpy(&f, body + array_at(w, w->spins) + (size_t)j * sizeof f,
               sizeof f);
        for (a = 0; a < 4; a++)
            q2 += f.q[a] * f.q[a];
        for (a = 0; a < 3; a++) {
            ok &= isfinite(f.L[a]) && isfinite(f.omega[a]);
            same &= f.inertia[a] == w->spins[j].inertia[a];
        }
        ok &= fabs(q2 - 1.0) < 1e-9;
        if (!ok || !same)
            return sph__world_fail(w, SPH_ERROR_VALUE,
                                   "%s: body %d's %s", path, j,
                                   ok ? "moments of inertia differ from "
                                        "this scene's"
                                      : "turn is not finite or not a unit "
                                        "quaternion");
    }
    return SPH_OK;
}

/* The ids must be a permutation of 0 .. n-1 (reads go through them).
** ids: as in the file (not aligned: read by memcpy). */
static int32_t check_ids(sph_world *w, const char *path,
                         const unsigned char *ids)
{
    int32_t i, id, bad = -1;
    int32_t *seen = (int32_t *)sph__calloc(&w->alloc,
                                           (size_t)(w->n > 0 ? w->n : 1),
                                           sizeof *seen);
    if (!seen)
        return sph__world_fail(w, SPH_ERROR_NOMEM, "%s: out of memory",
                               path);
    for (i = 0; i < w->n && bad < 0; i++) {
        memcpy(&id, ids + (size_t)i * sizeof id, sizeof id);
        if (id < 0 || id >= w->n || seen[id])
            bad = i;
        else
            seen[id] = 1;
    }
    sph__free(&w->alloc, seen);
    if (bad >= 0)
        return sph__world_fail(w, SPH_ERROR_VALUE,
                               "%s: particle ids are not a permutation "
                               "(slot %d)", path, bad);
    return SPH_OK;
}

int32_t sph_world_restore(sph_world *w, const char *path)
{
    char *text;
    unsigned char *data;
    size_t size = 0, hb = header_bytes();
    header f;
    reader r;
    void *ptr[MAX_ARRAYS];
    size_t bytes[MAX_ARRAYS];
    int32_t rc;
    int k, count;
    uint64_t sum;
    if (!w || !path)
        return SPH_ERROR_ARGUMENT;
    if (w->status != SPH_OK)
        return SPH_ERROR_STATE;
    rc = sph__world_read_file(w, path, &text, &size);
    if (rc != SPH_OK)
        return rc;
    data = (unsigned char *)text;
    r.p = data;
    r.end = data + size;
    if (size < hb + sizeof sum || memcmp(data, MAGIC, MAGIC_LEN) != 0) {
        sph__free(&w->alloc, data);
        return sph__world_fail(w, SPH_ERROR_VALUE,
                               "%s: not a libsph checkpoint (%s)", path,
                               size < hb + sizeof sum ? "too short"
                                                      : "no " MAGIC " mark");
    }
    r.p += MAGIC_LEN;
#define TAKE_(fld) take(&r, &f.fld, sizeof f.fld);
    HEADER_FIELDS(TAKE_)
#undef TAKE_
    rc = check_header(w, path, &f, size);
    if (rc == SPH_OK) {
        memcpy(&sum, r.end - sizeof sum, sizeof sum);
        if (sum != fnv(FNV_START, data, size - sizeof sum))
            rc = sph__world_fail(w, SPH_ERROR_VALUE,
                                 "%s: damaged (its checksum differs)", path);
    }
    if (rc == SPH_OK) /* the ids follow x[dim][n] and v[dim][n] */
        rc = check_ids(w, path, r.p + 2 * (size_t)f.dim * (size_t)f.n *
                                          sizeof(sph_real));
    if (rc == SPH_OK)
        rc = check_values(w, path, r.p, f.solver == SPH_SOLVER_IISPH);
    if (rc == SPH_OK)
        rc = check_floats(w, path, r.p);
    if (rc != SPH_OK) { /* the world is as it was */
        sph__free(&w->alloc, data);
        return rc;
    }
    /* all but the partials, which the binning's density pass would
       overwrite */
    count = state_arrays(w, ptr, bytes);
    for (k = 0; k < count - 1; k++)
        take(&r, ptr[k], bytes[k]);
    w->time = f.time;
    w->step = f.step;
    w->dt_last = f.dt_last;
    w->iterations = f.iterations;
    w->solver_error = f.solver_error;
    /* the saved slots are in the order of the saved grid: binning keeps
       it, and the sums are the saved world's */
    sph__world_rebin(w);
    take(&r, ptr[count - 1], bytes[count - 1]);
    sph__stats_reduce(w);
    memset(&w->timings, 0, sizeof w->timings);
    sph__free(&w->alloc, data);
    return SPH_OK;
}
