/*
** test_rotating.c - floating obstacles that turn (obstacle.rotates): the
** scene's checks and the calls' arguments; a box spinning free of
** everything, in 2-D and 3-D, turns at its spin exactly, its particles
** a rigid body's; one spinning into a wall bounces off it as the
** impulse at its corner says, one dropped spinning comes to rest on a
** face, on the floor or on a shelf, and one dropped on a block's edge
** turns off it; two boxes that strike keep their momenta; torque-free
** precession in 3-D against Euler's equations; angular momentum of
** fluid and box together against gravity and the container's torque,
** to rounding, and their energy; where floating boxes settle by their
** metacentric height: a wide one upright, a tall one on its side, a
** square one turned 45 degrees; the same bits for any thread count and
** across a checkpoint (both solvers).
*/
#include "test_util.h"
#include "world.h"

#include <math.h>
#include <string.h>

#define G 9.81
#define PI 3.14159265358979323846

/* An empty tank 0.2 m x 0.3 m without gravity, a 4 cm box of 500
** kg/m^3 spinning at 3 rad/s about its centre (0.1, 0.15), and one fluid
** particle in the far corner, 0.1 m from the box's reach (its corners'
** 0.028 m, the kernel's 0.02 m): nothing touches the box. */
static const char *const SPIN =
    "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = 1e-3\n"
    "end_time = 1\ngravity = 0 0\n"
    "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
    "[container]\nmin = 0 0\nmax = 0.2 0.3\n"
    "[particle]\nposition = 0.195 0.005\n"
    "[obstacle]\nmin = 0.08 0.13\nmax = 0.12 0.17\ndensity = 500\n"
    "rotates = true\nspin = 3\n";

static void test_scene_checks(void **state)
{
    const int32_t range = SPH_ERROR_RANGE;
    char text[1024];
    sph_world *w;
    double q[4], omega[3];
    size_t head = (size_t)(strstr(SPIN, "rotates") - SPIN);
    (void)state;
    /* a spin for a box that does not turn */
    snprintf(text, sizeof text, "%.*sspin = 3\n", (int)head, SPIN);
    expect_error(text, range, "test.ini:16: obstacle.spin needs "
                              "obstacle.rotates = true");
    /* turning needs a floating body */
    snprintf(text, sizeof text, "%.*srotates = true\n",
             (int)(strstr(SPIN, "density = 500") - SPIN), SPIN);
    expect_error(text, range, "test.ini:16: obstacle.rotates needs "
                              "obstacle.density > 0");
    /* extrapolated walls take one acceleration per body */
    snprintf(text, sizeof text,
             "%.*sboundary_pressure = extrapolated\n%s",
             (int)(strstr(SPIN, "[container]") - SPIN), SPIN,
             strstr(SPIN, "[container]"));
    expect_error(text, range, "test.ini:17: obstacle.rotates: "
                              "fluid.boundary_pressure = "
                              "extrapolated takes one acceleration per "
                              "body");
    /* the calls: the container and a box that does not turn are at rest */
    snprintf(text, sizeof text, "%.*s", (int)head, SPIN);
    w = make_world(text, NULL, 0, 1);
    assert_int_equal(sph_world_step(w), SPH_OK);
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    assert_true(q[0] == 1.0 && q[1] == 0.0 && q[2] == 0.0 && q[3] == 0.0);
    assert_int_equal(sph_world_body_angular_velocity(w, 0, omega), SPH_OK);
    assert_true(omega[0] == 0.0 && omega[1] == 0.0 && omega[2] == 0.0);
    assert_int_equal(sph_world_body_orientation(w, 2, q), SPH_ERROR_ARGUMENT);
    assert_non_null(strstr(sph_world_errmsg(w), "sph_world_body_orientation: "
                                                "body 2 is not one of"));
    assert_int_equal(sph_world_body_angular_velocity(w, 1, NULL),
                     SPH_ERROR_ARGUMENT);
    assert_non_null(strstr(sph_world_errmsg(w), "omega is NULL"));
    sph_world_destroy(w);
}

/* Whether the boundary particle at p lies in the box [lo, hi]: one of
** the box's particles, the container's lying outside its inside. */
static int inside(const double *p, const double lo[3], const double hi[3])
{
    int a;
    for (a = 0; a < 3; a++)
        if (p[a] < lo[a] || p[a] > hi[a])
            return 0;
    return 1;
}

/* No torque: L = I omega stays, so each step turns the box by omega dt,
** theta_n = n omega dt, and q = (cos(theta/2), 0, 0, sin(theta/2)). Its
** particles are a rigid body's: each moves at omega x (x_b - c) about
** the centre c, which stays, and each keeps its distance from c, the
** one farthest along the box's x axis at t = 0 being as far along it
** turned by theta; the wall faces they carry (world.h) turn with them. */
static void check_spin(const char *text, const double c[3])
{
    sph_world *w = make_world(text, NULL, 0, 1);
    const int64_t nb = sph_world_count(w, SPH_BOUNDARY);
    double *x0 = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION), *x, *v;
    double q[4], omega[3], d[3], lo[3], hi[3], reach0 = -1.0, reach = -1.0;
    double theta = 300 * 3.0 * 1e-3;
    int64_t i, count = 0;
    int n;
    assert_int_equal(sph_world_body_box(w, 1, lo, hi), SPH_OK);
    for (n = 1; n <= 300; n++) {
        double t = n * 3.0 * 1e-3;
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
        assert_near(q[0], cos(0.5 * t), 1e-12);
        assert_near(q[3], sin(0.5 * t), 1e-12);
        assert_true(q[1] == 0.0 && q[2] == 0.0);
    }
    assert_int_equal(sph_world_body_angular_velocity(w, 1, omega), SPH_OK);
    assert_near(omega[2], 3.0, 1e-12);
    assert_true(omega[0] == 0.0 && omega[1] == 0.0);
    assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
    assert_true(d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0);
    x = read_field(w, SPH_BOUNDARY, SPH_FIELD_POSITION);
    v = read_field(w, SPH_BOUNDARY, SPH_FIELD_VELOCITY);
    for (i = 0; i < nb; i++) {
        double r0[3], r[3], e0 = 0.0, e = 0.0;
        int a;
        if (!inside(x0 + 3 * i, lo, hi)) {
            assert_true(v[3 * i] == 0.0 && v[3 * i + 1] == 0.0);
            continue; /* the container's */
        }
        count++;
        for (a = 0; a < 3; a++) {
            r0[a] = x0[3 * i + a] - c[a];
            r[a] = x[3 * i + a] - c[a];
            e0 += r0[a] * r0[a];
            e += r[a] * r[a];
        }
        assert_near(sqrt(e), sqrt(e0), 1e-12);
        assert_near(v[3 * i], -omega[2] * r[1], 1e-12);
        assert_near(v[3 * i + 1], omega[2] * r[0], 1e-12);
        assert_true(v[3 * i + 2] == 0.0);
        assert_near(r[2], r0[2], 1e-12);
        if (r0[0] > reach0)
            reach0 = r0[0];
        if (r[0] * cos(theta) + r[1] * sin(theta) > reach)
            reach = r[0] * cos(theta) + r[1] * sin(theta);
    }
    assert_near(reach, reach0, 1e-12);
    assert_true(reach0 > 0.01); /* the box's outer layer, 1.5 cm out */
    /* their faces turn with them: n = R n(0) about z, and each particle
       lies its depth behind its face, c_b - n.x_b = depth_b */
    for (i = 0; i < w->nb; i++) {
        int64_t id = w->bid[i];
        double nx, ny, nz, face;
        if (id < w->body_start[1] || id >= w->body_start[2])
            continue;
        nx = w->b0n[0][id] * cos(theta) - w->b0n[1][id] * sin(theta);
        ny = w->b0n[0][id] * sin(theta) + w->b0n[1][id] * cos(theta);
        nz = w->p.dim == 3 ? w->b0n[2][id] : 0.0;
        assert_near(w->bn[0][i], nx, 1e-12);
        assert_near(w->bn[1][i], ny, 1e-12);
        face = w->bc[i] - w->bn[0][i] * w->bx[0][i] -
               w->bn[1][i] * w->bx[1][i] -
               (w->p.dim == 3 ? w->bn[2][i] * w->bx[2][i] : 0.0);
        assert_near(face, w->bdepth[i], 1e-12);
        if (w->p.dim == 3)
            assert_near(w->bn[2][i], nz, 1e-12);
    }
    assert_true(count >= 16); /* 4 x 4 lattice points, or more */
    free(x0);
    free(x);
    free(v);
    sph_world_destroy(w);
}

static void test_free_spin(void **state)
{
    const double c2[3] = {0.1, 0.15, 0.0}, c3[3] = {0.1, 0.15, 0.05};
    char text[1024];
    (void)state;
    check_spin(SPIN, c2);
    /* the same in 3-D, a 4 cm cube in a tank 0.1 m deep, spinning about
       its z axis (a principal axis, so it stays) */
    snprintf(text, sizeof text,
             "[simulation]\ndimension = 3\nspacing = 0.01\n"
             "time_step = 1e-3\nend_time = 1\ngravity = 0 0 0\n"
             "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
             "[container]\nmin = 0 0 0\nmax = 0.2 0.3 0.1\n"
             "[particle]\nposition = 0.195 0.005 0.005\n"
             "[obstacle]\nmin = 0.08 0.13 0.03\nmax = 0.12 0.17 0.07\n"
             "density = 500\nrotates = true\nspin = 3\n");
    check_spin(text, c3);
}

static void rotation(const double q[4], double R[3][3]);

/* Body 1's angular velocity in its own axes, R^T omega. */
static void body_axes(sph_world *w, double out[3])
{
    double q[4], omega[3], R[3][3];
    int a, b;
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    assert_int_equal(sph_world_body_angular_velocity(w, 1, omega), SPH_OK);
    rotation(q, R);
    for (b = 0; b < 3; b++) {
        out[b] = 0.0;
        for (a = 0; a < 3; a++)
            out[b] += R[a][b] * omega[a];
    }
}

/* Torque-free precession in 3-D: a 4 x 4 x 2 cm box has I_1 = I_2 = M
** (0.04^2 + 0.02^2) / 12 and I_3 = M (0.04^2 + 0.04^2) / 12 = 1.6 I_1.
** Set turning at omega = (1, 0, 3) rad/s in its axes (through the
** state: spin gives z alone), Euler's equations I_1 domega_1/dt = (I_1 -
** I_3) omega_2 omega_3, I_1 domega_2/dt = (I_3 - I_1) omega_3 omega_1
** give omega_3 constant and (omega_1, omega_2) = (cos, sin)(Omega t),
** Omega = (I_3 - I_1) / I_1 omega_3 = 1.8 rad/s, in the box's axes; in
** the world's, L stays. Returns the error |omega - that| at 1 s with
** the step dt. */
static double precession_error(double dt)
{
    char text[1024];
    sph_world *w;
    sph_spin_body *s;
    double wb[3], L0[3], e = 0.0;
    int a;
    snprintf(text, sizeof text,
             "[simulation]\ndimension = 3\nspacing = 0.01\n"
             "time_step = %g\nend_time = 1\ngravity = 0 0 0\n"
             "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
             "[container]\nmin = 0 0 0\nmax = 0.2 0.3 0.1\n"
             "[particle]\nposition = 0.195 0.005 0.005\n"
             "[obstacle]\nmin = 0.08 0.13 0.04\nmax = 0.12 0.17 0.06\n"
             "density = 500\nrotates = true\n", dt);
    w = make_world(text, NULL, 0, 1);
    s = &w->spins[1];
    assert_near(s->inertia[2] / s->inertia[0], 1.6, 1e-14);
    assert_near(s->inertia[1] / s->inertia[0], 1.0, 1e-12);
    s->omega[0] = 1.0, s->omega[2] = 3.0; /* R = 1 at t = 0 */
    for (a = 0; a < 3; a++)
        L0[a] = s->L[a] = s->inertia[a] * s->omega[a];
    while (sph_world_time(w) < 1.0 - 0.5 * dt)
        assert_int_equal(sph_world_step(w), SPH_OK);
    assert_near(sph_world_time(w), 1.0, 1e-9);
    body_axes(w, wb);
    wb[0] -= cos(1.8);
    wb[1] -= sin(1.8);
    wb[2] -= 3.0;
    for (a = 0; a < 3; a++) {
        e += wb[a] * wb[a];
        assert_true(s->L[a] == L0[a]); /* no torque */
    }
    sph_world_destroy(w);
    return sqrt(e);
}

/* The step is first order: at 1e-3 s the error after 1 s (Omega t = 1.8
** rad) is a few 1e-3 rad/s, and half the step halves it. Measured:
** 4.79e-3 and 2.39e-3 rad/s (ratio 2.00); R in place of R^T gives 6.1,
** the quaternions multiplied the other way round 1.5. */
static void test_precession(void **state)
{
    double coarse = precession_error(1e-3), fine = precession_error(5e-4);
    (void)state;
    print_message("torque-free precession at 1 s: error %.2e rad/s at dt "
                  "1e-3 s, %.2e at 5e-4 s (ratio %.2f)\n", coarse, fine,
                  coarse / fine);
    assert_true(coarse < 1e-2);
    assert_true(coarse / fine > 1.8 && coarse / fine < 2.2);
}

/* A box spinning against the left wall, gravity-free: its top left
** corner swings into the wall and takes a frictionless, inelastic
** impulse J along x. J passes through the corner P, so the box's angular
** momentum about P holds, I omega_0 = I omega_1 + M h V_1 (c - P = (h,
** -h), h = 0.02 m the half side), and the corner stops, V_1 = h omega_1:
** omega_1 = omega_0 I / (I + M h^2) = 3 x 0.4 = 1.2 rad/s (I = 2/3 M
** h^2), V_1 = 0.024 m/s. The box then leaves the wall, spinning at
** omega_1, V_y = 0 throughout; the impacts never add energy. Measured:
** 0.02401 m/s and 1.2043 rad/s (the corner meets the wall a step's
** turn, 0.003 rad, past upright). */
static void test_wall(void **state)
{
    char text[1024];
    sph_world *w;
    double v[3], omega[3], m, e, e0 = HUGE_VAL, I, v0 = 0.0, w0 = 0.0;
    int n;
    (void)state;
    snprintf(text, sizeof text, "%.*smin = 0 0.13\nmax = 0.04 0.17\n%s",
             (int)(strstr(SPIN, "min = 0.08") - SPIN), SPIN,
             strstr(SPIN, "density = 500"));
    w = make_world(text, NULL, 0, 1);
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    I = m * (0.04 * 0.04 + 0.04 * 0.04) / 12.0;
    for (n = 1; n <= 600; n++) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
        assert_int_equal(sph_world_body_angular_velocity(w, 1, omega),
                         SPH_OK);
        assert_true(v[1] == 0.0 && v[0] >= 0.0);
        e = 0.5 * m * v[0] * v[0] + 0.5 * I * omega[2] * omega[2];
        assert_true(e <= e0 * (1.0 + 1e-12));
        if (n > 500) /* in free flight, clear of the wall */
            assert_true(e == e0 && v[0] == v0 && omega[2] == w0);
        e0 = e, v0 = v[0], w0 = omega[2];
    }
    print_message("off the wall: V %.5f m/s, omega %.4f rad/s (by hand "
                  "0.024, 1.2)\n", v[0], omega[2]);
    assert_near(omega[2], 1.2, 0.02 * 1.2);
    assert_near(v[0], 0.024, 0.02 * 0.024);
    {
        double lo[3], hi[3];
        assert_int_equal(sph_world_body_box(w, 1, lo, hi), SPH_OK);
        /* its centre 0.02 + 0.6 s x 0.024 m/s out: clear of the wall,
           which its corners reach from 0.028 m */
        assert_true(lo[0] > 0.0 && 0.5 * (lo[0] + hi[0]) > 0.03);
    }
    sph_world_destroy(w);
}

/* A dense box (2000 kg/m^3) dropped spinning at 3 rad/s in the empty
** tank, under gravity: it lands on a corner, the floor's impulses turn
** it, and it comes to rest on a face, as a box dropped on a corner
** does: its roll a multiple of 90 degrees, its centre h = 0.02 m over
** the floor. The floor pushes along y alone, so with no friction it
** never moves along x. Measured at 1.5 s: a face down to 0.005
** degrees, centre 0.02000 m up, at rest (6e-16 rad/s); without the
** impulses it lands on its bounding box and spins on at 3 rad/s. */
static void test_landing(void **state)
{
    /* the lone fluid particle, viscous, stays in its corner */
    const char *sets[] = {"simulation.gravity=0 -9.81",
                          "obstacle.density=2000", "fluid.viscosity=0.01"};
    sph_world *w;
    double d[3], q[4], omega[3], roll90;
    (void)state;
    w = make_world(SPIN, sets, 3, 1);
    while (sph_world_time(w) < 1.5) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
        assert_true(d[0] == 0.0);
    }
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    assert_int_equal(sph_world_body_angular_velocity(w, 1, omega), SPH_OK);
    roll90 = fmod(fabs(2.0 * atan2(q[3], q[0])) + PI / 4, PI / 2) - PI / 4;
    print_message("landed: roll %.3f deg from a face, centre %.5f m up, "
                  "omega %.2e rad/s\n", roll90 * 180 / PI, 0.15 + d[1],
                  omega[2]);
    assert_true(fabs(roll90) < 0.5 * PI / 180);
    assert_near(0.15 + d[1], 0.02, 1e-4);
    assert_true(fabs(omega[2]) < 1e-2);
    sph_world_destroy(w);
}

/* A dense box (2000 kg/m^3) dropped spinning at 3 rad/s onto a fixed
** shelf 0.16 m wide whose top is at 0.1 m (the empty tank, gravity):
** the shelf's top stops its corners as the floor does (test_landing), and
** it comes to rest on a face on the shelf, its centre h = 0.02 m above
** it, never moving along x. Measured: 0.004 degrees from a face, centre
** 0.12000 m up, at rest (6e-16 rad/s). */
static void test_shelf(void **state)
{
    const char *sets[] = {"simulation.gravity=0 -9.81",
                          "obstacle[1].density=2000", "fluid.viscosity=0.01",
                          "obstacle[1].min=0.06 0.2",
                          "obstacle[1].max=0.1 0.24"};
    char text[1024];
    sph_world *w;
    double d[3], omega[3], roll90;
    (void)state;
    snprintf(text, sizeof text, "%.*s[obstacle]\nmin = 0 0.08\n"
             "max = 0.16 0.1\n%s", (int)(strstr(SPIN, "[obstacle]") - SPIN),
             SPIN, strstr(SPIN, "[obstacle]"));
    w = make_world(text, sets, 5, 1);
    while (sph_world_time(w) < 1.0) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, 2, d), SPH_OK);
        assert_true(d[0] == 0.0);
    }
    assert_int_equal(sph_world_body_angular_velocity(w, 2, omega), SPH_OK);
    {
        double q[4];
        assert_int_equal(sph_world_body_orientation(w, 2, q), SPH_OK);
        roll90 = fmod(fabs(2.0 * atan2(q[3], q[0])) + PI / 4, PI / 2) - PI / 4;
    }
    print_message("on the shelf: roll %.3f deg from a face, centre %.5f m "
                  "up, omega %.1e rad/s\n", roll90 * 180 / PI, 0.22 + d[1],
                  omega[2]);
    assert_true(fabs(roll90) < 0.5 * PI / 180);
    assert_near(0.22 + d[1], 0.12, 1e-4);
    assert_true(fabs(omega[2]) < 1e-6);
    sph_world_destroy(w);
}

/* The same box dropped without spin onto the corner of a block (0.08 m
** wide, 0.1 m high, against the left wall), a quarter of its width over
** the block: the block's corner goes into its foot, which turns it off
** the block; it lands on the floor beside it, slides back (no friction)
** and stops against the block's side (inelastic), resting on a face:
** centre 0.02 m up and 0.02 m from the block. Measured: (0.10000,
** 0.02000) m, at rest (1e-17 m/s, 6e-16 rad/s). Against the block's
** side the contact's normal is the side's, as the separating axis test
** finds (contact.c); stop 33's nearest face, which could be the block's
** foot on the floor unless a wall excluded it, bounced it back. */
static void test_edge(void **state)
{
    const char *sets[] = {"simulation.gravity=0 -9.81",
                          "obstacle[1].density=2000", "fluid.viscosity=0.01",
                          "obstacle[1].min=0.07 0.2",
                          "obstacle[1].max=0.11 0.24", "obstacle[1].spin=0"};
    char text[1024];
    sph_world *w;
    double lo[3], hi[3], v[3], omega[3];
    (void)state;
    snprintf(text, sizeof text, "%.*s[obstacle]\nmin = 0 0\n"
             "max = 0.08 0.1\n%s", (int)(strstr(SPIN, "[obstacle]") - SPIN),
             SPIN, strstr(SPIN, "[obstacle]"));
    w = make_world(text, sets, 6, 1);
    while (sph_world_time(w) < 1.5)
        assert_int_equal(sph_world_step(w), SPH_OK);
    assert_int_equal(sph_world_body_box(w, 2, lo, hi), SPH_OK);
    assert_int_equal(sph_world_body_velocity(w, 2, v), SPH_OK);
    assert_int_equal(sph_world_body_angular_velocity(w, 2, omega), SPH_OK);
    print_message("off the edge: centre (%.5f, %.5f) m, V (%.1e, %.1e), "
                  "omega %.1e\n", 0.5 * (lo[0] + hi[0]),
                  0.5 * (lo[1] + hi[1]), v[0], v[1], omega[2]);
    assert_near(0.5 * (lo[1] + hi[1]), 0.02, 1e-4);
    assert_near(0.5 * (lo[0] + hi[0]), 0.10, 1e-4);
    assert_true(fabs(v[0]) < 1e-6 && fabs(omega[2]) < 1e-6);
    sph_world_destroy(w);
}

/* Two boxes of 500 kg/m^3, without gravity: one spinning at 10 rad/s
** beside the other, at rest, 5 mm apart, so that its corners (0.028 m
** from its centre, 0.025 m from the other) strike it.
** The impulses act in equal and opposite pairs at the contact points, so
** the two keep their momentum (0) and their angular momentum about the
** origin, sum I omega + c x M V, to rounding; they lose energy. Measured:
** the struck box moves off at up to 0.0399 m/s; momentum within 7e-18
** kg m/s, angular momentum within 1.3e-18 of 2.1e-3 kg m^2/s (without
** the reaction on the struck box: 6.4e-2 and 8.7e-3). */
static void test_two_boxes(void **state)
{
    const char *sets[] = {"obstacle[1].min=0.085 0.13",
                          "obstacle[1].max=0.125 0.17", "obstacle[1].spin=0"};
    char text[1024];
    sph_world *w;
    double m, I, L0 = 0.0, e0 = HUGE_VAL, worst_p = 0.0, worst_l = 0.0;
    double kicked = 0.0;
    int n;
    (void)state;
    snprintf(text, sizeof text, "%.*s[obstacle]\nmin = 0.04 0.13\n"
             "max = 0.08 0.17\ndensity = 500\nrotates = true\nspin = 10\n"
             "%s", (int)(strstr(SPIN, "[obstacle]") - SPIN), SPIN,
             strstr(SPIN, "[obstacle]"));
    w = make_world(text, sets, 3, 1);
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    I = m * (0.04 * 0.04 + 0.04 * 0.04) / 12.0;
    for (n = 0; n <= 300; n++) {
        double p[2], L, e, v[3], omega[3];
        if (n > 0)
            assert_int_equal(sph_world_step(w), SPH_OK);
        pair_totals(w, m, I, p, &L, &e, v, omega);
        kicked = fmax(kicked, fabs(v[0]));
        if (n == 0)
            L0 = L;
        worst_p = fmax(worst_p, fmax(fabs(p[0]), fabs(p[1])));
        worst_l = fmax(worst_l, fabs(L - L0));
        assert_true(e <= e0 * (1.0 + 1e-12));
        e0 = e;
    }
    print_message("two boxes: the struck one moved off at up to %.4f m/s; "
                  "momentum within %.1e kg m/s, angular momentum within "
                  "%.1e of %.1e\n", kicked, worst_p, worst_l, L0);
    assert_true(kicked > 0.01); /* they met */
    assert_true(worst_p < 1e-14 && worst_l < 1e-12 * L0);
    sph_world_destroy(w);
}

/* Three 4 cm boxes of 1000 kg/m^3 in the empty tank, under gravity,
** each dropped 1 cm onto the one below, the middle one 1 cm right of
** the lowest and the top one 1.5 cm left of the middle: each centre of
** mass stands over what holds it, so the column stands. All contacts
** are solved together (contact.c); solved a body at a time, as in 1.13.0,
** the column rocked ever more and fell at about 1 s. Measured at 2 s: at
** rest to 5e-12 m/s and 3e-13 rad/s, not moved along x at all, the
** centres 0.02, 0.06 and 0.10 m up to 3e-5 m. */
static void test_column(void **state)
{
    char text[2048];
    const double x0[3] = {0.10, 0.11, 0.095};
    sph_world *w;
    int k, n = 0;
    (void)state;
    n = snprintf(text, sizeof text, "%.*s",
                 (int)(strstr(SPIN, "[obstacle]") - SPIN), SPIN);
    for (k = 0; k < 3; k++)
        n += snprintf(text + n, sizeof text - (size_t)n,
                      "[obstacle]\nmin = %.3f %.2f\nmax = %.3f %.2f\n"
                      "density = 1000\nrotates = true\n", x0[k], 0.05 * k,
                      x0[k] + 0.04, 0.05 * k + 0.04);
    {
        const char *sets[] = {"simulation.gravity=0 -9.81",
                              "fluid.viscosity=0.01"};
        w = make_world(text, sets, 2, 1);
    }
    while (sph_world_time(w) < 2.0)
        assert_int_equal(sph_world_step(w), SPH_OK);
    for (k = 1; k <= 3; k++) {
        double lo[3], hi[3], v[3], omega[3];
        assert_int_equal(sph_world_body_box(w, k, lo, hi), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, k, v), SPH_OK);
        assert_int_equal(sph_world_body_angular_velocity(w, k, omega),
                         SPH_OK);
        print_message("column, box %d: centre (%.5f, %.5f) m, V (%.1e, "
                      "%.1e) m/s, omega %.1e rad/s\n", k,
                      0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), v[0],
                      v[1], omega[2]);
        assert_near(0.5 * (lo[0] + hi[0]), x0[k - 1] + 0.02, 1e-9);
        assert_near(0.5 * (lo[1] + hi[1]), 0.02 + 0.04 * (k - 1), 1e-4);
        assert_true(fabs(v[0]) < 1e-9 && fabs(v[1]) < 1e-9);
        assert_true(fabs(omega[2]) < 1e-9);
    }
    sph_world_destroy(w);
}

/* A tank 0.5 m wide with water 0.15 m deep and a box of 500 kg/m^3, its
** foot 2 cm under the surface, wide (0.12 m x 0.06 m, centre x 0.25 m)
** unless the caller changes it; 5 mm spacing. */
static const char *const FLOAT =
    "[simulation]\ndimension = 2\nspacing = 0.005\ntime_step = 2e-4\n"
    "adaptive = true\nend_time = 3\ngravity = 0 -9.81\n"
    "[fluid]\ndensity = 1000\nstiffness = 2e5\nviscosity = 1e-3\n"
    "[container]\nmin = 0 0\nmax = 0.5 0.3\nlayers = 3\n"
    "[fluid_block]\nmin = 0 0\nmax = 0.5 0.15\n"
    "[obstacle]\nmin = 0.19 0.13\nmax = 0.31 0.19\ndensity = 500\n"
    "rotates = true\nspin = 2\n";

/* The rotation matrix of the unit quaternion q = (w, x, y, z). */
static void rotation(const double q[4], double R[3][3])
{
    R[0][0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]);
    R[0][1] = 2 * (q[1] * q[2] - q[0] * q[3]);
    R[0][2] = 2 * (q[1] * q[3] + q[0] * q[2]);
    R[1][0] = 2 * (q[1] * q[2] + q[0] * q[3]);
    R[1][1] = 1 - 2 * (q[1] * q[1] + q[3] * q[3]);
    R[1][2] = 2 * (q[2] * q[3] - q[0] * q[1]);
    R[2][0] = 2 * (q[1] * q[3] - q[0] * q[2]);
    R[2][1] = 2 * (q[2] * q[3] + q[0] * q[1]);
    R[2][2] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* The angular momentum about the origin of fluid and box, L = sum m x x
** v + c x M V + R I R^T omega (I the box's principal moments M (l_b^2 +
** l_c^2) / 12, l its sides, 0 across the plane in 2-D), and r the sum of
** m x over both. */
static void angular_momentum(sph_world *w, double L[3], double r[3])
{
    const int64_t n = sph_world_count(w, SPH_FLUID);
    double *x = read_field(w, SPH_FLUID, SPH_FIELD_POSITION);
    double *v = read_field(w, SPH_FLUID, SPH_FIELD_VELOCITY);
    double lo[3], hi[3], l2[3], V[3], omega[3], q[4], R[3][3], c[3], mv[3];
    double body[3], l[3], m, mf;
    sph_stats s;
    int64_t i;
    int a, b;
    assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
    mf = s.total_mass / (double)n;
    for (a = 0; a < 3; a++)
        L[a] = r[a] = 0.0;
    for (i = 0; i < n; i++) {
        cross(x + 3 * i, v + 3 * i, l);
        for (a = 0; a < 3; a++) {
            L[a] += mf * l[a];
            r[a] += mf * x[3 * i + a];
        }
    }
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    assert_int_equal(sph_world_body_box(w, 1, lo, hi), SPH_OK);
    assert_int_equal(sph_world_body_velocity(w, 1, V), SPH_OK);
    assert_int_equal(sph_world_body_angular_velocity(w, 1, omega), SPH_OK);
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    rotation(q, R);
    for (a = 0; a < 3; a++) {
        c[a] = 0.5 * (lo[a] + hi[a]);
        l2[a] = (hi[a] - lo[a]) * (hi[a] - lo[a]);
        mv[a] = m * V[a];
        r[a] += m * c[a];
    }
    cross(c, mv, l);
    for (b = 0; b < 3; b++) { /* I R^T omega, in the box's axes */
        body[b] = 0.0;
        for (a = 0; a < 3; a++)
            body[b] += R[a][b] * omega[a];
        body[b] *= m * (l2[(b + 1) % 3] + l2[(b + 2) % 3]) / 12.0;
    }
    for (a = 0; a < 3; a++) {
        L[a] += l[a];
        for (b = 0; b < 3; b++)
            L[a] += R[a][b] * body[b];
    }
    free(x);
    free(v);
}

/* Symplectic Euler changes the fluid's sum m x x v by dt sum m x_n x a_n
** (x_{n+1} x v_{n+1} - x_n x v_n = x_n x (v_{n+1} - v_n)), the box's c x
** M V and spin by dt c_n x (F + M g) and dt (T - c_n x F), T the fluid's
** torque on it about the origin; the fluid's pair forces lie along x_ij
** and the boundary's along x_ib (sph_world_body_force), so they cancel
** in pairs, and L_{n+1} - L_n = dt (r_n x g - T_0,n): r the sum of m x
** over fluid and box, T_0 the fluid's torque on the container. Without
** viscosity, as test_floating's momentum (the report's viscosity keeps
** momentum only where densities agree). */
static void check_balance(const char *text, const char *const *sets,
                          int count, int dim)
{
    sph_world *w = make_world(text, sets, count, 2);
    double L0[3], L1[3], r[3], rr[3], T0[3], f0[3], rg[3], q[4];
    double g[3] = {0.0, -G, 0.0}, worst = 0.0, scale, m;
    sph_stats s;
    int n, a;
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
    scale = (s.total_mass + m) * G * 0.2; /* the weight times 0.2 m */
    for (n = 0; n < 200; n++) {
        angular_momentum(w, L0, r);
        assert_int_equal(sph_world_body_force(w, 0, f0, T0), SPH_OK);
        assert_int_equal(sph_world_step(w), SPH_OK);
        angular_momentum(w, L1, rr);
        assert_int_equal(sph_world_stats(w, &s, sizeof s), SPH_OK);
        cross(r, g, rg);
        for (a = dim == 2 ? 2 : 0; a < 3; a++) {
            double e = fabs(L1[a] - L0[a] - s.dt * (rg[a] - T0[a])) /
                       (scale * s.dt);
            worst = e > worst ? e : worst;
        }
    }
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    assert_true(fabs(q[3]) > 1e-3); /* it turned */
    print_message("angular momentum balance in %d-D: %.1e of the weight "
                  "times 0.2 m per step\n", dim, worst);
    assert_true(worst < 1e-9);
    sph_world_destroy(w);
}

static void test_angular_momentum(void **state)
{
    const char *sets[] = {"fluid.viscosity=0", "simulation.spacing=0.01"};
    (void)state;
    check_balance(FLOAT, sets, 2, 2);
    /* 3-D: a 6 cm cube in water 0.1 m deep, its foot 2 cm under */
    check_balance(
        "[simulation]\ndimension = 3\nspacing = 0.01\ntime_step = 2e-4\n"
        "adaptive = true\nend_time = 1\ngravity = 0 -9.81 0\n"
        "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 0\n"
        "[container]\nmin = 0 0 0\nmax = 0.2 0.2 0.2\n"
        "[fluid_block]\nmin = 0 0 0\nmax = 0.2 0.1 0.2\n"
        "[obstacle]\nmin = 0.07 0.08 0.07\nmax = 0.13 0.14 0.13\n"
        "density = 500\nrotates = true\nspin = 2\n",
        NULL, 0, 3);
}

/* Roll of body 1 now [rad], from its orientation about z. */
static double roll(sph_world *w)
{
    double q[4];
    assert_int_equal(sph_world_body_orientation(w, 1, q), SPH_OK);
    return 2.0 * atan2(q[3], q[0]);
}

/* The mean roll [rad] of body 1 over [from, to], sampled every 0.01 s,
** and the largest |roll| of the steps on the way. */
static double mean_roll(sph_world *w, double from, double to, double *peak)
{
    double sum = 0.0, t = from;
    int count = 0;
    *peak = 0.0;
    for (; t < to + 1e-9; t += 0.01) {
        while (sph_world_time(w) < t) {
            assert_int_equal(sph_world_step(w), SPH_OK);
            if (fabs(roll(w)) > *peak)
                *peak = fabs(roll(w));
        }
        sum += roll(w);
        count++;
    }
    return sum / count;
}

/* A floating box of breadth B, height H and half the water's density
** draws d = H / 2 and is stable upright when its metacentric height GM
** = KB + BM - KG = d/2 + B^2 / (12 d) - H/2 = B^2 / (6 H) - H/4 is
** positive, that is for B / H > sqrt(3/2) = 1.22 (Bouguer's metacentre;
** e.g. Biran, Ship Hydrostatics and Stability, 2003, ch. 2). Each box
** starts at its draft, turning at 0.5 or 2 rad/s, and settles where
** that predicts:
** - wide, B / H = 2 (0.12 x 0.06 m, GM = 0.025 m): it rolls back through
**   upright (measured: at 0.41 s) and stays within a few degrees of it
**   (measured: mean -0.41 degrees over 0.5 to 1 s);
** - tall, B / H = 1/3 (0.04 x 0.12 m, GM = -0.028 m): it capsizes onto
**   its side, where B / H = 3 is stable (measured: 88.0 degrees at 1.2
**   s);
** - square, B = H = 0.08 m (GM = -0.0067 m): upright is unstable, and so
**   is the side by symmetry; it settles with a diagonal upright, turned
**   45 degrees, where the water line joins two corners and the wetted
**   half is a triangle whose centroid lies under the centre (the classic
**   result for a square log of half the water's density). Measured:
**   mean 43.9 degrees over 1.5 to 2 s. */
static void test_metacentre(void **state)
{
    const char *wide[] = {"obstacle.min=0.19 0.12", "obstacle.max=0.31 0.18"};
    const char *tall[] = {"obstacle.min=0.23 0.09", "obstacle.max=0.27 0.21",
                          "obstacle.spin=0.5"};
    const char *square[] = {"obstacle.min=0.21 0.11",
                            "obstacle.max=0.29 0.19", "obstacle.spin=0.5"};
    const double deg = PI / 180;
    sph_world *w = make_world(FLOAT, wide, 2, 2);
    double peak, th, crossed = 0.0, first = 0.0;
    (void)state;
    while (sph_world_time(w) < 0.5) {
        assert_int_equal(sph_world_step(w), SPH_OK);
        if (roll(w) < 0.0 && crossed == 0.0)
            crossed = sph_world_time(w);
        first = fabs(roll(w)) > first ? fabs(roll(w)) : first;
    }
    th = mean_roll(w, 0.5, 1.0, &peak);
    peak = peak > first ? peak : first;
    print_message("wide box: back through upright at %.2f s, mean roll "
                  "%.2f deg over 0.5 to 1 s\n", crossed, th / deg);
    assert_true(crossed > 0.0);
    assert_true(fabs(th) < 2.0 * deg);
    assert_true(peak < 10.0 * deg);
    sph_world_destroy(w);

    w = make_world(FLOAT, tall, 3, 2);
    while (sph_world_time(w) < 1.2)
        assert_int_equal(sph_world_step(w), SPH_OK);
    th = roll(w);
    print_message("tall box: roll %.1f deg at 1.2 s\n", th / deg);
    assert_true(fabs(th - 90.0 * deg) < 10.0 * deg);
    sph_world_destroy(w);

    w = make_world(FLOAT, square, 3, 2);
    th = mean_roll(w, 1.5, 2.0, &peak);
    print_message("square box: mean roll %.1f deg over 1.5 to 2 s\n",
                  th / deg);
    assert_true(fabs(th - 45.0 * deg) < 3.0 * deg);
    sph_world_destroy(w);
}

/* The largest change over 1.5 s of the energy of fluid (fluid_energy)
** and body 1, M |V|^2 / 2 + I omega^2 / 2 + M g d_y (I about z by its
** box, M = 0 for a fixed one), sampled every 20 steps; *traded the
** largest change of the body's part. Inviscid, with the energy-consistent
** conservative wall (validation case 4), at 10 mm. */
static double energy_drift(const char *const *more, int count,
                           double *traded)
{
    const char *sets[10] = {"fluid.viscosity=0", "fluid.boundary_viscosity=0",
                            "fluid.boundary_pressure=conservative",
                            "simulation.spacing=0.01", "obstacle.spin=6"};
    sph_world *w;
    double m, I, v[3], d[3], omega[3], lo[3], hi[3], e0, eb0 = 0.0;
    double worst = 0.0;
    int n;
    for (n = 0; n < count; n++)
        sets[5 + n] = more[n];
    w = make_world(FLOAT, sets, 5 + count, 2);
    assert_int_equal(sph_world_body_mass(w, 1, &m), SPH_OK);
    assert_int_equal(sph_world_body_box(w, 1, lo, hi), SPH_OK);
    I = m * ((hi[0] - lo[0]) * (hi[0] - lo[0]) +
             (hi[1] - lo[1]) * (hi[1] - lo[1])) / 12.0;
    *traded = 0.0;
    e0 = fluid_energy(w);
    for (n = 0; sph_world_time(w) < 1.5; n++) {
        if (n > 0)
            assert_int_equal(sph_world_step(w), SPH_OK);
        if (n % 20 == 0) {
            double eb;
            assert_int_equal(sph_world_body_velocity(w, 1, v), SPH_OK);
            assert_int_equal(sph_world_body_displacement(w, 1, d), SPH_OK);
            assert_int_equal(sph_world_body_angular_velocity(w, 1, omega),
                             SPH_OK);
            eb = 0.5 * m * (v[0] * v[0] + v[1] * v[1]) +
                 0.5 * I * omega[2] * omega[2] + m * G * d[1];
            if (n == 0)
                eb0 = eb, e0 += eb;
            worst = fmax(worst, fabs(fluid_energy(w) + eb - e0));
            *traded = fmax(*traded, fabs(eb - eb0));
        }
    }
    sph_world_destroy(w);
    return worst;
}

/* Energy with the turn: the wide box of test_metacentre set spinning at 6
** rad/s gives its I omega^2 / 2 = 0.097 J/m to the water (waves) and
** rocks. Fluid and box together change only by the step's error, most
** of it the fluid's own, which the same tank with the box fixed shows;
** the coupling's torque may add at most 2 % of what the box trades.
** Measured: 0.2024 J/m traded, the total within 0.00626 J/m, 0.00350
** with the box fixed (1.36 % of the trade more). This bounds gross
** errors only: a torque 5 % too large gives 1.83 %, which the angular
** momentum balance above catches (7.5e-4). */
static void test_energy(void **state)
{
    const char *wide[] = {"obstacle.min=0.19 0.12", "obstacle.max=0.31 0.18",
                          "obstacle.density=0", "obstacle.rotates=false",
                          "obstacle.spin=0"};
    double traded, still, turning = energy_drift(wide, 2, &traded);
    double none = energy_drift(wide, 5, &still);
    (void)state;
    assert_true(still == 0.0); /* the fixed box has no energy */
    print_message("spinning box: energy traded %.4f J/m, largest change of "
                  "the total %.5f J/m, %.5f with the box fixed (%.2f %% of "
                  "the trade more)\n", traded, turning, none,
                  100.0 * (turning - none) / traded);
    assert_true(traded > 0.09);
    assert_true(turning < none + 0.02 * traded);
}

/* The same bits on 1 and 2 threads, and after a checkpoint, with either
** solver (iisph takes the turning boundary's velocities into its
** source); a checkpoint of a box that turns is refused by the scene of
** one that does not. */
static void test_threads_and_checkpoint(void **state)
{
    const char *sets[] = {"simulation.spacing=0.01"};
    const char *iisph[] = {"simulation.spacing=0.01",
                           "simulation.solver=iisph",
                           "simulation.time_step=1e-3"};
    const char *fixed[] = {"simulation.spacing=0.01", "obstacle.rotates=false",
                           "obstacle.spin=0"};
    const char *path = "build/tests/rotating.bin";
    double d[3], q[4];
    (void)state;
    check_restart(FLOAT, iisph, 3, path, d, q);
    assert_true(q[3] != 0.0); /* it turned */
    check_restart(FLOAT, sets, 1, path, d, q);
    assert_true(q[3] != 0.0);
    check_refused(FLOAT, fixed, 3, path);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_checks),
        cmocka_unit_test(test_free_spin),
        cmocka_unit_test(test_precession),
        cmocka_unit_test(test_wall),
        cmocka_unit_test(test_landing),
        cmocka_unit_test(test_shelf),
        cmocka_unit_test(test_edge),
        cmocka_unit_test(test_two_boxes),
        cmocka_unit_test(test_column),
        cmocka_unit_test(test_angular_momentum),
        cmocka_unit_test(test_metacentre),
        cmocka_unit_test(test_energy),
        cmocka_unit_test(test_threads_and_checkpoint),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
