/*
** test_friction.c - Coulomb's friction in the contacts of floating
** obstacles (obstacle.friction): the scene's checks; a box on a slope
** (gravity turned by the slope's angle, in an empty tank) that sticks
** where tan(angle) < mu and slides with the acceleration g (sin - mu cos)
** where it is steeper, against the hand sums of the step, in 2-D and
** 3-D, for a box that turns and one that does not; a tall box that
** friction holds tips over where the slope passes its base, width over
** height, and stays where it does not; a stack that slides as one;
** friction between two boxes keeps their momentum and angular momentum;
** a box dropped spinning is thrown along by the floor and stops; the
** same bits for any thread count and across a checkpoint.
*/
#include "test_util.h"

#include <math.h>
#include <string.h>

#define G 9.81
#define PI 3.14159265358979323846
#define SLOPE (20.0 * PI / 180.0) /* tan = 0.364 */
#define DT 1e-3

/* An empty tank, long down the slope (+x), gravity at SLOPE from -y
** towards the direction (cos phi, 0, sin phi) (3-D; 2-D: +x), one fluid
** particle far down it, and a 4 cm box of 500 kg/m^3 on the floor at
** x = 0.05..0.09 (z = 0.05..0.09 in 3-D) with friction mu. */
static void slope_scene(char *text, size_t size, int dim, double phi,
                        double mu, const char *more)
{
    const double gt = G * sin(SLOPE), gn = G * cos(SLOPE);
    if (dim == 2)
        snprintf(text, size,
                 "[simulation]\ndimension = 2\nspacing = 0.01\n"
                 "time_step = %g\nend_time = 1\ngravity = %.17g %.17g\n"
                 "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
                 "[container]\nmin = 0 0\nmax = 0.6 0.3\n"
                 "[particle]\nposition = 0.595 0.005\n"
                 "[obstacle]\nmin = 0.05 0\nmax = 0.09 0.04\n"
                 "density = 500\nfriction = %.17g\n%s",
                 DT, gt, -gn, mu, more);
    else
        snprintf(text, size,
                 "[simulation]\ndimension = 3\nspacing = 0.01\n"
                 "time_step = %g\nend_time = 1\n"
                 "gravity = %.17g %.17g %.17g\n"
                 "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
                 "[container]\nmin = 0 0 0\nmax = 0.5 0.2 0.4\n"
                 "[particle]\nposition = 0.495 0.005 0.395\n"
                 "[obstacle]\nmin = 0.05 0 0.05\nmax = 0.09 0.04 0.09\n"
                 "density = 500\nfriction = %.17g\n%s",
                 DT, gt * cos(phi), -gn, gt * sin(phi), mu, more);
}

static void test_scene_checks(void **state)
{
    char text[2048];
    (void)state;
    slope_scene(text, sizeof text, 2, 0.0, -0.1, "");
    expect_error(text, SPH_ERROR_RANGE,
                 "test.ini:20: obstacle.friction = -0.1");
    /* friction with nothing floating to touch */
    slope_scene(text, sizeof text, 2, 0.0, 0.5, "");
    *strstr(text, "density = 500") = '#';
    expect_error(text, SPH_ERROR_RANGE,
                 "test.ini:16: obstacle.friction acts only where a "
                 "floating obstacle (obstacle.density > 0) touches");
    /* a fixed shelf may carry it, for the floating box on it */
    slope_scene(text, sizeof text, 2, 0.0, 0.5,
                "[obstacle]\nmin = 0.2 0.1\nmax = 0.3 0.12\nfriction = 1\n");
    sph_world_destroy(make_world(text, NULL, 0, 1));
}

/* Runs the box on the slope for n steps of DT; returns its displacement
** along the slope's direction (cos phi, 0, sin phi), *off its largest
** distance off that line (across it, and from the floor) and *turn its
** largest turn [rad] (2 asin |q_xyz|) over the run. */
static double slide(int dim, double phi, double mu, int rotates, int n,
                    double *off, double *turn)
{
    char text[2048];
    sph_world *w;
    double d[3], q[4], along = 0.0;
    int s;
    slope_scene(text, sizeof text, dim, phi, mu,
                rotates ? "rotates = true\n" : "");
    w = make_world(text, NULL, 0, 1);
    *off = *turn = 0.0;
    for (s = 0; s < n; s++) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
        assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
        along = d[0] * cos(phi) + d[2] * sin(phi);
        *off = fmax(*off, fmax(fabs(d[1]), fabs(d[2] * cos(phi) -
                                               d[0] * sin(phi))));
        *turn = fmax(*turn, 2.0 * asin(fmin(1.0, sqrt(q[1] * q[1] +
                                                      q[2] * q[2] +
                                                      q[3] * q[3]))));
    }
    sph_world_destroy(w);
    return along;
}

/* The slope. The step (floating.c): V += dt g, the box moves by dt V
** into the floor, which stops it (the impulse M dt g cos) and takes up
** to mu times that along the floor, moving it back by dt times what it
** took. Where tan < mu it takes all of it: the box never moves. Else
** after step n it slides at V_n = n dt a, a = g (sin - mu cos), so it has
** gone a dt^2 n (n + 1) / 2 (the continuum's a t^2 / 2 plus a dt t / 2).
** The same for a box that turns: its two (four) corners share the floor's
** impulses (no turn), the friction's torque balanced by the normal
** impulses' difference. Measured after 500 steps: 0.18932047 m at mu =
** 0.2 (and 0.42024101 without friction), at rest at mu = 0.5, in 2-D
** and 3-D, turned < 1e-14 rad, off its line by < 2e-15 m. (Before the
** container's clamp left turning boxes' velocities alone and friction's
** move left the sweeps (contact.c), the turning 3-D box sliding with
** friction yawed by 1.8e-6 rad.) */
static void test_slope(void **state)
{
    const int n = 500;
    int dim, rotates, m;
    (void)state;
    for (dim = 2; dim <= 3; dim++)
        for (rotates = 0; rotates <= 1; rotates++)
            for (m = 0; m < 3; m++) {
                const double mu = m == 0 ? 0.0 : m == 1 ? 0.2 : 0.5;
                const double phi = dim == 3 ? PI / 6.0 : 0.0;
                const double a = G * (sin(SLOPE) - mu * cos(SLOPE));
                const double hand =
                    a > 0.0 ? a * DT * DT * n * (n + 1) / 2.0 : 0.0;
                double off, turn, along;
                along = slide(dim, phi, mu, rotates, n, &off, &turn);
                print_message("%d-D, %s, mu %.1f: %.8f m down the slope "
                              "(hand %.8f), off its line %.1e m, turned "
                              "%.1e rad\n", dim,
                              rotates ? "turning" : "not turning", mu,
                              along, hand, off, turn);
                if (hand == 0.0)
                    assert_true(fabs(along) < 1e-12);
                else
                    assert_near(along, hand, 1e-9 * hand);
                assert_true(off < 1e-12 && turn < 1e-9);
            }
}

/* A box 6 cm tall on the slope, mu = 0.8 (> tan, so it does not slide):
** its weight's line, from the centre along g, meets the floor tan x
** height / 2 down the slope from the base's middle, outside the base
** where tan > width / height. Width 2.1 cm (0.35 < tan = 0.364) tips
** over onto its side, down the slope, and rests there; 2.3 cm (0.383)
** stays upright. Without friction the narrow one slides off down the
** slope and does not tip: nothing acts along the floor to turn it.
** Measured: -90.00 degrees at 1.5 s, 0, and 0 after 0.5 s of sliding. */
static void test_tipping(void **state)
{
    const double widths[3] = {0.071, 0.073, 0.071}, mus[3] = {0.8, 0.8, 0};
    int c;
    (void)state;
    for (c = 0; c < 3; c++) {
        char text[2048], more[128];
        sph_world *w;
        double q[4], roll, d[3];
        snprintf(more, sizeof more, "rotates = true\n");
        slope_scene(text, sizeof text, 2, 0.0, mus[c], more);
        {
            char *max = strstr(text, "max = 0.09 0.04");
            char tail[512];
            snprintf(tail, sizeof tail, "%s", max + strlen("max = 0.09 0.04"));
            snprintf(max, sizeof text - (size_t)(max - text),
                     "max = %.3f 0.06%s", widths[c], tail);
        }
        w = make_world(text, NULL, 0, 1);
        while (sph_world_time(w) < (c < 2 ? 1.5 : 0.5) - 0.5 * DT)
            assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
        roll = 2.0 * atan2(q[3], q[0]);
        print_message("%.1f cm wide, mu %.1f: roll %.2f deg, %.4f m down "
                      "the slope at %.1f s\n", (widths[c] - 0.05) * 100,
                      mus[c], roll * 180 / PI, d[0], sph_world_time(w));
        if (c == 0) /* on its side, down the slope (clockwise) */
            assert_near(roll, -PI / 2, 1e-3);
        else
            assert_true(fabs(roll) < 1e-9);
        if (c == 2) /* slid at g sin for 500 steps: the hand sum above */
            assert_near(d[0], G * sin(SLOPE) * DT * DT * 500 * 501 / 2,
                        1e-9);
        sph_world_destroy(w);
    }
}

/* Two boxes stacked on the slope, the lower one's mu 0.2 (the floor's
** contact takes it), the upper one's 0.5 (theirs takes it): the floor
** carries both and holds them back by 0.2 times both weights, and the
** upper needs only that share of its own weight to keep up, so the two
** slide as one at g (sin - 0.2 cos), the hand sum of test_slope. Boxes
** that turn share their contacts' impulses in the step they happen:
** measured 0.18932047 m after 500 steps, as the lone box. Boxes that do
** not turn pass the upper one's weight on to the lower one through
** their common velocity, so the floor first carries the upper box's
** weight a step late, then halves the lag each step; the floor's
** friction thus misses mu g cos dt of speed in all, and they slide
** mu g cos dt t further: measured 0.19024045 m, the hand sum plus that
** to 2e-6 m. */
static void test_stack(void **state)
{
    const int n = 500;
    const double a = G * (sin(SLOPE) - 0.2 * cos(SLOPE));
    const double hand = a * DT * DT * n * (n + 1) / 2.0;
    int rotates, s;
    (void)state;
    for (rotates = 0; rotates <= 1; rotates++) {
        char text[2048], more[256];
        sph_world *w;
        double lower[3], upper[3];
        snprintf(more, sizeof more,
                 "%s[obstacle]\nmin = 0.05 0.04\nmax = 0.09 0.08\n"
                 "density = 500\nfriction = 0.5\n%s",
                 rotates ? "rotates = true\n" : "",
                 rotates ? "rotates = true\n" : "");
        slope_scene(text, sizeof text, 2, 0.0, 0.2, more);
        w = make_world(text, NULL, 0, 1);
        for (s = 0; s < n; s++)
            assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 1, lower), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 2, upper), SPH_OK);
        print_message("stack, %s: %.8f and %.8f m down the slope (hand "
                      "%.8f)\n", rotates ? "turning" : "not turning",
                      lower[0], upper[0], hand);
        assert_near(upper[0], lower[0], 1e-12);
        if (rotates)
            assert_near(lower[0], hand, 1e-9 * hand);
        else
            assert_near(lower[0], hand + 0.2 * G * cos(SLOPE) * DT * n * DT,
                        1e-5);
        sph_world_destroy(w);
    }
}

/* The 4 cm box of 2000 kg/m^3 dropped spinning at 3 rad/s onto the
** floor (0.13 m below its foot, gravity straight down) with mu = 2: its
** lowest corner strikes the floor and friction holds it there, so the
** impulse acts at that corner and the box keeps its angular momentum
** about it, L_p = I omega + M (c - p) x V, and goes on pivoting about
** it, corner at rest: omega' = L_p / (I + M |c - p|^2), V' = omega' x
** (c - p). The struck corner lies left of the centre, so the box pivots
** clockwise and moves off to the right, then comes to rest on a face.
** Measured: omega' -11.8426 rad/s and V' (0.3189, -0.1026) m/s, as by
** hand; at rest on a face 0.0114 m to the right (without friction it
** stays at x = 0, test_rotating's landing). */
static void test_sticking_impact(void **state)
{
    const char *const scene =
        "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = 1e-3\n"
        "end_time = 1\ngravity = 0 -9.81\n"
        "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0.01\n"
        "[container]\nmin = 0 0\nmax = 0.2 0.3\n"
        "[particle]\nposition = 0.195 0.005\n"
        "[obstacle]\nmin = 0.08 0.13\nmax = 0.12 0.17\ndensity = 2000\n"
        "rotates = true\nspin = 3\nfriction = 2\n";
    sph_world *w = make_world(scene, NULL, 0, 1);
    double m, I, v0[3], w0[3], v[3], omega[3], lo[3], hi[3], q[4];
    double struck = 0.0;
    (void)state;
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    I = m * (0.04 * 0.04 + 0.04 * 0.04) / 12.0;
    for (;;) { /* free fall until the step whose contact stops it */
        assert_int_equal(sph_world_body_velocity(w, 1, v0), SPH_OK);
        assert_int_equal(sph_world_body_angular_velocity(w, 1, w0), SPH_OK);
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
        if (v[1] != v0[1] - G * DT)
            break;
        assert_true(sph_world_time(w) < 0.3);
    }
    assert_int_equal(sph_world_body_angular_velocity(w, 1, omega), SPH_OK);
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    {
        /* the lowest corner's arm r = p - c, R from q (about z) */
        const double th = 2.0 * atan2(q[3], q[0]);
        double r[2] = {0.0, HUGE_VAL}, lp, wp;
        int c;
        for (c = 0; c < 4; c++) {
            const double x = c & 1 ? 0.02 : -0.02;
            const double y = c & 2 ? 0.02 : -0.02;
            const double rx = cos(th) * x - sin(th) * y;
            const double ry = sin(th) * x + cos(th) * y;
            if (ry < r[1])
                r[0] = rx, r[1] = ry;
        }
        /* (c - p) x M V before the strike: V = v0 + g dt, omega = w0 */
        lp = I * w0[2] + m * (-r[0] * (v0[1] - G * DT) + r[1] * v0[0]);
        wp = lp / (I + m * (r[0] * r[0] + r[1] * r[1]));
        struck = r[0];
        print_message("struck corner at (%.4f, %.4f) m from the centre: "
                      "omega %.4f rad/s (hand %.4f), V (%.4f, %.4f) m/s "
                      "(hand %.4f, %.4f)\n", r[0], r[1], omega[2], wp, v[0],
                      v[1], wp * r[1], -wp * r[0]);
        assert_near(omega[2], wp, 1e-9 * fabs(wp));
        /* V' = omega' z x (c - p) = omega' (r_y, -r_x) */
        assert_near(v[0], wp * r[1], 1e-9 * fabs(wp) * 0.03);
        assert_near(v[1], -wp * r[0], 1e-9 * fabs(wp) * 0.03);
    }
    assert_true(struck < 0.0 && omega[2] < 0.0 && v[0] > 0.0);
    while (sph_world_time(w) < 1.0)
        assert_int_equal(sph_world_step(w), SPH_OK);
    assert_int_equal(sph_world_body_box(w, 1, lo, hi), SPH_OK);
    assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
    assert_int_equal(sph_world_body_angular_velocity(w, 1, omega), SPH_OK);
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    {
        const double roll90 =
            fmod(fabs(2.0 * atan2(q[3], q[0])) + PI / 4, PI / 2) - PI / 4;
        print_message("at rest: centre %.4f m right of where it fell, "
                      "%.3f deg from a face\n",
                      0.5 * (lo[0] + hi[0]) - 0.1, roll90 * 180 / PI);
        assert_true(fabs(roll90) < 0.5 * PI / 180);
    }
    assert_true(0.5 * (lo[0] + hi[0]) > 0.1 + 1e-3);
    assert_near(0.5 * (lo[1] + hi[1]), 0.02, 1e-4);
    assert_true(fabs(v[0]) < 1e-9 && fabs(omega[2]) < 1e-9);
    sph_world_destroy(w);
}

/* Two boxes without gravity, one spinning at 10 rad/s beside the other,
** its corners striking it (test_rotating's two boxes), with mu = 0.5,
** over 0.3 s at the step dt; returns the largest change of their angular
** momentum about the origin over its start, *L0. The friction impulses
** act in equal and opposite pairs at the contact points, so the two keep
** their momentum (0) to rounding, and lose energy; and they would keep
** their angular momentum as the normal impulses do, but for the move by
** dt f / M that keeps static friction from creeping (contact.c), which
** changes it by dt f x (V_k - V_j) a step: of the order of dt. */
static double rubbing_boxes(double dt, double *L0)
{
    char scene[1024];
    sph_world *w;
    double m, I, e0 = HUGE_VAL, worst_p = 0.0, worst_l = 0.0, spun = 0.0;
    int n;
    snprintf(scene, sizeof scene,
             "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = %g\n"
             "end_time = 1\ngravity = 0 0\n"
             "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
             "[container]\nmin = 0 0\nmax = 0.2 0.3\n"
             "[particle]\nposition = 0.195 0.005\n"
             "[obstacle]\nmin = 0.04 0.13\nmax = 0.08 0.17\ndensity = 500\n"
             "rotates = true\nspin = 10\nfriction = 0.5\n"
             "[obstacle]\nmin = 0.085 0.13\nmax = 0.125 0.17\n"
             "density = 500\nrotates = true\n", dt);
    w = make_world(scene, NULL, 0, 1);
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    I = m * (0.04 * 0.04 + 0.04 * 0.04) / 12.0;
    for (n = 0; n <= (int)(0.3 / dt + 0.5); n++) {
        double p[2], L, e, v[3], omega[3];
        if (n > 0)
            assert_int_equal(sph_world_step(w), SPH_OK);
        pair_totals(w, m, I, p, &L, &e, v, omega);
        spun = fmax(spun, fabs(omega[2]));
        if (n == 0)
            *L0 = L;
        worst_p = fmax(worst_p, fmax(fabs(p[0]), fabs(p[1])));
        worst_l = fmax(worst_l, fabs(L - *L0));
        assert_true(e <= e0 * (1.0 + 1e-12));
        e0 = e;
    }
    print_message("two boxes with friction, dt %g s: the struck one spun "
                  "at up to %.3f rad/s; momentum within %.1e kg m/s, "
                  "angular momentum within %.2e of %.1e\n", dt, spun,
                  worst_p, worst_l, *L0);
    assert_true(spun > 0.1); /* they met, and rubbed */
    assert_true(worst_p < 1e-14);
    sph_world_destroy(w);
    return worst_l;
}

/* Measured: momentum within 7e-18; angular momentum within 9.2e-7 of
** 2.1e-3 at dt = 1e-3 s and 3.3e-7 at 5e-4 s (a ratio of 2.8: at least
** first order; without friction test_rotating finds it kept to 1e-18). */
static void test_momentum(void **state)
{
    double L0, coarse, fine;
    (void)state;
    coarse = rubbing_boxes(1e-3, &L0);
    fine = rubbing_boxes(5e-4, &L0);
    assert_true(coarse < 1e-3 * L0);
    assert_true(coarse / fine > 1.6);
}

/* The same bits on 1 and 2 threads, and after a checkpoint: the box
** dropped spinning into a shallow layer of water (two rows) lands on the
** floor within the run; a checkpoint is refused by the scene with
** another mu. */
static void test_threads_and_checkpoint(void **state)
{
    const char *const scene =
        "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = 2e-4\n"
        "adaptive = true\nend_time = 1\ngravity = 0 -9.81\n"
        "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 1e-3\n"
        "[container]\nmin = 0 0\nmax = 0.2 0.3\n"
        "[fluid_block]\nmin = 0 0\nmax = 0.2 0.02\n"
        "[obstacle]\nmin = 0.08 0.025\nmax = 0.12 0.065\ndensity = 2000\n"
        "rotates = true\nspin = 3\nfriction = 0.5\n";
    const char *other[] = {"obstacle.friction=0.4"};
    const char *path = "build/tests/friction.bin";
    double d[3], q[4];
    (void)state;
    check_restart(scene, NULL, 0, path, d, q);
    assert_true(q[3] != 0.0 && d[1] < -0.004); /* it turned and fell */
    check_refused(scene, other, 1, path);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_checks),
        cmocka_unit_test(test_slope),
        cmocka_unit_test(test_tipping),
        cmocka_unit_test(test_stack),
        cmocka_unit_test(test_sticking_impact),
        cmocka_unit_test(test_momentum),
        cmocka_unit_test(test_threads_and_checkpoint),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
