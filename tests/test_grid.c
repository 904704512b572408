/*
** test_grid.c - the neighbour grid (report 2.2) against brute force: every
** pair closer than the radius is found exactly once, with negative
** coordinates, points on cell edges and periodic axes.
*/
#include "test_util.h"
#include "neighbor_grid.h"

#include <math.h>

#define N_POINTS 1500

typedef struct cloud {
    int dim, n;
    double lo[3], hi[3], radius;
    int32_t periodic[3];
    sph_real *x[3];
} cloud;

static unsigned next(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* Random points in [lo, hi]; every fifth one snapped onto a cell edge. */
static void fill(cloud *c, unsigned seed, double cell)
{
    int i, a;
    for (a = 0; a < 3; a++)
        c->x[a] = (sph_real *)calloc((size_t)c->n, sizeof(sph_real));
    for (i = 0; i < c->n; i++)
        for (a = 0; a < c->dim; a++) {
            double u = next(&seed) / 16777216.0, v;
            v = c->lo[a] + u * (c->hi[a] - c->lo[a]);
            if (i % 5 == 0) /* exactly on a cell boundary */
                v = c->lo[a] + floor((v - c->lo[a]) / cell) * cell;
            if (c->periodic[a] && v >= c->hi[a])
                v = c->lo[a];
            c->x[a][i] = (sph_real)v;
        }
}

/* Minimum-image distance^2 between i and j. */
static double dist2(const cloud *c, int i, int j)
{
    double d2 = 0;
    int a;
    for (a = 0; a < c->dim; a++) {
        double d = (double)c->x[a][i] - (double)c->x[a][j];
        if (c->periodic[a]) {
            double L = c->hi[a] - c->lo[a];
            d -= L * floor(d / L + 0.5);
        }
        d2 += d * d;
    }
    return d2;
}

static void check_cloud(cloud *c)
{
    sph_grid g;
    int32_t *key = malloc((size_t)c->n * sizeof *key);
    int32_t *order = malloc((size_t)c->n * sizeof *order);
    int32_t *start, *hits = calloc((size_t)c->n, sizeof *hits);
    sph_real *sx[3];
    int i, j, a, pairs_grid = 0, pairs_brute = 0;
    double r2 = c->radius * c->radius;

    assert_int_equal(sph__grid_init(&g, c->dim, c->lo, c->hi, c->radius,
                                    c->periodic), 0);
    for (a = 0; a < c->dim; a++)
        assert_true(g.cell[a] >= c->radius);
    start = malloc((size_t)(g.ncells + 1) * sizeof *start);
    sph__grid_keys(&g, c->n, (const sph_real *const *)c->x, key, 2);
    sph__grid_sort(&g, c->n, key, start, order);
    /* the order is a stable permutation sorted by cell */
    for (i = 1; i < c->n; i++) {
        assert_true(key[order[i - 1]] <= key[order[i]]);
        if (key[order[i - 1]] == key[order[i]])
            assert_true(order[i - 1] < order[i]);
    }
    assert_int_equal(start[g.ncells], c->n);
    for (a = 0; a < 3; a++) {
        sx[a] = malloc((size_t)c->n * sizeof(sph_real));
        for (i = 0; i < c->n; i++)
            sx[a][i] = a < c->dim ? c->x[a][order[i]] : 0;
    }
    /* every neighbour of sorted point i found through the segments */
    for (i = 0; i < c->n; i++) {
        sph_segment seg[SPH_MAX_SEGMENTS];
        int32_t s, ns = sph__grid_segments(&g, start,
                                           sph__grid_cell(&g,
                                               (const sph_real *const *)sx, i),
                                           seg);
        memset(hits, 0, (size_t)c->n * sizeof *hits);
        for (s = 0; s < ns; s++)
            for (j = seg[s].begin; j < seg[s].end; j++) {
                double d2 = 0;
                for (a = 0; a < c->dim; a++) {
                    double d = (double)sx[a][i] -
                               ((double)sx[a][j] + (double)seg[s].shift[a]);
                    d2 += d * d;
                }
                if (d2 < r2) {
                    hits[order[j]]++;
                    pairs_grid++;
                }
            }
        for (j = 0; j < c->n; j++) {
            int want = dist2(c, order[i], j) < r2;
            pairs_brute += want;
            if (hits[j] != want) {
                print_error("point %d: neighbour %d found %d times, brute "
                            "force says %d\n", order[i], j, hits[j], want);
                fail();
            }
        }
    }
    assert_int_equal(pairs_grid, pairs_brute);
    assert_true(pairs_brute > c->n); /* the test saw real neighbourhoods */
    for (a = 0; a < 3; a++) {
        free(sx[a]);
        free(c->x[a]);
    }
    free(key);
    free(order);
    free(start);
    free(hits);
}

static void test_grid_2d_negative(void **state)
{
    cloud c = {2, N_POINTS, {-1.3, -0.45, 0}, {0.7, 0.35, 0}, 0.08,
               {0, 0, 0}, {NULL, NULL, NULL}};
    (void)state;
    fill(&c, 7u, c.radius);
    check_cloud(&c);
}

static void test_grid_3d_negative(void **state)
{
    cloud c = {3, N_POINTS, {-0.5, -0.25, -0.4}, {0.1, 0.2, 0.0}, 0.09,
               {0, 0, 0}, {NULL, NULL, NULL}};
    (void)state;
    fill(&c, 11u, c.radius);
    check_cloud(&c);
}

static void test_grid_periodic(void **state)
{
    cloud c2 = {2, N_POINTS, {-0.3, 0.0, 0}, {0.4, 0.5, 0}, 0.07,
                {1, 0, 0}, {NULL, NULL, NULL}};
    cloud c3 = {3, N_POINTS, {0.0, -0.2, 0.0}, {0.3, 0.25, 0.35}, 0.08,
                {1, 0, 1}, {NULL, NULL, NULL}};
    (void)state;
    /* a period that is not a multiple of the radius: cells grow */
    fill(&c2, 3u, 0.7 / floor(0.7 / 0.07));
    check_cloud(&c2);
    fill(&c3, 5u, 0.3 / floor(0.3 / 0.08));
    check_cloud(&c3);
}

/* Sorts c serially, takes its points into that order, moves each by up to
** move cells along each axis (kept in the box) and checks that the
** parallel sort of the moved points gives the serial sort's order and
** starts for several chunk counts; returns what it returned for the
** most chunks (256). */
static int check_sort_near(cloud *c, double move, unsigned seed)
{
    sph_grid g;
    const int32_t threads[] = {2, 3, 8, 300};
    int32_t *key = malloc((size_t)c->n * sizeof *key);
    int32_t *order = malloc((size_t)c->n * sizeof *order);
    int32_t *ref = malloc((size_t)c->n * sizeof *ref);
    int32_t *start, *ref_start, *cs;
    sph_real *sx[3];
    int i, a, t, rc = -1;
    size_t cells;

    assert_int_equal(sph__grid_init(&g, c->dim, c->lo, c->hi, c->radius,
                                    c->periodic), 0);
    cells = (size_t)g.ncells + 1;
    start = malloc(cells * sizeof *start);
    ref_start = malloc(cells * sizeof *start);
    cs = malloc(cells * sizeof *start);
    sph__grid_keys(&g, c->n, (const sph_real *const *)c->x, key, 1);
    sph__grid_sort(&g, c->n, key, start, order);
    for (a = 0; a < 3; a++) {
        sx[a] = calloc((size_t)c->n, sizeof(sph_real));
        for (i = 0; a < c->dim && i < c->n; i++) {
            double v = (double)c->x[a][order[i]] +
                       move * g.cell[a] * (next(&seed) / 8388608.0 - 1.0);
            v = v < c->lo[a] ? c->lo[a] : v > c->hi[a] ? c->hi[a] : v;
            sx[a][i] = (sph_real)v;
        }
    }
    sph__grid_keys(&g, c->n, (const sph_real *const *)sx, key, 1);
    sph__grid_sort(&g, c->n, key, ref_start, ref);
    for (t = 0; t < 4; t++) {
        memcpy(cs, start, cells * sizeof *cs);
        rc = sph__grid_sort_near(&g, c->n, key, cs, order, threads[t]);
        /* within a cell's move every chunk finds its points; farther,
           wide windows may still hold them, the narrow ones do not */
        assert_true(move < 1.0 ? rc == 1 : rc == 1 || rc == 2);
        assert_memory_equal(order, ref, (size_t)c->n * sizeof *ref);
        assert_memory_equal(cs, ref_start, cells * sizeof *cs);
    }
    /* one thread, or starts that do not count the points: declined */
    memcpy(cs, start, cells * sizeof *cs);
    assert_int_equal(sph__grid_sort_near(&g, c->n, key, cs, order, 1), 0);
    cs[g.ncells] = 0;
    assert_int_equal(sph__grid_sort_near(&g, c->n, key, cs, order, 2), 0);
    for (a = 0; a < 3; a++) {
        free(sx[a]);
        free(c->x[a]);
    }
    free(key);
    free(order);
    free(ref);
    free(start);
    free(ref_start);
    free(cs);
    return rc;
}

/* The parallel sort gives the serial one's result: in parallel after
** moves of up to one cell, by the fallback after moves of three. */
static void test_grid_sort_near(void **state)
{
    cloud c2 = {2, N_POINTS, {-1.3, -0.45, 0}, {0.7, 0.35, 0}, 0.04,
                {0, 0, 0}, {NULL, NULL, NULL}};
    cloud c3 = {3, N_POINTS, {-0.5, -0.25, -0.4}, {0.1, 0.2, 0.0}, 0.05,
                {0, 0, 0}, {NULL, NULL, NULL}};
    (void)state;
    fill(&c2, 7u, c2.radius);
    assert_int_equal(check_sort_near(&c2, 0.99, 1u), 1);
    fill(&c2, 7u, c2.radius);
    assert_int_equal(check_sort_near(&c2, 3.0, 2u), 2);
    fill(&c3, 11u, c3.radius);
    assert_int_equal(check_sort_near(&c3, 0.99, 3u), 1);
    fill(&c3, 11u, c3.radius);
    assert_int_equal(check_sort_near(&c3, 3.0, 4u), 2);
}

/* Fewer than 3 cells along a periodic axis would visit a cell twice. */
static void test_grid_periodic_too_short(void **state)
{
    sph_grid g;
    double lo[3] = {0, 0, 0}, hi[3] = {0.25, 1, 0};
    int32_t periodic[3] = {1, 0, 0};
    (void)state;
    assert_int_equal(sph__grid_init(&g, 2, lo, hi, 0.1, periodic),
                     SPH_ERROR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_2d_negative),
        cmocka_unit_test(test_grid_3d_negative),
        cmocka_unit_test(test_grid_periodic),
        cmocka_unit_test(test_grid_periodic_too_short),
        cmocka_unit_test(test_grid_sort_near),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
