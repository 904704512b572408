/*
** main.c - the sph command: runs a scene and writes VTK frames and
** stats.csv. Uses include/sph.h only.
**
** Exit codes: 0 done; 1 other failure (I/O, memory); 2 bad input (scene or
** arguments, nothing written); 3 the simulation became unstable (frames
** written so far stay); 130 interrupted (outputs closed cleanly).
*/
#define _POSIX_C_SOURCE 200809L

#include "atomic_file.h"
#include "progress.h"
#include "sph.h"
#include "stats_csv.h"
#include "vtk_writer.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { EXIT_DONE = 0, EXIT_FAILURE_OTHER = 1, EXIT_BAD_INPUT = 2,
       EXIT_UNSTABLE = 3, EXIT_INTERRUPTED = 130 };

/* Set by SIGINT/SIGTERM; the only process-wide state, as signals demand. */
static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static double wall_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct options {
    const char *scene;
    const char *out_dir;
    const char **sets;
    int32_t set_count;
    const char *checkpoint; /* written with every frame, or NULL */
    const char *restart;    /* checkpoint to continue from, or NULL */
    int64_t steps;   /* -1: run to end_time */
    int32_t threads; /* 0: scene or default */
    int quiet;
} options;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sph SCENE.ini [options]\n"
            "  --steps N            run exactly N steps instead of to "
            "simulation.end_time\n"
            "  --out DIR            output directory (default "
            "out/<scene name>/)\n"
            "  --set SECTION.KEY=V  override a scene key (repeatable; "
            "SECTION[N].KEY for\n"
            "                       the N-th of repeated sections, from 0)\n"
            "  --threads N          OpenMP threads (default: scene, then "
            "OpenMP's)\n"
            "  --checkpoint FILE    write the state to FILE with every frame "
            "and at the end\n"
            "  --restart FILE       continue from a checkpoint of this scene "
            "(default DIR:\n"
            "                       out/<scene name>-from-<its step>/)\n"
            "  --quiet              no progress bar and no summary\n"
            "  --keys               print the scene keys as a Markdown "
            "table\n"
            "  --help, --version\n"
            "Writes DIR/stats.csv, DIR/fluid_NNNNNN.vtp, DIR/boundary.vtp "
            "(dynamic or extrapolated\nwalls, moving obstacles: "
            "DIR/boundary_NNNNNN.vtp) and DIR/particles.pvd.\n"
            "Exit: 0 done, 1 I/O failure, 2 bad input, 3 unstable, 130 "
            "interrupted.\n");
}

/* One cell of a Markdown table row: " text |", a '|' in the text
** escaped so that it stays in its cell (word lists, |g|). */
static void print_cell(const char *text)
{
    putchar(' ');
    for (; *text; text++) {
        if (*text == '|')
            putchar('\\');
        putchar(*text);
    }
    fputs(" |", stdout);
}

static void print_keys(void)
{
    sph_key_info k;
    int32_t i;
    printf("| key | type | default | range | unit | meaning |\n"
           "|---|---|---|---|---|---|\n");
    for (i = 0; sph_scene_key(i, &k) == SPH_OK; i++) {
        printf("| `%s.%s`%s |", k.section, k.key,
               k.repeatable ? " (repeatable section)" : "");
        print_cell(k.type);
        print_cell(k.default_value ? k.default_value : "**required**");
        print_cell(k.range);
        print_cell(k.unit[0] ? k.unit : "-");
        print_cell(k.doc);
        putchar('\n');
    }
}

/* Parses a non-negative integer option value. */
static int parse_count(const char *s, int64_t *out)
{
    char *end;
    long long v;
    errno = 0;
    v = strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < 0)
        return 0;
    *out = v;
    return 1;
}

/* Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->steps = -1;
    o->sets = (const char **)calloc((size_t)argc, sizeof *o->sets);
    if (!o->sets)
        return EXIT_FAILURE_OTHER;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *val = NULL, *eq;
        char name[32];
        int64_t n;
        if (a[0] != '-' || a[1] != '-') {
            if (a[0] == '-' && a[1] != '\0') {
                fprintf(stderr, "sph: unknown option '%s' (see --help)\n", a);
                return EXIT_BAD_INPUT;
            }
            if (o->scene) {
                fprintf(stderr, "sph: more than one scene ('%s', '%s')\n",
                        o->scene, a);
                return EXIT_BAD_INPUT;
            }
            o->scene = a;
            continue;
        }
        eq = strchr(a, '=');
        snprintf(name, sizeof name, "%.*s",
                 (int)(eq ? (size_t)(eq - a) : strlen(a)), a);
        if (strcmp(name, "--help") == 0) {
            usage(stdout);
            return EXIT_DONE;
        }
        if (strcmp(name, "--version") == 0) {
            printf("sph %s (libsph %s)\n", SPH_VERSION_STRING,
                   sph_version_string());
            return EXIT_DONE;
        }
        if (strcmp(name, "--keys") == 0) {
            print_keys();
            return EXIT_DONE;
        }
        if (strcmp(name, "--quiet") == 0) {
            o->quiet = 1;
            continue;
        }
        if (strcmp(name, "--steps") && strcmp(name, "--out") &&
            strcmp(name, "--set") && strcmp(name, "--threads") &&
            strcmp(name, "--checkpoint") && strcmp(name, "--restart")) {
            fprintf(stderr, "sph: unknown option '%s' (see --help)\n", name);
            return EXIT_BAD_INPUT;
        }
        val = eq ? eq + 1 : (i + 1 < argc ? argv[++i] : NULL);
        if (!val) {
            fprintf(stderr, "sph: %s needs a value\n", name);
            return EXIT_BAD_INPUT;
        }
        if (strcmp(name, "--out") == 0) {
            o->out_dir = val;
        } else if (strcmp(name, "--checkpoint") == 0) {
            o->checkpoint = val;
        } else if (strcmp(name, "--restart") == 0) {
            o->restart = val;
        } else if (strcmp(name, "--set") == 0) {
            o->sets[o->set_count++] = val;
        } else if (!parse_count(val, &n) ||
                   (strcmp(name, "--threads") == 0 && (n < 1 || n > 4096))) {
            fprintf(stderr, "sph: %s: expected a %s, got '%s'\n", name,
                    strcmp(name, "--threads") == 0 ? "count from 1 to 4096"
                                                   : "count >= 0",
                    val);
            return EXIT_BAD_INPUT;
        } else if (strcmp(name, "--steps") == 0) {
            o->steps = n;
        } else {
            o->threads = (int32_t)n;
        }
    }
    if (!o->scene) {
        fprintf(stderr, "sph: no scene file given\n");
        usage(stderr);
        return EXIT_BAD_INPUT;
    }
    return -1;
}

/* out/<basename of the scene without .ini>/, or for a run restarted at
** step k, out/<...>-from-k/: the first run's frames stay. */
static void default_out_dir(const char *scene, int64_t restart_step,
                            char *buf, size_t size)
{
    const char *base = strrchr(scene, '/');
    size_t n;
    base = base ? base + 1 : scene;
    n = strlen(base);
    if (n > 4 && strcmp(base + n - 4, ".ini") == 0)
        n -= 4;
    if (restart_step >= 0)
        snprintf(buf, size, "out/%.*s-from-%lld", (int)n, base,
                 (long long)restart_step);
    else
        snprintf(buf, size, "out/%.*s", (int)n, base);
}

static int exit_code_for(int32_t status)
{
    switch (status) {
    case SPH_ERROR_NOMEM:
        return EXIT_FAILURE_OTHER;
    case SPH_ERROR_UNSTABLE:
        return EXIT_UNSTABLE;
    default:
        return EXIT_BAD_INPUT;
    }
}

typedef struct run {
    sph_world *w;
    vtk_series vtk;
    stats_csv csv;
    double end_time, frame_interval, next_frame;
    int64_t stats_interval;
    int64_t last_frame_step; /* step of the newest frame, -1 if none */
    int64_t last_row_step;
    double dt_min, dt_max;   /* over the steps taken */
    const char *checkpoint;  /* or NULL */
    int checkpoint_failed;   /* the world's message says why */
} run;

/* The first multiple of interval after t, with 1e-12 of slack for the
** rounding of t. Computed rather than summed frame by frame, so an
** interval below the rounding of t cannot stall it (a frame each step
** then) and a restart lands on the first run's frame times. */
static double next_frame_time(double t, double interval)
{
    return (floor(t / interval * (1 + 1e-12)) + 1) * interval;
}

/* Whether an obstacle moves now or later: then the boundary goes with
** each frame. */
static int bodies_move(sph_world *w)
{
    int32_t k, n = sph_world_body_count(w);
    for (k = 1; k < n; k++) {
        int32_t moves = 0;
        sph_world_body_moves(w, k, &moves);
        if (moves)
            return 1;
    }
    return 0;
}

/* A frame, and the checkpoint beside it. An unstable world cannot be
** saved (SPH_ERROR_STATE): the checkpoint of the last good frame stays. */
static int write_frame(run *r)
{
    int32_t rc;
    if (!vtk_write_frame(&r->vtk, r->w))
        return 0;
    r->last_frame_step = sph_world_step_count(r->w);
    if (!r->checkpoint)
        return 1;
    rc = sph_world_save(r->w, r->checkpoint);
    if (rc != SPH_OK && rc != SPH_ERROR_STATE) {
        r->checkpoint_failed = 1;
        return 0;
    }
    return 1;
}

static int write_row(run *r)
{
    r->last_row_step = sph_world_step_count(r->w);
    return stats_csv_row(&r->csv, r->w);
}

/* Rows and frames due after a step. */
static int outputs_after_step(run *r)
{
    int64_t step = sph_world_step_count(r->w);
    double t = sph_world_time(r->w);
    if (step % r->stats_interval == 0 && !write_row(r))
        return 0;
    if (r->frame_interval > 0 && t >= r->next_frame - 1e-12 * r->next_frame) {
        r->next_frame = next_frame_time(t, r->frame_interval);
        return write_frame(r);
    }
    return 1;
}

/* The last state always ends up in stats.csv and in a frame. */
static int outputs_at_end(run *r)
{
    int64_t step = sph_world_step_count(r->w);
    int ok = 1;
    if (r->last_row_step != step)
        ok = write_row(r);
    if (ok && r->last_frame_step != step)
        ok = write_frame(r);
    return stats_csv_close(&r->csv) && ok;
}

/* Why an output could not be written: the checkpoint's message from the
** library, or the frames' and stats' errno with the file (the folder when
** it could not be made or cleared). Then stats.csv is closed: whole up to
** the failure, or, if its own write failed, removed. */
static void report_write_error(run *r, const char *dir)
{
    int err = errno;
    if (r->checkpoint_failed)
        fprintf(stderr, "sph: %s\n", sph_world_errmsg(r->w));
    else if (r->vtk.failed[0])
        fprintf(stderr, "sph: cannot write %s: %s\n", r->vtk.failed,
                strerror(err));
    else if (r->csv.failed)
        fprintf(stderr, "sph: cannot write %s: %s\n", r->csv.af.path,
                strerror(err));
    else
        fprintf(stderr, "sph: cannot write to %s: %s\n", dir,
                strerror(err));
    stats_csv_close(&r->csv);
}

/* first_step and t0: where this run began (a restart's checkpoint). */
static void summary(run *r, const char *out_dir, double wall, int threads,
                    int64_t first_step, double t0)
{
    sph_stats s;
    int64_t nf = sph_world_count(r->w, SPH_FLUID), steps;
    double adaptive = 0, time_step = 0;
    sph_world_stats(r->w, &s, sizeof s);
    steps = s.step - first_step;
    sph_world_get_number(r->w, "simulation.adaptive", &adaptive);
    sph_world_get_number(r->w, "simulation.time_step", &time_step);
    if (first_step > 0)
        printf("sph: %lld steps from the checkpoint at step %lld, t = %.6g "
               "s,\n    ", (long long)steps, (long long)first_step, t0);
    else
        printf("sph: %lld steps ", (long long)steps);
    printf("to t = %.6g s in %.3f s on %d thread%s\n", s.time, wall,
           threads, threads == 1 ? "" : "s");
    printf("  particles  %lld fluid, %lld boundary\n", (long long)nf,
           (long long)sph_world_count(r->w, SPH_BOUNDARY));
    printf("  speed      %.4g particle-steps/s (%.4g steps/s)\n",
           wall > 0 ? (double)nf * (double)steps / wall : 0.0,
           wall > 0 ? (double)steps / wall : 0.0);
    printf("  density    final error avg %+.4f %%, max %+.4f %% "
           "(rho0-relative)\n",
           100 * s.avg_density_error, 100 * s.max_density_error);
    if (steps > 0 && adaptive != 0)
        printf("  time step  min %.4g s, mean %.4g s, max %.4g s "
               "(time_step %.4g s)\n", r->dt_min,
               (s.time - t0) / (double)steps, r->dt_max, time_step);
    else if (steps > 0)
        printf("  time step  %.4g s (fixed)\n", time_step);
    printf("  output     %s/ (%d frames, stats.csv)\n", out_dir,
           (int)r->vtk.frames);
}

int main(int argc, char **argv)
{
    options o;
    sph_world_def def = sph_default_world_def();
    run r;
    char dir[1024];
    int rc, code = EXIT_DONE, io_ok = 1;
    int32_t status = SPH_OK;
    int64_t first_step = 0;
    double start, frame_interval, end_time, stats_interval, t0 = 0;
    progress bar;

    rc = parse_args(argc, argv, &o);
    if (rc >= 0) {
        free(o.sets);
        return rc;
    }
    memset(&r, 0, sizeof r);
    def.scene_path = o.scene;
    def.overrides = o.sets;
    def.override_count = o.set_count;
    def.threads = o.threads;
    status = sph_world_create(&def, &r.w);
    free(o.sets);
    if (status == SPH_OK && o.restart)
        status = sph_world_restore(r.w, o.restart);
    if (status != SPH_OK) {
        fprintf(stderr, "sph: %s\n", sph_world_errmsg(r.w));
        sph_world_destroy(r.w);
        return exit_code_for(status);
    }
    first_step = sph_world_step_count(r.w);
    t0 = sph_world_time(r.w);
    sph_world_get_number(r.w, "simulation.end_time", &end_time);
    sph_world_get_number(r.w, "output.frame_interval", &frame_interval);
    sph_world_get_number(r.w, "output.stats_interval", &stats_interval);
    r.end_time = end_time;
    r.frame_interval = frame_interval;
    /* frames at the times the first run had them */
    r.next_frame =
        frame_interval > 0 ? next_frame_time(t0, frame_interval) : 0;
    r.checkpoint = o.checkpoint;
    r.stats_interval = (int64_t)stats_interval;
    r.last_frame_step = -1;
    r.last_row_step = -1;
    r.dt_min = HUGE_VAL;

    if (o.out_dir)
        snprintf(dir, sizeof dir, "%s", o.out_dir);
    else
        default_out_dir(o.scene, o.restart ? first_step : -1, dir,
                        sizeof dir);
    {
        double write_boundary = 1, wall = 0;
        sph_world_get_number(r.w, "output.boundary", &write_boundary);
        /* fluid.boundary_pressure as its word's index: 2 "dynamic" and
           3 "extrapolated", whose boundary particles change with the
           fluid */
        sph_world_get_number(r.w, "fluid.boundary_pressure", &wall);
        if (!make_dirs(dir) || !vtk_series_init(&r.vtk, dir) ||
            !stats_csv_open(&r.csv, dir, r.w) ||
            (write_boundary != 0 &&
             !vtk_write_boundary(&r.vtk, r.w,
                                 wall >= 2 || bodies_move(r.w))) ||
            !write_row(&r) || !write_frame(&r)) {
            report_write_error(&r, dir);
            vtk_series_free(&r.vtk);
            sph_world_destroy(r.w);
            return EXIT_FAILURE_OTHER;
        }
    }

    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    start = wall_s();
    progress_init(&bar, stderr, !o.quiet, start, first_step);
    for (;;) {
        int64_t step = sph_world_step_count(r.w);
        double t = sph_world_time(r.w), frac;
        if (o.steps >= 0 ? step - first_step >= o.steps
                         : t >= end_time * (1.0 - 1e-12))
            break;
        if (g_stop) {
            code = EXIT_INTERRUPTED;
            break;
        }
        status = sph_world_step(r.w);
        if (status != SPH_OK) {
            code = exit_code_for(status);
            break;
        }
        {
            sph_stats s;
            sph_world_stats(r.w, &s, sizeof s);
            r.dt_min = s.dt < r.dt_min ? s.dt : r.dt_min;
            r.dt_max = s.dt > r.dt_max ? s.dt : r.dt_max;
        }
        if (!outputs_after_step(&r)) {
            io_ok = 0;
            break;
        }
        frac = o.steps >= 0
                   ? (o.steps ? (double)(step + 1 - first_step) / o.steps : 1)
                   : (sph_world_time(r.w) - t0) / (end_time - t0);
        progress_update(&bar, wall_s(), frac, sph_world_time(r.w),
                        end_time, step + 1);
    }
    progress_done(&bar);
    if (io_ok && !outputs_at_end(&r))
        io_ok = 0;
    if (!io_ok) {
        report_write_error(&r, dir);
        code = EXIT_FAILURE_OTHER;
    } else if (code == EXIT_UNSTABLE) {
        fprintf(stderr, "sph: %s\n", sph_world_errmsg(r.w));
        fprintf(stderr, "sph: %d frame%s up to that step %s in %s/\n",
                (int)r.vtk.frames, r.vtk.frames == 1 ? "" : "s",
                r.vtk.frames == 1 ? "is" : "are", dir);
    } else if (code == EXIT_INTERRUPTED) {
        fprintf(stderr, "sph: interrupted at step %lld; outputs in %s/\n",
                (long long)sph_world_step_count(r.w), dir);
    } else if (code != EXIT_DONE) {
        fprintf(stderr, "sph: %s\n", sph_world_errmsg(r.w));
    }
    if (!o.quiet && code == EXIT_DONE)
        summary(&r, dir, wall_s() - start, sph_world_threads(r.w),
                first_step, t0);
    vtk_series_free(&r.vtk);
    sph_world_destroy(r.w);
    return code;
}
