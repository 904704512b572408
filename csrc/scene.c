/*
** scene.c - the scene format: one table lists every key with its type,
** default, range, unit and meaning. The table drives parsing, validation,
** defaults, sph_world_get_number and the documentation (sph_scene_key).
*/
#include "scene.h"
#include "ini.h"
#include "sph.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum key_type {
    KT_NUMBER,
    KT_INTEGER,
    KT_VECTOR,
    KT_BOOL,
    KT_AXES,
    KT_WORD      /* one of the words in range, stored as its index */
} key_type;

typedef struct key_spec {
    const char *section, *key;
    key_type type;
    const char *def;     /* default in scene syntax; NULL: required or derived */
    double lo, hi;       /* allowed range */
    unsigned char lo_open, hi_open;
    const char *range, *unit, *doc;
    size_t offset;       /* into sph_scene, or into the item of a repeatable
                            section */
} key_spec;

#define INF HUGE_VAL
#define SIM(f) offsetof(sph_scene, f)
#define BOX(f) offsetof(sph_scene_box, f)
#define PART(f) offsetof(sph_scene_particle, f)

static const key_spec KEYS[] = {
    {"simulation", "dimension", KT_INTEGER, NULL, 2, 3, 0, 0, "2 or 3", "",
     "Space dimension.", SIM(dimension)},
    {"simulation", "spacing", KT_NUMBER, NULL, 0, INF, 1, 0, "> 0", "m",
     "Particle spacing dx; the particle mass is rho0 dx^d / S, S the "
     "lattice kernel sum (see above).", SIM(spacing)},
    {"simulation", "smoothing_ratio", KT_NUMBER, "1", 1, 2, 0, 0, "1 to 2",
     "",
     "Smoothing length h over spacing; 1 is the report's h = dx (kernel "
     "support 2 dx); 1.1 makes the gradient exact to 0.4 % on square and "
     "hexagonal packings alike.", SIM(smoothing_ratio)},
    {"simulation", "time_step", KT_NUMBER, NULL, 0, INF, 1, 0, "> 0", "s",
     "Time step; with adaptive = true the largest step allowed. At "
     "least end_time / 2^54, under which t + dt would round to t before "
     "the end.",
     SIM(time_step)},
    {"simulation", "end_time", KT_NUMBER, NULL, 0, INF, 1, 0, "> 0", "s",
     "Simulated time at which a run stops.", SIM(end_time)},
    {"simulation", "gravity", KT_VECTOR, "0 -9.81 0", 0, 0, 0, 0, "any",
     "m/s^2",
     "Gravity (any uniform body acceleration), d numbers; y is up.",
     SIM(gravity)},
    {"simulation", "adaptive", KT_BOOL, "false", 0, 1, 0, 0, "true/false", "",
     "Choose dt each step from the CFL bounds (see cfl).", SIM(adaptive)},
    {"simulation", "cfl", KT_NUMBER, "0.4", 0, 1, 1, 0, "(0, 1]", "",
     "CFL number lambda: dt = min(lambda h/v_max, lambda h/c, "
     "lambda sqrt(h/a_max), 0.125 h^2/nu, lambda h/sqrt(g H), "
     "time_step), h the spacing, g H the range of -g.x over the fluid "
     "(periodic axes left out); iisph drops lambda h/c.", SIM(cfl)},
    {"simulation", "threads", KT_INTEGER, "0", 0, 4096, 0, 0, "0 to 4096", "",
     "OpenMP threads; 0 = OpenMP default. The CLI's --threads overrides.",
     SIM(threads)},
    {"simulation", "solver", KT_WORD, "wcsph", 0, 0, 0, 0, "wcsph|iisph", "",
     "Pressure solver: wcsph, the report's state equation (fluid.stiffness "
     "sets the speed of sound and so the time step); iisph, implicit "
     "incompressible SPH (Ihmsen et al. 2014), which solves for the "
     "pressure that keeps the density at rho0, so the time step is bounded "
     "by the flow speed only.", SIM(solver)},
    {"simulation", "solver_tolerance", KT_NUMBER, "0.001", 0, 0.1, 1, 0,
     "(0, 0.1]", "",
     "iisph: the mean compression (rho - rho0)/rho0 predicted for the end "
     "of the step at which the pressure iteration stops.",
     SIM(solver_tolerance)},
    {"simulation", "solver_max_iterations", KT_INTEGER, "100", 2, 100000, 0,
     0, "2 to 100000", "",
     "iisph: most pressure iterations per step; a step that reaches it "
     "goes on with the pressure it has (stats.csv: solver_error).",
     SIM(solver_max_iterations)},

    {"fluid", "density", KT_NUMBER, NULL, 0, INF, 1, 0, "> 0", "kg/m^3",
     "Rest density rho0.", SIM(density)},
    {"fluid", "stiffness", KT_NUMBER, NULL, 0, INF, 1, 0, "> 0", "Pa",
     "Stiffness k of the state equation p = k((rho/rho0)^gamma - 1); "
     "required by wcsph, unused by iisph.", SIM(stiffness)},
    {"fluid", "viscosity", KT_NUMBER, NULL, 0, INF, 0, 0, ">= 0", "m^2/s",
     "Kinematic viscosity nu of the Laplacian form (report 2.8).",
     SIM(viscosity)},
    {"fluid", "boundary_viscosity", KT_NUMBER, NULL, 0, INF, 0, 0, ">= 0",
     "m^2/s",
     "Viscosity between fluid and boundary particles (wall friction); "
     "0 = free slip. Default: fluid.viscosity (no slip).",
     SIM(boundary_viscosity)},
    {"fluid", "exponent", KT_NUMBER, "1", 1, 10, 0, 0, "1 to 10", "",
     "Tait exponent gamma; 1 is the report's state equation (2.10).",
     SIM(exponent)},
    {"fluid", "clamp_negative_pressure", KT_BOOL, "true", 0, 1, 0, 0,
     "true/false", "",
     "Set negative pressures to 0 (free surfaces without tension).",
     SIM(clamp_negative_pressure)},
    {"fluid", "boundary_pressure", KT_WORD, "mirrored", 0, 0, 0, 0,
     "mirrored|conservative|dynamic|extrapolated", "",
     "Fluid-boundary pressure: mirrored, p_b = p_i (report 3.3, 2 p_i/rho_i^2); "
     "conservative, p_i/rho_i^2 only, the force that follows from the "
     "internal energy, which keeps inviscid flows' energy (use >= 3 "
     "layers); dynamic, the boundary particles' own density and pressure "
     "(Crespo et al. 2007), also energy-conserving; extrapolated, each "
     "boundary particle's pressure from the fluid's around it plus the "
     "hydrostatic difference rho (g - a_wall) . (x_b - x_f) (Adami et al. "
     "2012), exact for a fluid at rest.",
     SIM(boundary_pressure)},
    {"fluid", "viscosity_correction", KT_BOOL, "false", 0, 1, 0, 0,
     "true/false", "",
     "Divide the viscosity term by its shear factor C on the square "
     "lattice the fluid starts on (C = 0.659 in 2-D, 0.708 in 3-D at h = "
     "dx), for laminar flows that keep that lattice.",
     SIM(viscosity_correction)},
    {"fluid", "gradient_correction", KT_BOOL, "false", 0, 1, 0, 0,
     "true/false", "",
     "Correct the kernel gradient of the pressure force by the matrix of "
     "Bonet & Lok (1999), which makes it exact for a linear pressure in "
     "any particle arrangement: without it a sheared arrangement under "
     "gravity feels a sideways force of about 0.01 g, which drives slow "
     "viscous flows. Blended to the report's gradient where a particle's "
     "neighbourhood is less than half full (free surfaces, splashes); "
     "wcsph only.",
     SIM(gradient_correction)},

    {"container", "min", KT_VECTOR, NULL, 0, 0, 0, 0, "below max", "m",
     "Lower corner of the inside of the container (walls lie outside).",
     SIM(container_min)},
    {"container", "max", KT_VECTOR, NULL, 0, 0, 0, 0, "above min", "m",
     "Upper corner of the inside of the container.", SIM(container_max)},
    {"container", "layers", KT_INTEGER, "2", 2, 16, 0, 0, "2 to 16", "",
     "Layers of boundary particles in each wall.", SIM(layers)},
    {"container", "periodic", KT_AXES, "none", 0, 0, 0, 0,
     "none, or axes from x y z", "",
     "Axes without walls where particles wrap around (e.g. x); the "
     "container length there must be a multiple of spacing, >= 6 spacings.",
     SIM(periodic)},

    {"fluid_block", "min", KT_VECTOR, NULL, 0, 0, 0, 0, "inside container",
     "m", "Lower corner of a block of fluid filled at spacing h.", BOX(min)},
    {"fluid_block", "max", KT_VECTOR, NULL, 0, 0, 0, 0, "inside container",
     "m", "Upper corner of the block.", BOX(max)},
    {"fluid_block", "velocity", KT_VECTOR, "0 0 0", 0, 0, 0, 0, "any", "m/s",
     "Initial velocity of the block's particles.", BOX(velocity)},
    {"fluid_block", "hydrostatic", KT_BOOL, "false", 0, 1, 0, 0,
     "true/false", "",
     "Start the block in hydrostatic equilibrium, its top the free "
     "surface: each row sits compressed to the density the state equation "
     "gives for p = rho0 |g| d, d its depth below the top at rest density, "
     "so the fluid does not first fall and ring at the speed of sound. "
     "Needs gravity along one axis, not a periodic one, a floor pressure "
     "rho0 |g| H of at most fluid.stiffness, and simulation.solver = wcsph "
     "(iisph's first solve finds the hydrostatic pressure).",
     BOX(hydrostatic)},

    {"particle", "position", KT_VECTOR, NULL, 0, 0, 0, 0, "inside container",
     "m", "Position of a single fluid particle.", PART(position)},
    {"particle", "velocity", KT_VECTOR, "0 0 0", 0, 0, 0, 0, "any", "m/s",
     "Initial velocity of the particle.", PART(velocity)},

    {"obstacle", "min", KT_VECTOR, NULL, 0, 0, 0, 0, "inside the walls", "m",
     "Lower corner of a solid box filled with boundary particles.",
     BOX(min)},
    {"obstacle", "max", KT_VECTOR, NULL, 0, 0, 0, 0, "inside the walls", "m",
     "Upper corner of the box (at least one spacing thick).", BOX(max)},
    {"obstacle", "velocity", KT_VECTOR, "0 0 0", 0, 0, 0, 0, "any", "m/s",
     "Velocity at which the box translates from move_from to move_until, "
     "a prescribed motion the fluid does not change; it then stays put.",
     BOX(velocity)},
    {"obstacle", "move_from", KT_NUMBER, "0", 0, INF, 0, 0, ">= 0", "s",
     "Time before which the box rests (to let the fluid settle, e.g.); "
     "its translation and oscillation start then.", BOX(move_from)},
    {"obstacle", "move_until", KT_NUMBER, "0", 0, INF, 0, 0, ">= 0", "s",
     "Time at which the box stops; needed with a velocity, after "
     "move_from. The moved box must stay inside the walls (on periodic "
     "axes it wraps).",
     BOX(move_until)},
    {"obstacle", "amplitude", KT_VECTOR, "0 0 0", 0, 0, 0, 0, "any", "m",
     "Amplitude A of an oscillation the box adds to its translation, "
     "A sin(2 pi (t - move_from) / period) from move_from to the end of "
     "the run (a piston wave maker, e.g.); it starts from its place "
     "with velocity 2 pi A / period (see ramp). The swept box must stay "
     "inside the walls.",
     BOX(amplitude)},
    {"obstacle", "period", KT_NUMBER, "0", 0, INF, 0, 0, ">= 0", "s",
     "Period of the oscillation; needed with an amplitude.", BOX(period)},
    {"obstacle", "ramp", KT_NUMBER, "0", 0, INF, 0, 0, ">= 0", "s",
     "Time over which the oscillation's amplitude grows smoothly from 0 "
     "to A, as (1 - cos(pi (t - move_from) / ramp)) / 2, so the box "
     "starts at rest; 0 = the full amplitude at once. Needs an "
     "amplitude.",
     BOX(ramp)},
    {"obstacle", "density", KT_NUMBER, "0", 0, INF, 0, 0, ">= 0", "kg/m^3",
     "Density of a body free to translate: > 0 makes it float or sink "
     "under gravity and the fluid's force, its mass the density times its "
     "box's volume (per metre of depth in 2-D); it turns only with "
     "obstacle.rotates, and the container's walls and the other obstacles "
     "stop it. 0 = fixed, or the prescribed motion of velocity and "
     "amplitude, which it excludes. Needs walls on every axis and a box "
     "inside the container.",
     BOX(density)},
    {"obstacle", "rotates", KT_BOOL, "false", 0, 1, 0, 0, "true/false", "",
     "A floating obstacle that also turns about its centre (a uniform "
     "box's centre of mass) under the fluid's torque; false = held by "
     "guides, translating only. The container's walls and the other "
     "obstacles stop its corners by inelastic impulses (frictionless "
     "unless obstacle.friction) that turn it too. "
     "Needs obstacle.density > 0, and a boundary_pressure other than "
     "extrapolated.",
     BOX(rotates)},
    {"obstacle", "spin", KT_NUMBER, "0", -INF, INF, 0, 0, "any", "rad/s",
     "Angular velocity at t = 0 about the z axis (counter-clockwise seen "
     "from +z, in 2-D the plane's) of an obstacle that rotates.",
     BOX(spin)},
    {"obstacle", "friction", KT_NUMBER, "0", 0, INF, 0, 0, ">= 0", "",
     "Coulomb's coefficient mu of a floating obstacle's contacts with the "
     "container's walls and the other obstacles (a contact takes the "
     "larger mu of its two bodies; the walls' is 0): the contact's "
     "impulse along its face is at most mu times the one across it, and "
     "stops the sliding where it can (static friction), so a box on a "
     "slope of tan(angle) < mu stays put. 0 = frictionless. Not the "
     "fluid's drag on the box, which is fluid.boundary_viscosity.",
     BOX(friction)},

    {"output", "frame_interval", KT_NUMBER, "0.02", 0, INF, 0, 0, ">= 0", "s",
     "Simulated time between VTK frames; 0 = first and last frame only.",
     SIM(frame_interval)},
    {"output", "stats_interval", KT_INTEGER, "1", 1, 1e9, 0, 0, ">= 1",
     "steps", "Steps between rows of stats.csv.", SIM(stats_interval)},
    {"output", "boundary", KT_BOOL, "true", 0, 1, 0, 0, "true/false", "",
     "Write the boundary particles to boundary.vtp.", SIM(write_boundary)},
};

#define KEY_COUNT ((int32_t)(sizeof KEYS / sizeof KEYS[0]))
/* sph_scene.numbers holds a value per key: the table must fit (C99 has
** no static_assert; a negative array size stops the build) */
typedef char sph__keys_fit_numbers
    [sizeof KEYS / sizeof KEYS[0] <=
             sizeof ((sph_scene *)0)->numbers / sizeof(double)
         ? 1
         : -1];

typedef struct section_spec {
    const char *name;
    int repeatable;
    int required;
} section_spec;

static const section_spec SECTIONS[] = {
    {"simulation", 0, 1}, {"fluid", 0, 1},      {"container", 0, 1},
    {"output", 0, 0},     {"fluid_block", 1, 0}, {"particle", 1, 0},
    {"obstacle", 1, 0},
};

#define SECTION_COUNT ((int32_t)(sizeof SECTIONS / sizeof SECTIONS[0]))

static const section_spec *find_section(const char *name)
{
    int32_t i;
    for (i = 0; i < SECTION_COUNT; i++)
        if (strcmp(SECTIONS[i].name, name) == 0)
            return &SECTIONS[i];
    return NULL;
}

static int32_t find_key(const char *section, const char *key)
{
    int32_t i;
    for (i = 0; i < KEY_COUNT; i++)
        if (strcmp(KEYS[i].section, section) == 0 &&
            strcmp(KEYS[i].key, key) == 0)
            return i;
    return -1;
}

/* Lists the keys of a section into buf: "a, b, c". */
static void key_list(const char *section, char *buf, size_t size)
{
    int32_t i;
    size_t used = 0;
    buf[0] = '\0';
    for (i = 0; i < KEY_COUNT; i++) {
        if (strcmp(KEYS[i].section, section) != 0)
            continue;
        used += (size_t)snprintf(buf + used, used < size ? size - used : 0,
                                 "%s%s", used ? ", " : "", KEYS[i].key);
    }
}

/* ---- hints for misspelt names ------------------------------------------ */

#define HINT_LEN 32 /* longer names get no hint */

/* The optimal string alignment distance of a and b: the fewest
** insertions, deletions, substitutions and swaps of two neighbouring
** characters that turn one into the other (Damerau 1964); HINT_LEN + 1
** when either is longer than HINT_LEN. */
static int32_t name_distance(const char *a, const char *b)
{
    int32_t d[HINT_LEN + 1][HINT_LEN + 1];
    int32_t i, j, n = (int32_t)strlen(a), m = (int32_t)strlen(b);
    if (n > HINT_LEN || m > HINT_LEN)
        return HINT_LEN + 1;
    for (i = 0; i <= n; i++)
        d[i][0] = i;
    for (j = 0; j <= m; j++)
        d[0][j] = j;
    for (i = 1; i <= n; i++)
        for (j = 1; j <= m; j++) {
            int32_t best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < best)
                best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best)
                best = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] &&
                a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[n][m];
}

/* Whether a name at distance dist from what was written (of length len)
** is close enough to suggest: at most 2 edits, and fewer than half the
** written name's characters, so "min" does not suggest "max". */
static int near_name(int32_t dist, size_t len)
{
    return dist <= 2 && (size_t)(2 * dist) < len;
}

/* The hint for key, unknown in [section], into buf ("" when none):
** "; 'viscosity' is a key of [fluid]" (every section that has it), else
** "; did you mean 'spacing'?" for the nearest key of the section, or for
** the one key of the section that key begins ("frame": frame_interval). */
static void key_hint(const char *section, const char *key, char *buf,
                     size_t size)
{
    int32_t i, best = -1, best_dist = HINT_LEN + 1, prefix = -1, prefixes = 0;
    size_t used = 0, len = strlen(key);
    buf[0] = '\0';
    for (i = 0; i < KEY_COUNT; i++) /* a key is once in a section */
        if (strcmp(KEYS[i].key, key) == 0) {
            if (used)
                used += (size_t)snprintf(buf + used,
                                         used < size ? size - used : 0,
                                         ", [%s]", KEYS[i].section);
            else
                used = (size_t)snprintf(buf, size, "; '%s' is a key of [%s]",
                                        key, KEYS[i].section);
        }
    if (used)
        return;
    for (i = 0; i < KEY_COUNT; i++) {
        int32_t dist;
        if (strcmp(KEYS[i].section, section) != 0)
            continue;
        if (len >= 3 && strncmp(KEYS[i].key, key, len) == 0) {
            prefix = i;
            prefixes++;
        }
        dist = name_distance(key, KEYS[i].key);
        if (near_name(dist, len) && dist < best_dist) {
            best = i;
            best_dist = dist;
        }
    }
    if (best < 0 && prefixes == 1)
        best = prefix;
    if (best >= 0)
        snprintf(buf, size, "; did you mean '%s'?", KEYS[best].key);
}

/* The hint for an unknown section name, into buf ("" when none). */
static void section_hint(const char *name, char *buf, size_t size)
{
    int32_t i, best = -1, best_dist = HINT_LEN + 1;
    buf[0] = '\0';
    for (i = 0; i < SECTION_COUNT; i++) {
        int32_t dist = name_distance(name, SECTIONS[i].name);
        if (near_name(dist, strlen(name)) && dist < best_dist) {
            best = i;
            best_dist = dist;
        }
    }
    if (best >= 0)
        snprintf(buf, size, "; did you mean [%s]?", SECTIONS[best].name);
}

/* ---- values ----------------------------------------------------------- */

typedef struct parse_ctx {
    const sph_ini *ini;
    sph_error *err;
    int32_t dimension;
    const sph_scene *scene; /* the single sections, once read */
} parse_ctx;

/* One decimal number from *s up to a space, tab, comma or the end, past
** which *s then points: digits, signs, '.' and an exponent only (no hex,
** inf or nan), finite and not out of range. strtod reads the decimal
** point of the process's LC_NUMERIC, which a program embedding the
** library may have set (e.g. to "de_DE", where it is ','): the '.' of the
** scene is swapped for that point (found by printing 0.5, which unlike
** localeconv is thread-safe) before strtod sees it, as Lua's l_str2d
** does, so scenes read the same in any locale. */
static int parse_number(const char **s, double *out)
{
    char text[128], point[8], half[16], *end;
    size_t n = 0, plen;
    const char *p = *s;
    snprintf(half, sizeof half, "%.1f", 0.5); /* "0.5", "0,5", ... */
    plen = strlen(half) - 2;
    if (plen == 0 || plen >= sizeof point)
        return 0;
    memcpy(point, half + 1, plen);
    for (; *p && *p != ' ' && *p != '\t' && *p != ','; p++) {
        const char *add = p;
        size_t len = 1;
        if (!strchr("0123456789+-.eE", *p))
            return 0;
        if (*p == '.')
            add = point, len = plen;
        if (n + len >= sizeof text)
            return 0;
        memcpy(text + n, add, len);
        n += len;
    }
    text[n] = '\0';
    errno = 0;
    *out = strtod(text, &end);
    *s = p;
    return n > 0 && *end == '\0' && errno != ERANGE && isfinite(*out);
}

static int parse_double(const char *s, double *out)
{
    return parse_number(&s, out) && *s == '\0';
}

static int in_range(const key_spec *k, double v)
{
    if (k->lo_open ? !(v > k->lo) : !(v >= k->lo))
        return 0;
    if (k->hi_open ? !(v < k->hi) : !(v <= k->hi))
        return 0;
    return 1;
}

static int parse_bool(const char *s, int32_t *out)
{
    static const char *const yes[] = {"true", "yes", "on", "1"};
    static const char *const no[] = {"false", "no", "off", "0"};
    size_t i;
    for (i = 0; i < 4; i++) {
        if (strcmp(s, yes[i]) == 0)
            return *out = 1, 1;
        if (strcmp(s, no[i]) == 0)
            return *out = 0, 1;
    }
    return 0;
}

/* Space-separated numbers: exactly dim of them, or (lenient, for defaults)
** at least dim, of which the first dim count. */
static int parse_vector(const char *s, int32_t dim, int lenient, double *out)
{
    int32_t n = 0;
    out[0] = out[1] = out[2] = 0.0;
    for (;;) {
        double v;
        while (*s == ' ' || *s == '\t' || *s == ',')
            s++;
        if (*s == '\0')
            break;
        if (!parse_number(&s, &v))
            return 0;
        if (n < 3)
            out[n] = v;
        n++;
    }
    if (lenient)
        return n >= dim;
    if (n != dim)
        return 0;
    return 1;
}

static int parse_axes(const char *s, int32_t dim, int32_t *out)
{
    out[0] = out[1] = out[2] = 0;
    if (strcmp(s, "none") == 0)
        return 1;
    for (; *s; s++) {
        int axis;
        if (*s == ' ')
            continue;
        axis = *s - 'x';
        if (axis < 0 || axis >= dim || out[axis])
            return 0;
        out[axis] = 1;
    }
    return 1;
}

/* Parses value into base + k->offset; where/name describe it in messages. */
static int32_t parse_value(parse_ctx *c, const key_spec *k, const char *value,
                           int is_default, const char *where, void *base)
{
    char *field = (char *)base + k->offset;
    sph_error *err = c->err;
    double d;
    int32_t i32;
    char *end;
    long l;

    switch (k->type) {
    case KT_NUMBER:
        if (!parse_double(value, &d))
            return sph__fail(err, SPH_ERROR_VALUE,
                             "%s: %s.%s: expected a number, got '%s'", where,
                             k->section, k->key, value);
        if (!in_range(k, d))
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: %s.%s = %s: out of range (must be %s)",
                             where, k->section, k->key, value, k->range);
        memcpy(field, &d, sizeof d);
        return SPH_OK;
    case KT_INTEGER:
        errno = 0;
        l = strtol(value, &end, 10);
        if (end == value || *end != '\0' || errno == ERANGE)
            return sph__fail(err, SPH_ERROR_VALUE,
                             "%s: %s.%s: expected an integer, got '%s'",
                             where, k->section, k->key, value);
        if (!in_range(k, (double)l))
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: %s.%s = %s: out of range (must be %s)",
                             where, k->section, k->key, value, k->range);
        i32 = (int32_t)l;
        memcpy(field, &i32, sizeof i32);
        return SPH_OK;
    case KT_BOOL:
        if (!parse_bool(value, &i32))
            return sph__fail(err, SPH_ERROR_VALUE,
                             "%s: %s.%s: expected true or false, got '%s'",
                             where, k->section, k->key, value);
        memcpy(field, &i32, sizeof i32);
        return SPH_OK;
    case KT_VECTOR: {
        double v[3];
        if (!parse_vector(value, c->dimension, is_default, v))
            return sph__fail(err, SPH_ERROR_VALUE,
                             "%s: %s.%s: expected %d space-separated "
                             "numbers, got '%s'", where, k->section, k->key,
                             c->dimension, value);
        memcpy(field, v, sizeof v);
        return SPH_OK;
    }
    case KT_WORD: {
        /* the words are listed in k->range as "a|b|c" */
        const char *r = k->range;
        int32_t index = 0;
        size_t n = strlen(value);
        while (*r) {
            const char *bar = strchr(r, '|');
            size_t len = bar ? (size_t)(bar - r) : strlen(r);
            if (len == n && strncmp(r, value, n) == 0) {
                memcpy(field, &index, sizeof index);
                return SPH_OK;
            }
            index++;
            r += len + (bar != NULL);
        }
        return sph__fail(err, SPH_ERROR_VALUE,
                         "%s: %s.%s: expected one of %s, got '%s'", where,
                         k->section, k->key, k->range, value);
    }
    case KT_AXES: {
        int32_t axes[3];
        if (!parse_axes(value, c->dimension, axes))
            return sph__fail(err, SPH_ERROR_VALUE,
                             "%s: %s.%s: expected none or axis letters among "
                             "%s, got '%s'", where, k->section, k->key,
                             c->dimension == 2 ? "x y" : "x y z", value);
        memcpy(field, axes, sizeof axes);
        return SPH_OK;
    }
    }
    return SPH_OK;
}

static const sph_ini_entry *find_entry(const sph_ini *ini, int32_t section,
                                       const char *key)
{
    int32_t i;
    for (i = 0; i < ini->entry_count; i++)
        if (ini->entries[i].section == section &&
            strcmp(ini->entries[i].key, key) == 0)
            return &ini->entries[i];
    return NULL;
}

static int32_t find_instance(const sph_ini *ini, const char *name)
{
    int32_t i;
    for (i = 0; i < ini->section_count; i++)
        if (strcmp(ini->sections[i].name, name) == 0)
            return i;
    return -1;
}

static void section_where(const sph_ini *ini, int32_t s, char *buf,
                          size_t size)
{
    int32_t i;
    if (s >= 0 && ini->sections[s].line > 0) {
        snprintf(buf, size, "%s:%d", ini->file, ini->sections[s].line);
        return;
    }
    /* a section an override made: the first override into it */
    for (i = 0; s >= 0 && i < ini->entry_count; i++)
        if (ini->entries[i].section == s && ini->entries[i].override > 0) {
            sph__ini_where(ini, &ini->entries[i], buf, size);
            return;
        }
    snprintf(buf, size, "%s", ini->file);
}

/* fluid_block.hydrostatic = true (at where): the state equation's
** compression along one gravity axis with walls (geometry.c). */
static int32_t check_hydrostatic(parse_ctx *c, const sph_scene_box *b,
                                 const char *where)
{
    const sph_scene *s = c->scene;
    int32_t a, u = 0, axes = 0;
    double head;
    if (!b->hydrostatic)
        return SPH_OK;
    if (s->solver == SPH_SOLVER_IISPH)
        return sph__fail(c->err, SPH_ERROR_RANGE,
                         "%s: fluid_block.hydrostatic = true needs "
                         "simulation.solver = wcsph: it compresses the block "
                         "by the state equation, which iisph does not use "
                         "(its first solve finds the hydrostatic pressure)",
                         where);
    for (a = 0; a < s->dimension; a++)
        if (s->gravity[a] != 0.0)
            u = a, axes++;
    if (axes != 1 || s->periodic[u])
        return sph__fail(c->err, SPH_ERROR_RANGE,
                         "%s: fluid_block.hydrostatic = true needs "
                         "simulation.gravity along one axis with walls "
                         "(gravity has %d nonzero components%s)", where, axes,
                         axes == 1 ? ", along a periodic axis" : "");
    /* the floor's pressure rho0 |g| H at most k: the state equation then
       compresses the floor row by at most 2^(1/gamma) (a weakly
       compressible fluid keeps to about 1 %); beyond, a huge block would
       start squeezed into a few cells */
    head = s->density * fabs(s->gravity[u]) * (b->max[u] - b->min[u]);
    if (!(head <= s->stiffness))
        return sph__fail(c->err, SPH_ERROR_RANGE,
                         "%s: fluid_block.hydrostatic = true: the block's "
                         "floor pressure rho0 |g| H = %g Pa exceeds "
                         "fluid.stiffness = %g Pa, which would start it "
                         "compressed %.3g-fold; raise the stiffness", where,
                         head, s->stiffness,
                         pow(1.0 + head / s->stiffness, 1.0 / s->exponent));
    return SPH_OK;
}

/* Fills the keys of one section instance s (-1: absent) into base. */
static int32_t read_section(parse_ctx *c, const char *name, int32_t s,
                            void *base, char *where_out, sph_scene *scene)
{
    const sph_ini *ini = c->ini;
    char where[SPH_WHERE_SIZE], swhere[SPH_WHERE_SIZE];
    int32_t i, rc;

    section_where(ini, s, swhere, sizeof swhere);
    if (where_out)
        snprintf(where_out, SPH_WHERE_SIZE, "%s", swhere);
    for (i = 0; i < KEY_COUNT; i++) {
        const key_spec *k = &KEYS[i];
        const sph_ini_entry *e;
        if (strcmp(k->section, name) != 0)
            continue;
        e = s >= 0 ? find_entry(ini, s, k->key) : NULL;
        if (e) {
            sph__ini_where(ini, e, where, sizeof where);
            rc = parse_value(c, k, e->value, 0, where, base);
            if (rc == SPH_OK && scene && k->offset == SIM(spacing))
                snprintf(scene->spacing_where, SPH_WHERE_SIZE, "%s", where);
            /* [simulation] is read before [fluid] */
            if (rc == SPH_OK && scene && k->offset == SIM(boundary_pressure) &&
                (scene->boundary_pressure == SPH_WALL_DYNAMIC ||
                 scene->boundary_pressure == SPH_WALL_EXTRAPOLATED) &&
                scene->solver == SPH_SOLVER_IISPH)
                return sph__fail(c->err, SPH_ERROR_RANGE,
                                 "%s: fluid.boundary_pressure = %s "
                                 "needs simulation.solver = wcsph: the wall "
                                 "particles' pressure comes from the state "
                                 "equation, which iisph does not use",
                                 where,
                                 scene->boundary_pressure == SPH_WALL_DYNAMIC
                                     ? "dynamic"
                                     : "extrapolated");
            if (rc == SPH_OK && scene &&
                k->offset == SIM(gradient_correction) &&
                scene->gradient_correction &&
                scene->solver == SPH_SOLVER_IISPH)
                return sph__fail(c->err, SPH_ERROR_RANGE,
                                 "%s: fluid.gradient_correction = true "
                                 "needs simulation.solver = wcsph: iisph's "
                                 "pressure solve uses the report's "
                                 "gradient", where);
            if (rc == SPH_OK && !scene && k->offset == BOX(hydrostatic) &&
                strcmp(name, "fluid_block") == 0)
                rc = check_hydrostatic(c, (const sph_scene_box *)base, where);
        } else if (k->def) {
            rc = parse_value(c, k, k->def, 1, swhere, base);
        } else if (k->offset == SIM(boundary_viscosity) && scene) {
            scene->boundary_viscosity = scene->viscosity;
            rc = SPH_OK;
        } else if (k->offset == SIM(stiffness) && scene &&
                   scene->solver == SPH_SOLVER_IISPH) {
            rc = SPH_OK; /* no state equation: stays 0 */
        } else {
            return sph__fail(c->err, SPH_ERROR_MISSING,
                             "%s: [%s] lacks the required key '%s' (%s)",
                             swhere, name, k->key, k->doc);
        }
        if (rc != SPH_OK)
            return rc;
        if (scene && (k->type == KT_NUMBER || k->type == KT_INTEGER ||
                      k->type == KT_BOOL || k->type == KT_WORD)) {
            const char *field = (const char *)base + k->offset;
            double d;
            if (k->type == KT_NUMBER) {
                memcpy(&d, field, sizeof d);
            } else {
                int32_t v;
                memcpy(&v, field, sizeof v);
                d = v;
            }
            scene->numbers[i] = d;
        }
    }
    return SPH_OK;
}

/* Unknown sections and keys, repeated single sections, missing sections. */
static int32_t check_names(const sph_ini *ini, sph_error *err)
{
    int32_t i;
    char known[256];
    char hint[96];
    for (i = 0; i < ini->section_count; i++) {
        const sph_ini_section *s = &ini->sections[i];
        const section_spec *spec = find_section(s->name);
        char where[SPH_WHERE_SIZE];
        section_where(ini, i, where, sizeof where);
        if (!spec) {
            section_hint(s->name, hint, sizeof hint);
            return sph__fail(err, SPH_ERROR_UNKNOWN_KEY,
                             "%s: unknown section [%s]%s (known: simulation, "
                             "fluid, container, output, fluid_block, "
                             "particle, obstacle)", where, s->name, hint);
        }
        if (!spec->repeatable && s->instance > 0)
            return sph__fail(err, SPH_ERROR_DUPLICATE,
                             "%s: section [%s] given twice (only "
                             "fluid_block, particle and obstacle repeat)",
                             where, s->name);
    }
    for (i = 0; i < ini->entry_count; i++) {
        const sph_ini_entry *e = &ini->entries[i];
        const char *section = ini->sections[e->section].name;
        if (find_key(section, e->key) < 0) {
            char where[SPH_WHERE_SIZE];
            sph__ini_where(ini, e, where, sizeof where);
            key_list(section, known, sizeof known);
            key_hint(section, e->key, hint, sizeof hint);
            return sph__fail(err, SPH_ERROR_UNKNOWN_KEY,
                             "%s: %s.%s: unknown key%s (known in [%s]: %s)",
                             where, section, e->key, hint, section, known);
        }
    }
    for (i = 0; i < SECTION_COUNT; i++)
        if (SECTIONS[i].required && find_instance(ini, SECTIONS[i].name) < 0) {
            key_list(SECTIONS[i].name, known, sizeof known);
            return sph__fail(err, SPH_ERROR_MISSING,
                             "%s: missing section [%s] (keys: %s)", ini->file,
                             SECTIONS[i].name, known);
        }
    return SPH_OK;
}

/* ---- cross-key checks -------------------------------------------------- */

static const char AXIS[] = "xyz";

/* Relative tolerance for geometry that should line up with the lattice. */
#define GEO_EPS 1e-6

static int32_t check_box(const sph_scene *s, const sph_scene_box *b,
                         const char *section, const double *lo,
                         const double *hi, const char *space,
                         sph_error *err)
{
    int32_t a;
    double tol = GEO_EPS * s->spacing;
    for (a = 0; a < s->dimension; a++) {
        if (!(b->max[a] > b->min[a]))
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: %s.max: %c = %g is not above min %g",
                             b->where, section, AXIS[a], b->max[a],
                             b->min[a]);
        if ((b->max[a] - b->min[a]) / s->spacing < 1.0 - GEO_EPS)
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: %s: thinner than one spacing along %c "
                             "(%g < %g)", b->where, section, AXIS[a],
                             b->max[a] - b->min[a], s->spacing);
        if (b->min[a] < lo[a] - tol || b->max[a] > hi[a] + tol)
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: %s: reaches outside %s along %c "
                             "([%g, %g] not in [%g, %g])", b->where, section,
                             space, AXIS[a], b->min[a], b->max[a], lo[a],
                             hi[a]);
    }
    return SPH_OK;
}

static int boxes_overlap(const sph_scene_box *p, const sph_scene_box *q,
                         int32_t dim, double tol)
{
    int32_t a;
    for (a = 0; a < dim; a++)
        if (p->max[a] <= q->min[a] + tol || q->max[a] <= p->min[a] + tol)
            return 0;
    return 1;
}

/* A moving obstacle: its velocity needs a stop time and its amplitude a
** period; the box where it stops (the path between is then inside too,
** both boxes being), and that box swept by the oscillation, must stay
** inside the walls, except along periodic axes, where it wraps. */
static int32_t check_motion(const sph_scene *s, const sph_scene_box *b,
                            const double *lo, const double *hi,
                            sph_error *err)
{
    int32_t a, moves = 0, swings = 0;
    double tol = GEO_EPS * s->spacing;
    for (a = 0; a < s->dimension; a++) {
        moves |= b->velocity[a] != 0.0;
        swings |= b->amplitude[a] != 0.0;
    }
    if (moves && !(b->move_until > 0.0))
        return sph__fail(err, SPH_ERROR_MISSING,
                         "%s: obstacle.move_until: needed with "
                         "obstacle.velocity (the time at which the box "
                         "stops)", b->where);
    if (moves && !(b->move_until > b->move_from))
        return sph__fail(err, SPH_ERROR_RANGE,
                         "%s: obstacle.move_until: %g s is not after "
                         "obstacle.move_from, %g s", b->where,
                         b->move_until, b->move_from);
    if (swings && !(b->period > 0.0))
        return sph__fail(err, SPH_ERROR_MISSING,
                         "%s: obstacle.period: needed with "
                         "obstacle.amplitude (the period of the "
                         "oscillation)", b->where);
    if (b->ramp > 0.0 && !swings)
        return sph__fail(err, SPH_ERROR_MISSING,
                         "%s: obstacle.ramp: ramps an oscillation, but "
                         "obstacle.amplitude is 0", b->where);
    if (!s->adaptive) {
        /* a fixed step must keep the body's travel per step under cfl
           dx, as the adaptive one does (integrate.c); its speed is at
           most |u| + |A| (omega + pi / (2 ramp)) along each axis
           (boundary.c, motion) */
        /* rate: the swing's speed per metre of amplitude, at most */
        double rate = swings ? 2.0 * SPH_PI / b->period : 0.0, u2 = 0.0;
        double swing2 = 0.0; /* the oscillation's part */
        if (b->ramp > 0.0)
            rate += SPH_PI / (2.0 * b->ramp);
        for (a = 0; a < s->dimension; a++) {
            double sw = fabs(b->amplitude[a]) * rate;
            double u = fabs(b->velocity[a]) + sw;
            u2 += u * u;
            swing2 += sw * sw;
        }
        if (sqrt(u2) * s->time_step > s->cfl * s->spacing)
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: obstacle.%s: the box moves at up to "
                             "%g m/s, %g spacings in a fixed "
                             "simulation.time_step of %g s, more than "
                             "simulation.cfl = %g: lower the step or set "
                             "simulation.adaptive = true", b->where,
                             swing2 > 0.25 * u2 ? "amplitude" : "velocity",
                             sqrt(u2), sqrt(u2) * s->time_step / s->spacing,
                             s->time_step, s->cfl);
    }
    for (a = 0; a < s->dimension; a++) {
        double d =
            moves ? b->velocity[a] * (b->move_until - b->move_from) : 0.0;
        double amp = fabs(b->amplitude[a]);
        double lo_d = (d < 0.0 ? d : 0.0) - amp;
        double hi_d = (d > 0.0 ? d : 0.0) + amp;
        if (s->periodic[a])
            continue;
        if (!isfinite(d) || b->min[a] + d < lo[a] - tol ||
            b->max[a] + d > hi[a] + tol)
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: obstacle.move_until: at t = %g s the box "
                             "has moved to [%g, %g] along %c, outside the "
                             "container's walls [%g, %g]", b->where,
                             b->move_until, b->min[a] + d, b->max[a] + d,
                             AXIS[a], lo[a], hi[a]);
        if (!isfinite(amp) || b->min[a] + lo_d < lo[a] - tol ||
            b->max[a] + hi_d > hi[a] + tol)
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: obstacle.amplitude: the box swings over "
                             "[%g, %g] along %c, outside the container's "
                             "walls [%g, %g]", b->where, b->min[a] + lo_d,
                             b->max[a] + hi_d, AXIS[a], lo[a], hi[a]);
    }
    return SPH_OK;
}

/* A floating obstacle (floating.c): no prescribed motion, walls on every
** axis to stop it, and a start clear of the walls and of the other
** obstacles, which it may touch but not overlap. */
static int32_t check_floating(const sph_scene *s, int32_t k,
                              sph_error *err)
{
    const sph_scene_box *b = &s->obstacles[k];
    int32_t a, j;
    for (a = 0; a < s->dimension; a++) {
        if (b->velocity[a] != 0.0 || b->amplitude[a] != 0.0)
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: obstacle.density: a floating obstacle "
                             "moves by gravity and the fluid's force, not "
                             "by obstacle.%s", b->where,
                             b->velocity[a] != 0.0 ? "velocity"
                                                   : "amplitude");
        if (s->periodic[a])
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: obstacle.density: a floating obstacle "
                             "needs walls on every axis to stop it (%c is "
                             "in container.periodic)", b->where, AXIS[a]);
    }
    if (b->move_from != 0.0 || b->move_until != 0.0 || b->period != 0.0 ||
        b->ramp != 0.0)
        return sph__fail(err, SPH_ERROR_RANGE,
                         "%s: obstacle.density: a floating obstacle takes "
                         "no move_from, move_until, period or ramp",
                         b->where);
    if (check_box(s, b, "obstacle", s->container_min, s->container_max,
                  "the container (a floating obstacle starts inside it)",
                  err) != SPH_OK)
        return SPH_ERROR_RANGE;
    for (j = 0; j < s->obstacle_count; j++)
        if (j != k && boxes_overlap(b, &s->obstacles[j], s->dimension,
                                    GEO_EPS * s->spacing))
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: obstacle.density: a floating obstacle "
                             "may touch others but not overlap them, as "
                             "it does the obstacle at %s", b->where,
                             s->obstacles[j].where);
    return SPH_OK;
}

/* obstacle.rotates and obstacle.spin: a floating box that turns, whose
** boundary the extrapolated walls (one acceleration per body) cannot
** follow. */
static int32_t check_rotating(const sph_scene *s, const sph_scene_box *b,
                              sph_error *err)
{
    if (b->spin != 0.0 && !b->rotates)
        return sph__fail(err, SPH_ERROR_RANGE,
                         "%s: obstacle.spin needs obstacle.rotates = true",
                         b->where);
    if (!b->rotates)
        return SPH_OK;
    if (!(b->density > 0.0))
        return sph__fail(err, SPH_ERROR_RANGE,
                         "%s: obstacle.rotates needs obstacle.density > 0 "
                         "(a floating obstacle)", b->where);
    if (s->boundary_pressure == SPH_WALL_EXTRAPOLATED)
        return sph__fail(err, SPH_ERROR_RANGE,
                         "%s: obstacle.rotates: fluid.boundary_pressure = "
                         "extrapolated takes one acceleration per body, "
                         "which a turning body does not have; use "
                         "mirrored, conservative or dynamic", b->where);
    return SPH_OK;
}

/* obstacle.friction acts in contacts with floating obstacles only. */
static int32_t check_friction(const sph_scene *s, const sph_scene_box *b,
                              sph_error *err)
{
    int32_t k;
    if (!(b->friction > 0.0))
        return SPH_OK;
    for (k = 0; k < s->obstacle_count; k++)
        if (s->obstacles[k].density > 0.0)
            return SPH_OK;
    return sph__fail(err, SPH_ERROR_RANGE,
                     "%s: obstacle.friction acts only where a floating "
                     "obstacle (obstacle.density > 0) touches; this scene "
                     "has none", b->where);
}

static int32_t cross_check(const sph_scene *s, const char *container_where,
                           sph_error *err)
{
    int32_t a, i, j;
    double outer_lo[3], outer_hi[3];
    for (a = 0; a < s->dimension; a++) {
        double len = s->container_max[a] - s->container_min[a];
        if (!(len >= s->spacing * (1.0 - GEO_EPS)))
            return sph__fail(err, SPH_ERROR_RANGE,
                             "%s: container.max: inside must be at least one "
                             "spacing long along %c (min %g, max %g)",
                             container_where, AXIS[a], s->container_min[a],
                             s->container_max[a]);
        if (s->periodic[a]) {
            double cells = len / s->spacing;
            if (fabs(cells - floor(cells + 0.5)) > GEO_EPS * cells)
                return sph__fail(err, SPH_ERROR_RANGE,
                                 "%s: container.periodic: length %g along %c "
                                 "is not a multiple of spacing %g",
                                 container_where, len, AXIS[a], s->spacing);
            if (cells < 6.0 - GEO_EPS)
                return sph__fail(err, SPH_ERROR_RANGE,
                                 "%s: container.periodic: length %g along %c "
                                 "is under 6 spacings", container_where, len,
                                 AXIS[a]);
            outer_lo[a] = s->container_min[a];
            outer_hi[a] = s->container_max[a];
        } else {
            outer_lo[a] = s->container_min[a] - s->layers * s->spacing;
            outer_hi[a] = s->container_max[a] + s->layers * s->spacing;
        }
    }
    /* a fluid particle half a spacing inside must see walls down to the
       support: layers * dx >= 2h - dx/2 */
    if (s->layers < 2.0 * s->smoothing_ratio - 0.5 - GEO_EPS)
        return sph__fail(err, SPH_ERROR_RANGE,
                         "%s: container.layers = %d is too thin for "
                         "simulation.smoothing_ratio = %g (needs at least "
                         "%d)", container_where, s->layers, s->smoothing_ratio,
                         (int)ceil(2.0 * s->smoothing_ratio - 0.5 - GEO_EPS));
    if (s->block_count == 0 && s->particle_count == 0)
        return sph__fail(err, SPH_ERROR_MISSING,
                         "%s: no fluid: add a [fluid_block] or [particle] "
                         "section", container_where);
    for (i = 0; i < s->block_count; i++) {
        int32_t rc = check_box(s, &s->blocks[i], "fluid_block",
                               s->container_min, s->container_max,
                               "the container", err);
        if (rc != SPH_OK)
            return rc;
        for (j = 0; j < i; j++)
            if (boxes_overlap(&s->blocks[i], &s->blocks[j], s->dimension,
                              GEO_EPS * s->spacing))
                return sph__fail(err, SPH_ERROR_RANGE,
                                 "%s: fluid_block overlaps the fluid_block at "
                                 "%s", s->blocks[i].where,
                                 s->blocks[j].where);
    }
    for (i = 0; i < s->obstacle_count; i++) {
        int32_t rc = check_box(s, &s->obstacles[i], "obstacle", outer_lo,
                               outer_hi, "the container's walls", err);
        if (rc == SPH_OK)
            rc = check_motion(s, &s->obstacles[i], outer_lo, outer_hi, err);
        if (rc == SPH_OK && s->obstacles[i].density > 0.0)
            rc = check_floating(s, i, err);
        if (rc == SPH_OK)
            rc = check_rotating(s, &s->obstacles[i], err);
        if (rc == SPH_OK)
            rc = check_friction(s, &s->obstacles[i], err);
        if (rc != SPH_OK)
            return rc;
    }
    for (i = 0; i < s->particle_count; i++) {
        sph_scene_box at; /* the particle as a box of no size */
        memset(&at, 0, sizeof at);
        for (a = 0; a < s->dimension; a++) {
            double x = s->particles[i].position[a];
            if (x < s->container_min[a] || x > s->container_max[a])
                return sph__fail(err, SPH_ERROR_RANGE,
                                 "%s: particle.position: %c = %g is outside "
                                 "the container [%g, %g]",
                                 s->particles[i].where, AXIS[a], x,
                                 s->container_min[a], s->container_max[a]);
            at.min[a] = at.max[a] = x;
        }
        /* inside a block it sits on or between the lattice's particles
           (1.45 rho0 between them) and blows the block apart; inside an
           obstacle it sits among boundary particles */
        for (j = 0; j < s->block_count; j++)
            if (boxes_overlap(&at, &s->blocks[j], s->dimension,
                              GEO_EPS * s->spacing))
                return sph__fail(err, SPH_ERROR_RANGE,
                                 "%s: particle.position lies inside the "
                                 "fluid_block at %s",
                                 s->particles[i].where, s->blocks[j].where);
        for (j = 0; j < s->obstacle_count; j++)
            if (boxes_overlap(&at, &s->obstacles[j], s->dimension,
                              GEO_EPS * s->spacing))
                return sph__fail(err, SPH_ERROR_RANGE,
                                 "%s: particle.position lies inside the "
                                 "obstacle at %s",
                                 s->particles[i].where,
                                 s->obstacles[j].where);
        /* two at one point (across a periodic axis too) feel the same
           forces, and between them the kernel's gradient is 0: they
           would move as one particle of twice the mass for ever */
        for (j = 0; j < i; j++) {
            double d2 = 0.0;
            for (a = 0; a < s->dimension; a++) {
                double d = fabs(s->particles[i].position[a] -
                                s->particles[j].position[a]);
                double len = s->container_max[a] - s->container_min[a];
                if (s->periodic[a] && len - d < d)
                    d = len - d;
                d2 += d * d;
            }
            if (d2 <= GEO_EPS * GEO_EPS * s->spacing * s->spacing)
                return sph__fail(err, SPH_ERROR_RANGE,
                                 "%s: particle.position is the position of "
                                 "the particle at %s: the two would move "
                                 "as one particle of twice the mass",
                                 s->particles[i].where,
                                 s->particles[j].where);
        }
    }
    return SPH_OK;
}

/* The clock t += dt (world.c) runs in double precision: once dt is at
** most half a unit in the last place of t, 2^(e-53) for t in [2^e,
** 2^(e+1)), t + dt rounds to t (IEEE 754, round to nearest). That happens
** below t = 2^54 dt at the latest, so a time_step under end_time / 2^54
** (the largest step, when adaptive) never reaches the end. */
static int32_t check_clock(const sph_ini *ini, int32_t sim,
                           const sph_scene *s, sph_error *err)
{
    char where[SPH_WHERE_SIZE];
    if (!(s->end_time > ldexp(s->time_step, 54)))
        return SPH_OK;
    sph__ini_where(ini, find_entry(ini, sim, "time_step"), where,
                   sizeof where);
    return sph__fail(err, SPH_ERROR_RANGE,
                     "%s: simulation.time_step: %g s would take %.3g steps "
                     "to reach simulation.end_time = %g s, more than 2^54: "
                     "in double precision t + dt stops moving before then",
                     where, s->time_step, s->end_time / s->time_step,
                     s->end_time);
}

/* ---- reading ----------------------------------------------------------- */

static int32_t read_items(parse_ctx *c, sph_allocator *alloc,
                          const char *name, size_t item_size, void **items,
                          int32_t *count)
{
    const sph_ini *ini = c->ini;
    int32_t i, n = 0, k = 0, rc;
    char *array;
    for (i = 0; i < ini->section_count; i++)
        n += strcmp(ini->sections[i].name, name) == 0;
    *count = 0;
    *items = NULL;
    if (n == 0)
        return SPH_OK;
    array = (char *)sph__calloc(alloc, (size_t)n, item_size);
    if (!array)
        return sph__fail(c->err, SPH_ERROR_NOMEM, "%s: out of memory",
                         ini->file);
    *items = array;
    *count = n;
    for (i = 0; i < ini->section_count; i++) {
        char *item;
        if (strcmp(ini->sections[i].name, name) != 0)
            continue;
        item = array + (size_t)k++ * item_size;
        /* both item structs keep where[] at the same place: after the
           vectors; ask the struct itself */
        rc = read_section(c, name, i, item,
                          item_size == sizeof(sph_scene_box)
                              ? ((sph_scene_box *)(void *)item)->where
                              : ((sph_scene_particle *)(void *)item)->where,
                          NULL);
        if (rc != SPH_OK)
            return rc;
    }
    return SPH_OK;
}

int32_t sph__scene_read(sph_scene *scene, sph_allocator *alloc,
                        const char *file, const char *text,
                        const char *const *overrides, int32_t override_count,
                        sph_error *err)
{
    sph_ini ini;
    parse_ctx c;
    int32_t i, rc, sim;
    char container_where[SPH_WHERE_SIZE];
    static const char *const singles[] = {"simulation", "fluid", "container",
                                          "output"};

    memset(scene, 0, sizeof *scene);
    for (i = 0; i < (int32_t)(sizeof scene->numbers / sizeof(double)); i++)
        scene->numbers[i] = NAN;
    rc = sph__ini_parse(&ini, alloc, file, text, err);
    ini.overrides = overrides;
    for (i = 0; rc == SPH_OK && i < override_count; i++)
        rc = sph__ini_override(&ini, overrides[i], i + 1, err);
    if (rc == SPH_OK)
        rc = check_names(&ini, err);
    if (rc != SPH_OK)
        goto done;

    c.ini = &ini;
    c.err = err;
    c.dimension = 3;
    c.scene = NULL;
    /* the dimension decides how many numbers a vector has: read it first */
    sim = find_instance(&ini, "simulation");
    {
        const sph_ini_entry *e = find_entry(&ini, sim, "dimension");
        char where[SPH_WHERE_SIZE];
        if (!e) {
            section_where(&ini, sim, where, sizeof where);
            rc = sph__fail(err, SPH_ERROR_MISSING,
                           "%s: [simulation] lacks the required key "
                           "'dimension' (%s)", where, KEYS[0].doc);
            goto done;
        }
        sph__ini_where(&ini, e, where, sizeof where);
        rc = parse_value(&c, &KEYS[0], e->value, 0, where, scene);
        if (rc != SPH_OK)
            goto done;
        c.dimension = scene->dimension;
    }
    for (i = 0; i < 4; i++) {
        rc = read_section(&c, singles[i], find_instance(&ini, singles[i]),
                          scene, i == 2 ? container_where : NULL, scene);
        if (rc != SPH_OK)
            goto done;
    }
    c.scene = scene;
    rc = read_items(&c, alloc, "fluid_block", sizeof(sph_scene_box),
                    (void **)&scene->blocks, &scene->block_count);
    if (rc == SPH_OK)
        rc = read_items(&c, alloc, "particle", sizeof(sph_scene_particle),
                        (void **)&scene->particles, &scene->particle_count);
    if (rc == SPH_OK)
        rc = read_items(&c, alloc, "obstacle", sizeof(sph_scene_box),
                        (void **)&scene->obstacles, &scene->obstacle_count);
    if (rc == SPH_OK)
        rc = cross_check(scene, container_where, err);
    if (rc == SPH_OK)
        rc = check_clock(&ini, sim, scene, err);
done:
    sph__ini_free(&ini);
    if (rc != SPH_OK)
        sph__scene_free(scene, alloc);
    return rc;
}

void sph__scene_free(sph_scene *scene, sph_allocator *alloc)
{
    SPH_FREE(alloc, scene->blocks);
    SPH_FREE(alloc, scene->particles);
    SPH_FREE(alloc, scene->obstacles);
    scene->block_count = scene->particle_count = scene->obstacle_count = 0;
}

int32_t sph__scene_number(const sph_scene *scene, const char *name,
                          double *out)
{
    const char *dot = name ? strchr(name, '.') : NULL;
    char section[32];
    int32_t i;
    size_t n;
    if (!dot || (n = (size_t)(dot - name)) >= sizeof section)
        return SPH_ERROR_ARGUMENT;
    memcpy(section, name, n);
    section[n] = '\0';
    i = find_key(section, dot + 1);
    if (i < 0 || isnan(scene->numbers[i]))
        return SPH_ERROR_ARGUMENT;
    *out = scene->numbers[i];
    return SPH_OK;
}

int32_t sph_scene_key(int32_t index, sph_key_info *out)
{
    const key_spec *k;
    const section_spec *s;
    if (index < 0 || index >= KEY_COUNT || !out)
        return SPH_ERROR_ARGUMENT;
    k = &KEYS[index];
    s = find_section(k->section);
    out->section = k->section;
    out->key = k->key;
    switch (k->type) {
    case KT_NUMBER: out->type = "number"; break;
    case KT_INTEGER: out->type = "integer"; break;
    case KT_VECTOR: out->type = "vector"; break;
    case KT_BOOL: out->type = "bool"; break;
    case KT_AXES: out->type = "axes"; break;
    case KT_WORD: out->type = "word"; break;
    }
    out->default_value = k->def;
    if (!k->def && k->offset == SIM(boundary_viscosity))
        out->default_value = "fluid.viscosity";
    out->range = k->range;
    out->unit = k->unit;
    out->doc = k->doc;
    out->repeatable = s ? s->repeatable : 0;
    return SPH_OK;
}
