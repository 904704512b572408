/*
** test_hydrostatic_start.c - fluid_block.hydrostatic: a block that starts
** compressed to its hydrostatic pressure. The rows' places against a
** quadrature of the compression by hand, the pressures the density
** summation then gives against rho0 g d, and the start's quiet against
** the column dropped from rest, whose swing the spring it is predicts.
*/
#include "test_util.h"

#include <math.h>

#define G 9.81
#define RHO0 1000.0

/* A 2-D column 0.1 m wide and 0.2 m high at spacing 0.01 m, k = 2e4 Pa:
** rho0 g H / k = 0.098, a compression of up to 10 % at the floor. */
static const char COLUMN[] =
    "[simulation]\n"
    "dimension = 2\n"
    "spacing = 0.01\n"
    "time_step = 1e-4\n"
    "end_time = 1\n"
    "[fluid]\n"
    "density = 1000\n"
    "stiffness = 2e4\n"
    "viscosity = 1e-3\n"
    "[container]\n"
    "min = 0 0\n"
    "max = 0.1 0.3\n"
    "[fluid_block]\n"
    "min = 0 0\n"
    "max = 0.1 0.2\n"
    "hydrostatic = true\n";

/* The depth a slice of rest depth d takes compressed, by Simpson's rule
** (2000 intervals) over the slices' shrink rho0/rho = (1 + c u)^(-1/gamma)
** of the state equation's inverse at p = rho0 g u, c = rho0 g / k. */
static double depth_by_hand(double d, double c, double gamma)
{
    const int n = 2000;
    double s = 0, du = d / n;
    int i;
    for (i = 0; i <= n; i++) {
        double f = pow(1.0 + c * i * du, -1.0 / gamma);
        s += f * (i == 0 || i == n ? 1 : i % 2 ? 4 : 2);
    }
    return s * du / 3.0;
}

/* Every particle of a column with gravity along `axis` (down: towards
** -axis) at its hand place: the particle created i-th is in row
** j = i / per_row of the rest lattice, (j + 1/2) dx from the block's
** lower face lo (blocks fill x fastest, gravity's axis last); the floor
** side stays; the other coordinates stay on the lattice. */
static void check_rows(sph_world *w, int dim, int axis, int64_t per_row,
                       double lo, double len, double k, double gamma,
                       int down)
{
    int64_t n = sph_world_count(w, SPH_FLUID), i;
    double *x = read_field(w, SPH_FLUID, SPH_FIELD_POSITION);
    double c = RHO0 * G / k, dx = 0.01, full = depth_by_hand(len, c, gamma);
    int a;
    for (i = 0; i < n; i++) {
        double q = x[3 * i + axis], want = NAN;
        double rest = lo + ((double)(i / per_row) + 0.5) * dx;
        if (down)
            want = lo + full - depth_by_hand(lo + len - rest, c, gamma);
        else
            want = lo + len - full + depth_by_hand(rest - lo, c, gamma);
        assert_near(q, want, 1e-9);
        for (a = 0; a < dim; a++) {
            double r = x[3 * i + a] / dx - 0.5;
            if (a != axis)
                assert_near(r, floor(r + 0.5), 1e-9);
        }
    }
    free(x);
}

/* The rows against the quadrature, for gamma = 1 (the report's state
** equation) and 7 (Tait's), gravity down and up, and in 3-D along z. The
** surface comes down by H - ln(1 + c H)/c = 9.35 mm (gamma = 1). */
static void test_rows_by_hand(void **state)
{
    static const char *const tait[] = {"fluid.exponent=7"};
    static const char *const up[] = {"simulation.gravity=0 9.81",
                                     "fluid_block.min=0 0.1",
                                     "fluid_block.max=0.1 0.3"};
    static const char *const three[] = {
        "simulation.dimension=3", "simulation.gravity=0 0 -9.81",
        "container.min=0 0 0",
        "container.max=0.05 0.05 0.3", "fluid_block.min=0 0 0",
        "fluid_block.max=0.05 0.05 0.2"};
    sph_world *w;
    double *x, top = 0;
    int64_t i, n;
    (void)state;
    w = make_world(COLUMN, NULL, 0, 1);
    assert_int_equal(sph_world_count(w, SPH_FLUID), 200);
    check_rows(w, 2, 1, 10, 0.0, 0.2, 2e4, 1.0, 1);
    n = sph_world_count(w, SPH_FLUID);
    x = read_field(w, SPH_FLUID, SPH_FIELD_POSITION);
    for (i = 0; i < n; i++)
        top = fmax(top, x[3 * i + 1]);
    /* the top row, 0.195 m at rest, half a spacing below the surface
       ln(1 + c H)/c = 0.190654 m (the half-slice above it shrinks by
       1.2e-3 of itself) */
    assert_near(top, log1p(0.0981) / 0.4905 - 0.005, 1e-5);
    free(x);
    sph_world_destroy(w);
    w = make_world(COLUMN, tait, 1, 1);
    check_rows(w, 2, 1, 10, 0.0, 0.2, 2e4, 7.0, 1);
    sph_world_destroy(w);
    w = make_world(COLUMN, up, 3, 1);
    check_rows(w, 2, 1, 10, 0.1, 0.2, 2e4, 1.0, 0);
    sph_world_destroy(w);
    w = make_world(COLUMN, three, 6, 1);
    assert_int_equal(sph_world_count(w, SPH_FLUID), 500);
    check_rows(w, 3, 2, 25, 0.0, 0.2, 2e4, 1.0, 1);
    sph_world_destroy(w);
}

/* At creation the density summation of the compressed rows gives the
** hydrostatic pressure rho0 g d, d the rest depth of the row below the
** top (scenes/hydrostatic_2d.ini: 0.005 m, k = 2e5 Pa), within 2 % of
** the floor's, away from the walls (whose particles do not compress:
** beside them the start is short of it, by up to a quarter in the floor
** row); from rest the same column starts at p = 0. */
static void test_initial_pressure(void **state)
{
    static const char *const ratio[][2] = {
        {"fluid_block.hydrostatic=true", "simulation.smoothing_ratio=1"},
        {"fluid_block.hydrostatic=true", "simulation.smoothing_ratio=1.1"},
        {"fluid_block.hydrostatic=false", "simulation.smoothing_ratio=1"}};
    const double dx = 0.005, H = 0.2, floor_p = RHO0 * G * H;
    int r;
    (void)state;
    for (r = 0; r < 3; r++) {
        sph_world *w = open_scene("scenes/hydrostatic_2d.ini", ratio[r], 2, 1);
        int64_t n = sph_world_count(w, SPH_FLUID), i, m = 0;
        double *x = read_field(w, SPH_FLUID, SPH_FIELD_POSITION);
        double *p = read_field(w, SPH_FLUID, SPH_FIELD_PRESSURE);
        double worst = 0;
        for (i = 0; i < n; i++) {
            /* creation order: 20 particles a row, 40 rows */
            double row = (double)(i / 20), col = (double)(i % 20);
            double want = r < 2 ? RHO0 * G * (H - (row + 0.5) * dx) : 0.0;
            if (row < 2 || row > 36 || col < 2 || col > 17)
                continue;
            worst = fmax(worst, fabs(p[i] - want) / floor_p);
            m++;
        }
        print_message("%s, %s: %lld inner particles, worst |p - rho0 g d| "
                      "= %.4f of rho0 g H\n", ratio[r][0], ratio[r][1],
                      (long long)m, worst);
        assert_int_equal(m, 16 * 35);
        assert_true(worst <= (r < 2 ? 0.02 : 1e-9));
        free(x);
        free(p);
        sph_world_destroy(w);
    }
}

/* Dropped from rest the column is a spring released unstretched: it
** swings through its equilibrium with the kinetic energy the compression
** there stores, int p^2/(2k) dV = W (rho0 g)^2 H^3 / (6k) = 0.0642 J/m
** (scenes/hydrostatic_2d.ini, W = 0.1 m, less what the viscosity takes
** in the swing). Started hydrostatic it is at that equilibrium and keeps
** below 1 % of it; its remaining motion is the lattice's repacking near
** the walls and the surface. */
static void test_quiet_start(void **state)
{
    static const char *const start[][1] = {{"fluid_block.hydrostatic=false"},
                                           {"fluid_block.hydrostatic=true"}};
    const double W = 0.1, H = 0.2, k = 2e5;
    const double spring = W * RHO0 * G * RHO0 * G * H * H * H / (6.0 * k);
    double peak[2] = {0, 0};
    int r;
    (void)state;
    for (r = 0; r < 2; r++) {
        sph_world *w = open_scene("scenes/hydrostatic_2d.ini", start[r], 1, 1);
        while (sph_world_time(w) < 0.1) {
            sph_stats s;
            assert_int_equal(sph_world_step(w), SPH_OK);
            sph_world_stats(w, &s, sizeof s);
            peak[r] = fmax(peak[r], s.kinetic_energy);
        }
        sph_world_destroy(w);
    }
    print_message("peak kinetic energy in 0.1 s: from rest %.4g J/m, "
                  "hydrostatic %.4g J/m; spring %.4g J/m\n", peak[0],
                  peak[1], spring);
    assert_true(peak[0] >= 0.6 * spring && peak[0] <= spring);
    assert_true(peak[1] <= 0.01 * spring);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rows_by_hand),
        cmocka_unit_test(test_initial_pressure),
        cmocka_unit_test(test_quiet_start),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
