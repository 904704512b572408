/*
** world.c - the world's life: creation from a scene, the step pipeline,
** and the accessors of sph.h.
**
** One step (report algorithm 2, with the density pass moved to the end so
** that after a step positions, velocities and densities all belong to the
** same time):
**     1. accelerations from the current densities    (wcsph.c)
**     2. time step, fixed or CFL                       (integrate.c)
**        iisph: 1 without pressure, 2, then the pressure solve (iisph.c)
**     3. symplectic Euler, stray particle check        (integrate.c)
**     4. bin and reorder the fluid by cell             (neighbor_grid.c)
**     5. density and pressure                          (wcsph.c)
**        dynamic walls: the boundary particles' too
**     6. statistics, fixed-order reductions            (stats.c)
*/
#define _POSIX_C_SOURCE 200809L

#include "world.h"
#include "boundary.h"
#include "contact.h"
#include "geometry.h"
#include "integrate.h"
#include "kernel.h"
#include "stats.h"
#include "eos.h"
#include "floating.h"
#include "iisph.h"
#include "wcsph.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

sph_world_def sph_default_world_def(void)
{
    sph_world_def def;
    memset(&def, 0, sizeof def);
    return def;
}

int32_t sph__world_fail(sph_world *w, int32_t status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sph__vformat(w->errmsg, sizeof w->errmsg, fmt, ap);
    va_end(ap);
    return status;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int32_t resolve_threads(int32_t asked)
{
#ifdef _OPENMP
    return asked > 0 ? asked : omp_get_max_threads();
#else
    (void)asked;
    return 1;
#endif
}

/* ---- creation ---------------------------------------------------------- */

/* The size of an open file by seeking to its end, or -1 where it cannot
** seek (a pipe); the stream is back at its start. Only a hint: a
** directory's is LONG_MAX on Linux, and a file may grow meanwhile. */
static long size_hint(FILE *f)
{
    long end = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    if (fseek(f, 0, SEEK_SET) != 0)
        end = -1;
    return end;
}

/* Reads path whole, in blocks (so pipes read too, and a directory fails
** at its first read), into a NUL-terminated block of the world's
** allocator; *size its bytes before the NUL. Past the first block the
** size the file had at opening is allocated at once, so a large
** checkpoint takes its size once, not up to 3 times in doublings. */
int32_t sph__world_read_file(sph_world *w, const char *path, char **data,
                             size_t *size)
{
    FILE *f = fopen(path, "rb");
    size_t cap = 4096, len = 0, got;
    long hint;
    char *buf;
    *data = NULL;
    *size = 0;
    if (!f)
        return sph__world_fail(w, SPH_ERROR_IO, "%s: cannot open: %s", path,
                               strerror(errno));
    hint = size_hint(f);
    buf = (char *)sph__alloc(&w->alloc, cap);
    while (buf && (got = fread(buf + len, 1, cap - len - 1, f)) > 0) {
        len += got;
        if (len + 1 == cap) {
            /* hint + 2: room to read the last byte and then see EOF */
            size_t more = hint >= 0 && (size_t)hint / 2 >= cap
                              ? (size_t)hint + 2
                              : cap * 2;
            char *bigger = (char *)sph__alloc(&w->alloc, more);
            if (bigger)
                memcpy(bigger, buf, len);
            sph__free(&w->alloc, buf);
            buf = bigger;
            cap = more;
        }
    }
    if (!buf) {
        fclose(f);
        return sph__world_fail(w, SPH_ERROR_NOMEM,
                               "%s: out of memory at %zu bytes", path, cap);
    }
    if (ferror(f)) {
        int err = errno; /* a directory opens, then fails here: EISDIR */
        fclose(f);
        sph__free(&w->alloc, buf);
        return sph__world_fail(w, SPH_ERROR_IO, "%s: cannot read: %s", path,
                               strerror(err));
    }
    fclose(f);
    buf[len] = '\0';
    *data = buf;
    *size = len;
    return SPH_OK;
}

/* The scene file's text: a file holding a NUL byte is not a scene. */
static int32_t read_scene_file(sph_world *w, const char *path, char **text)
{
    size_t len;
    int32_t rc = sph__world_read_file(w, path, text, &len);
    if (rc == SPH_OK && strlen(*text) != len) {
        sph__free(&w->alloc, *text);
        *text = NULL;
        return sph__world_fail(w, SPH_ERROR_SYNTAX,
                               "%s: contains a NUL byte; not a text file",
                               path);
    }
    return rc;
}

static void derive_params(sph_world *w)
{
    const sph_scene *s = &w->scene;
    sph_params *p = &w->p;
    int32_t a;
    p->dim = s->dimension;
    p->dx = s->spacing;
    p->h = s->smoothing_ratio * s->spacing;
    p->support = 2.0 * p->h;
    p->alpha = s->dimension == 2 ? 5.0 / (14.0 * SPH_PI * p->h * p->h)
                                 : 1.0 / (4.0 * SPH_PI * p->h * p->h * p->h);
    /* The lattice the fluid starts on sums the kernel to S/dx^d, not
       1/dx^d (report 3.1.1: 1.001/h^2), so masses rho0 dx^d would start it
       at S rho0: 0.09 % over rho0 in 2-D, which a stiff state equation
       turns into a pressure near the whole hydrostatic head of a dam break.
       Masses rho0 dx^d / S start it at rest, at rho0. */
    p->lattice_volume = pow(s->spacing, s->dimension) /
                        sph_kernel_lattice_sum(s->dimension,
                                               s->smoothing_ratio);
    p->mass = s->density * p->lattice_volume;
    p->rho0 = s->density;
    p->k = s->stiffness;
    p->gamma = s->exponent;
    p->clamp = s->clamp_negative_pressure;
    p->wall_pressure = s->boundary_pressure == SPH_WALL_MIRRORED ? 2.0 : 1.0;
    p->extrapolated_wall = s->boundary_pressure == SPH_WALL_EXTRAPOLATED;
    p->dynamic_wall =
        s->boundary_pressure == SPH_WALL_DYNAMIC || p->extrapolated_wall;
    p->nu = s->viscosity;
    p->nu_b = s->boundary_viscosity;
    p->visc_scale = s->viscosity_correction
                        ? 1.0 / sph_kernel_shear_lattice_factor(
                                    s->dimension, s->smoothing_ratio)
                        : 1.0;
    p->correction = s->gradient_correction;
    p->dt = s->time_step;
    p->adaptive = s->adaptive;
    p->cfl = s->cfl;
    /* c^2 = dp/drho at rho0 for p = k((rho/rho0)^gamma - 1) */
    p->sound = sqrt(s->exponent * s->stiffness / s->density);
    p->solver = s->solver;
    p->tolerance = s->solver_tolerance;
    p->max_iterations = s->solver_max_iterations;
    p->dshape2_lattice =
        sph_kernel_dshape2_lattice_sum(s->dimension, s->smoothing_ratio);
    if (p->solver == SPH_SOLVER_IISPH) {
        /* no state equation: the force pass gives the non-pressure
           accelerations, and no sound speed bounds the step */
        p->k = 0.0;
        p->sound = 0.0;
    }
    for (a = 0; a < 3; a++) {
        p->gravity[a] = a < s->dimension ? s->gravity[a] : 0.0;
        p->periodic[a] = s->periodic[a];
    }
    sph__geometry_outer_box(s, p->lo, p->hi);
}

/* Bytes a world needs per fluid and per boundary particle. */
static double fluid_bytes(const sph_params *p)
{
    double bytes = (3.0 * p->dim + 4.0) * sizeof(sph_real) +
                   4.0 * sizeof(int32_t) +
                   (double)RED_COUNT * sizeof(double) / SPH_BLOCK;
    if (p->correction)
        bytes += (p->dim == 2 ? 3.0 : 6.0) * sizeof(sph_real);
    if (p->solver == SPH_SOLVER_IISPH)
        bytes += (3.0 + 2.0 * p->dim) * sizeof(sph_real) + sizeof(int64_t) +
                 sph__iisph_pairs_per_particle(p) *
                     (sizeof(int32_t) + p->dim * sizeof(sph_real));
    return bytes;
}

static double boundary_bytes(const sph_params *p)
{
    /* positions, face normal, face offset, depth, volume and id, plus key,
       order and a gather buffer while binning; dynamic walls: the walls'
       share of the density, the density and the pressure term
       (extrapolated walls: the last two) */
    return (2.0 * p->dim + 4.0 +
            (p->extrapolated_wall ? 2.0 : p->dynamic_wall ? 3.0 : 0.0)) *
               sizeof(sph_real) +
           3.0 * sizeof(int32_t);
}

static int64_t memory_limit(const sph_world_def *def)
{
    long pages, page;
    if (def->memory_limit > 0)
        return def->memory_limit;
#ifdef _SC_PHYS_PAGES
    pages = sysconf(_SC_PHYS_PAGES);
    page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0)
        return (int64_t)pages * page;
#else
    (void)pages;
    (void)page;
#endif
    return INT64_MAX;
}

static int32_t check_size(sph_world *w, const sph_world_def *def)
{
    const sph_scene *s = &w->scene;
    double nf, nb, cells = 1, bytes, limit = (double)memory_limit(def);
    int32_t a;
    sph__geometry_bound(s, &nf, &nb);
    for (a = 0; a < s->dimension; a++)
        cells *= floor((w->p.hi[a] - w->p.lo[a]) / w->p.support) + 1.0;
    bytes = nf * fluid_bytes(&w->p) + nb * boundary_bytes(&w->p) +
            2.0 * 4.0 * cells;
    if (nf + nb > (double)SPH_MAX_PARTICLES ||
        cells > (double)SPH_MAX_PARTICLES)
        return sph__world_fail(
            w, SPH_ERROR_TOO_LARGE,
            "%s: simulation.spacing = %g gives %.3g fluid and %.3g boundary "
            "particles in %.3g grid cells; at most %d fit this library's "
            "indices", s->spacing_where, s->spacing, nf, nb, cells,
            SPH_MAX_PARTICLES);
    if (bytes > limit)
        return sph__world_fail(
            w, SPH_ERROR_TOO_LARGE,
            "%s: simulation.spacing = %g gives %.3g fluid and %.3g boundary "
            "particles needing %.3g GiB, more than the %.3g GiB of memory",
            s->spacing_where, s->spacing, nf, nb, bytes / 1073741824.0,
            limit / 1073741824.0);
    return SPH_OK;
}

/* Fluid left out where obstacles cover it (geometry.c): a block they cover
** whole is a mistake in the scene, not a world without that fluid. (The
** scene refuses a single particle inside an obstacle.) */
static int32_t check_buried(sph_world *w)
{
    int32_t i = sph__geometry_buried(&w->scene);
    if (i < 0)
        return SPH_OK;
    return sph__world_fail(w, SPH_ERROR_RANGE,
                           "%s: fluid_block lies inside obstacles: every "
                           "one of its particles would be left out",
                           w->scene.blocks[i].where);
}

static int alloc_reals(sph_world *w, sph_real **arrays, int32_t count,
                       int64_t n)
{
    int32_t a;
    for (a = 0; a < count; a++) {
        arrays[a] = (sph_real *)sph__calloc(&w->alloc, (size_t)n,
                                            sizeof(sph_real));
        if (!arrays[a])
            return 0;
    }
    return 1;
}

static int32_t *alloc_ints(sph_world *w, int64_t n)
{
    return (int32_t *)sph__calloc(&w->alloc, (size_t)n, sizeof(int32_t));
}

static int allocate(sph_world *w, int64_t nf, int64_t nb)
{
    int32_t dim = w->p.dim, ok;
    int64_t cells = w->grid.ncells + 1;
    w->n = (int32_t)nf;
    w->nb = (int32_t)nb;
    w->nblocks = (int32_t)((nf + SPH_BLOCK - 1) / SPH_BLOCK);
    ok = alloc_reals(w, w->x, dim, nf) && alloc_reals(w, w->v, dim, nf) &&
         alloc_reals(w, w->a, dim, nf) && alloc_reals(w, &w->scratch, 1, nf) &&
         alloc_reals(w, &w->rho, 1, nf) &&
         alloc_reals(w, &w->pterm, 1, nf) && alloc_reals(w, &w->vol, 1, nf) &&
         alloc_reals(w, w->bx, dim, nb) && alloc_reals(w, &w->bvol, 1, nb) &&
         alloc_reals(w, w->bn, dim, nb) && alloc_reals(w, &w->bc, 1, nb) &&
         alloc_reals(w, &w->bdepth, 1, nb);
    if (ok && w->p.correction)
        ok = alloc_reals(w, w->corr, dim == 2 ? 3 : 6, nf);
    if (ok && w->p.dynamic_wall)
        ok = alloc_reals(w, &w->bpterm, 1, nb) &&
             alloc_reals(w, &w->brho, 1, nb) &&
             (w->p.extrapolated_wall || alloc_reals(w, &w->brest, 1, nb));
    if (ok && w->p.solver == SPH_SOLVER_IISPH) {
        int64_t pairs =
            (int64_t)ceil(sph__iisph_pairs_per_particle(&w->p) * (double)nf);
        /* compact pairs save 36 % of the memory in 3-D for 4 % more time;
           in 2-D they would save 22 % for 20 % (iisph_dim.h) */
        w->pair_compact = dim == 3 && !w->p.periodic[0] &&
                          !w->p.periodic[1] && !w->p.periodic[2];
        ok = alloc_reals(w, &w->press, 1, nf) &&
             alloc_reals(w, &w->aii, 1, nf) &&
             alloc_reals(w, &w->src, 1, nf) &&
             alloc_reals(w, w->ap, dim, nf) &&
             alloc_reals(w, w->gb, dim, nf) &&
             alloc_reals(w, w->pair_g, sph__iisph_pair_arrays(w), pairs);
        w->pair_start = (int64_t *)sph__calloc(&w->alloc, (size_t)nf + 1,
                                               sizeof(int64_t));
        w->pair_j = alloc_ints(w, pairs);
        w->pair_cap = pairs;
        ok = ok && w->pair_start && w->pair_j;
    }
    if (!ok)
        return 0;
    w->id = alloc_ints(w, nf);
    w->id_next = alloc_ints(w, nf);
    w->key = alloc_ints(w, nf > nb ? nf : nb);
    w->order = alloc_ints(w, nf > nb ? nf : nb);
    w->cell_start = alloc_ints(w, cells);
    w->bcell_start = alloc_ints(w, cells);
    w->bid = alloc_ints(w, nb);
    w->nbodies = w->scene.obstacle_count + 1;
    w->body_start = (int64_t *)sph__calloc(
        &w->alloc, (size_t)w->nbodies + 1, sizeof(int64_t));
    if (sph__floating_any(&w->scene) &&
        !(w->floats = (sph_float_body *)sph__calloc(
              &w->alloc, (size_t)w->nbodies, sizeof *w->floats)))
        return 0;
    if (sph__rotating_any(&w->scene) &&
        !(w->spins = (sph_spin_body *)sph__calloc(
              &w->alloc, (size_t)w->nbodies, sizeof *w->spins)))
        return 0;
    if (w->spins) {
        w->contact_room = sph__contact_room(w);
        if (!(w->contacts = sph__calloc(&w->alloc, (size_t)w->contact_room,
                                        sph__contact_size())))
            return 0;
    }
    if (w->p.extrapolated_wall &&
        !(w->body_ga = (double(*)[3])sph__calloc(
              &w->alloc, (size_t)w->nbodies, sizeof *w->body_ga)))
        return 0;
    w->partial = (double *)sph__calloc(
        &w->alloc, (size_t)(w->nblocks > 0 ? w->nblocks : 1) * RED_COUNT,
        sizeof(double));
    return w->id && w->id_next && w->key && w->order && w->cell_start &&
           w->bcell_start && w->bid && w->body_start && w->partial;
}

/* Gathers array a into the order of w->order through the scratch array,
** which takes the old array's place: one spare array serves all fields. */
static void gather(sph_world *w, sph_real **a)
{
    const int32_t n = w->n, *order = w->order;
    sph_real *src = *a, *dst = w->scratch;
    int32_t i;
    SPH_OMP(parallel for num_threads(w->threads) schedule(static))
    for (i = 0; i < n; i++)
        dst[i] = src[order[i]];
    *a = dst;
    w->scratch = src;
}

/* Bins the fluid by cell and reorders its state to match (step 4). */
static void bin_fluid(sph_world *w)
{
    const int32_t n = w->n, *order = w->order;
    int32_t i, a, *t;
    sph__grid_keys(&w->grid, n, (const sph_real *const *)w->x, w->key,
                   w->threads);
    /* the fluid was sorted by the same grid a step before (or, at the
       start, not at all: the parallel sort declines) */
    if (!sph__grid_sort_near(&w->grid, n, w->key, w->cell_start, w->order,
                             w->threads))
        sph__grid_sort(&w->grid, n, w->key, w->cell_start, w->order);
    for (a = 0; a < w->p.dim; a++) {
        gather(w, &w->x[a]);
        gather(w, &w->v[a]);
    }
    if (w->press) /* iisph: the start value of the next solve */
        gather(w, &w->press);
    SPH_OMP(parallel for num_threads(w->threads) schedule(static))
    for (i = 0; i < n; i++)
        w->id_next[i] = w->id[order[i]];
    t = w->id;
    w->id = w->id_next;
    w->id_next = t;
}

/* The fields the force pass reads from the binned state: densities and
** pressures, the dynamic walls' pressures, the gradient correction. */
static void sum_fields(sph_world *w)
{
    sph__density(w);
    if (w->p.dynamic_wall)
        sph__boundary_pressure(w);
    if (w->p.correction)
        sph__gradient_correction(w);
}

void sph__world_rebin(sph_world *w)
{
    sph__boundary_place(w);
    bin_fluid(w);
    sum_fields(w);
}

static int32_t build(sph_world *w, const sph_world_def *def)
{
    int64_t nf, nb, i;
    int32_t rc;
    derive_params(w);
    rc = check_size(w, def);
    if (rc == SPH_OK)
        rc = check_buried(w);
    if (rc != SPH_OK)
        return rc;
    rc = sph__grid_init(&w->grid, w->p.dim, w->p.lo, w->p.hi, w->p.support,
                        w->p.periodic);
    if (rc != SPH_OK)
        return sph__world_fail(w, rc,
                               "%s: the container is too large for a grid "
                               "of cells of %g m", w->scene.spacing_where,
                               w->p.support);
    sph__geometry_count(&w->scene, &nf, &nb);
    if (!allocate(w, nf, nb))
        return sph__world_fail(w, SPH_ERROR_NOMEM,
                               "%s: out of memory for %lld fluid and %lld "
                               "boundary particles", w->scene.spacing_where,
                               (long long)nf, (long long)nb);
    {
        sph_boundary_out b;
        int32_t a;
        for (a = 0; a < 3; a++) {
            b.x[a] = w->bx[a];
            b.n[a] = w->bn[a];
        }
        b.c = w->bc;
        b.depth = w->bdepth;
        sph__geometry_fill(&w->scene, w->x, w->v, &b);
        sph__geometry_body_starts(&w->scene, w->body_start);
    }
    for (i = 0; i < nf; i++)
        w->id[i] = (int32_t)i;
    sph__floating_init(w);
    if (!sph__boundary_init(w))
        return sph__world_fail(w, SPH_ERROR_NOMEM, "out of memory");
    sph__world_rebin(w);
    /* dt = 0: a measuring pass (a is all zero here), for the initial
       energies, momentum and largest speed */
    sph__integrate(w, 0.0);
    sph__stats_reduce(w);
    return SPH_OK;
}

int32_t sph_world_create(const sph_world_def *def, sph_world **out)
{
    sph_world_def d = def ? *def : sph_default_world_def();
    sph_allocator alloc;
    sph_world *w;
    sph_error err;
    char *text = NULL;
    const char *name;
    int32_t rc;

    if (!out)
        return SPH_ERROR_ARGUMENT;
    *out = NULL;
    sph__allocator_init(&alloc, d.alloc, d.alloc_ud);
    w = (sph_world *)sph__calloc(&alloc, 1, sizeof *w);
    if (!w)
        return SPH_ERROR_NOMEM;
    w->alloc = alloc;
    *out = w;
    w->status = SPH_ERROR_STATE;
    name = d.scene_path ? d.scene_path : "<string>";
    if (d.override_count < 0 || (d.override_count > 0 && !d.overrides) ||
        d.threads < 0) {
        w->status = sph__world_fail(w, SPH_ERROR_ARGUMENT,
                                    "sph_world_create: bad overrides or "
                                    "threads in the definition");
        return w->status;
    }
    if (!d.scene_text && !d.scene_path) {
        w->status = sph__world_fail(w, SPH_ERROR_ARGUMENT,
                                    "sph_world_create: neither scene_text "
                                    "nor scene_path given");
        return w->status;
    }
    if (!d.scene_text) {
        rc = read_scene_file(w, d.scene_path, &text);
        if (rc != SPH_OK)
            return w->status = rc;
    }
    rc = sph__scene_read(&w->scene, &w->alloc, name,
                         d.scene_text ? d.scene_text : text, d.overrides,
                         d.override_count, &err);
    sph__free(&w->alloc, text);
    if (rc != SPH_OK) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s", err.msg);
        return w->status = rc;
    }
    w->threads_asked = d.threads > 0 ? d.threads : w->scene.threads;
    w->threads = resolve_threads(w->threads_asked);
    rc = build(w, &d);
    if (rc != SPH_OK)
        return w->status = rc;
    w->status = SPH_OK;
    w->errmsg[0] = '\0';
    return SPH_OK;
}

void sph_world_destroy(sph_world *w)
{
    sph_allocator alloc;
    int32_t a;
    if (!w)
        return;
    alloc = w->alloc;
    for (a = 0; a < 3; a++) {
        sph__free(&alloc, w->x[a]);
        sph__free(&alloc, w->v[a]);
        sph__free(&alloc, w->a[a]);
        sph__free(&alloc, w->bx[a]);
        sph__free(&alloc, w->bn[a]);
        sph__free(&alloc, w->bv[a]);
        sph__free(&alloc, w->b0x[a]);
        sph__free(&alloc, w->b0n[a]);
        sph__free(&alloc, w->ap[a]);
        sph__free(&alloc, w->gb[a]);
        sph__free(&alloc, w->pair_g[a]);
    }
    sph__free(&alloc, w->pair_start);
    sph__free(&alloc, w->pair_j);
    sph__free(&alloc, w->press);
    sph__free(&alloc, w->aii);
    sph__free(&alloc, w->src);
    sph__free(&alloc, w->scratch);
    sph__free(&alloc, w->rho);
    sph__free(&alloc, w->pterm);
    sph__free(&alloc, w->vol);
    for (a = 0; a < 6; a++)
        sph__free(&alloc, w->corr[a]);
    sph__free(&alloc, w->id);
    sph__free(&alloc, w->id_next);
    sph__free(&alloc, w->key);
    sph__free(&alloc, w->order);
    sph__free(&alloc, w->cell_start);
    sph__free(&alloc, w->bcell_start);
    sph__free(&alloc, w->bvol);
    sph__free(&alloc, w->bc);
    sph__free(&alloc, w->bdepth);
    sph__free(&alloc, w->b0c);
    sph__free(&alloc, w->b0depth);
    sph__free(&alloc, w->bspare);
    sph__free(&alloc, w->bpterm);
    sph__free(&alloc, w->brest);
    sph__free(&alloc, w->brho);
    sph__free(&alloc, w->bid);
    sph__free(&alloc, w->body_start);
    sph__free(&alloc, w->body_ga);
    sph__free(&alloc, w->floats);
    sph__free(&alloc, w->spins);
    sph__free(&alloc, w->contacts);
    sph__free(&alloc, w->partial);
    sph__scene_free(&w->scene, &alloc);
    sph__free(&alloc, w);
}

/* ---- stepping ---------------------------------------------------------- */

#define STRAY_HINT \
    "try a smaller simulation.time_step or simulation.adaptive = true"

static int32_t report_stray(sph_world *w, int32_t bad)
{
    /* the stray particle's slot: ids are a permutation */
    int32_t i, slot = 0;
    const char *what;
    for (i = 0; i < w->n; i++)
        if (w->id[i] == bad) {
            slot = i;
            break;
        }
    what = isfinite((double)w->x[0][slot]) ? "left the container"
                                            : "became NaN or infinite";
    w->status = SPH_ERROR_UNSTABLE;
    if (w->p.dim == 3)
        return sph__world_fail(
            w, SPH_ERROR_UNSTABLE,
            "unstable at step %lld, t = %.9g s: fluid particle %d %s "
            "(position (%g, %g, %g), speed %.4g m/s); " STRAY_HINT,
            (long long)w->step, w->time, bad, what, (double)w->x[0][slot],
            (double)w->x[1][slot], (double)w->x[2][slot],
            w->stats.max_speed);
    return sph__world_fail(
        w, SPH_ERROR_UNSTABLE,
        "unstable at step %lld, t = %.9g s: fluid particle %d %s (position "
        "(%g, %g), speed %.4g m/s); " STRAY_HINT,
        (long long)w->step, w->time, bad, what, (double)w->x[0][slot],
        (double)w->x[1][slot], w->stats.max_speed);
}

/* The adaptive step fell below DT_COLLAPSE of simulation.time_step: the
** bounds no longer let the run reach its end (with an absurd gravity, say,
** the weight's bound alone gave 1e-153 s), so it stops as unstable. */
#define DT_COLLAPSE 1e-9

static int32_t report_collapse(sph_world *w, double dt)
{
    w->status = SPH_ERROR_UNSTABLE;
    return sph__world_fail(
        w, SPH_ERROR_UNSTABLE,
        "unstable at step %lld, t = %.9g s: the time step fell to %.4g s, "
        "under %g of simulation.time_step = %g s (largest speed %.4g m/s, "
        "acceleration %.4g m/s^2, g H %.4g m^2/s^2)",
        (long long)w->step + 1, w->time, dt, DT_COLLAPSE, w->p.dt,
        sqrt(w->v2_max), sqrt(w->a2_max), w->head);
}

int32_t sph_world_step(sph_world *w)
{
    double t0, t1, t2, t3, t4, dt;
    int32_t bad;
    if (!w)
        return SPH_ERROR_ARGUMENT;
    if (w->status != SPH_OK)
        return SPH_ERROR_STATE;
    t0 = now_s();
    sph__forces(w);
    dt = sph__time_step(w);
    if (!(dt >= DT_COLLAPSE * w->p.dt))
        return report_collapse(w, dt); /* nothing moved */
    if (w->p.solver == SPH_SOLVER_IISPH) {
        int32_t rc = sph__iisph_solve(w, dt);
        if (rc != SPH_OK)
            return rc; /* nothing moved; the world stays usable */
    }
    if (w->floats) /* from the forces of this state, as the fluid */
        sph__floating_advance(w, dt);
    t1 = now_s();
    sph__integrate(w, dt);
    w->time += dt;
    w->step++;
    w->dt_last = dt;
    bad = sph__stats_stray(w);
    t2 = now_s();
    if (bad >= 0) {
        sph__stats_reduce(w); /* the state reached, densities of before */
        return report_stray(w, bad);
    }
    sph__boundary_place(w);
    bin_fluid(w);
    t3 = now_s();
    sum_fields(w);
    sph__stats_reduce(w);
    t4 = now_s();
    w->timings.force_s += t1 - t0;
    w->timings.integrate_s += t2 - t1;
    w->timings.neighbor_s += t3 - t2;
    w->timings.density_s += t4 - t3;
    w->timings.steps++;
    return SPH_OK;
}

/* ---- accessors --------------------------------------------------------- */

static int usable(const sph_world *w)
{
    return w && (w->status == SPH_OK || w->status == SPH_ERROR_UNSTABLE);
}

int64_t sph_world_count(const sph_world *w, int32_t kind)
{
    if (!usable(w))
        return 0;
    return kind == SPH_FLUID ? w->n : kind == SPH_BOUNDARY ? w->nb : 0;
}

int32_t sph_world_dimension(const sph_world *w)
{
    return usable(w) ? w->p.dim : 0;
}

double sph_world_time(const sph_world *w) { return usable(w) ? w->time : 0; }

int64_t sph_world_step_count(const sph_world *w)
{
    return usable(w) ? w->step : 0;
}

const char *sph_world_errmsg(const sph_world *w)
{
    return w ? w->errmsg : "out of memory";
}

/* Where a read puts component c of the particle created k-th: doubles
** or floats, stride values apart. */
typedef struct read_target {
    double *d;
    float *f;
    int64_t stride;
} read_target;

static inline void put(const read_target *t, int64_t k, int32_t c, double v)
{
    if (t->d)
        t->d[k * t->stride + c] = v;
    else
        t->f[k * t->stride + c] = (float)v;
}

static int64_t field_width(int32_t field)
{
    return (field == SPH_FIELD_POSITION || field == SPH_FIELD_VELOCITY) ? 3
                                                                        : 1;
}

/* One loop a field, particles in slot order, written in creation order. */
static void read_into(const sph_world *w, int32_t kind, int32_t field,
                      const read_target *t)
{
    const int fluid = kind == SPH_FLUID;
    const int32_t *ids = fluid ? w->id : w->bid, dim = w->p.dim;
    const int64_t n = fluid ? w->n : w->nb;
    int64_t i;
    int32_t a;
    switch (field) {
    case SPH_FIELD_POSITION:
        for (i = 0; i < n; i++)
            for (a = 0; a < 3; a++)
                put(t, ids[i], a,
                    a >= dim ? 0.0 : fluid ? (double)w->x[a][i]
                                           : (double)w->bx[a][i]);
        break;
    case SPH_FIELD_VELOCITY:
        for (i = 0; i < n; i++)
            for (a = 0; a < 3; a++)
                put(t, ids[i], a,
                    a >= dim  ? 0.0
                    : fluid   ? (double)w->v[a][i]
                    : w->bv[0] ? (double)w->bv[a][i]
                               : 0.0);
        break;
    case SPH_FIELD_DENSITY:
        for (i = 0; i < n; i++)
            put(t, ids[i], 0,
                fluid             ? (double)w->rho[i]
                : w->p.dynamic_wall ? (double)w->brho[i]
                                    : w->p.rho0);
        break;
    case SPH_FIELD_PRESSURE:
        for (i = 0; i < n; i++)
            put(t, ids[i], 0,
                !fluid ? (w->p.dynamic_wall
                              ? sph_eos_pressure(&w->p, (double)w->brho[i])
                              : 0.0)
                : w->press ? (double)w->press[i]
                           : sph_eos_pressure(&w->p, (double)w->rho[i]));
        break;
    case SPH_FIELD_VOLUME:
        for (i = 0; i < n; i++)
            put(t, ids[i], 0, fluid ? (double)w->vol[i] : (double)w->bvol[i]);
        break;
    case SPH_FIELD_SPEED:
        for (i = 0; i < n; i++) {
            double v2 = 0.0;
            for (a = 0; a < dim && (fluid || w->bv[0]); a++) {
                double u = fluid ? (double)w->v[a][i] : (double)w->bv[a][i];
                v2 += u * u;
            }
            put(t, ids[i], 0, sqrt(v2));
        }
        break;
    }
}

static int32_t check_read(sph_world *w, int32_t kind, int32_t field,
                          const void *out, int64_t stride, int64_t capacity,
                          const char *fn)
{
    int64_t n, width;
    if (!w)
        return SPH_ERROR_ARGUMENT;
    if (!usable(w))
        return SPH_ERROR_STATE;
    if ((kind != SPH_FLUID && kind != SPH_BOUNDARY) || field < 0 ||
        field >= SPH_FIELD_COUNT_ || !out)
        return sph__world_fail(w, SPH_ERROR_ARGUMENT,
                               "%s: bad kind %d, field %d or NULL buffer", fn,
                               kind, field);
    n = kind == SPH_FLUID ? w->n : w->nb;
    width = field_width(field);
    if (stride < width)
        return sph__world_fail(w, SPH_ERROR_ARGUMENT,
                               "%s: stride %lld below the field's %lld "
                               "values", fn, (long long)stride,
                               (long long)width);
    if (n > 0 && capacity < (n - 1) * stride + width)
        return sph__world_fail(w, SPH_ERROR_ARGUMENT,
                               "%s: buffer of %lld values, %lld needed", fn,
                               (long long)capacity,
                               (long long)((n - 1) * stride + width));
    return SPH_OK;
}

int32_t sph_world_read(sph_world *w, int32_t kind, int32_t field,
                       double *out, int64_t capacity)
{
    read_target t;
    int32_t rc = check_read(w, kind, field, out, field_width(field), capacity,
                            "sph_world_read");
    if (rc != SPH_OK)
        return rc;
    t.d = out;
    t.f = NULL;
    t.stride = field_width(field);
    read_into(w, kind, field, &t);
    return SPH_OK;
}

int32_t sph_world_read_f32(sph_world *w, int32_t kind, int32_t field,
                           float *out, int64_t stride, int64_t capacity)
{
    read_target t;
    int32_t rc = check_read(w, kind, field, out, stride, capacity,
                            "sph_world_read_f32");
    if (rc != SPH_OK)
        return rc;
    t.d = NULL;
    t.f = out;
    t.stride = stride;
    read_into(w, kind, field, &t);
    return SPH_OK;
}

int32_t sph_world_stats(const sph_world *w, sph_stats *out, size_t size)
{
    if (!w || !out)
        return SPH_ERROR_ARGUMENT;
    if (!usable(w))
        return SPH_ERROR_STATE;
    memcpy(out, &w->stats, size < sizeof w->stats ? size : sizeof w->stats);
    return SPH_OK;
}

int32_t sph_world_timings(const sph_world *w, sph_timings *out, size_t size)
{
    if (!w || !out)
        return SPH_ERROR_ARGUMENT;
    if (!usable(w))
        return SPH_ERROR_STATE;
    memcpy(out, &w->timings,
           size < sizeof w->timings ? size : sizeof w->timings);
    return SPH_OK;
}

int32_t sph_world_set_threads(sph_world *w, int32_t threads)
{
    if (!w || threads < 0)
        return w ? sph__world_fail(w, SPH_ERROR_ARGUMENT,
                                   "sph_world_set_threads: %d < 0", threads)
                 : SPH_ERROR_ARGUMENT;
    w->threads_asked = threads;
    w->threads = resolve_threads(threads);
    return SPH_OK;
}

int32_t sph_world_threads(const sph_world *w) { return w ? w->threads : 0; }

int32_t sph_world_get_number(sph_world *w, const char *key, double *out)
{
    if (!w || !out)
        return SPH_ERROR_ARGUMENT;
    if (!usable(w))
        return SPH_ERROR_STATE;
    if (sph__scene_number(&w->scene, key, out) != SPH_OK)
        return sph__world_fail(w, SPH_ERROR_ARGUMENT,
                               "sph_world_get_number: '%s' is not a numeric "
                               "key of a single section", key ? key : "");
    return SPH_OK;
}
