/*
** test_scene_mutations.c - bad input never crashes: the shipped scenes,
** mutated thousands of ways with a fixed seed (bytes flipped, spans cut,
** lines repeated, values swapped for extremes, sections added, text cut
** short), each either build a world that steps and reads back finite
** numbers (the forces on its bodies, their velocities, displacements
** and masses too), or fail
** with a known status and a message that starts with the scene's name
** and, where it names a line, a line the text has.
** Under `make asan` the same runs check every access and every free.
** (tests/fuzz/ holds the coverage-guided form of this for libFuzzer.)
*/
#include "test_util.h"

#include <math.h>
#include <stdio.h>

#define NAME "mutant.ini"
#define MUTANTS_PER_SCENE 400
#define MEMORY_LIMIT (16 << 20) /* bytes: keeps each world small and quick */
#define MAX_TEXT 16384

/* xorshift64* (Vigna 2016): the same mutants on every machine. */
static uint64_t next_random(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ULL;
}

static size_t below(uint64_t *s, size_t n)
{
    return n ? (size_t)(next_random(s) % n) : 0;
}

/* Values a careless or hostile scene might hold. */
static const char *const VALUES[] = {
    "0", "-1", "1e308", "-1e308", "1e-320", "nan", "-nan", "inf", "-inf",
    "", " ", "1e999", "2147483648", "-2147483649", "9223372036854775808",
    "0x10", "1e-9", "3", "2", "4", "true", "false", "yes", "dynamic",
    "iisph", "x", "xyz", "x y z", "1 2", "1 2 3", "1 2 3 4", "0 0 0",
    "1e-3 1e-3", "-5 -5", "1e30 1e30", "none", "#", "=", "\"0.1\"",
};

/* Lines a mutant may gain. */
static const char *const LINES[] = {
    "[fluid_block]", "[particle]", "[obstacle]", "[simulation]", "[fluid]",
    "[container]", "[output]", "[", "]", "[]", "=", "= 1", "x = 1",
    "# comment", "; comment", "min = 0 0", "max = 1 1", "min = 0 0 0",
    "max = 1 1 1", "position = 0.5 0.5", "velocity = 1 0", "threads = 64",
    "layers = 1000000", "periodic = x", "periodic = xyz",
    "boundary_pressure = dynamic", "solver = iisph", "adaptive = true",
    "dimension = 3", "spacing = 1e-6", "time_step = 1e30", "\t", "\r",
    "density = 500",
};

static const char BYTES[] = "\n\r\t =[]#;.-+e0123456789xyz\x7f\xff\x80";

/* Copies text into out and mutates it 1 to 4 times. */
static void mutate(const char *text, char *out, uint64_t *s)
{
    size_t n = strlen(text), k, rounds = 1 + below(s, 4);
    memcpy(out, text, n + 1);
    for (k = 0; k < rounds; k++) {
        size_t at = below(s, n + 1), len, line_end;
        char tmp[MAX_TEXT];
        const char *add = NULL;
        switch (below(s, 7)) {
        case 0: /* flip a bit */
            if (n)
                out[below(s, n)] ^= (char)(1 << below(s, 7));
            break;
        case 1: /* one byte becomes a meaningful one */
            if (n)
                out[below(s, n)] = BYTES[below(s, sizeof BYTES - 1)];
            break;
        case 2: /* cut a span */
            len = below(s, 24);
            if (at + len > n)
                len = n - at;
            memmove(out + at, out + at + len, n - at - len + 1);
            n -= len;
            break;
        case 3: /* repeat the line at `at` */
            while (at > 0 && out[at - 1] != '\n')
                at--;
            for (line_end = at; line_end < n && out[line_end] != '\n';)
                line_end++;
            len = line_end - at;
            if (n + len + 1 < MAX_TEXT) {
                memcpy(tmp, out + at, len);
                tmp[len] = '\n';
                memmove(out + at + len + 1, out + at, n - at + 1);
                memcpy(out + at, tmp, len + 1);
                n += len + 1;
            }
            break;
        case 4: /* a value becomes an extreme one */
        {
            char *eq = strchr(out + at, '=');
            if (eq) {
                char *end = strchr(eq, '\n');
                size_t tail = end ? strlen(end) : 0;
                add = VALUES[below(s, sizeof VALUES / sizeof *VALUES)];
                len = strlen(add);
                if ((size_t)(eq + 2 - out) + len + tail < MAX_TEXT) {
                    memcpy(tmp, end ? end : "", tail + 1);
                    eq[1] = ' ';
                    memcpy(eq + 2, add, len);
                    memcpy(eq + 2 + len, tmp, tail + 1);
                    n = strlen(out);
                }
            }
            break;
        }
        case 5: /* a line appears at the start of a line */
            while (at > 0 && out[at - 1] != '\n')
                at--;
            add = LINES[below(s, sizeof LINES / sizeof *LINES)];
            len = strlen(add);
            if (n + len + 1 < MAX_TEXT) {
                memmove(out + at + len + 1, out + at, n - at + 1);
                memcpy(out + at, add, len);
                out[at + len] = '\n';
                n += len + 1;
            }
            break;
        default: /* the text ends early */
            out[at] = '\0';
            n = at;
            break;
        }
        n = strlen(out); /* a flipped bit may have made a NUL */
    }
}

static int count_lines(const char *t)
{
    int lines = 1;
    for (; *t; t++)
        lines += *t == '\n';
    return lines;
}

/* A failed create: a status of the table, and "mutant.ini: ..." or
** "mutant.ini:LINE: ..." with LINE in the text, or "override 1 ..." or
** "override '...'" when the override was at fault. */
static void check_failure(int32_t rc, const sph_world *w, const char *text,
                          const char *override)
{
    const char *msg = sph_world_errmsg(w);
    size_t len;
    assert_true(rc > SPH_OK && rc < SPH_STATUS_COUNT_);
    assert_non_null(msg);
    len = strlen(msg);
    assert_true(len > strlen(NAME) + 2 && len < 512);
    if (override && (strncmp(msg, "override 1", 10) == 0 ||
                     strncmp(msg, "override '", 10) == 0))
        return;
    if (strncmp(msg, NAME ":", strlen(NAME) + 1) != 0) {
        print_error("message without the scene's name: %s\n--- scene:\n%s\n",
                    msg, text);
        fail();
    }
    if (msg[strlen(NAME) + 1] != ' ') {
        long line = strtol(msg + strlen(NAME) + 1, NULL, 10);
        if (line < 1 || line > count_lines(text)) {
            print_error("line %ld of %d: %s\n", line, count_lines(text), msg);
            fail();
        }
    }
}

/* A built world: two steps; while they succeed, every particle's
** position and density are finite; after them, the force, torque and
** velocity of every body (the container and each obstacle) are. */
static void check_world(sph_world *w, const char *text)
{
    int32_t body;
    int k;
    for (k = 0; k < 2; k++) {
        int32_t rc = sph_world_step(w);
        int kind;
        if (rc != SPH_OK) {
            assert_true(rc == SPH_ERROR_UNSTABLE || rc == SPH_ERROR_NOMEM);
            assert_true(strlen(sph_world_errmsg(w)) > 0);
            return;
        }
        for (kind = SPH_FLUID; kind <= SPH_BOUNDARY; kind++) {
            double *x = read_field(w, kind, SPH_FIELD_POSITION);
            double *rho = read_field(w, kind, SPH_FIELD_DENSITY);
            int64_t i, n = sph_world_count(w, kind);
            for (i = 0; i < n; i++)
                if (!isfinite(x[3 * i] + x[3 * i + 1] + x[3 * i + 2]) ||
                    !isfinite(rho[i])) {
                    print_error("step %d, kind %d, particle %lld: x %g %g "
                                "%g, rho %g\n--- scene:\n%s\n",
                                k + 1, kind, (long long)i, x[3 * i],
                                x[3 * i + 1], x[3 * i + 2], rho[i], text);
                    fail();
                }
            free(x);
            free(rho);
        }
    }
    assert_true(sph_world_body_count(w) >= 1);
    for (body = 0; body < sph_world_body_count(w); body++) {
        double f[3], t[3], u[3], d[3], m;
        assert_int_equal(sph_world_body_force(w, body, f, t), SPH_OK);
        assert_int_equal(sph_world_body_velocity(w, body, u), SPH_OK);
        assert_int_equal(sph_world_body_displacement(w, body, d), SPH_OK);
        assert_int_equal(sph_world_body_mass(w, body, &m), SPH_OK);
        if (!isfinite(f[0] + f[1] + f[2] + t[0] + t[1] + t[2] + u[0] + u[1] +
                      u[2] + d[0] + d[1] + d[2] + m)) {
            print_error("body %d: force %g %g %g, torque %g %g %g, velocity "
                        "%g %g %g, displacement %g %g %g, mass %g\n--- "
                        "scene:\n%s\n", body, f[0], f[1], f[2], t[0], t[1],
                        t[2], u[0], u[1], u[2], d[0], d[1], d[2], m, text);
            fail();
        }
    }
}

/* A shipped scene's text; it fits MAX_TEXT with room to grow. */
static char *read_scene(const char *path)
{
    size_t n;
    char *text = slurp(path, &n);
    assert_non_null(text);
    assert_true(n < MAX_TEXT / 2);
    return text;
}

/* Builds a world from text with at most one override and checks it. */
static int check_scene(const char *text, const char *override)
{
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    int32_t rc;
    int built = 0;
    def.scene_text = text;
    def.scene_path = NAME;
    def.threads = 1;
    def.memory_limit = MEMORY_LIMIT;
    def.overrides = &override;
    def.override_count = override ? 1 : 0;
    rc = sph_world_create(&def, &w);
    if (rc == SPH_OK) {
        built = 1;
        check_world(w, text);
    } else {
        check_failure(rc, w, text, override);
    }
    sph_world_destroy(w);
    return built;
}

/* Mutants of one shipped scene; returns how many built a world. */
static int run_mutants(const char *path, uint64_t seed)
{
    char *text = read_scene(path), *mutant = (char *)malloc(MAX_TEXT);
    int m, built = 0;
    assert_non_null(mutant);
    for (m = 0; m < MUTANTS_PER_SCENE; m++) {
        mutate(text, mutant, &seed);
        built += check_scene(mutant, NULL);
    }
    free(mutant);
    free(text);
    return built;
}

static const char *const SCENES[] = {
    "scenes/dam_break_2d.ini",        "scenes/dam_break_2d_iisph.ini",
    "scenes/dam_break_3d.ini",        "scenes/hydrostatic_2d.ini",
    "scenes/single_particle_2d.ini",  "scenes/slabs_2d.ini",
    "scenes/dam_break_obstacle_2d.ini", "scenes/dam_break_gate_2d.ini",
    "scenes/wave_flume_2d.ini",       "scenes/floating_box_2d.ini",
    "scenes/rolling_log_2d.ini",      "scenes/debris_2d.ini",
    "tests/validation/scenes/poiseuille_2d.ini",
};

static void test_mutated_scenes(void **state)
{
    size_t k;
    int built = 0, total = 0;
    (void)state;
    for (k = 0; k < sizeof SCENES / sizeof *SCENES; k++) {
        built += run_mutants(SCENES[k], 0x9E3779B97F4A7C15ULL + k);
        total += MUTANTS_PER_SCENE;
    }
    /* Both paths are exercised: many mutants still build a world, more
    ** are refused (a mutation hits a value or a name more often than a
    ** comment). */
    print_message("%d of %d mutants built a world\n", built, total);
    assert_true(built > total / 20 && built < total - total / 20);
}

/* Every key of the table set to every value of VALUES by an override,
** on a 2-D and a 3-D scene. */
static void test_every_key_extreme(void **state)
{
    static const char *const bases[] = {
        "scenes/dam_break_gate_2d.ini", /* the keys of a moving obstacle */
        "tests/validation/scenes/hydrostatic_3d.ini", /* 2000 particles */
    };
    size_t b, v;
    int built = 0, total = 0;
    (void)state;
    for (b = 0; b < 2; b++) {
        char *text = read_scene(bases[b]);
        sph_key_info k;
        int32_t i;
        for (i = 0; sph_scene_key(i, &k) == SPH_OK; i++)
            for (v = 0; v < sizeof VALUES / sizeof *VALUES; v++) {
                char set[256];
                snprintf(set, sizeof set, "%s.%s=%s", k.section, k.key,
                         VALUES[v]);
                built += check_scene(text, set);
                total++;
            }
        free(text);
    }
    print_message("%d of %d key settings built a world\n", built, total);
    assert_true(built > total / 20 && built < total - total / 20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mutated_scenes),
        cmocka_unit_test(test_every_key_extreme),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
