/*
** neighbor_grid.h - uniform-grid neighbour search (report 2.2): cells of
** edge >= the support radius, particles binned by a counting sort into one
** contiguous order plus a cell start array (in parallel over ranges of
** cells when the points were sorted so a step before). A particle's
** neighbours lie in the 3^d cells around its own; with cells numbered x
** fastest, the three cells of a row are contiguous, so a neighbourhood is
** a few index ranges ("segments") rather than 9 or 27 cells.
*/
#ifndef SPH_NEIGHBOR_GRID_H
#define SPH_NEIGHBOR_GRID_H

#include "config.h"

/* Most segments of one neighbourhood: 3^(d-1) rows, each split in two
** where a periodic x axis wraps. */
#define SPH_MAX_SEGMENTS 18

typedef struct sph_grid {
    int32_t dim;
    double origin[3];   /* lower corner of cell (0, 0, 0) [m] */
    double cell[3];     /* cell edge per axis, >= radius [m] */
    double inv_cell[3];
    int32_t n[3];       /* cells per axis, 1 on axes >= dim */
    int32_t periodic[3];
    double period[3];   /* domain length on periodic axes [m] */
    int64_t ncells;
} sph_grid;

typedef struct sph_segment {
    int32_t begin, end;  /* particles [begin, end) in binned order */
    sph_real shift[3];   /* periodic image offset to add to x_j */
} sph_segment;

/* Grid over [lo, hi] with cells of at least radius. On a periodic axis the
** cells divide hi - lo exactly (at least 3 of them). Returns SPH_OK, or
** SPH_ERROR_TOO_LARGE when the cell count would not fit memory indices. */
SPH_INTERNAL int32_t sph__grid_init(sph_grid *g, int32_t dim,
                                    const double lo[3], const double hi[3],
                                    double radius, const int32_t periodic[3]);
/* Cell index of point i; points outside the grid go to the nearest cell. */
SPH_INTERNAL int32_t sph__grid_cell(const sph_grid *g,
                                    const sph_real *const x[3], int64_t i);
/* Cell of every point into key (parallel with threads). */
SPH_INTERNAL void sph__grid_keys(const sph_grid *g, int32_t n,
                                 const sph_real *const x[3], int32_t *key,
                                 int32_t threads);
/* Stable counting sort by key: order[k] = the point placed k-th;
** cell_start (ncells + 1 entries) gives each cell's range. */
SPH_INTERNAL void sph__grid_sort(const sph_grid *g, int32_t n,
                                 const int32_t *key, int32_t *cell_start,
                                 int32_t *order);
/* The sort above, in parallel, for points that were sorted by the same
** grid one step before and have moved at most one cell along each axis
** since: cell_start on entry is that sort's. Each of up to threads chunks
** owns a range of cells and collects their points from the index range
** the last order held them in. The result is sph__grid_sort's, for any
** thread count. Returns 1 when sorted so, 2 when a point had moved
** farther and it fell back on sph__grid_sort, 0 (nothing done) for
** threads < 2 or a cell_start that does not count n points. */
#define SPH_SORT_CHUNKS 256
SPH_INTERNAL int sph__grid_sort_near(const sph_grid *g, int32_t n,
                                     const int32_t *key, int32_t *cell_start,
                                     int32_t *order, int32_t threads);
/* The neighbour ranges of cell (from binned cell_start) into seg; returns
** their count. Empty ranges are left out. */
SPH_INTERNAL int32_t sph__grid_segments(const sph_grid *g,
                                        const int32_t *cell_start,
                                        int32_t cell, sph_segment *seg);

#endif /* SPH_NEIGHBOR_GRID_H */
