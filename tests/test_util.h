/*
** test_util.h - helpers shared by the cmocka tests.
*/
#ifndef SPH_TEST_UTIL_H
#define SPH_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sph.h"

/* Asserts |a - b| <= tol, printing both on failure. */
#define assert_near(a, b, tol)                                               \
    do {                                                                     \
        double a_ = (a), b_ = (b), t_ = (tol);                               \
        if (!(a_ - b_ <= t_ && b_ - a_ <= t_)) {                             \
            print_error("%s = %.12g, expected %.12g +- %.3g\n", #a, a_, b_,  \
                        t_);                                                 \
            fail();                                                          \
        }                                                                    \
    } while (0)

/* The kernel sum of the ideal lattice at h = dx, by hand (report 3.2):
** S = (W(0) + 4 W(1) + 4 W(sqrt2)) h^2 = 5/(14 pi) (8 + 4 (2 - sqrt2)^3)
** = 1.000862 in 2-D. Particle masses are rho0 h^2 / S. */
#define LATTICE_SUM_2D \
    (5.0 / (14.0 * 3.14159265358979323846) * \
     (8.0 + 4.0 * (2.0 - 1.41421356237309505) * (2.0 - 1.41421356237309505) * \
      (2.0 - 1.41421356237309505)))

/* Creates a world from scene text (NULL: the file at path) with
** overrides; fails the test unless it succeeds. */
static inline sph_world *create_world(const char *text, const char *path,
                                      const char *const *sets, int count,
                                      int threads)
{
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    int32_t rc;
    def.scene_text = text;
    def.scene_path = path;
    def.overrides = sets;
    def.override_count = count;
    def.threads = threads;
    rc = sph_world_create(&def, &w);
    if (rc != SPH_OK) {
        print_error("create: %s: %s\n", sph_status_name(rc),
                    sph_world_errmsg(w));
        sph_world_destroy(w);
        fail();
    }
    return w;
}

/* A world of scene text, named test.ini in messages. */
static inline sph_world *make_world(const char *text, const char *const *sets,
                                    int count, int threads)
{
    return create_world(text, "test.ini", sets, count, threads);
}

/* A world of scene text (named test.ini) fails with code and a message
** that contains what. */
static inline void expect_error(const char *text, int32_t code,
                                const char *what)
{
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    def.scene_text = text;
    def.scene_path = "test.ini";
    assert_int_equal(sph_world_create(&def, &w), code);
    if (!strstr(sph_world_errmsg(w), what)) {
        print_error("message '%s' lacks '%s'\n", sph_world_errmsg(w), what);
        fail();
    }
    sph_world_destroy(w);
}

/* A world of the scene file at path. */
static inline sph_world *open_scene(const char *path, const char *const *sets,
                                    int count, int threads)
{
    return create_world(NULL, path, sets, count, threads);
}

/* A whole file in a new NUL-terminated buffer (*len its bytes, if len);
** NULL when it cannot be opened. */
static inline char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = (char *)malloc((size_t)n + 1);
    if (fread(buf, 1, (size_t)n, f) != (size_t)n)
        n = 0;
    buf[n] = '\0';
    fclose(f);
    if (len)
        *len = (size_t)n;
    return buf;
}

/* Reads a fluid field into a new buffer (3 doubles per particle for
** vectors). */
static inline double *read_field(sph_world *w, int32_t kind, int32_t field)
{
    int64_t n = sph_world_count(w, kind);
    int64_t width =
        (field == SPH_FIELD_POSITION || field == SPH_FIELD_VELOCITY) ? 3 : 1;
    double *buf = (double *)malloc((size_t)(n * width + 1) * sizeof *buf);
    assert_non_null(buf);
    assert_int_equal(sph_world_read(w, kind, field, buf, n * width), SPH_OK);
    return buf;
}

static inline uint64_t fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

/* Hash of the whole fluid state (positions, velocities, densities,
** pressures) and of the statistics, bit by bit. */
static inline uint64_t state_hash(sph_world *w)
{
    uint64_t h = 14695981039346656037ULL;
    int64_t n = sph_world_count(w, SPH_FLUID);
    int32_t f;
    sph_stats s;
    for (f = 0; f < 4; f++) {
        double *b = read_field(w, SPH_FLUID, f);
        h = fnv1a(h, b, (size_t)(n * (f < 2 ? 3 : 1)) * sizeof *b);
        free(b);
    }
    assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
    h = fnv1a(h, &s, sizeof s);
    return h;
}

/* The state hash after `steps` steps of a world on `threads` threads. */
static inline uint64_t run_hash(const char *scene, const char *const *sets,
                                int count, int threads, int steps)
{
    sph_world *w = make_world(scene, sets, count, threads);
    uint64_t h;
    int i;
#ifdef _OPENMP
    assert_int_equal(sph_world_threads(w), threads);
#else
    assert_int_equal(sph_world_threads(w), 1); /* make OPENMP=0 */
#endif
    for (i = 0; i < steps; i++)
        assert_int_equal(sph_world_step(w), SPH_OK);
    h = state_hash(w);
    sph_world_destroy(w);
    return h;
}

/* The fluid's energy K + U + e: kinetic and potential (sph_stats) and
** the state equation's internal energy e = sum m (k/rho0) (ln(rho/rho0)
** + rho0/rho - 1), pressure clamped at 0 below rho0, so e = 0 there
** (validation case 4). */
static inline double fluid_energy(sph_world *w)
{
    const int64_t n = sph_world_count(w, SPH_FLUID);
    double *rho = read_field(w, SPH_FLUID, SPH_FIELD_DENSITY), e = 0.0;
    double rho0, k;
    sph_stats s;
    int64_t i;
    assert_int_equal(sph_world_get_number(w, "fluid.density", &rho0),
                     SPH_OK);
    assert_int_equal(sph_world_get_number(w, "fluid.stiffness", &k), SPH_OK);
    assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
    for (i = 0; i < n; i++) {
        double r = rho[i] > rho0 ? rho[i] : rho0;
        e += (s.total_mass / (double)n) * (k / rho0) *
             (log(r / rho0) + rho0 / r - 1.0);
    }
    free(rho);
    return s.kinetic_energy + s.potential_energy + e;
}

/* A floating body's run is the same on 1 and 2 threads (200 steps), and
** across a checkpoint at path saved after 100 steps on 2 threads and
** restored on 1: both go on 100 steps to the same state, body 1 where
** and as turned as the saved world's; d and q get that displacement and
** orientation, for the caller to check that it moved. The file stays
** for the caller's refusals. */
static inline void check_restart(const char *scene, const char *const *sets,
                                 int count, const char *path, double d[3],
                                 double q[4])
{
    sph_world *a, *b;
    double db[3], qb[4];
    int n;
    assert_true(run_hash(scene, sets, count, 1, 200) ==
                run_hash(scene, sets, count, 2, 200));
    a = make_world(scene, sets, count, 2);
    for (n = 0; n < 100; n++)
        assert_int_equal(sph_world_step(a), SPH_OK);
    assert_int_equal(sph_world_save(a, path), SPH_OK);
    b = make_world(scene, sets, count, 1);
    assert_int_equal(sph_world_restore(b, path), SPH_OK);
    for (n = 0; n < 100; n++) {
        assert_int_equal(sph_world_step(a), SPH_OK);
        assert_int_equal(sph_world_step(b), SPH_OK);
    }
    assert_int_equal(sph_world_body_displacement(a, 1, d), SPH_OK);
    assert_int_equal(sph_world_body_displacement(b, 1, db), SPH_OK);
    assert_memory_equal(d, db, 3 * sizeof *d);
    assert_int_equal(sph_world_body_orientation(a, 1, q), SPH_OK);
    assert_int_equal(sph_world_body_orientation(b, 1, qb), SPH_OK);
    assert_memory_equal(q, qb, 4 * sizeof *q);
    assert_true(state_hash(a) == state_hash(b));
    sph_world_destroy(a);
    sph_world_destroy(b);
}

/* The checkpoint at path is refused by the world of scene with sets, as
** a checkpoint of other walls or obstacles; the file stays. */
static inline void check_refused(const char *scene, const char *const *sets,
                                 int count, const char *path)
{
    sph_world *b = make_world(scene, sets, count, 1);
    assert_int_equal(sph_world_restore(b, path), SPH_ERROR_VALUE);
    assert_non_null(strstr(sph_world_errmsg(b), "walls or obstacles"));
    sph_world_destroy(b);
}

/* Bodies 1 and 2 of a 2-D world, boxes of mass m and moment of inertia
** I each: their momentum p, their angular momentum about the origin *L
** (I omega + c x m V each) and their kinetic energy *e; v2 and omega2 get
** body 2's velocity and angular velocity. */
static inline void pair_totals(sph_world *w, double m, double I, double p[2],
                               double *L, double *e, double v2[3],
                               double omega2[3])
{
    int k;
    p[0] = p[1] = *L = *e = 0.0;
    for (k = 1; k <= 2; k++) {
        double lo[3], hi[3], c[2];
        assert_int_equal(sph_world_body_box(w, k, lo, hi), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, k, v2), SPH_OK);
        assert_int_equal(sph_world_body_angular_velocity(w, k, omega2),
                         SPH_OK);
        c[0] = 0.5 * (lo[0] + hi[0]), c[1] = 0.5 * (lo[1] + hi[1]);
        p[0] += m * v2[0], p[1] += m * v2[1];
        *L += I * omega2[2] + m * (c[0] * v2[1] - c[1] * v2[0]);
        *e += 0.5 * m * (v2[0] * v2[0] + v2[1] * v2[1]) +
              0.5 * I * omega2[2] * omega2[2];
    }
}

#endif
