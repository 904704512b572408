/*
** bench.c - the benchmark: 2-D dam breaks of about 1e4, 1e5, 1e6 and 4e6
** fluid particles and 3-D ones of 1e5 and 1e6, each run for a fixed number
** of steps after a warm-up on 1 thread and on all cores. Prints one row per
** case and thread count and writes the rows as CSV. Uses sph.h only; peak
** memory comes from a counting allocator handed to the world.
**
**     build/bench [--threads 1,2,...] [--cases NAME,...] [--csv PATH]
**                 [--solver-csv PATH] [--scale F] [--repeat R]
**
** Each CSV is written to PATH.tmp and renamed when its table is done
** (atomic_file.c, as the sph command's files), so a run that fails or is
** stopped leaves no truncated table; the printed rows keep the figures.
** Ctrl-C (SIGINT, or SIGTERM) stops it at the next step: the temporary
** files are removed, a line says so, exit 130, as the sph command's.
**
** The machine this runs on may be shared and noisy: each case runs R
** batches of its timed steps and reports the median batch. Memory is the
** allocator's peak over the fluid particles (boundary included in the
** bytes, not in the count).
**
** A second table compares the pressure solvers by time to solution: the
** validated 2-D dam break (5000 particles) run to t = 0.2 s with each
** solver and its own adaptive step, R times; it gives steps, the median
** wall time and the simulated seconds per wall second (cases dam-wcsph,
** dam-iisph, and dam-dynamic: wcsph with fluid.boundary_pressure = dynamic,
** whose walls' density pass is the cost of that wall model; CSV:
** --solver-csv PATH). Named with --cases: dam-corrected, wcsph with
** fluid.gradient_correction = true (its matrix pass and heavier force
** pass); dam-extrapolated, wcsph with fluid.boundary_pressure =
** extrapolated (its walls' pass over the fluid); dam3d-wcsph and dam3d-iisph, the same column a deep in 3-D
** (16 000 particles; minutes on 2 cores, so not by default).
*/
#define _POSIX_C_SOURCE 200809L

#include "sph.h"
#include "../cli/atomic_file.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef struct bench_case {
    const char *name;
    int dim;
    int cells;      /* column width a in particles */
    int warmup;     /* steps before timing */
    int steps;      /* timed steps */
} bench_case;

/* Column a wide, 2a high (and a deep in 3-D): 2 a^2 or 2 a^3 particles.
** Fewer steps for the big cases keep the whole run under 10 minutes on 2
** cores. */
static const bench_case CASES[] = {
    {"2d-1e4", 2, 71, 20, 100},  {"2d-1e5", 2, 224, 10, 20},
    {"2d-1e6", 2, 707, 3, 4},    {"2d-4e6", 2, 1414, 2, 2},
    {"3d-1e5", 3, 37, 5, 10},    {"3d-1e6", 3, 79, 2, 2},
};
#define CASE_COUNT ((int)(sizeof CASES / sizeof CASES[0]))

enum { EXIT_INTERRUPTED = 130 };

/* Set by SIGINT/SIGTERM; the only process-wide state, as signals demand.
** Every step loop reads it, so a stop waits one step at most (or for the
** world being built, then its first step). */
static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

/* Counting allocator: the peak of bytes held is the world's memory. */
typedef struct counter {
    long long held, peak;
} counter;

static void *count_alloc(void *ud, void *ptr, size_t old_size,
                         size_t new_size)
{
    counter *c = (counter *)ud;
    if (new_size == 0) {
        if (ptr)
            c->held -= (long long)old_size;
        free(ptr);
        return NULL;
    }
    ptr = malloc(new_size);
    if (ptr) {
        c->held += (long long)new_size;
        if (c->held > c->peak)
            c->peak = c->held;
    }
    return ptr;
}

static double wall_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The dam break of scenes/dam_break_2d.ini at a = 1 m (any a gives the
** same steps), in a tank 4a x 3a (x a in 3-D). */
static void scene_text(const bench_case *c, char *buf, size_t size)
{
    double h = 1.0 / c->cells;
    if (c->dim == 2)
        snprintf(buf, size,
                 "[simulation]\ndimension = 2\nspacing = %.17g\n"
                 "time_step = 1e-4\nadaptive = true\nend_time = 1\n"
                 "[fluid]\ndensity = 1000\nstiffness = 1.2e7\n"
                 "viscosity = 3e-4\nboundary_viscosity = 0\n"
                 "[container]\nmin = 0 0\nmax = 4 3\n"
                 "[fluid_block]\nmin = 0 0\nmax = 1 2\n", h);
    else
        snprintf(buf, size,
                 "[simulation]\ndimension = 3\nspacing = %.17g\n"
                 "time_step = 1e-4\nadaptive = true\nend_time = 1\n"
                 "[fluid]\ndensity = 1000\nstiffness = 1.2e7\n"
                 "viscosity = 3e-4\nboundary_viscosity = 0\n"
                 "[container]\nmin = 0 0 0\nmax = 4 3 1\n"
                 "[fluid_block]\nmin = 0 0 0\nmax = 1 2 1\n", h);
}

/* Time to solution: scenes/dam_break_2d.ini (a = 0.05715 m, c = 25 m/s,
** nu = 3e-4 m^2/s, the validated scene) at a/h = 50 until the front nears
** the far wall, t = 0.2 s. The state equation bounds wcsph's step by
** 0.4 h / c = 1.8e-5 s; iisph's step is bounded by the flow, 0.4 h / v_max
** (about 2.9e-4 s at 1.6 m/s), and time_step = 1e-3 s. In 3-D the column
** and the tank are a deep, at a/h = 20. */
typedef struct solver_case {
    const char *name;
    int dim;
    int cells;      /* a / h */
    const char *solver;
    const char *wall; /* fluid.boundary_pressure */
    int corrected;    /* fluid.gradient_correction */
    double time_step;
    int named_only; /* runs only when --cases names it */
} solver_case;

static const solver_case SOLVER_CASES[] = {
    {"dam-wcsph", 2, 50, "wcsph", "mirrored", 0, 1e-4, 0},
    {"dam-iisph", 2, 50, "iisph", "mirrored", 0, 1e-3, 0},
    {"dam-dynamic", 2, 50, "wcsph", "dynamic", 0, 1e-4, 0},
    {"dam-corrected", 2, 50, "wcsph", "mirrored", 1, 1e-4, 1},
    {"dam-extrapolated", 2, 50, "wcsph", "extrapolated", 0, 1e-4, 1},
    {"dam3d-wcsph", 3, 20, "wcsph", "mirrored", 0, 1e-4, 1},
    {"dam3d-iisph", 3, 20, "iisph", "mirrored", 0, 1e-3, 1},
};
#define SOLVER_CASE_COUNT \
    ((int)(sizeof SOLVER_CASES / sizeof SOLVER_CASES[0]))
#define SOLVER_END_TIME 0.2

static void solver_scene_text(const solver_case *c, char *buf, size_t size)
{
    const double a = 0.05715;
    char zero[4] = "", deep[32] = "";
    if (c->dim == 3) {
        strcpy(zero, " 0");
        snprintf(deep, sizeof deep, " %.17g", a);
    }
    snprintf(buf, size,
             "[simulation]\ndimension = %d\nspacing = %.17g\n"
             "time_step = %g\nadaptive = true\nend_time = 1\n"
             "solver = %s\n"
             "[fluid]\ndensity = 1000\nstiffness = 6.25e5\n"
             "viscosity = 3e-4\nboundary_viscosity = 0\n"
             "boundary_pressure = %s\ngradient_correction = %s\n"
             "[container]\nmin = 0 0%s\nmax = %.17g %.17g%s\n"
             "[fluid_block]\nmin = 0 0%s\nmax = %.17g %.17g%s\n",
             c->dim, a / c->cells, c->time_step, c->solver, c->wall,
             c->corrected ? "true" : "false", zero,
             6 * a, 4 * a, deep, zero, a, 2 * a, deep);
}

typedef struct row {
    const char *name;
    int threads;
    long long particles, steps;
    double pps;  /* particle-steps per second */
    double ns[4]; /* neighbour, density, forces, integration per p-step */
    double bytes_per_particle;
} row;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#define MAX_REPEAT 15

static int run_case(const bench_case *c, int threads, double scale,
                    int repeat, row *r)
{
    char text[1024];
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    sph_timings t0, t1;
    counter mem = {0, 0};
    double wall[MAX_REPEAT], phase[4][MAX_REPEAT], ps;
    int i, k, b, steps = (int)ceil(c->steps * scale), rc;

    scene_text(c, text, sizeof text);
    def.scene_text = text;
    def.scene_path = c->name;
    def.threads = threads;
    def.alloc = count_alloc;
    def.alloc_ud = &mem;
    rc = sph_world_create(&def, &w);
    if (rc != SPH_OK) {
        fprintf(stderr, "bench: %s: %s\n", c->name, sph_world_errmsg(w));
        sph_world_destroy(w);
        return 0;
    }
    for (i = 0; i < c->warmup && !g_stop; i++)
        if (sph_world_step(w) != SPH_OK)
            break;
    r->particles = sph_world_count(w, SPH_FLUID);
    ps = (double)r->particles * steps;
    for (b = 0; b < repeat; b++) {
        double start;
        sph_world_timings(w, &t0, sizeof t0);
        start = wall_s();
        for (i = 0; i < steps; i++) {
            if (g_stop) {
                sph_world_destroy(w);
                return 0;
            }
            if ((rc = sph_world_step(w)) != SPH_OK) {
                fprintf(stderr, "bench: %s: %s\n", c->name,
                        sph_world_errmsg(w));
                sph_world_destroy(w);
                return 0;
            }
        }
        wall[b] = wall_s() - start;
        sph_world_timings(w, &t1, sizeof t1);
        phase[0][b] = t1.neighbor_s - t0.neighbor_s;
        phase[1][b] = t1.density_s - t0.density_s;
        phase[2][b] = t1.force_s - t0.force_s;
        phase[3][b] = t1.integrate_s - t0.integrate_s;
    }
    qsort(wall, (size_t)repeat, sizeof wall[0], cmp_double);
    r->name = c->name;
    r->threads = sph_world_threads(w);
    r->steps = steps;
    r->pps = ps / wall[repeat / 2];
    for (k = 0; k < 4; k++) {
        qsort(phase[k], (size_t)repeat, sizeof(double), cmp_double);
        r->ns[k] = 1e9 * phase[k][repeat / 2] / ps;
    }
    r->bytes_per_particle = (double)mem.peak / (double)r->particles;
    sph_world_destroy(w);
    return 1;
}

static int listed(const char *list, const char *name)
{
    const char *p = list;
    size_t n = strlen(name);
    if (!list)
        return 1;
    while ((p = strstr(p, name)) != NULL) {
        if ((p == list || p[-1] == ',') && (p[n] == ',' || p[n] == '\0'))
            return 1;
        p += n;
    }
    return 0;
}

typedef struct solver_row {
    long long particles, steps;
    double wall;        /* median [s] */
    double iterations;  /* mean pressure iterations per step */
    double density_error; /* largest max_density_error of any step */
    double bytes_per_particle;
} solver_row;

static int run_solver_case(const solver_case *c, int threads, int repeat,
                           solver_row *r)
{
    char text[1024];
    double wall[MAX_REPEAT];
    int b;
    solver_scene_text(c, text, sizeof text);
    for (b = 0; b < repeat; b++) {
        sph_world_def def = sph_default_world_def();
        sph_world *w = NULL;
        long long iters = 0;
        double start, worst = 0;
        counter mem = {0, 0};
        def.scene_text = text;
        def.alloc = count_alloc;
        def.alloc_ud = &mem;
        def.scene_path = c->name;
        def.threads = threads;
        if (sph_world_create(&def, &w) != SPH_OK) {
            fprintf(stderr, "bench: %s: %s\n", c->name, sph_world_errmsg(w));
            sph_world_destroy(w);
            return 0;
        }
        start = wall_s();
        while (sph_world_time(w) < SOLVER_END_TIME) {
            sph_stats st;
            if (g_stop) {
                sph_world_destroy(w);
                return 0;
            }
            if (sph_world_step(w) != SPH_OK) {
                fprintf(stderr, "bench: %s: %s\n", c->name,
                        sph_world_errmsg(w));
                sph_world_destroy(w);
                return 0;
            }
            sph_world_stats(w, &st, sizeof st);
            iters += st.solver_iterations;
            worst = st.max_density_error > worst ? st.max_density_error
                                                 : worst;
        }
        wall[b] = wall_s() - start;
        r->particles = sph_world_count(w, SPH_FLUID);
        r->steps = sph_world_step_count(w);
        r->iterations = (double)iters / (double)r->steps;
        r->density_error = worst;
        r->bytes_per_particle = (double)mem.peak / (double)r->particles;
        sph_world_destroy(w);
    }
    qsort(wall, (size_t)repeat, sizeof wall[0], cmp_double);
    r->wall = wall[repeat / 2];
    return 1;
}

/* Renames csv into place once its table is done; 0, with a line naming
** it, if a write failed (a full disk). */
static int commit_csv(atomic_file *csv)
{
    if (atomic_commit(csv))
        return 1;
    fprintf(stderr, "bench: %s: %s\n", csv->path, strerror(errno));
    return 0;
}

/* The table of ns per particle-step by phase into csv; commits csv, or
** on a failed case removes it. */
static int phase_table(const char *cases, atomic_file *csv,
                       const int *threads, int nthreads, double scale,
                       int repeat, long cores)
{
    int k, i;
    fprintf(csv->f, "case,threads,particles,steps,particle_steps_per_s,"
                    "neighbor_ns,density_ns,force_ns,integrate_ns,"
                    "bytes_per_particle\n");
    printf("libsph %s bench, %ld cores, median of %d batches; ns per "
           "particle-step by phase; peak bytes per fluid particle\n",
           sph_version_string(), cores, repeat);
    printf("%-7s %3s %9s %5s %12s %9s %9s %9s %9s %7s\n", "case", "thr",
           "particles", "steps", "p-steps/s", "nbr ns", "dens ns", "force ns",
           "integ ns", "B/part");
    fflush(stdout);
    for (k = 0; k < CASE_COUNT; k++) {
        if (!listed(cases, CASES[k].name))
            continue;
        for (i = 0; i < nthreads; i++) {
            row r;
            if (!run_case(&CASES[k], threads[i], scale, repeat, &r)) {
                atomic_abort(csv);
                return 0;
            }
            printf("%-7s %3d %9lld %5lld %12.4g %9.1f %9.1f %9.1f %9.1f "
                   "%7.1f\n", r.name, r.threads, r.particles, r.steps, r.pps,
                   r.ns[0], r.ns[1], r.ns[2], r.ns[3], r.bytes_per_particle);
            fflush(stdout);
            fprintf(csv->f,
                    "%s,%d,%lld,%lld,%.6g,%.2f,%.2f,%.2f,%.2f,%.1f\n",
                    r.name, r.threads, r.particles, r.steps, r.pps, r.ns[0],
                    r.ns[1], r.ns[2], r.ns[3], r.bytes_per_particle);
        }
    }
    return commit_csv(csv);
}

/* Whether the solver table runs case k: listed, or by default unless it
** runs only when named. */
static int solver_listed(const char *cases, int k)
{
    return listed(cases, SOLVER_CASES[k].name) &&
           (cases || !SOLVER_CASES[k].named_only);
}

/* The solver table into csv, opened by main before any case ran (so a
** path it cannot write costs no run); commits csv, or on a failed case
** removes it. */
static int solver_table(const char *cases, atomic_file *csv,
                        const int *threads, int nthreads, int repeat)
{
    int k, i;
    fprintf(csv->f, "case,threads,particles,steps,sim_time_s,wall_s,"
                    "sim_s_per_wall_s,iterations_per_step,"
                    "max_density_error,bytes_per_particle\n");
    printf("\ntime to solution: dam break to t = %g s, median "
           "of %d runs\n", SOLVER_END_TIME, repeat);
    printf("%-16s %3s %9s %6s %8s %10s %8s %9s %7s\n", "case", "thr",
           "particles", "steps", "wall s", "sim s/s", "iter/st", "max err",
           "B/part");
    fflush(stdout);
    for (k = 0; k < SOLVER_CASE_COUNT; k++) {
        if (!solver_listed(cases, k))
            continue;
        for (i = 0; i < nthreads; i++) {
            solver_row r;
            if (!run_solver_case(&SOLVER_CASES[k], threads[i], repeat, &r)) {
                atomic_abort(csv);
                return 0;
            }
            printf("%-16s %3d %9lld %6lld %8.3f %10.4g %8.1f %8.2f%% %7.1f\n",
                   SOLVER_CASES[k].name, threads[i], r.particles, r.steps,
                   r.wall, SOLVER_END_TIME / r.wall, r.iterations,
                   100 * r.density_error, r.bytes_per_particle);
            fflush(stdout);
            fprintf(csv->f, "%s,%d,%lld,%lld,%g,%.4f,%.6g,%.2f,%.6g,%.1f\n",
                    SOLVER_CASES[k].name, threads[i], r.particles, r.steps,
                    SOLVER_END_TIME, r.wall, SOLVER_END_TIME / r.wall,
                    r.iterations, r.density_error, r.bytes_per_particle);
        }
    }
    return commit_csv(csv);
}

/* Whether the n characters at p name a case of either table. */
static int case_named(const char *p, size_t n)
{
    int k, found = 0;
    for (k = 0; k < CASE_COUNT; k++)
        found |= strlen(CASES[k].name) == n &&
                 strncmp(CASES[k].name, p, n) == 0;
    for (k = 0; k < SOLVER_CASE_COUNT; k++)
        found |= strlen(SOLVER_CASES[k].name) == n &&
                 strncmp(SOLVER_CASES[k].name, p, n) == 0;
    return found;
}

/* Whether every name in the comma-separated list is a case of either
** table; else says which is not and lists them. */
static int known_cases(const char *list)
{
    const char *p = list;
    int k;
    while (*p) {
        size_t n = strcspn(p, ",");
        if (!case_named(p, n)) {
            fprintf(stderr, "bench: --cases: no case '%.*s'; cases:", (int)n,
                    p);
            for (k = 0; k < CASE_COUNT; k++)
                fprintf(stderr, " %s", CASES[k].name);
            for (k = 0; k < SOLVER_CASE_COUNT; k++)
                fprintf(stderr, " %s", SOLVER_CASES[k].name);
            fprintf(stderr, "\n");
            return 0;
        }
        p += n + (p[n] == ',');
    }
    return 1;
}

/* A whole decimal integer in [lo, hi] at s, else 0 with a message. */
static int whole_number(const char *opt, const char *s, long lo, long hi,
                        long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < lo || v > hi) {
        fprintf(stderr, "bench: %s: expected a whole number from %ld to %ld, "
                        "got '%s'\n", opt, lo, hi, s);
        return 0;
    }
    *out = v;
    return 1;
}

int main(int argc, char **argv)
{
    const char *csv_path = "build/bench.csv", *cases = NULL;
    const char *solver_csv = "build/bench_solvers.csv";
    int threads[16], nthreads = 0, i, k, repeat = 3, ok, solver = 0;
    double scale = 1.0;
    atomic_file csv, solver_file;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);

    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
            csv_path = argv[++i];
        } else if (strcmp(argv[i], "--solver-csv") == 0 && i + 1 < argc) {
            solver_csv = argv[++i];
        } else if (strcmp(argv[i], "--cases") == 0 && i + 1 < argc) {
            cases = argv[++i];
            if (!known_cases(cases))
                return 2;
        } else if (strcmp(argv[i], "--scale") == 0 && i + 1 < argc) {
            char *end;
            const char *s = argv[++i];
            scale = strtod(s, &end);
            if (end == s || *end || !(scale > 0) || scale > 1e3) {
                fprintf(stderr, "bench: --scale: expected a factor > 0 "
                                "and <= 1000, got '%s'\n", s);
                return 2;
            }
        } else if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
            long v;
            if (!whole_number("--repeat", argv[++i], 1, MAX_REPEAT, &v))
                return 2;
            repeat = (int)v;
        } else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
            char list[256], *s;
            snprintf(list, sizeof list, "%s", argv[++i]);
            for (s = strtok(list, ","); s; s = strtok(NULL, ",")) {
                long v;
                if (nthreads == 16) {
                    fprintf(stderr, "bench: --threads: at most 16 counts\n");
                    return 2;
                }
                if (!whole_number("--threads", s, 1, 4096, &v))
                    return 2;
                threads[nthreads++] = (int)v;
            }
            if (nthreads == 0) {
                fprintf(stderr, "bench: --threads: expected counts like "
                                "1,2\n");
                return 2;
            }
        } else {
            fprintf(stderr,
                    "usage: bench [--threads 1,2] [--cases 2d-1e4,...] "
                    "[--csv PATH] [--solver-csv PATH] [--scale F] "
                    "[--repeat R]\n");
            return 2;
        }
    }
    if (nthreads == 0) {
        threads[nthreads++] = 1;
        if (cores > 1)
            threads[nthreads++] = (int)cores;
    }
    for (k = 0; k < SOLVER_CASE_COUNT && !solver; k++)
        solver = solver_listed(cases, k);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    if (solver && !atomic_open(&solver_file, solver_csv)) {
        perror(solver_csv);
        return 1;
    }
    if (!atomic_open(&csv, csv_path)) {
        perror(csv_path);
        if (solver)
            atomic_abort(&solver_file);
        return 1;
    }
    ok = phase_table(cases, &csv, threads, nthreads, scale, repeat, cores);
    if (solver && ok)
        ok = solver_table(cases, &solver_file, threads, nthreads, repeat);
    else if (solver)
        atomic_abort(&solver_file);
    if (g_stop && !ok) {
        fprintf(stderr, "bench: interrupted; no CSV written for the table "
                        "it was running (its rows so far are printed)\n");
        return EXIT_INTERRUPTED;
    }
    return ok ? 0 : 1;
}
