/*
** iisph.c - the IISPH pressure solve (iisph.h): the passes, instantiated
** from iisph_dim.h once per dimension and pair layout (full; compact in
** 3-D), and the Jacobi iteration. The variant is chosen once per pass.
**
** One solve (Ihmsen et al. 2014, its pressure solve and integration):
**     v* = v + dt a_nonpressure
**     the fluid pairs within the support and their grad W (counted, then
**     stored); s_i, a_ii, gb_i from v*; p_i = p_i(t - dt) / 2
**     repeat: a^p from p; p += 0.5 (s - A p) / a_ii, p >= 0
**     until the mean predicted compression <= tolerance (and >= 2 rounds)
**     a = a_nonpressure + a^p
*/
#include "iisph.h"
#include "kernel.h"

#include <math.h>

#define DIM 2
#define PAIRS_COMPACT 0
#include "iisph_dim.h"
#undef PAIRS_COMPACT
#undef DIM
#define DIM 3
#define PAIRS_COMPACT 0
#include "iisph_dim.h"
#undef PAIRS_COMPACT
#define PAIRS_COMPACT 1
#include "iisph_dim.h"
#undef PAIRS_COMPACT
#undef DIM

/* The block functions of the world's dimension and pair layout, chosen
** once per pass: name_full_2d, name_full_3d or name_compact_3d. */
#define VARIANT(w, name)                                                  \
    ((w)->p.dim == 2 ? name##_full_2d                                     \
                     : ((w)->pair_compact ? name##_compact_3d             \
                                          : name##_full_3d))

static void count_pairs(sph_world *w)
{
    int32_t blk, nblocks = w->nblocks;
    if (w->p.dim == 2) {
        SPH_OMP(parallel for num_threads(w->threads) schedule(static))
        for (blk = 0; blk < nblocks; blk++)
            iisph_count_block_2d(w, blk);
    } else {
        SPH_OMP(parallel for num_threads(w->threads) schedule(static))
        for (blk = 0; blk < nblocks; blk++)
            iisph_count_block_3d(w, blk);
    }
}

/* Counts into offsets, and room for them: grows the pair arrays by a
** quarter more than needed when they are too small. */
static int32_t reserve_pairs(sph_world *w)
{
    const int32_t arrays = sph__iisph_pair_arrays(w);
    int64_t i, total;
    int32_t a, ok;
    w->pair_start[0] = 0;
    for (i = 0; i < w->n; i++)
        w->pair_start[i + 1] += w->pair_start[i];
    total = w->pair_start[w->n];
    if (total <= w->pair_cap)
        return SPH_OK;
    sph__free(&w->alloc, w->pair_j);
    for (a = 0; a < arrays; a++)
        sph__free(&w->alloc, w->pair_g[a]);
    w->pair_cap = total + total / 4;
    w->pair_j = (int32_t *)sph__calloc(&w->alloc, (size_t)w->pair_cap,
                                       sizeof(int32_t));
    ok = w->pair_j != NULL;
    for (a = 0; a < arrays; a++) {
        w->pair_g[a] = (sph_real *)sph__calloc(&w->alloc, (size_t)w->pair_cap,
                                               sizeof(sph_real));
        ok = ok && w->pair_g[a];
    }
    if (ok)
        return SPH_OK;
    w->pair_cap = 0;
    return sph__world_fail(w, SPH_ERROR_NOMEM,
                           "step %lld: out of memory for %lld neighbour "
                           "pairs of the implicit solver",
                           (long long)w->step + 1, (long long)total);
}

static void prepare(sph_world *w, double dt)
{
    int32_t blk, nblocks = w->nblocks;
    void (*block)(sph_world *, int32_t, double) =
        VARIANT(w, iisph_prepare_block);
    SPH_OMP(parallel for num_threads(w->threads) schedule(static))
    for (blk = 0; blk < nblocks; blk++)
        block(w, blk, dt);
}

static void pressure_accelerations(sph_world *w, int final)
{
    int32_t blk, nblocks = w->nblocks;
    void (*block)(sph_world *, int32_t, int) =
        VARIANT(w, iisph_pressure_block);
    SPH_OMP(parallel for num_threads(w->threads) schedule(static))
    for (blk = 0; blk < nblocks; blk++)
        block(w, blk, final);
}

/* One Jacobi sweep; returns the mean predicted compression / rho0 of the
** pressures before it, summed over blocks in order. */
static double jacobi(sph_world *w, double dt, double aii_min)
{
    int32_t blk, nblocks = w->nblocks;
    double sum = 0;
    void (*block)(sph_world *, int32_t, double, double) =
        VARIANT(w, iisph_jacobi_block);
    SPH_OMP(parallel for num_threads(w->threads) schedule(static))
    for (blk = 0; blk < nblocks; blk++)
        block(w, blk, dt, aii_min);
    for (blk = 0; blk < nblocks; blk++)
        sum += w->partial[(size_t)blk * RED_COUNT + RED_SOLVER];
    return w->n > 0 ? sum / ((double)w->n * w->p.rho0) : 0.0;
}

int32_t sph__iisph_pair_arrays(const sph_world *w)
{
    return w->pair_compact ? 1 : w->p.dim;
}

double sph__iisph_pairs_per_particle(const sph_params *p)
{
    /* the particles a disc (sphere) of radius 2h holds at spacing dx:
       12.6 (33.5); the lattice has 8 (26) within it at h = dx, a settled
       fluid packs closer (hexagonal: 12 in 2-D) */
    double r = 2.0 * p->h / p->dx;
    return p->dim == 2 ? SPH_PI * r * r : 4.0 / 3.0 * SPH_PI * r * r * r;
}

int32_t sph__iisph_solve(sph_world *w, double dt)
{
    const sph_params *p = &w->p;
    const int32_t n = w->n, dim = p->dim;
    /* a_ii of a particle inside the lattice is about
       -dt^2 m^2 G^2 sum_j (dW/dq/alpha)^2 / rho0^2 (plus a smaller gradient
       term); one a million times smaller has no neighbours to push */
    const double mG = p->mass * p->alpha / p->h;
    const double aii_min = 1e-6 * dt * dt * mG * mG * p->dshape2_lattice /
                           (p->rho0 * p->rho0);
    double err = 0;
    int32_t i, a, it = 0, rc;

    for (a = 0; a < dim; a++) {
        sph_real *restrict vs = w->ap[a];
        const sph_real *restrict v = w->v[a], *restrict acc = w->a[a];
        SPH_OMP(parallel for num_threads(w->threads) schedule(static))
        for (i = 0; i < n; i++)
            vs[i] = v[i] + (sph_real)dt * acc[i];
    }
    count_pairs(w);
    rc = reserve_pairs(w);
    if (rc != SPH_OK)
        return rc;
    prepare(w, dt);
    while (it < p->max_iterations) {
        pressure_accelerations(w, 0);
        err = jacobi(w, dt, aii_min);
        it++;
        if (it >= 2 && err <= p->tolerance)
            break;
    }
    pressure_accelerations(w, 1);
    w->iterations = it;
    w->solver_error = err;
    return SPH_OK;
}
