/*
** test_body_motion.c - obstacles that move (obstacle.velocity from
** obstacle.move_from to obstacle.move_until, obstacle.amplitude and
** obstacle.period, obstacle.ramp): the scene's checks (also a fixed step
** that a body would cross too far), the prescribed path and velocity (a
** translation, one with an oscillation after a rest, one with a ramped
** oscillation), the box a body fills (sph_world_body_box, also across a
** periodic seam), Galilean invariance of the wall friction (2-D and 3-D),
** the
** fluid a plunger displaces (level and lift by hand; a 3-D plunger with
** each solver), and bit-identical results for any thread count. Couette flow under a moving lid is validation case 3
** (tests/validation, and its fast form in test_validation_fast.py).
*/
#include "test_util.h"

#include <math.h>
#include <string.h>

/* A tank 0.2 m wide with water 0.1 m deep and a plunger 0.04 m wide
** whose foot starts at 0.12 m, 2 cm above the water, and sinks at
** 0.2 m/s for 0.3 s, to a foot at y_f = 0.06 m. */
static const char *const PLUNGER =
    "[simulation]\ndimension = 2\nspacing = 0.005\ntime_step = 1e-3\n"
    "adaptive = true\nend_time = 2.5\ngravity = 0 -9.81\n"
    "[fluid]\ndensity = 1000\nstiffness = 2e5\nviscosity = 0.01\n"
    "[container]\nmin = 0 0\nmax = 0.2 0.25\n"
    "[fluid_block]\nmin = 0 0\nmax = 0.2 0.1\n"
    "[obstacle]\nmin = 0.08 0.12\nmax = 0.12 0.22\n"
    "velocity = 0 -0.2\nmove_until = 0.3\n";

static void test_scene_checks(void **state)
{
    char text[1024];
    (void)state;
    /* a velocity without a stop time: the section's line and the key */
    snprintf(text, sizeof text, "%.*s", (int)(strstr(PLUNGER, "move_until") -
                                              PLUNGER), PLUNGER);
    expect_error(text, SPH_ERROR_MISSING,
                 "test.ini:18: obstacle.move_until: needed with "
                 "obstacle.velocity");
    /* sinking for 0.8 s takes the foot to -0.04 m, through the floor's
       walls (2 layers, down to -0.01 m): refused with where it would be */
    snprintf(text, sizeof text, "%.*smove_until = 0.8\n",
             (int)(strstr(PLUNGER, "move_until") - PLUNGER), PLUNGER);
    expect_error(text, SPH_ERROR_RANGE,
                 "obstacle.move_until: at t = 0.8 s the box has moved to "
                 "[-0.04, 0.06] along y, outside the container's walls "
                 "[-0.01, 0.26]");
    /* a stop time before the start: refused */
    snprintf(text, sizeof text, "%smove_from = 0.4\n", PLUNGER);
    expect_error(text, SPH_ERROR_RANGE,
                 "test.ini:18: obstacle.move_until: 0.3 s is not after "
                 "obstacle.move_from, 0.4 s");
    /* an amplitude without a period */
    snprintf(text, sizeof text, "%samplitude = 0.01 0\n", PLUNGER);
    expect_error(text, SPH_ERROR_MISSING,
                 "test.ini:18: obstacle.period: needed with "
                 "obstacle.amplitude");
    /* swinging 0.09 m along x takes the box (0.08 to 0.12) to [-0.01,
       0.21], through both side walls (2 layers, to -0.01 and 0.21 m,
       outside the tolerance): 0.085 m stays inside */
    snprintf(text, sizeof text, "%samplitude = 0.0901 0\nperiod = 1\n",
             PLUNGER);
    expect_error(text, SPH_ERROR_RANGE,
                 "obstacle.amplitude: the box swings over [-0.0101, "
                 "0.2101] along x, outside the container's walls [-0.01, "
                 "0.21]");
    snprintf(text, sizeof text, "%samplitude = 0.085 0\nperiod = 1\n",
             PLUNGER);
    sph_world_destroy(make_world(text, NULL, 0, 1));
    /* a ramp without an oscillation */
    snprintf(text, sizeof text, "%sramp = 0.5\n", PLUNGER);
    expect_error(text, SPH_ERROR_MISSING,
                 "test.ini:18: obstacle.ramp: ramps an oscillation, but "
                 "obstacle.amplitude is 0");
    /* a fixed step of 1 ms and a swing of 1 cm at a period of 10 ms
       with the sinking: up to 0.2 + 0.01 (2 pi / 0.01) = 6.48319 m/s,
       1.29664 spacings of 5 mm a step, over cfl = 0.4: refused, and
       accepted with an adaptive step; the sinking alone is 0.04 */
    snprintf(text, sizeof text, "%samplitude = 0 0.01\nperiod = 0.01\n",
             PLUNGER);
    *strstr(text, "adaptive = true") = '#';
    expect_error(text, SPH_ERROR_RANGE,
                 "test.ini:18: obstacle.amplitude: the box moves at up to "
                 "6.48319 m/s, 1.29664 spacings in a fixed "
                 "simulation.time_step of 0.001 s, more than "
                 "simulation.cfl = 0.4");
    snprintf(text, sizeof text, "%samplitude = 0 0.01\nperiod = 0.01\n",
             PLUNGER);
    sph_world_destroy(make_world(text, NULL, 0, 1));
    /* the ramp's growth adds pi A / (2 T_r): 0.01 pi / 0.02 = 1.5708
       m/s to a swing of 0.01 (2 pi / 0.1) = 0.6283 m/s, 2.3991 m/s in
       all with the sinking, 0.4798 spacings a step: refused; without
       the ramp 0.8283 m/s, 0.1657 spacings, accepted */
    snprintf(text, sizeof text, "%samplitude = 0 0.01\nperiod = 0.1\n"
             "ramp = 0.01\n", PLUNGER);
    *strstr(text, "adaptive = true") = '#';
    expect_error(text, SPH_ERROR_RANGE,
                 "obstacle.amplitude: the box moves at up to 2.39911 m/s, "
                 "0.479823 spacings");
    *strstr(text, "ramp = 0.01") = '#';
    sph_world_destroy(make_world(text, NULL, 0, 1));
    /* a stop time alone moves nothing and is fine */
    snprintf(text, sizeof text, "%.*smove_until = 5\n",
             (int)(strstr(PLUNGER, "velocity") - PLUNGER), PLUNGER);
    sph_world_destroy(make_world(text, NULL, 0, 1));
}

/* The boundary now against the plunger's prescribed displacement dy and
** velocity vy along y (its 8 x 20 particles, created after the walls,
** which stay at x0 and at rest); body 1's velocity, and whether it
** moves now or later. */
static void check_placed(sph_world *w, const double *x0, double dy,
                         double vy, int32_t moving)
{
    const int64_t nb = sph_world_count(w, SPH_BOUNDARY);
    double *x = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION);
    double *v = read_field(w, SPH_BOUNDARY, SPH_FIELD_VELOCITY);
    double u[3];
    int32_t moves = -1;
    int64_t i;
    for (i = 0; i < nb; i++) {
        const int plunger = i >= nb - 160;
        assert_near(x[3 * i], x0[3 * i], 0.0);
        assert_near(x[3 * i + 1], x0[3 * i + 1] + (plunger ? dy : 0.0),
                    1e-15);
        assert_true(v[3 * i] == 0);
        assert_near(v[3 * i + 1], plunger ? vy : 0.0, 1e-14);
    }
    assert_int_equal(sph_world_body_velocity(w, 1, u), SPH_OK);
    assert_near(u[1], vy, 1e-14);
    assert_int_equal(sph_world_body_moves(w, 1, &moves), SPH_OK);
    assert_int_equal(moves, moving);
    free(x);
    free(v);
}

/* Where the plunger's particles are: x0 + u min(t, 0.3 s), read at
** several times against positions at t = 0, with the velocity u before
** the stop and 0 after; the container's walls stay put. */
static void test_path(void **state)
{
    sph_world *w = make_world(PLUNGER, NULL, 0, 2);
    double *x0 = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION);
    double u[3];
    int32_t moves = -1;
    int checks = 0, moved = 0, i;
    (void)state;
    assert_int_equal(sph_world_body_count(w), 2);
    assert_int_equal(sph_world_body_velocity(w, 1, u), SPH_OK);
    assert_true(u[0] == 0 && u[1] == -0.2 && u[2] == 0);
    assert_int_equal(sph_world_body_velocity(w, 0, u), SPH_OK);
    assert_true(u[0] == 0 && u[1] == 0 && u[2] == 0);
    assert_int_equal(sph_world_body_velocity(w, 2, u), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_body_velocity(w, 1, NULL), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_body_moves(w, 0, &moves), SPH_OK);
    assert_int_equal(moves, 0); /* the container */
    assert_int_equal(sph_world_body_moves(w, 2, &moves), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_body_moves(w, 1, NULL), SPH_ERROR_ARGUMENT);
    while (sph_world_time(w) < 0.5) {
        const double t = sph_world_time(w);
        const double dy = -0.2 * (t < 0.3 ? t : 0.3);
        check_placed(w, x0, dy, t < 0.3 ? -0.2 : 0.0, t < 0.3);
        moved += dy != 0;
        checks++;
        for (i = 0; i < 97; i++)
            assert_int_equal(sph_world_step(w), SPH_OK);
    }
    assert_true(checks > 5 && moved > 0);
    free(x0);
    sph_world_destroy(w);
}

/* The box each body fills (sph_world_body_box) against the scene's by
** hand: the container's inside, and the plunger's [0.08, 0.12] x [0.12,
** 0.22] at t = 0, 0.2 m/s x 0.3 s = 0.06 m lower once it has stopped.
** On a periodic x axis a box carried past the seam comes back by the
** period: [0.15, 0.19] moved 0.2 m/s x 0.3 s = 0.06 m is [0.21, 0.25],
** its centre 0.23 beyond the container's 0.2, so [0.01, 0.05]; its
** particles wrap there too. */
static void check_box(sph_world *w, int32_t body, const double lo[3],
                      const double hi[3])
{
    double l[3], h[3];
    int a;
    assert_int_equal(sph_world_body_box(w, body, l, h), SPH_OK);
    for (a = 0; a < 3; a++) {
        assert_near(l[a], lo[a], 1e-15);
        assert_near(h[a], hi[a], 1e-15);
    }
}

static void test_box(void **state)
{
    static const double c_lo[3] = {0, 0, 0}, c_hi[3] = {0.2, 0.25, 0};
    static const double lo0[3] = {0.08, 0.12, 0}, hi0[3] = {0.12, 0.22, 0};
    static const double lo1[3] = {0.08, 0.06, 0}, hi1[3] = {0.12, 0.16, 0};
    static const double w_lo[3] = {0.01, 0.12, 0}, w_hi[3] = {0.05, 0.22, 0};
    char text[1024];
    sph_world *w = make_world(PLUNGER, NULL, 0, 2);
    double l[3], h[3], *x;
    int64_t i, nb;
    (void)state;
    check_box(w, 0, c_lo, c_hi);
    check_box(w, 1, lo0, hi0);
    assert_int_equal(sph_world_body_box(w, 2, l, h), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_body_box(w, 1, NULL, h), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_body_box(w, 1, l, NULL), SPH_ERROR_ARGUMENT);
    assert_non_null(strstr(sph_world_errmsg(w), "sph_world_body_box: hi"));
    while (sph_world_time(w) < 0.35)
        assert_int_equal(sph_world_step(w), SPH_OK);
    check_box(w, 1, lo1, hi1);
    check_box(w, 0, c_lo, c_hi);
    sph_world_destroy(w);

    /* the plunger as a conveyed block on a periodic x axis */
    snprintf(text, sizeof text, "%.*speriodic = x\n%.*s",
             (int)(strstr(PLUNGER, "[fluid_block]") - PLUNGER), PLUNGER,
             (int)(strstr(PLUNGER, "[obstacle]") -
                   strstr(PLUNGER, "[fluid_block]")),
             strstr(PLUNGER, "[fluid_block]"));
    strcat(text, "[obstacle]\nmin = 0.15 0.12\nmax = 0.19 0.22\n"
                 "velocity = 0.2 0\nmove_until = 0.3\n");
    w = make_world(text, NULL, 0, 2);
    while (sph_world_time(w) < 0.35)
        assert_int_equal(sph_world_step(w), SPH_OK);
    check_box(w, 1, w_lo, w_hi);
    nb = sph_world_count(w, SPH_BOUNDARY);
    x = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION);
    for (i = 0; i < nb; i++) /* the block's particles: where the box is */
        if (x[3 * i + 1] > 0.1 && x[3 * i + 1] < 0.24)
            assert_true(x[3 * i] > 0.0099 && x[3 * i] < 0.0501);
    free(x);
    sph_world_destroy(w);
}

/* The plunger rests until t0 = 0.05 s, then sinks at 0.2 m/s until 0.3 s
** and swings along y with amplitude A = 1 cm and period 0.2 s for the
** rest of the run, ramped up over T_r (0: at once): y = y0 - 0.2
** (min(t, 0.3) - t0) + A r sin(omega tau) from t0 on, tau = t - t0,
** r = (1 - cos(pi tau / T_r)) / 2 before T_r and 1 after. */
static double swing_y(double t, double tr)
{
    const double pi = 3.14159265358979323846, t0 = 0.05, tau = t - t0;
    const double r = tau < tr ? 0.5 * (1.0 - cos(pi * tau / tr)) : 1.0;
    return t < t0 ? 0.0
                  : -0.2 * ((t < 0.3 ? t : 0.3) - t0) +
                        0.01 * r * sin(2.0 * pi / 0.2 * tau);
}

/* The path swing_y and its velocity, by the product rule, -0.2 [t < 0.3]
** + A (r' sin(omega tau) + r omega cos(omega tau)), r' = pi sin(pi tau /
** T_r) / (2 T_r) before T_r, else 0; the velocity is itself checked
** against a centred difference of swing_y (to 1e-9 m/s: the difference's
** own error, the third derivative times e^2 / 6, is under 1e-11 at e =
** 1e-7 s, rounding ~ 1e-16 / e). The body moves later while it rests,
** and swings on after 0.3 s. */
static void swing(double tr, const char *text)
{
    const double pi = 3.14159265358979323846, t0 = 0.05;
    const double om = 2.0 * pi / 0.2;
    sph_world *w = make_world(text, NULL, 0, 2);
    double *x0 = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION);
    int checks = 0, before = 0, ramping = 0, i;
    while (sph_world_time(w) < 0.6) {
        const double t = sph_world_time(w), tau = t - t0, e = 1e-7;
        const double r = tau < 0    ? 0.0
                         : tau < tr ? 0.5 * (1.0 - cos(pi * tau / tr))
                                    : 1.0;
        const double dr =
            tau >= 0 && tau < tr ? 0.5 * pi * sin(pi * tau / tr) / tr : 0.0;
        const double vy =
            t < t0 ? 0.0
                   : (t < 0.3 ? -0.2 : 0.0) +
                         0.01 * (dr * sin(om * tau) + r * om * cos(om * tau));
        if (t > t0 + e && fabs(t - 0.3) > e)
            assert_near(vy,
                        (swing_y(t + e, tr) - swing_y(t - e, tr)) / (2 * e),
                        1e-9);
        check_placed(w, x0, swing_y(t, tr), vy, 1);
        before += t < t0;
        ramping += tau > 0 && tau < tr;
        checks++;
        for (i = 0; i < 23; i++)
            assert_int_equal(sph_world_step(w), SPH_OK);
    }
    assert_true(checks > 20 && before > 1 && (tr == 0 || ramping > 5));
    free(x0);
    sph_world_destroy(w);
}

static void test_oscillation(void **state)
{
    char text[1024];
    (void)state;
    snprintf(text, sizeof text, "%smove_from = 0.05\namplitude = 0 0.01\n"
             "period = 0.2\n", PLUNGER);
    swing(0.0, text);
}

/* The swing ramped up over T_r = 0.3 s starts at rest: just after t0 its
** part of the velocity is, to leading order in tau (r ~ (pi tau /
** T_r)^2 / 4, r' ~ pi^2 tau / (2 T_r^2), sin ~ omega tau, cos ~ 1),
** A omega pi^2 tau^2 (1/2 + 1/4) / T_r^2 = 25.8 tau^2 m/s (3e-5 at 1 ms;
** the next terms are (omega tau)^2 ~ 1e-3 of it); unramped it would
** start at A omega = 0.314 m/s. */
static void test_ramp(void **state)
{
    const double pi = 3.14159265358979323846, t0 = 0.05, tr = 0.3;
    char text[1024];
    sph_world *w;
    double u[3], tau, lead;
    (void)state;
    snprintf(text, sizeof text, "%smove_from = 0.05\namplitude = 0 0.01\n"
             "period = 0.2\nramp = 0.3\n", PLUNGER);
    swing(tr, text);
    w = make_world(text, NULL, 0, 1);
    while (sph_world_time(w) < t0 + 1e-3)
        assert_int_equal(sph_world_step(w), SPH_OK);
    assert_true(sph_world_time(w) < t0 + 2e-3);
    assert_int_equal(sph_world_body_velocity(w, 1, u), SPH_OK);
    tau = sph_world_time(w) - t0;
    lead = 0.75 * 0.01 * (2.0 * pi / 0.2) * pi * pi * tau * tau / (tr * tr);
    assert_near(u[1] + 0.2, lead, 0.01 * lead);
    sph_world_destroy(w);
}

/* Galilean invariance: a particle at rest over a slab sliding at U = 0.5
** m/s feels the same friction as a particle moving at -U over a slab at
** rest (only v_i - v_b enters the no-slip term), dragged along U; and the
** sliding slab's force is minus the particle's change of momentum. In
** 2-D along x, in 3-D along z; m the particle's mass (0: the world's). */
static void galilean(const char *base, const char *u, const char *minus_u,
                     const char *at, int axis, double m)
{
    char moving[1024], still[1024];
    sph_world *a, *b;
    int n, c;
    snprintf(moving, sizeof moving, "%svelocity = %s\nmove_until = 0.01\n"
             "[particle]\nposition = %s\n", base, u, at);
    snprintf(still, sizeof still, "%s[particle]\nposition = %s\n"
             "velocity = %s\n", base, at, minus_u);
    a = make_world(moving, NULL, 0, 1);
    b = make_world(still, NULL, 0, 1);
    if (m == 0) {
        sph_stats s;
        sph_world_stats(a, &s, sizeof s);
        m = s.total_mass;
    }
    for (n = 0; n < 5; n++) {
        double va0[3], vb0[3], va1[3], vb1[3], f[3], dt;
        sph_stats s;
        sph_world_read(a, SPH_FLUID, SPH_FIELD_VELOCITY, va0, 3);
        sph_world_read(b, SPH_FLUID, SPH_FIELD_VELOCITY, vb0, 3);
        assert_int_equal(sph_world_body_force(a, 1, f, NULL), SPH_OK);
        assert_int_equal(sph_world_step(a), SPH_OK);
        assert_int_equal(sph_world_step(b), SPH_OK);
        sph_world_stats(a, &s, sizeof s);
        dt = s.dt;
        sph_world_read(a, SPH_FLUID, SPH_FIELD_VELOCITY, va1, 3);
        sph_world_read(b, SPH_FLUID, SPH_FIELD_VELOCITY, vb1, 3);
        assert_true(va1[axis] - va0[axis] > 0); /* dragged along U */
        for (c = 0; c < 3; c++)
            assert_near(va1[c] - va0[c], vb1[c] - vb0[c],
                        1e-9 * fabs(va1[axis] - va0[axis]));
        assert_near(f[axis], -m * (va1[axis] - va0[axis]) / dt,
                    1e-9 * fabs(f[axis]));
    }
    sph_world_destroy(a);
    sph_world_destroy(b);
}

static void test_galilean(void **state)
{
    static const char *const BASE_2D =
        "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = 1e-4\n"
        "end_time = 1\ngravity = 0 0\n"
        "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 1e-3\n"
        "[container]\nmin = 0 0\nmax = 0.4 0.3\n"
        "[obstacle]\nmin = 0.1 0.1\nmax = 0.3 0.13\n";
    static const char *const BASE_3D =
        "[simulation]\ndimension = 3\nspacing = 0.01\ntime_step = 1e-4\n"
        "end_time = 1\ngravity = 0 0 0\n"
        "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 1e-3\n"
        "[container]\nmin = 0 0 0\nmax = 0.2 0.2 0.3\n"
        "[obstacle]\nmin = 0.05 0.05 0.1\nmax = 0.15 0.08 0.2\n";
    (void)state;
    galilean(BASE_2D, "0.5 0", "-0.5 0", "0.2 0.137", 0,
             1000 * 0.01 * 0.01 / LATTICE_SUM_2D);
    galilean(BASE_3D, "0 0 0.5", "0 0 -0.5", "0.1 0.087 0.15", 2, 0);
}

/* In 3-D: a plunger sinking into a tank, with each solver: its particles
** follow the path, no fluid is left inside it, iisph's compression stays
** near its tolerance while it sinks (the wall's velocity in the source),
** and 1 and 2 threads give the same bits. */
static void test_plunger_3d(void **state)
{
    static const char *const TANK =
        "[simulation]\ndimension = 3\nspacing = 0.01\ntime_step = 1e-3\n"
        "adaptive = true\nend_time = 1\ngravity = 0 -9.81 0\n"
        "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0.01\n"
        "[container]\nmin = 0 0 0\nmax = 0.16 0.2 0.16\n"
        "[fluid_block]\nmin = 0 0 0\nmax = 0.16 0.08 0.16\n"
        "[obstacle]\nmin = 0.06 0.1 0.06\nmax = 0.1 0.18 0.1\n"
        "velocity = 0 -0.2 0\nmove_until = 0.25\n";
    static const char *const iisph[] = {"simulation.solver=iisph"};
    int solver;
    (void)state;
    for (solver = 0; solver < 2; solver++) {
        sph_world *w = make_world(TANK, iisph, solver, 2);
        const int64_t nb = sph_world_count(w, SPH_BOUNDARY);
        double *x0 = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION);
        double squeeze = 0, *x, *b;
        int64_t i, n, inside = 0;
        sph_stats s;
        while (sph_world_time(w) < 0.3) {
            assert_int_equal(sph_world_step(w), SPH_OK);
            sph_world_stats(w, &s, sizeof s);
            if (s.max_density_error > squeeze)
                squeeze = s.max_density_error;
        }
        /* the plunger, 4 x 8 x 4 particles created last, 5 cm down */
        b = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION);
        for (i = nb - 128; i < nb; i++)
            assert_near(b[3 * i + 1], x0[3 * i + 1] - 0.05, 1e-12);
        x = read_field(w, SPH_FLUID, SPH_FIELD_POSITION);
        n = sph_world_count(w, SPH_FLUID);
        for (i = 0; i < n; i++)
            inside += x[3 * i] > 0.06 && x[3 * i] < 0.1 &&
                      x[3 * i + 2] > 0.06 && x[3 * i + 2] < 0.1 &&
                      x[3 * i + 1] > 0.05;
        print_message("3-D plunger, %s: largest compression %.5f, %lld "
                      "fluid particles inside\n",
                      solver ? "iisph" : "wcsph", squeeze, (long long)inside);
        assert_int_equal(inside, 0);
        if (solver)
            assert_true(squeeze < 0.002);
        free(x0);
        free(x);
        free(b);
        sph_world_destroy(w);
        assert_true(run_hash(TANK, iisph, solver, 1, 60) ==
                    run_hash(TANK, iisph, solver, 2, 60));
    }
}

/* The plunger, settled after it stops: the water it displaced, (W - w)
** (H' - y_f) + W y_f = W H, stands at H' = y_f + W (H - y_f)/(W - w) =
** 0.11 m, 1 cm above the 0.1 m it started at; the plunger feels rho_c g w
** (H' - y_f) = 19.62 N/m (1 + p_c/k) upwards, p_c = rho0 g (H' - y_f)/2
** at the middle of its wetted height (as test_body_force's Archimedes;
** iisph keeps rho0, p_c/k = 0), and the floor carries the water's weight
** and that. Within 3 % with the state equation (1.008 measured); iisph's
** pressures are noisier (1.031 measured here, 0.956 for case 6's box):
** within 5 %. No fluid particle is left inside the plunger's box. While
** it sinks, iisph's continuity source takes the wall's velocity, so the
** largest compression stays near the solver's tolerance (0.1 % on the
** mean): within 0.2 % (0.0996 % measured; without the wall's velocity
** in the source 0.42 %). */
static void plunger(const char *const *sets, int count, double k,
                    double within)
{
    sph_world *w = make_world(PLUNGER, sets, count, 0);
    const double g = 9.81, yf = 0.06, W = 0.2, wp = 0.04, H = 0.1;
    const double level = yf + W * (H - yf) / (W - wp);
    const double pc = 1000 * g * (level - yf) / 2;
    const double lift = 1000 * g * wp * (level - yf) * (1 + pc / k);
    double plunger[3], floor[3], top = 0, *x, squeeze = 0;
    int64_t i, n, inside = 0;
    sph_stats s;
    while (sph_world_time(w) < 2.5) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        sph_world_stats(w, &s, sizeof s);
        if (s.time < 0.35 && s.max_density_error > squeeze)
            squeeze = s.max_density_error;
    }
    sph_world_stats(w, &s, sizeof s);
    assert_true(s.kinetic_energy < 1e-5 * s.total_mass * g * H);
    assert_int_equal(sph_world_body_force(w, 1, plunger, NULL), SPH_OK);
    assert_int_equal(sph_world_body_force(w, 0, floor, NULL), SPH_OK);
    /* the level: the top particle of the columns beside the walls, half a
       spacing below the surface */
    x = read_field(w, SPH_FLUID, SPH_FIELD_POSITION);
    n = sph_world_count(w, SPH_FLUID);
    for (i = 0; i < n; i++) {
        if (x[3 * i] < 0.01 && x[3 * i + 1] > top)
            top = x[3 * i + 1];
        inside += x[3 * i] > 0.08 && x[3 * i] < 0.12 && x[3 * i + 1] > yf;
    }
    free(x);
    print_message("level %.4f m (hand %.4f), plunger %.3f N/m (hand %.3f, "
                  "ratio %.4f), floor %.3f (M g + lift %.3f); largest "
                  "compression while it sinks %.5f\n",
                  top + 0.0025, level, plunger[1], lift, plunger[1] / lift,
                  -floor[1], s.total_mass * g + plunger[1], squeeze);
    assert_int_equal(inside, 0);
    assert_near(top + 0.0025, level, 0.0025);
    assert_near(plunger[1] / lift, 1.0, within);
    if (count > 0) /* iisph */
        assert_true(squeeze < 0.002);
    assert_near(-floor[1], s.total_mass * g + plunger[1],
                2e-3 * s.total_mass * g);
    sph_world_destroy(w);
}

static void test_plunger(void **state)
{
    static const char *const iisph[] = {"simulation.solver=iisph"};
    (void)state;
    plunger(NULL, 0, 2e5, 0.03);
    plunger(iisph, 1, HUGE_VAL, 0.05);
}

/* Moving bodies keep results bit-identical for any thread count: the
** boundary is placed from its initial state and the time alone. */
static void test_threads(void **state)
{
    static const char *const dyn[] = {"fluid.boundary_pressure=dynamic"};
    static const char *const iisph[] = {"simulation.solver=iisph"};
    (void)state;
    assert_true(run_hash(PLUNGER, NULL, 0, 1, 400) ==
                run_hash(PLUNGER, NULL, 0, 2, 400));
    assert_true(run_hash(PLUNGER, dyn, 1, 1, 400) ==
                run_hash(PLUNGER, dyn, 1, 2, 400));
    assert_true(run_hash(PLUNGER, iisph, 1, 1, 150) ==
                run_hash(PLUNGER, iisph, 1, 2, 150));
    {
        char text[1024];
        snprintf(text, sizeof text, "%samplitude = 0.01 0.01\n"
                 "period = 0.1\n", PLUNGER);
        assert_true(run_hash(text, NULL, 0, 1, 400) ==
                    run_hash(text, NULL, 0, 2, 400));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_checks),
        cmocka_unit_test(test_path),
        cmocka_unit_test(test_box),
        cmocka_unit_test(test_oscillation),
        cmocka_unit_test(test_ramp),
        cmocka_unit_test(test_galilean),
        cmocka_unit_test(test_plunger),
        cmocka_unit_test(test_plunger_3d),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
