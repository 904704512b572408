/*
** neighbor_grid.c - counting-sort cell lists (report 2.2).
*/
#include "neighbor_grid.h"
#include "sph.h"

#include <math.h>
#include <string.h>

int32_t sph__grid_init(sph_grid *g, int32_t dim, const double lo[3],
                       const double hi[3], double radius,
                       const int32_t periodic[3])
{
    int32_t a;
    double total = 1.0;
    memset(g, 0, sizeof *g);
    g->dim = dim;
    for (a = 0; a < 3; a++) {
        g->n[a] = 1;
        g->cell[a] = radius;
        g->inv_cell[a] = 1.0 / radius;
        if (a >= dim)
            continue;
        g->origin[a] = lo[a];
        if (periodic[a]) {
            double len = hi[a] - lo[a], n = floor(len / radius);
            if (n < 3.0)
                return SPH_ERROR_RANGE;
            if (n > 1e9)
                return SPH_ERROR_TOO_LARGE;
            g->periodic[a] = 1;
            g->period[a] = len;
            g->n[a] = (int32_t)n;
            g->cell[a] = len / n;
            g->inv_cell[a] = n / len;
        } else {
            /* cells cover [lo, hi] with x = hi falling in the last one */
            double n = floor((hi[a] - lo[a]) / radius) + 1.0;
            if (n > 1e9)
                return SPH_ERROR_TOO_LARGE;
            g->n[a] = (int32_t)n;
        }
        total *= g->n[a];
    }
    /* cell_start needs ncells + 1 int32 entries holding counts up to n */
    if (total > (double)SPH_MAX_PARTICLES)
        return SPH_ERROR_TOO_LARGE;
    g->ncells = (int64_t)total;
    return SPH_OK;
}

static int32_t clamp_index(double f, int32_t n)
{
    int32_t c;
    if (!(f >= 0.0)) /* also catches NaN */
        return 0;
    if (f >= (double)n)
        return n - 1;
    c = (int32_t)f;
    return c < n ? c : n - 1;
}

int32_t sph__grid_cell(const sph_grid *g, const sph_real *const x[3],
                       int64_t i)
{
    int32_t a, c[3] = {0, 0, 0};
    for (a = 0; a < g->dim; a++)
        c[a] = clamp_index(floor(((double)x[a][i] - g->origin[a]) *
                                 g->inv_cell[a]),
                           g->n[a]);
    return c[0] + g->n[0] * (c[1] + g->n[1] * c[2]);
}

void sph__grid_keys(const sph_grid *g, int32_t n, const sph_real *const x[3],
                    int32_t *key, int32_t threads)
{
    int32_t i;
    (void)threads;
    SPH_OMP(parallel for num_threads(threads) schedule(static))
    for (i = 0; i < n; i++)
        key[i] = sph__grid_cell(g, x, i);
}

void sph__grid_sort(const sph_grid *g, int32_t n, const int32_t *key,
                    int32_t *cell_start, int32_t *order)
{
    int64_t c, ncells = g->ncells;
    int32_t i;
    /* counts land one cell up, so that the prefix sum gives starts */
    memset(cell_start, 0, (size_t)(ncells + 1) * sizeof *cell_start);
    for (i = 0; i < n; i++)
        cell_start[key[i] + 1]++;
    for (c = 0; c < ncells; c++)
        cell_start[c + 1] += cell_start[c];
    /* scatter in index order keeps the sort stable; it advances each
       start to the next cell's start, which the shift below undoes */
    for (i = 0; i < n; i++)
        order[cell_start[key[i]]++] = i;
    memmove(cell_start + 1, cell_start, (size_t)ncells * sizeof *cell_start);
    cell_start[0] = 0;
}

/* ---- the parallel sort of a grid sorted one step before -------------- */

/* A chunk of the parallel sort: it owns cells [lo, hi) and finds their
** points among the indices [first, last) of the last order. */
typedef struct sort_chunk {
    int64_t lo, hi;
    int32_t first, last;
    int32_t count; /* its points found */
    int32_t base;  /* points in the cells before lo */
} sort_chunk;

/* Work of cells [0, c): a cell costs about a third of a point. */
static int64_t sort_weight(const int32_t *cell_start, int64_t c)
{
    return c + 3 * (int64_t)cell_start[c];
}

/* Cells into chunks of equal work, with each chunk's index window: the
** points whose last cell lay within reach cells of its own (cell_start is
** the last sort's, so cell_start[c] is the first index of cell c then). */
static void sort_chunks(const sph_grid *g, const int32_t *cell_start,
                        int32_t count, sort_chunk *ch)
{
    const int64_t ncells = g->ncells;
    /* a point that moved at most one cell along each axis changed its cell
       index by at most 1 + nx (2-D), 1 + nx + nx ny (3-D): cells are
       numbered x fastest */
    const int64_t reach =
        1 + (int64_t)g->n[0] * (1 + (g->dim == 3 ? (int64_t)g->n[1] : 0));
    const int64_t total = sort_weight(cell_start, ncells);
    int32_t k;
    for (k = 0; k < count; k++) {
        /* the first cell whose work before it reaches k / count of all */
        int64_t target = total * k / count;
        int64_t a = 0, b = ncells;
        while (a < b) {
            int64_t m = a + (b - a) / 2;
            if (sort_weight(cell_start, m) < target)
                a = m + 1;
            else
                b = m;
        }
        ch[k].lo = k == 0 ? 0 : a;
        if (k > 0)
            ch[k - 1].hi = ch[k].lo;
    }
    ch[count - 1].hi = ncells;
    for (k = 0; k < count; k++) {
        int64_t lo = ch[k].lo - reach, hi = ch[k].hi + reach;
        ch[k].first = cell_start[lo > 0 ? lo : 0];
        ch[k].last = cell_start[hi < ncells ? hi : ncells];
    }
}

int sph__grid_sort_near(const sph_grid *g, int32_t n, const int32_t *key,
                        int32_t *cell_start, int32_t *order, int32_t threads)
{
    sort_chunk ch[SPH_SORT_CHUNKS];
    int32_t count = threads < SPH_SORT_CHUNKS ? threads : SPH_SORT_CHUNKS;
    int32_t k, found = 0;
    if (count < 2 || cell_start[g->ncells] != n)
        return 0;
    sort_chunks(g, cell_start, count, ch);
    /* counts into cell_start[c] of each chunk's own cells */
    SPH_OMP(parallel for num_threads(threads) schedule(static))
    for (k = 0; k < count; k++) {
        sort_chunk *q = &ch[k];
        int32_t i, m = 0;
        int64_t cc;
        for (cc = q->lo; cc < q->hi; cc++)
            cell_start[cc] = 0;
        for (i = q->first; i < q->last; i++) {
            int64_t ck = key[i];
            if (ck >= q->lo && ck < q->hi) {
                cell_start[ck]++;
                m++;
            }
        }
        q->count = m;
    }
    for (k = 0; k < count; k++) {
        ch[k].base = found;
        found += ch[k].count;
    }
    if (found != n) {
        /* a point moved farther than reach (or across a periodic boundary
           of the slowest axis, y in 2-D, z in 3-D): cell_start no longer
           holds the last sort's starts, the serial sort rebuilds it */
        sph__grid_sort(g, n, key, cell_start, order);
        return 2;
    }
    /* each cell's end, then the points from the last down, each cell's
       end moving down to its start: stable, with the starts in place */
    SPH_OMP(parallel for num_threads(threads) schedule(static))
    for (k = 0; k < count; k++) {
        const sort_chunk *q = &ch[k];
        int32_t i, run = q->base;
        int64_t cc;
        for (cc = q->lo; cc < q->hi; cc++) {
            run += cell_start[cc];
            cell_start[cc] = run;
        }
        for (i = q->last - 1; i >= q->first; i--) {
            int64_t ck = key[i];
            if (ck >= q->lo && ck < q->hi)
                order[--cell_start[ck]] = i;
        }
    }
    cell_start[g->ncells] = n;
    return 1;
}

/* Wraps cell coordinate c on axis a; returns 0 when it is off a
** non-periodic grid. *shift gets the image offset. */
static int wrap(const sph_grid *g, int32_t a, int32_t c, int32_t *out,
                double *shift)
{
    *shift = 0.0;
    if (c >= 0 && c < g->n[a]) {
        *out = c;
        return 1;
    }
    if (!g->periodic[a])
        return 0;
    if (c < 0) {
        *out = c + g->n[a];
        *shift = -g->period[a];
    } else {
        *out = c - g->n[a];
        *shift = g->period[a];
    }
    return 1;
}

static int32_t add_segment(sph_segment *seg, int32_t count,
                           const int32_t *cell_start, int64_t first,
                           int64_t last, double sx, double sy, double sz)
{
    int32_t b = cell_start[first], e = cell_start[last + 1];
    if (b == e)
        return count;
    seg[count].begin = b;
    seg[count].end = e;
    seg[count].shift[0] = (sph_real)sx;
    seg[count].shift[1] = (sph_real)sy;
    seg[count].shift[2] = (sph_real)sz;
    return count + 1;
}

int32_t sph__grid_segments(const sph_grid *g, const int32_t *cell_start,
                           int32_t cell, sph_segment *seg)
{
    int32_t nx = g->n[0], ny = g->n[1];
    int32_t cx = cell % nx, cy = (cell / nx) % ny, cz = cell / (nx * ny);
    int32_t dy, dz, count = 0;
    int32_t zlo = g->dim == 3 ? -1 : 0, zhi = g->dim == 3 ? 1 : 0;

    for (dz = zlo; dz <= zhi; dz++) {
        int32_t z;
        double sz;
        if (!wrap(g, 2, cz + dz, &z, &sz))
            continue;
        for (dy = -1; dy <= 1; dy++) {
            int32_t y;
            double sy;
            int64_t row;
            if (!wrap(g, 1, cy + dy, &y, &sy))
                continue;
            row = (int64_t)nx * (y + (int64_t)ny * z);
            if (!g->periodic[0]) {
                int32_t lo = cx > 0 ? cx - 1 : 0;
                int32_t hi = cx < nx - 1 ? cx + 1 : nx - 1;
                count = add_segment(seg, count, cell_start, row + lo,
                                    row + hi, 0.0, sy, sz);
            } else if (cx == 0) {
                count = add_segment(seg, count, cell_start, row, row + 1,
                                    0.0, sy, sz);
                count = add_segment(seg, count, cell_start, row + nx - 1,
                                    row + nx - 1, -g->period[0], sy, sz);
            } else if (cx == nx - 1) {
                count = add_segment(seg, count, cell_start, row + nx - 2,
                                    row + nx - 1, 0.0, sy, sz);
                count = add_segment(seg, count, cell_start, row, row,
                                    g->period[0], sy, sz);
            } else {
                count = add_segment(seg, count, cell_start, row + cx - 1,
                                    row + cx + 1, 0.0, sy, sz);
            }
        }
    }
    return count;
}
