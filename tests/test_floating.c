/*
** test_floating.c - floating obstacles (obstacle.density): the scene's
** checks; free fall, exact to rounding, and the landing on the floor, in
** 2-D and 3-D; a box that lands on a fixed shelf and one that lands on
** a floating box; momentum of fluid and body together against gravity
** and the container's walls, and their energy without viscosity;
** Archimedes' draft of a box of half the
** water's density, by hand; the same bits for any thread count and
** across a checkpoint.
*/
#include "test_util.h"

#include <math.h>
#include <string.h>

#define G 9.81

/* An empty tank 0.2 m x 0.3 m with a 4 cm box of 500 kg/m^3 whose foot
** is at 0.2 m, and one fluid particle in the far corner, 0.12 m from
** the box's path (the kernel reaches 0.02 m): nothing touches the box
** until the floor. Fixed step 1e-3 s. */
static const char *const DROP =
    "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = 1e-3\n"
    "end_time = 1\ngravity = 0 -9.81\n"
    "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
    "[container]\nmin = 0 0\nmax = 0.2 0.3\n"
    "[particle]\nposition = 0.18 0.005\n"
    "[obstacle]\nmin = 0.02 0.2\nmax = 0.06 0.24\ndensity = 500\n";

static void test_scene_checks(void **state)
{
    const int32_t range = SPH_ERROR_RANGE;
    char text[1024];
    (void)state;
    /* a prescribed motion besides: refused at the obstacle's line */
    snprintf(text, sizeof text, "%svelocity = 0 -0.1\nmove_until = 0.1\n",
             DROP);
    expect_error(text, range, "test.ini:16: obstacle.density: a floating "
                              "obstacle moves by gravity and the fluid's "
                              "force, not by obstacle.velocity");
    snprintf(text, sizeof text, "%samplitude = 0.01 0\nperiod = 1\n", DROP);
    expect_error(text, range, "not by obstacle.amplitude");
    snprintf(text, sizeof text, "%smove_from = 0.5\n", DROP);
    expect_error(text, range, "takes no move_from");
    /* no walls to stop it along x */
    snprintf(text, sizeof text, "%.*smax = 0.2 0.3\nperiodic = x\n%s",
             (int)(strstr(DROP, "max = 0.2 0.3") - DROP), DROP,
             strstr(DROP, "[particle]"));
    expect_error(text, range, "(x is in container.periodic)");
    /* in the walls, where a fixed obstacle may be: refused */
    snprintf(text, sizeof text, "%.*smax = 0.06 0.31\ndensity = 500\n",
             (int)(strstr(DROP, "max = 0.06") - DROP), DROP);
    expect_error(text, range, "reaches outside the container (a floating "
                              "obstacle starts inside it) along y");
    /* overlapping another obstacle, which a fixed one may */
    snprintf(text, sizeof text,
             "%s[obstacle]\nmin = 0.05 0.1\nmax = 0.1 0.21\n", DROP);
    expect_error(text, range, "test.ini:16: obstacle.density: a floating "
                              "obstacle may touch others but not overlap "
                              "them, as it does the obstacle at "
                              "test.ini:20");
    /* touching one is fine */
    snprintf(text, sizeof text,
             "%s[obstacle]\nmin = 0.06 0.1\nmax = 0.1 0.2\n", DROP);
    sph_world_destroy(make_world(text, NULL, 0, 1));
}

/* Symplectic Euler from rest, v_n = -n g dt and y_n = -g dt^2 n (n + 1)
** / 2 (report 2.5), while the box falls clear of everything; then it
** rests on the floor, its foot on the container's inside, at rest. */
static void check_drop(const char *text, int32_t dim)
{
    sph_world *w = make_world(text, NULL, 0, 1);
    double d[3], v[3], m, dt = 1e-3;
    int n;
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    assert_near(m, dim == 2 ? 500 * 0.04 * 0.04 : 500 * 0.04 * 0.04 * 0.04,
                1e-15);
    assert_int_equal(sph_world_body_mass(w, 0, &m), SPH_OK);
    assert_true(m == 0.0);
    for (n = 1; n <= 150; n++) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
        assert_near(v[1], -G * dt * n, 1e-12);
        assert_near(d[1], -G * dt * dt * n * (n + 1) / 2.0, 1e-12);
        assert_true(d[0] == 0.0 && v[0] == 0.0 && d[2] == 0.0);
    }
    /* at 0.15 s it has fallen 0.111 m of its 0.2; by 0.3 s it has
       landed (free fall: 0.2 s) */
    for (; n <= 300; n++)
        assert_int_equal(sph_world_step(w), SPH_OK);
    assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
    assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
    /* each step falls g dt^2 into the floor from rest and is put back */
    assert_near(d[1], -0.2, 1e-12);
    assert_true(v[1] == 0.0);
    sph_world_destroy(w);
}

static void test_free_fall(void **state)
{
    char text[1024];
    (void)state;
    check_drop(DROP, 2);
    /* the same in 3-D, the box 4 cm deep in a tank 0.1 m deep */
    snprintf(text, sizeof text,
             "[simulation]\ndimension = 3\nspacing = 0.01\n"
             "time_step = 1e-3\nend_time = 1\ngravity = 0 -9.81 0\n"
             "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
             "[container]\nmin = 0 0 0\nmax = 0.2 0.3 0.1\n"
             "[particle]\nposition = 0.18 0.005 0.09\n"
             "[obstacle]\nmin = 0.02 0.2 0.03\nmax = 0.06 0.24 0.07\n"
             "density = 500\n");
    check_drop(text, 3);
}

/* A box dropped onto a fixed shelf whose top is at 0.1 m stays on it,
** foot on the shelf's face; one dropped onto a floating box resting on
** the shelf rests on that box. Each step both fall g dt^2 = 1e-5 m from
** rest before the contacts put them back (floating.c), so the stack
** holds to that. */
static void test_stacking(void **state)
{
    char text[1024];
    sph_world *w;
    double d1[3], d2[3], v[3];
    int n;
    (void)state;
    snprintf(text, sizeof text,
             "%s[obstacle]\nmin = 0 0.09\nmax = 0.1 0.1\n"
             "[obstacle]\nmin = 0.02 0.1\nmax = 0.06 0.14\n"
             "density = 2000\n", DROP);
    w = make_world(text, NULL, 0, 1);
    for (n = 0; n < 400; n++)
        assert_int_equal(sph_world_step(w), SPH_OK);
    /* body 1 falls 0.06 m onto body 3 (0.04 m tall), which has sat on the
       shelf (body 2) from the start: foot of 1 at 0.14 m, of 3 at 0.1 */
    assert_int_equal(sph_world_body_displacement(w, 1, d1), SPH_OK);
    assert_int_equal(sph_world_body_displacement(w, 3, d2), SPH_OK);
    assert_near(0.2 + d1[1], 0.14, 2e-5);
    assert_near(0.1 + d2[1], 0.1, 2e-5);
    assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
    assert_near(v[1], 0.0, 2 * G * 1e-3);
    assert_int_equal(sph_world_body_displacement(w, 2, d2), SPH_OK);
    assert_true(d2[0] == 0.0 && d2[1] == 0.0);
    sph_world_destroy(w);
}

/* A tank 0.4 m wide with water 0.15 m deep and a box 0.1 m x 0.06 m of
** 500 kg/m^3 whose foot starts at 0.13 m, 2 cm under the surface; 5 mm
** spacing. */
static const char *const FLOAT =
    "[simulation]\ndimension = 2\nspacing = 0.005\ntime_step = 2e-4\n"
    "adaptive = true\nend_time = 3\ngravity = 0 -9.81\n"
    "[fluid]\ndensity = 1000\nstiffness = 2e5\nviscosity = 1e-3\n"
    "[container]\nmin = 0 0\nmax = 0.4 0.3\nlayers = 3\n"
    "[fluid_block]\nmin = 0 0\nmax = 0.4 0.15\n"
    "[obstacle]\nmin = 0.15 0.13\nmax = 0.25 0.19\ndensity = 500\n";

/* While it floats, the momentum of fluid and box changes only by gravity
** and the container's force: P_{n+1} - P_n = dt ((M_f + M_b) g - F_0,n),
** F_0,n the fluid's force on the container in the state the step starts
** from (sph_world_body_force), the box's share of the boundary force
** being minus the fluid's. Without viscosity, as validation case 4: the
** report's viscosity (2.8) weighs pair ij by m/rho_j and ji by m/rho_i,
** so it keeps momentum only where densities agree (with this scene's
** viscosity the balance misses by 4e-4 of the weight, with the box fixed
** as with it floating). */
static void test_momentum(void **state)
{
    const char *inviscid[] = {"fluid.viscosity=0"};
    sph_world *w = make_world(FLOAT, inviscid, 1, 2);
    sph_stats s;
    double m, v[3], f0[3], p0, worst = 0.0, scale;
    int n;
    (void)state;
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    assert_near(m, 500 * 0.1 * 0.06, 1e-12);
    assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
    scale = (s.total_mass + m) * G;
    for (n = 0; n < 300; n++) {
        assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
        assert_int_equal(sph_world_body_force(w, 0, f0, NULL), SPH_OK);
        p0 = s.momentum[1] + m * v[1];
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
        {
            double dp = s.momentum[1] + m * v[1] - p0;
            double want = s.dt * (-(s.total_mass + m) * G - f0[1]);
            double e = fabs(dp - want) / (scale * s.dt);
            worst = e > worst ? e : worst;
        }
    }
    /* the box moved (in these 0.04 s it sinks with the water, which
       starts at rest density, without pressure) */
    assert_int_equal(sph_world_body_displacement(w, 1, v), SPH_OK);
    assert_true(fabs(v[1]) > 1e-5);
    assert_true(worst < 1e-9); /* measured: 2.9e-14 */
    sph_world_destroy(w);
}

/* The energy of fluid and box together, E = K_f + U_f + e_f + M |V|^2 / 2
** + M g d_y: e_f = sum m (k/rho0) (ln(rho/rho0) + rho0/rho - 1) the
** state equation's internal energy (pressure clamped at 0 below rho0, so
** e = 0 there: validation case 4), d the box's displacement. Without
** viscosity and with the energy-consistent wall pressure (boundary_pressure
** = conservative, case 4) nothing but the step's error changes E, while
** the box and the water trade energy as it sinks with the settling water
** and is lifted again; if the box's force were not minus its share of the
** boundary terms, that trade would not balance. At 10 mm for 1.5 s
** (measured: 0.45 J/m traded, E within 0.0042 J/m, 0.93 %). */
static void test_energy(void **state)
{
    const char *sets[] = {"fluid.viscosity=0", "fluid.boundary_viscosity=0",
                          "fluid.boundary_pressure=conservative",
                          "simulation.spacing=0.01"};
    sph_world *w = make_world(FLOAT, sets, 4, 2);
    double m, v[3], d[3], e0, worst = 0.0, traded = 0.0;
    int n;
    (void)state;
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    e0 = fluid_energy(w);
    for (n = 1; sph_world_time(w) < 1.5; n++) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        if (n % 20 == 0) {
            double eb, de;
            assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
            assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
            eb = 0.5 * m * (v[0] * v[0] + v[1] * v[1]) + m * G * d[1];
            de = fabs(fluid_energy(w) + eb - e0); /* eb = 0 at t = 0 */
            worst = de > worst ? de : worst;
            traded = fabs(eb) > traded ? fabs(eb) : traded;
        }
    }
    print_message("energy traded by the box %.4f J/m, largest change of "
                  "the total %.5f J/m (%.2f %%)\n", traded, worst,
                  100.0 * worst / traded);
    assert_true(traded > 0.2);
    assert_true(worst < 0.02 * traded);
    sph_world_destroy(w);
}

/* Archimedes: at rest the box displaces its own mass, a draft of s =
** rho_b H_b / rho0 = 0.03 m. The water: 80 x 30 lattice points less the
** 20 x 4 inside the box (centres 0.1325 to 0.1475 m), 0.058 m^2 of
** lattice at rho0 (its mass over rho0 is 0.09 % less, validation case 6),
** which hydrostatic pressure compresses by rho0 g H / (2 k) = 0.37 % on
** average; with the 0.1 x 0.03 m^2 the box displaces, the level is H =
** (0.058 (1 - 0.0037) + 0.003) / 0.4 = 0.15197 m, so the foot rests at
** H - s = 0.12197 m, a displacement of -8.04 mm. The box's heave rings
** for seconds (period about 0.5 s, measured); the mean over t = 1.5 to
** 2.5 s, sampled every 0.01 s, is its rest. Measured: foot at 0.12222
** m, 0.25 mm (0.8 % of the draft) high (at 10 mm spacing about 4 %). */
static void test_archimedes(void **state)
{
    sph_world *w = make_world(FLOAT, NULL, 0, 2);
    double d[3], sum = 0.0, t = 1.5, mean, H;
    double area = (80.0 * 30.0 - 20.0 * 4.0) * 0.005 * 0.005;
    int count = 0;
    (void)state;
    assert_near(area, 0.058, 1e-15);
    H = (area * (1.0 - 1000 * G * 0.15 / (2 * 2e5)) + 0.1 * 0.03) / 0.4;
    while (sph_world_time(w) < 1.5)
        assert_int_equal(sph_world_step(w), SPH_OK);
    for (; t < 2.5 + 1e-9; t += 0.01) {
        while (sph_world_time(w) < t)
            assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
        sum += d[1];
        count++;
    }
    mean = sum / count;
    print_message("floating box: foot at %.5f m, by hand %.5f m\n",
                  0.13 + mean, H - 0.03);
    assert_near(0.13 + mean, H - 0.03, 0.02 * 0.03);
    sph_world_destroy(w);
}

/* The same bits on 1 and 2 threads, and after a checkpoint; a
** checkpoint of another density refused. */
static void test_threads_and_checkpoint(void **state)
{
    const char *sets[] = {"simulation.spacing=0.01"};
    const char *path = "build/tests/floating.bin";
    double d[3], q[4];
    (void)state;
    check_restart(FLOAT, sets, 1, path, d, q);
    assert_true(d[1] != 0.0);
    assert_true(q[0] == 1.0 && q[3] == 0.0); /* it does not turn */
    /* a box of another density is another scene: refused, as another
       motion is */
    {
        const char *other[] = {"simulation.spacing=0.01",
                               "obstacle.density=600"};
        check_refused(FLOAT, other, 2, path);
    }
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_checks),
        cmocka_unit_test(test_free_fall),
        cmocka_unit_test(test_stacking),
        cmocka_unit_test(test_momentum),
        cmocka_unit_test(test_energy),
        cmocka_unit_test(test_archimedes),
        cmocka_unit_test(test_threads_and_checkpoint),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
