/*
** test_scene.c - the scene format: every class of error returns its status
** and a message naming file:line (or the override) and the key; defaults,
** overrides and the key table work; numbers read the same in any locale.
*/
#define _POSIX_C_SOURCE 200809L /* setenv, mkdtemp */
#include "test_util.h"

#include <locale.h>
#include <stdio.h>

/* The base scene, one line an entry; tests replace or add lines. */
static const char *const BASE[] = {
    "[simulation]",      /* 1 */
    "dimension = 2",     /* 2 */
    "spacing = 0.01",    /* 3 */
    "time_step = 1e-4",  /* 4 */
    "end_time = 0.1",    /* 5 */
    "[fluid]",           /* 6 */
    "density = 1000",    /* 7 */
    "stiffness = 1e4",   /* 8 */
    "viscosity = 1e-3",  /* 9 */
    "[container]",       /* 10 */
    "min = 0 0",         /* 11 */
    "max = 0.2 0.2",     /* 12 */
    "[fluid_block]",     /* 13 */
    "min = 0 0",         /* 14 */
    "max = 0.1 0.1",     /* 15 */
};
#define BASE_LINES 15

/* The base with line `line` (1-based) replaced by `with` (NULL: kept;
** "" removes it) and `extra` appended. */
static char *scene(int line, const char *with, const char *extra)
{
    static char buf[4096];
    size_t used = 0;
    int i;
    for (i = 1; i <= BASE_LINES; i++) {
        const char *l = (i == line && with) ? with : BASE[i - 1];
        used += (size_t)snprintf(buf + used, sizeof buf - used, "%s\n", l);
    }
    if (extra)
        snprintf(buf + used, sizeof buf - used, "%s", extra);
    return buf;
}

/* sph_world_create of scene text named test.ini, with overrides. */
static int32_t try_scene(const char *text, const char *const *sets,
                         int count, sph_world **w)
{
    sph_world_def def = sph_default_world_def();
    def.scene_text = text;
    def.scene_path = "test.ini";
    def.overrides = sets;
    def.override_count = count;
    return sph_world_create(&def, w);
}

static void expect(const char *text, const char *const *sets, int count,
                   int32_t status, const char *part1, const char *part2)
{
    sph_world *w = NULL;
    int32_t rc = try_scene(text, sets, count, &w);
    const char *msg = sph_world_errmsg(w);
    if (rc != status || (part1 && !strstr(msg, part1)) ||
        (part2 && !strstr(msg, part2))) {
        print_error("got %s '%s'; wanted %s with '%s' and '%s'\n",
                    sph_status_name(rc), msg, sph_status_name(status),
                    part1 ? part1 : "", part2 ? part2 : "");
        sph_world_destroy(w);
        fail();
    }
    /* a failed world refuses work */
    if (status != SPH_OK) {
        double x;
        assert_non_null(w);
        assert_int_equal(sph_world_step(w), SPH_ERROR_STATE);
        assert_int_equal(sph_world_read(w, SPH_FLUID, SPH_FIELD_DENSITY, &x,
                                        1), SPH_ERROR_STATE);
        assert_int_equal(sph_world_count(w, SPH_FLUID), 0);
    }
    sph_world_destroy(w);
}

static void test_scene_valid(void **state)
{
    (void)state;
    expect(scene(0, NULL, NULL), NULL, 0, SPH_OK, NULL, NULL);
    /* comments, blank lines, CRLF, inline comments, tabs */
    expect(scene(3, "spacing\t=  0.01   # h [m]\r", "\n; note\n\n"), NULL, 0,
           SPH_OK, NULL, NULL);
    expect(scene(13, "[fluid_block]   ; first block", NULL), NULL, 0, SPH_OK,
           NULL, NULL);
}

static void test_scene_io(void **state)
{
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    (void)state;
    def.scene_path = "no/such/scene.ini";
    assert_int_equal(sph_world_create(&def, &w), SPH_ERROR_IO);
    assert_non_null(strstr(sph_world_errmsg(w), "no/such/scene.ini"));
    sph_world_destroy(w);
    /* a directory opens on Linux and fails at the first read */
    def.scene_path = "scenes";
    assert_int_equal(sph_world_create(&def, &w), SPH_ERROR_IO);
    assert_string_equal(sph_world_errmsg(w),
                        "scenes: cannot read: Is a directory");
    sph_world_destroy(w);
    /* a definition without any scene */
    def.scene_path = NULL;
    assert_int_equal(sph_world_create(&def, &w), SPH_ERROR_ARGUMENT);
    sph_world_destroy(w);
    assert_int_equal(sph_world_create(&def, NULL), SPH_ERROR_ARGUMENT);
}

static void test_scene_syntax(void **state)
{
    (void)state;
    expect(scene(8, "stiffness 1e4", NULL), NULL, 0, SPH_ERROR_SYNTAX,
           "test.ini:8:", "key = value");
    expect(scene(6, "[fluid", NULL), NULL, 0, SPH_ERROR_SYNTAX,
           "test.ini:6:", "section");
    expect(scene(6, "[fl uid]", NULL), NULL, 0, SPH_ERROR_SYNTAX,
           "test.ini:6:", "fl uid");
    expect(scene(8, "stiff-ness = 1e4", NULL), NULL, 0, SPH_ERROR_SYNTAX,
           "test.ini:8:", "stiff-ness");
    expect(scene(1, "dimension = 2", NULL), NULL, 0, SPH_ERROR_SYNTAX,
           "test.ini:1:", "before any [section]");
}

static void test_scene_unknown(void **state)
{
    (void)state;
    expect(scene(8, "stifness = 1e4", NULL), NULL, 0, SPH_ERROR_UNKNOWN_KEY,
           "test.ini:8:", "fluid.stifness");
    expect(scene(0, NULL, "[boundary]\nlayers = 2\n"), NULL, 0,
           SPH_ERROR_UNKNOWN_KEY, "test.ini:16:", "[boundary]");
}

/* The message of a scene that fails with SPH_ERROR_UNKNOWN_KEY, into
** buf, for checks that a hint is absent. */
static const char *unknown_msg(const char *text, const char *const *sets,
                               int count, char *buf, size_t size)
{
    sph_world *w = NULL;
    assert_int_equal(try_scene(text, sets, count, &w), SPH_ERROR_UNKNOWN_KEY);
    snprintf(buf, size, "%s", sph_world_errmsg(w));
    sph_world_destroy(w);
    return buf;
}

/* A misspelt or misplaced name is named with what was meant: one or two
** edits (a swap of neighbours counts one) from a key of its section, the
** one key it begins, or the sections where the key belongs. */
static void test_scene_hints(void **state)
{
    const char *typo_section[] = {"fluidd.viscosity=1"};
    const char *typo_key[] = {"fluid.viscosty=1"};
    char buf[512];
    (void)state;
    /* one deletion, one swap, one substitution (the messages keep the
    ** list of known keys) */
    expect(scene(8, "stifness = 1e4", NULL), NULL, 0, SPH_ERROR_UNKNOWN_KEY,
           "test.ini:8: fluid.stifness: unknown key; did you mean "
           "'stiffness'?", "(known in [fluid]: density, stiffness");
    expect(scene(7, "denstiy = 1000", NULL), NULL, 0, SPH_ERROR_UNKNOWN_KEY,
           "test.ini:7:", "did you mean 'density'?");
    expect(scene(11, "mix = 0 0", NULL), NULL, 0, SPH_ERROR_UNKNOWN_KEY,
           "test.ini:11:", "did you mean 'min'?");
    /* the beginning of exactly one key */
    expect(scene(0, NULL, "[output]\nframe = 0.1\n"), NULL, 0,
           SPH_ERROR_UNKNOWN_KEY, "test.ini:17:",
           "did you mean 'frame_interval'?");
    /* a key of other sections */
    expect(scene(5, "viscosity = 1e-3", NULL), NULL, 0,
           SPH_ERROR_UNKNOWN_KEY, "test.ini:5: simulation.viscosity",
           "'viscosity' is a key of [fluid] (known in [simulation]");
    expect(scene(9, "min = 0 0", NULL), NULL, 0, SPH_ERROR_UNKNOWN_KEY,
           "test.ini:9:",
           "'min' is a key of [container], [fluid_block], [obstacle]");
    /* sections; an override that makes one is named as the override */
    expect(scene(6, "[fluix]", NULL), NULL, 0, SPH_ERROR_UNKNOWN_KEY,
           "test.ini:6: unknown section [fluix]; did you mean [fluid]?",
           NULL);
    expect(scene(0, NULL, NULL), typo_section, 1, SPH_ERROR_UNKNOWN_KEY,
           "override 1 'fluidd.viscosity=1': unknown section [fluidd]; "
           "did you mean [fluid]?", NULL);
    expect(scene(0, NULL, NULL), typo_key, 1, SPH_ERROR_UNKNOWN_KEY,
           "override 1 'fluid.viscosty=1': fluid.viscosty: unknown key; "
           "did you mean 'viscosity'?", NULL);
    /* nothing near: no hint. "visc" is 5 edits from viscosity and begins
    ** two keys; "mn" is one edit from "min" but has only 2 letters */
    assert_null(strstr(unknown_msg(scene(9, "visc = 1e-3", NULL), NULL, 0,
                                   buf, sizeof buf), "did you mean"));
    assert_non_null(strstr(buf, "fluid.visc: unknown key (known in"));
    assert_null(strstr(unknown_msg(scene(11, "mn = 0 0", NULL), NULL, 0,
                                   buf, sizeof buf), "did you mean"));
    assert_null(strstr(unknown_msg(scene(0, NULL, "[boundary]\n"), NULL, 0,
                                   buf, sizeof buf), "did you mean"));
}

static void test_scene_duplicate(void **state)
{
    (void)state;
    expect(scene(9, "stiffness = 2e4", NULL), NULL, 0, SPH_ERROR_DUPLICATE,
           "test.ini:9:", "fluid.stiffness");
    expect(scene(0, NULL, "[fluid]\ndensity = 1\n"), NULL, 0,
           SPH_ERROR_DUPLICATE, "test.ini:16:", "[fluid]");
}

static void test_scene_value(void **state)
{
    (void)state;
    expect(scene(8, "stiffness = abc", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:8:", "fluid.stiffness");
    expect(scene(8, "stiffness = 1e4x", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:8:", "fluid.stiffness");
    expect(scene(8, "stiffness = nan", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:8:", "fluid.stiffness");
    expect(scene(8, "stiffness = 1e999", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:8:", "fluid.stiffness");
    /* C99's strtod reads these, a scene does not: decimal numbers only */
    expect(scene(8, "stiffness = 0x2710", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:8:", "fluid.stiffness");
    expect(scene(8, "stiffness = inf", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:8:", "fluid.stiffness");
    expect(scene(12, "max = 0x1p-3 0.2", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:12:", "container.max");
    expect(scene(8, "stiffness =", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:8:", "fluid.stiffness");
    expect(scene(2, "dimension = 2.5", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:2:", "simulation.dimension");
    expect(scene(12, "max = 0.2 0.2 0.2", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:12:", "container.max");
    expect(scene(11, "min = 0", NULL), NULL, 0, SPH_ERROR_VALUE,
           "test.ini:11:", "container.min");
    expect(scene(0, NULL, "[output]\nboundary = maybe\n"), NULL, 0,
           SPH_ERROR_VALUE, "test.ini:17:", "output.boundary");
    expect(scene(0, NULL, "[particle]\nposition = 0.1 y\n"), NULL, 0,
           SPH_ERROR_VALUE, "test.ini:17:", "particle.position");
    expect(scene(12, "max = 0.2 0.2\n[simulation]", NULL), NULL, 0,
           SPH_ERROR_DUPLICATE, "test.ini:13:", "[simulation]");
    expect(scene(0, NULL, "periodic = w\n"), NULL, 0, SPH_ERROR_UNKNOWN_KEY,
           "test.ini:16:", "fluid_block.periodic");
    expect(scene(12, "max = 0.2 0.2\nperiodic = z", NULL), NULL, 0,
           SPH_ERROR_VALUE, "test.ini:13:", "container.periodic");
    expect(scene(5, "end_time = 0.1\nsolver = pcisph", NULL), NULL, 0,
           SPH_ERROR_VALUE, "test.ini:6:", "simulation.solver");
    expect(scene(5, "end_time = 0.1\nsolver_max_iterations = many", NULL),
           NULL, 0, SPH_ERROR_VALUE, "test.ini:6:",
           "simulation.solver_max_iterations");
}

/* A program that embeds the library may set LC_NUMERIC, e.g. to German,
** whose decimal point is ',' (strtod("0.005") then reads 0): the scene's
** numbers must read the same. The locale is compiled into a temporary
** directory (localedef, from Debian's locales; the test is skipped where
** it cannot be made); the world must have spacing 0.005 exactly and
** (0.1 / 0.005)^2 = 400 particles in its 0.1 m block, with the vector
** "0.2, 0.2" still two numbers; and an error message prints its numbers
** with '.' as in the C locale. */
static void test_scene_locale(void **state)
{
    char dir[] = "/tmp/sph_locale_XXXXXX", cmd[256], *text;
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    double v = 0;
    (void)state;
    if (!mkdtemp(dir))
        skip();
    snprintf(cmd, sizeof cmd, "localedef -i de_DE -f UTF-8 %s/de_DE.UTF-8 "
             ">/dev/null 2>&1", dir);
    if (system(cmd) == -1 || setenv("LOCPATH", dir, 1) != 0 ||
        !setlocale(LC_NUMERIC, "de_DE.UTF-8")) {
        snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
        (void)system(cmd);
        skip();
    }
    assert_true(strtod("0.005", NULL) == 0.0); /* the locale is in force */
    text = scene(3, "spacing = 0.005", NULL);
    memcpy(strstr(text, "max = 0.2 0.2"), "max = 0.2,0.2", 13);
    def.scene_text = text;
    assert_int_equal(sph_world_create(&def, &w), SPH_OK);
    assert_int_equal(sph_world_get_number(w, "simulation.spacing", &v),
                     SPH_OK);
    assert_true(v == 0.005);
    assert_int_equal(sph_world_count(w, SPH_FLUID), 400);
    sph_world_destroy(w);
    /* messages print numbers with '.' too (printf alone gives "1,5") */
    {
        const char *wide[] = {"simulation.smoothing_ratio=1.5"};
        def.overrides = wide;
        def.override_count = 1;
        assert_int_equal(sph_world_create(&def, &w), SPH_ERROR_RANGE);
        assert_non_null(strstr(sph_world_errmsg(w),
                               "simulation.smoothing_ratio = 1.5 (needs"));
        sph_world_destroy(w);
    }
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* Back to the C locale, also after a failed test_scene_locale. */
static int c_locale(void **state)
{
    (void)state;
    return setlocale(LC_NUMERIC, "C") ? 0 : -1;
}

static void test_scene_range(void **state)
{
    (void)state;
    expect(scene(3, "spacing = 0", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:3:", "simulation.spacing");
    expect(scene(3, "spacing = -0.01", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:3:", "simulation.spacing");
    expect(scene(2, "dimension = 4", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:2:", "simulation.dimension");
    expect(scene(4, "time_step = -1e-4", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:4:", "simulation.time_step");
    /* a step under end_time / 2^54 = 5.55e-18 s, at which t + dt would
       round to t before the end (scene.c, check_clock; the run had gone on
       for ever), and one just over it, which is taken */
    expect(scene(4, "time_step = 1e-30", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:4: simulation.time_step: 1e-30 s would take 1e+29 "
           "steps", "more than 2^54");
    expect(scene(4, "time_step = 5.5e-18", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:4:", "more than 2^54");
    expect(scene(4, "time_step = 5.6e-18", NULL), NULL, 0, SPH_OK, NULL,
           NULL);
    expect(scene(9, "viscosity = -1", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:9:", "fluid.viscosity");
    expect(scene(7, "density = 0", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:7:", "fluid.density");
    expect(scene(5, "end_time = 0.1\ncfl = 1.5", NULL), NULL, 0,
           SPH_ERROR_RANGE, "test.ini:6:", "simulation.cfl");
    expect(scene(12, "max = 0.2 0.2\nlayers = 1", NULL), NULL, 0,
           SPH_ERROR_RANGE, "test.ini:13:", "container.layers");
    /* geometry that does not fit */
    expect(scene(15, "max = 0.3 0.1", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:13:", "fluid_block");
    expect(scene(15, "max = 0.1 -0.1", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:13:", "fluid_block.max");
    expect(scene(15, "max = 0.1 0.005", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:13:", "thinner than one spacing");
    expect(scene(12, "max = -0.2 0.2", NULL), NULL, 0, SPH_ERROR_RANGE,
           "test.ini:10:", "container.max");
    expect(scene(0, NULL, "[fluid_block]\nmin = 0.05 0.05\nmax = 0.15 0.15\n"),
           NULL, 0, SPH_ERROR_RANGE, "test.ini:16:", "overlaps");
    expect(scene(0, NULL, "[particle]\nposition = 0.1 0.25\n"), NULL, 0,
           SPH_ERROR_RANGE, "test.ini:16:", "particle.position");
    expect(scene(0, NULL, "[obstacle]\nmin = 0.1 0.1\nmax = 0.3 0.3\n"), NULL,
           0, SPH_ERROR_RANGE, "test.ini:16:", "obstacle");
    /* obstacles cut fluid out of a block, but a block they cover whole
       (one obstacle or two halves) or a particle inside one is refused,
       where before it made a world short of that fluid (none at all: a
       summary of NaN) */
    expect(scene(0, NULL, "[obstacle]\nmin = 0 0\nmax = 0.1 0.1\n"), NULL, 0,
           SPH_ERROR_RANGE, "test.ini:13: fluid_block lies inside obstacles",
           "left out");
    expect(scene(0, NULL, "[obstacle]\nmin = 0 0\nmax = 0.05 0.1\n"
                          "[obstacle]\nmin = 0.05 0\nmax = 0.1 0.1\n"),
           NULL, 0, SPH_ERROR_RANGE, "test.ini:13:", "inside obstacles");
    expect(scene(0, NULL, "[obstacle]\nmin = 0 0\nmax = 0.05 0.1\n"), NULL, 0,
           SPH_OK, NULL, NULL);
    expect(scene(0, NULL, "[obstacle]\nmin = 0.12 0.12\nmax = 0.18 0.18\n"
                          "[particle]\nposition = 0.15 0.15\n"),
           NULL, 0, SPH_ERROR_RANGE, "test.ini:19: particle.position lies "
           "inside the obstacle at test.ini:16", NULL);
    expect(scene(0, NULL, "[obstacle]\nmin = 0.12 0.12\nmax = 0.18 0.18\n"
                          "[particle]\nposition = 0.15 0.19\n"),
           NULL, 0, SPH_OK, NULL, NULL);
    /* a particle inside a block sits on or between its lattice points
       (at 0.055 0.05 it starts at 1.45 rho0, and 0.01 s later the fluid
       moves at 0.78 m/s); on the block's face it is half a spacing from
       the nearest, as the lattice's next row would be */
    expect(scene(0, NULL, "[particle]\nposition = 0.055 0.05\n"), NULL, 0,
           SPH_ERROR_RANGE, "test.ini:16: particle.position lies inside the "
           "fluid_block at test.ini:13", NULL);
    expect(scene(0, NULL, "[particle]\nposition = 0.1 0.05\n"), NULL, 0,
           SPH_OK, NULL, NULL);
    /* two particles at one point stay together: by hand, each of the
       pair's sums (2.9) is twice one alone's and the pressure gradient
       between them is 0, so both get the same acceleration each step
       (measured before this check: still at one point after bouncing
       off the floor, 0.3 s); the same point across a periodic axis too;
       a quarter spacing apart they are two (they part on the floor) */
    expect(scene(0, NULL, "[particle]\nposition = 0.15 0.15\n"
                          "[particle]\nposition = 0.15 0.15\n"),
           NULL, 0, SPH_ERROR_RANGE, "test.ini:18: particle.position is the "
           "position of the particle at test.ini:16", "twice the mass");
    expect(scene(12, "max = 0.2 0.2\nperiodic = x",
                 "[particle]\nposition = 0 0.15\n"
                 "[particle]\nposition = 0.2 0.15\n"),
           NULL, 0, SPH_ERROR_RANGE, "test.ini:19:", "test.ini:17");
    expect(scene(0, NULL, "[particle]\nposition = 0.15 0.15\n"
                          "[particle]\nposition = 0.1525 0.15\n"),
           NULL, 0, SPH_OK, NULL, NULL);
    expect(scene(12, "max = 0.205 0.2\nperiodic = x", NULL), NULL, 0,
           SPH_ERROR_RANGE, "test.ini:10:", "container.periodic");
    expect(scene(12, "max = 0.05 0.2\nperiodic = x", NULL), NULL,
           0, SPH_ERROR_RANGE, "test.ini:10:", "under 6 spacings");
    expect(scene(5, "end_time = 0.1\nsolver_tolerance = 0", NULL), NULL, 0,
           SPH_ERROR_RANGE, "test.ini:6:", "simulation.solver_tolerance");
    expect(scene(5, "end_time = 0.1\nsolver_max_iterations = 1", NULL), NULL,
           0, SPH_ERROR_RANGE, "test.ini:6:",
           "simulation.solver_max_iterations");
    {
        /* dynamic walls take their pressure from the state equation,
           which iisph has not: refused at the key, in the file or set */
        static const char *const iisph[] = {"simulation.solver=iisph"};
        static const char *const dynamic[] = {
            "fluid.boundary_pressure=dynamic"};
        expect(scene(9, "viscosity = 1e-3\nboundary_pressure = dynamic",
                     NULL), iisph, 1, SPH_ERROR_RANGE, "test.ini:10:",
               "fluid.boundary_pressure = dynamic needs simulation.solver");
        expect(scene(5, "end_time = 0.1\nsolver = iisph", NULL), dynamic, 1,
               SPH_ERROR_RANGE, "override 1", "fluid.boundary_pressure");
        expect(scene(9, "viscosity = 1e-3\nboundary_pressure = dynamic",
                     NULL), NULL, 0, SPH_OK, NULL, NULL);
        /* so do extrapolated walls, from the fluid's */
        expect(scene(9, "viscosity = 1e-3\nboundary_pressure = extrapolated",
                     NULL), iisph, 1, SPH_ERROR_RANGE, "test.ini:10:",
               "fluid.boundary_pressure = extrapolated needs "
               "simulation.solver");
    }
    {
        /* a hydrostatic start compresses by the state equation along one
           gravity axis with walls: refused at the key otherwise */
        static const char *const iisph[] = {"simulation.solver=iisph"};
        static const char *const oblique[] = {"simulation.gravity=1 -9.81"};
        static const char *const none[] = {"simulation.gravity=0 0"};
        static const char *const wrap[] = {"container.periodic=y"};
        const char *text = scene(15, "max = 0.1 0.1\nhydrostatic = true",
                                 NULL);
        expect(text, NULL, 0, SPH_OK, NULL, NULL);
        expect(text, iisph, 1, SPH_ERROR_RANGE, "test.ini:16:",
               "fluid_block.hydrostatic = true needs simulation.solver");
        expect(text, oblique, 1, SPH_ERROR_RANGE, "test.ini:16:",
               "2 nonzero components");
        expect(text, none, 1, SPH_ERROR_RANGE, "test.ini:16:",
               "fluid_block.hydrostatic");
        expect(text, wrap, 1, SPH_ERROR_RANGE, "test.ini:16:",
               "along a periodic axis");
        {
            /* rho0 g H = 981 Pa over k = 500 Pa: refused, not squeezed */
            static const char *const soft[] = {"fluid.stiffness=500"};
            expect(text, soft, 1, SPH_ERROR_RANGE, "test.ini:16:",
                   "floor pressure rho0 |g| H = 981 Pa exceeds "
                   "fluid.stiffness = 500 Pa");
        }
        expect(scene(15, "max = 0.1 0.1\nhydrostatic = maybe", NULL), NULL, 0,
               SPH_ERROR_VALUE, "test.ini:16:", "fluid_block.hydrostatic");
    }
}

static void test_scene_missing(void **state)
{
    (void)state;
    expect(scene(8, "", NULL), NULL, 0, SPH_ERROR_MISSING, "test.ini:6:",
           "'stiffness'");
    /* iisph has no state equation: it needs no stiffness, and says so in
       the message wcsph gives */
    expect(scene(8, "", NULL), NULL, 0, SPH_ERROR_MISSING, "test.ini:6:",
           "unused by iisph");
    {
        static const char *const iisph[] = {"simulation.solver=iisph"};
        double k = -1;
        sph_world *w = NULL;
        sph_world_def def = sph_default_world_def();
        def.scene_text = scene(8, "", NULL);
        def.overrides = iisph;
        def.override_count = 1;
        assert_int_equal(sph_world_create(&def, &w), SPH_OK);
        assert_int_equal(sph_world_get_number(w, "simulation.solver", &k),
                         SPH_OK);
        assert_true(k == 1.0); /* the word's index in wcsph|iisph */
        sph_world_destroy(w);
    }
    expect(scene(2, "", NULL), NULL, 0, SPH_ERROR_MISSING, "test.ini:1:",
           "'dimension'");
    expect(scene(15, "", NULL), NULL, 0, SPH_ERROR_MISSING, "test.ini:13:",
           "'max'");
    {
        /* no [fluid] section at all */
        char *t = scene(0, NULL, NULL);
        char *f = strstr(t, "[fluid]\n");
        memcpy(f, "[fluix]", 7);
        expect(t, NULL, 0, SPH_ERROR_UNKNOWN_KEY, "test.ini:6:", "[fluix]");
    }
    expect(scene(13, "[obstacle]", NULL), NULL, 0, SPH_ERROR_MISSING,
           "test.ini:10:", "no fluid");
}

static void test_scene_too_large(void **state)
{
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    (void)state;
    /* 1e-6 m in a 0.1 m block: 1e10 particles, past any index */
    expect(scene(3, "spacing = 1e-6", NULL), NULL, 0, SPH_ERROR_TOO_LARGE,
           "test.ini:3:", "simulation.spacing");
    /* 1e-4 m: 1e6 particles, but a memory limit of 1 MB */
    def.scene_text = scene(3, "spacing = 1e-4", NULL);
    def.scene_path = "test.ini";
    def.memory_limit = 1 << 20;
    assert_int_equal(sph_world_create(&def, &w), SPH_ERROR_TOO_LARGE);
    assert_non_null(strstr(sph_world_errmsg(w), "test.ini:3:"));
    assert_non_null(strstr(sph_world_errmsg(w), "GiB"));
    sph_world_destroy(w);
}

static void test_scene_overrides(void **state)
{
    const char *ok[] = {"fluid.stiffness=2e4", "output.frame_interval = 0.5",
                        "fluid_block.max=0.05 0.1"};
    const char *bad_value[] = {"fluid.stiffness=soft"};
    const char *bad_key[] = {"fluid.stifness=1"};
    const char *bad_form[] = {"fluid-stiffness"};
    const char *two_blocks[] = {"fluid_block.max=0.05 0.05"};
    const char *indexed[] = {"fluid_block[1].max=0.2 0.15",
                             "fluid_block[0].max=0.1 0.05"};
    const char *past[] = {"fluid_block[2].max=0.2 0.05"};
    const char *new_section[] = {"output.stats_interval=5"};
    sph_world *w;
    double v;
    (void)state;
    w = make_world(scene(0, NULL, NULL), ok, 3, 1);
    assert_int_equal(sph_world_get_number(w, "fluid.stiffness", &v), SPH_OK);
    assert_near(v, 2e4, 0);
    assert_int_equal(sph_world_get_number(w, "output.frame_interval", &v),
                     SPH_OK);
    assert_near(v, 0.5, 0);
    assert_int_equal(sph_world_count(w, SPH_FLUID), 5 * 10);
    /* defaults */
    assert_int_equal(sph_world_get_number(w, "simulation.cfl", &v), SPH_OK);
    assert_near(v, 0.4, 0);
    assert_int_equal(sph_world_get_number(w, "container.layers", &v), SPH_OK);
    assert_near(v, 2, 0);
    assert_int_equal(sph_world_get_number(w, "fluid.clamp_negative_pressure",
                                          &v), SPH_OK);
    assert_near(v, 1, 0);
    assert_int_equal(sph_world_get_number(w, "fluid.boundary_viscosity", &v),
                     SPH_OK);
    assert_near(v, 1e-3, 0);
    assert_int_equal(sph_world_get_number(w, "fluid.nothing", &v),
                     SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_get_number(w, "container.min", &v),
                     SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_get_number(w, "nodot", &v),
                     SPH_ERROR_ARGUMENT);
    sph_world_destroy(w);
    w = make_world(scene(0, NULL, NULL), new_section, 1, 1);
    assert_int_equal(sph_world_get_number(w, "output.stats_interval", &v),
                     SPH_OK);
    assert_near(v, 5, 0);
    sph_world_destroy(w);

    expect(scene(0, NULL, NULL), bad_value, 1, SPH_ERROR_VALUE,
           "override 1 'fluid.stiffness=soft'", "fluid.stiffness");
    expect(scene(0, NULL, NULL), bad_key, 1, SPH_ERROR_UNKNOWN_KEY,
           "override 1", "fluid.stifness");
    expect(scene(0, NULL, NULL), bad_form, 1, SPH_ERROR_SYNTAX,
           "fluid-stiffness", "section.key=value");
    {
        const char *extra = "[fluid_block]\nmin = 0.1 0.1\nmax = 0.2 0.2\n";
        expect(scene(0, NULL, extra), two_blocks, 1, SPH_ERROR_SYNTAX,
               "fluid_block[N]", NULL);
        w = make_world(scene(0, NULL, extra), indexed, 2, 1);
        /* 10 x 5 + 10 x 5 */
        assert_int_equal(sph_world_count(w, SPH_FLUID), 100);
        sph_world_destroy(w);
        expect(scene(0, NULL, extra), past, 1, SPH_ERROR_RANGE,
               "no instance 2", NULL);
    }
}

static void test_scene_keys_table(void **state)
{
    sph_key_info k;
    int32_t i, found = 0;
    (void)state;
    for (i = 0; sph_scene_key(i, &k) == SPH_OK; i++) {
        assert_non_null(k.section);
        assert_non_null(k.doc);
        assert_true(strlen(k.doc) > 10);
        if (strcmp(k.section, "simulation") == 0 &&
            strcmp(k.key, "spacing") == 0) {
            found = 1;
            assert_null(k.default_value); /* required */
            assert_string_equal(k.unit, "m");
        }
    }
    assert_true(found);
    assert_true(i > 20);
    assert_int_equal(sph_scene_key(i, &k), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_scene_key(-1, &k), SPH_ERROR_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_valid),
        cmocka_unit_test(test_scene_io),
        cmocka_unit_test(test_scene_syntax),
        cmocka_unit_test(test_scene_unknown),
        cmocka_unit_test(test_scene_hints),
        cmocka_unit_test(test_scene_duplicate),
        cmocka_unit_test(test_scene_value),
        cmocka_unit_test_teardown(test_scene_locale, c_locale),
        cmocka_unit_test(test_scene_range),
        cmocka_unit_test(test_scene_missing),
        cmocka_unit_test(test_scene_too_large),
        cmocka_unit_test(test_scene_overrides),
        cmocka_unit_test(test_scene_keys_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
