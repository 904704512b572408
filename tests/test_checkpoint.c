/*
** test_checkpoint.c - sph_world_save and sph_world_restore: a world
** restored from a checkpoint steps on bit for bit as the one that saved
** it (wcsph with fixed and adaptive steps, the three walls, the
** corrected gradient, iisph, a periodic channel, 3-D, moving obstacles),
** on another thread count too; files that do not fit (damaged, cut
** short, forged, of another scene) are refused with a message and leave
** the world as it was.
*/
#include "test_util.h"

#include <stdio.h>
#include <sys/stat.h>

#define FILE_A "build/tests/checkpoint_a.bin"

/* A column falling into a box: it moves, so a step that reads a stale
** value shows. */
static const char *const DAM_2D =
    "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = 2e-4\n"
    "end_time = 1\n"
    "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 1e-3\n"
    "[container]\nmin = 0 0\nmax = 0.3 0.2\n"
    "[fluid_block]\nmin = 0 0\nmax = 0.1 0.15\n";

static const char *const DAM_3D =
    "[simulation]\ndimension = 3\nspacing = 0.02\ntime_step = 4e-4\n"
    "end_time = 1\nadaptive = true\n"
    "[fluid]\ndensity = 1000\nstiffness = 1e5\nviscosity = 1e-3\n"
    "[container]\nmin = 0 0 0\nmax = 0.3 0.3 0.2\n"
    "[fluid_block]\nmin = 0 0 0\nmax = 0.12 0.16 0.12\n";

/* Body-force-driven flow along a periodic x. */
static const char *const CHANNEL_2D =
    "[simulation]\ndimension = 2\nspacing = 0.01\ntime_step = 2e-4\n"
    "end_time = 1\ngravity = 2 0\n"
    "[fluid]\ndensity = 1000\nstiffness = 1e4\nviscosity = 1e-2\n"
    "[container]\nmin = 0 0\nmax = 0.1 0.1\nperiodic = x\n"
    "[fluid_block]\nmin = 0 0\nmax = 0.1 0.1\n";

static void step_n(sph_world *w, int n)
{
    int i;
    for (i = 0; i < n; i++)
        assert_int_equal(sph_world_step(w), SPH_OK);
}

/* World a steps `before`, saves, steps `after`; world b (another thread
** count) restores and steps `after`: the same state, bit for bit, at the
** restore and at the end. */
static void check_continuation(const char *scene, const char *const *sets,
                               int count, int before, int after)
{
    sph_world *a = make_world(scene, sets, count, 1);
    sph_world *b = make_world(scene, sets, count, 2);
    uint64_t saved, end;
    double t_saved;
    step_n(a, before);
    saved = state_hash(a);
    t_saved = sph_world_time(a);
    assert_int_equal(sph_world_save(a, FILE_A), SPH_OK);
    step_n(a, after);
    end = state_hash(a);
    assert_true(end != saved);
    assert_true(state_hash(b) != saved);
    assert_int_equal(sph_world_restore(b, FILE_A), SPH_OK);
    assert_true(state_hash(b) == saved);
    assert_int_equal(sph_world_step_count(b), before);
    assert_true(sph_world_time(b) == t_saved);
    step_n(b, after);
    if (state_hash(b) != end) {
        print_error("restored world differs after %d steps\n", after);
        fail();
    }
    assert_int_equal(sph_world_step_count(b), before + after);
    assert_true(sph_world_time(b) == sph_world_time(a));
    sph_world_destroy(a);
    sph_world_destroy(b);
}

static void test_continue_wcsph(void **state)
{
    static const char *const adaptive[] = {"simulation.adaptive=true"};
    (void)state;
    check_continuation(DAM_2D, NULL, 0, 60, 60);
    check_continuation(DAM_2D, adaptive, 1, 60, 60);
}

static void refused(sph_world *w, const char *path, int32_t status,
                    const char *want);

static void test_continue_walls(void **state)
{
    static const char *const conservative[] = {
        "fluid.boundary_pressure=conservative", "container.layers=3"};
    static const char *const dynamic[] = {"fluid.boundary_pressure=dynamic"};
    static const char *const extrapolated[] = {
        "fluid.boundary_pressure=extrapolated"};
    (void)state;
    check_continuation(DAM_2D, conservative, 2, 50, 50);
    check_continuation(DAM_2D, dynamic, 1, 50, 50);
    check_continuation(DAM_2D, extrapolated, 1, 50, 50);
    {
        /* both walls carry a pressure; only how they get it differs */
        sph_world *a = make_world(DAM_2D, dynamic, 1, 1);
        sph_world *b = make_world(DAM_2D, extrapolated, 1, 1);
        step_n(a, 5);
        assert_int_equal(sph_world_save(a, FILE_A), SPH_OK);
        refused(b, FILE_A, SPH_ERROR_VALUE, "settings differ");
        sph_world_destroy(a);
        sph_world_destroy(b);
    }
}

/* fluid.gradient_correction: B_i is recomputed from the restored state */
static void test_continue_corrected(void **state)
{
    static const char *const corrected[] = {"fluid.gradient_correction=true"};
    (void)state;
    check_continuation(DAM_2D, corrected, 1, 50, 50);
}

static void test_continue_iisph(void **state)
{
    static const char *const iisph[] = {"simulation.solver=iisph",
                                        "simulation.time_step=1e-3",
                                        "simulation.adaptive=true"};
    (void)state;
    check_continuation(DAM_2D, iisph, 3, 20, 20);
}

static void test_continue_periodic_and_3d(void **state)
{
    (void)state;
    check_continuation(CHANNEL_2D, NULL, 0, 40, 40);
    check_continuation(DAM_3D, NULL, 0, 20, 20);
}

/* Moving obstacles are placed from the time alone: a gate lifting out of
** the dam (each solver), a block crossing the periodic x of the channel
** (its particles, at x = 0.09 m, wrap at 0.1 m in the second half), and
** the gate swinging in the dam after a rest, also with a ramp. */
static void test_continue_moving(void **state)
{
    static const char *const gate[] = {
        "obstacle.min=0.1 0", "obstacle.max=0.12 0.17",
        "obstacle.velocity=0 1", "obstacle.move_until=0.02"};
    static const char *const gate_iisph[] = {
        "obstacle.min=0.1 0", "obstacle.max=0.12 0.17",
        "obstacle.velocity=0 1", "obstacle.move_until=0.02",
        "simulation.solver=iisph", "simulation.time_step=1e-3",
        "simulation.adaptive=true"};
    static const char *const block[] = {
        "obstacle.min=0.085 0.04", "obstacle.max=0.1 0.06",
        "obstacle.velocity=1 0", "obstacle.move_until=0.2"};
    static const char *const faster[] = {
        "obstacle.min=0.1 0", "obstacle.max=0.12 0.17",
        "obstacle.velocity=0 2", "obstacle.move_until=0.01"};
    /* the gate swinging along x from t = 5 ms, a 50 ms period */
    static const char *const swing[] = {
        "obstacle.min=0.1 0", "obstacle.max=0.12 0.17",
        "obstacle.amplitude=0.004 0", "obstacle.period=0.05",
        "obstacle.move_from=0.005"};
    static const char *const swing_later[] = {
        "obstacle.min=0.1 0", "obstacle.max=0.12 0.17",
        "obstacle.amplitude=0.004 0", "obstacle.period=0.05",
        "obstacle.move_from=0.006"};
    static const char *const ramped[] = {
        "obstacle.min=0.1 0", "obstacle.max=0.12 0.17",
        "obstacle.amplitude=0.004 0", "obstacle.period=0.05",
        "obstacle.move_from=0.005", "obstacle.ramp=0.03"};
    char dam[512], channel[512];
    sph_world *w;
    (void)state;
    snprintf(dam, sizeof dam, "%s[obstacle]\n", DAM_2D);
    snprintf(channel, sizeof channel, "%s[obstacle]\n", CHANNEL_2D);
    check_continuation(dam, gate, 4, 50, 50);
    /* the same start, another motion: refused */
    w = make_world(dam, faster, 4, 1);
    assert_int_equal(sph_world_restore(w, FILE_A), SPH_ERROR_VALUE);
    assert_non_null(strstr(sph_world_errmsg(w), "walls or obstacles differ"));
    sph_world_destroy(w);
    check_continuation(dam, gate_iisph, 7, 10, 10);
    check_continuation(channel, block, 4, 40, 40);
    check_continuation(dam, swing, 5, 50, 50);
    /* the same swing started 1 ms later: another motion, refused */
    w = make_world(dam, swing_later, 5, 1);
    assert_int_equal(sph_world_restore(w, FILE_A), SPH_ERROR_VALUE);
    assert_non_null(strstr(sph_world_errmsg(w), "walls or obstacles differ"));
    sph_world_destroy(w);
    /* the swing ramped up over 30 ms (steps of 0.2 ms), saved while it
       grows (12 ms) and run past the ramp's end (42 ms); without the
       ramp: another motion, refused */
    check_continuation(dam, ramped, 6, 60, 150);
    w = make_world(dam, swing, 5, 1);
    assert_int_equal(sph_world_restore(w, FILE_A), SPH_ERROR_VALUE);
    assert_non_null(strstr(sph_world_errmsg(w), "walls or obstacles differ"));
    sph_world_destroy(w);
}

/* A restart may run longer: end_time and threads are not in the file. */
static void test_restore_longer_run(void **state)
{
    static const char *const longer[] = {"simulation.end_time=5",
                                         "simulation.threads=3"};
    sph_world *a = make_world(DAM_2D, NULL, 0, 1);
    sph_world *b = make_world(DAM_2D, longer, 2, 0);
    (void)state;
    step_n(a, 10);
    assert_int_equal(sph_world_save(a, FILE_A), SPH_OK);
    assert_int_equal(sph_world_restore(b, FILE_A), SPH_OK);
    assert_true(state_hash(a) == state_hash(b));
    sph_world_destroy(a);
    sph_world_destroy(b);
}

/* path's bytes; the test fails when it cannot be read. */
static unsigned char *read_all(const char *path, size_t *size)
{
    unsigned char *buf = (unsigned char *)slurp(path, size);
    assert_non_null(buf);
    return buf;
}

static void write_all(const char *path, const void *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, size, f), size);
    fclose(f);
}

/* Restoring `path` into w fails with status and a message holding want;
** w's state is unchanged and it still steps. */
static void refused(sph_world *w, const char *path, int32_t status,
                    const char *want)
{
    uint64_t before = state_hash(w);
    int64_t steps = sph_world_step_count(w);
    int32_t rc = sph_world_restore(w, path);
    if (rc != status || !strstr(sph_world_errmsg(w), want) ||
        !strstr(sph_world_errmsg(w), path)) {
        print_error("%s: %s: %s (wanted %s, '%s')\n", path,
                    sph_status_name(rc), sph_world_errmsg(w),
                    sph_status_name(status), want);
        fail();
    }
    assert_true(state_hash(w) == before);
    assert_int_equal(sph_world_step_count(w), steps);
    assert_int_equal(sph_world_step(w), SPH_OK);
}

/* The file's checksum, FNV-1a of all bytes before its last 8, rewritten
** after an edit so that the check behind it is reached. */
static void reseal(unsigned char *data, size_t size)
{
    uint64_t h = fnv1a(14695981039346656037ULL, data, size - 8);
    memcpy(data + size - 8, &h, 8);
}

static void test_restore_refuses(void **state)
{
    /* other scenes: the override, and what the message says */
    static const char *const others[][2] = {
        {"fluid.stiffness=2e5", "settings differ"},
        {"simulation.spacing=0.005", "with 600 and"},
        {"simulation.solver=iisph", "iisph"},
        {"fluid.gradient_correction=true", "settings differ"},
        {"fluid.boundary_pressure=extrapolated", "settings differ"},
        {"container.max=0.3 0.25", "boundary particles"},
    };
    const char *bad = "build/tests/checkpoint_bad.bin";
    sph_world *a = make_world(DAM_2D, NULL, 0, 1), *other;
    unsigned char *data, *copy;
    size_t size, cuts[6], k, n, id_at;
    int32_t real_size;
    (void)state;
    step_n(a, 5);
    assert_int_equal(sph_world_save(a, FILE_A), SPH_OK);
    data = read_all(FILE_A, &size);
    /* the header is 8 + 6 * 4 + 2 * 8 + 3 * 8 + 8 + 4 = 84 bytes, its
       first number the size of a real; then x and v (2 x 2 x n reals),
       the ids (n int32), the partials, the checksum (8) */
    n = 10 * 15;
    assert_int_equal(sph_world_count(a, SPH_FLUID), n);
    memcpy(&real_size, data + 8, 4);
    assert_true(real_size == 4 || real_size == 8);
    id_at = 84 + 4 * n * (size_t)real_size;
    assert_true(size > id_at + n * 4 + 8);

    refused(a, "build/tests/no_such_checkpoint.bin", SPH_ERROR_IO,
            "cannot open: No such file or directory");
    /* a directory opens and fails at the first read (ftell had given
       LONG_MAX for it, and the restore asked for that many bytes) */
    refused(a, "build/tests", SPH_ERROR_IO, "cannot read: Is a directory");
    write_all(bad, DAM_2D, strlen(DAM_2D));
    refused(a, bad, SPH_ERROR_VALUE, "not a libsph checkpoint");
    cuts[0] = 0;
    cuts[1] = 7;
    cuts[2] = 83;
    cuts[3] = 84;
    cuts[4] = size / 2;
    cuts[5] = size - 1;
    for (k = 0; k < 6; k++) {
        write_all(bad, data, cuts[k]);
        refused(a, bad, SPH_ERROR_VALUE, cuts[k] < 92 ? "too short"
                                                        : "bytes, a whole");
    }
    copy = (unsigned char *)malloc(size);
    assert_non_null(copy);
    memcpy(copy, data, size);
    copy[100] ^= 1; /* a position bit */
    write_all(bad, copy, size);
    refused(a, bad, SPH_ERROR_VALUE, "damaged");
    /* the size of a real as a machine of the other byte order writes it
       (it had been taken for a libsph of reals 2^24 times the size) */
    memcpy(copy, data, size);
    for (k = 0; k < 4; k++)
        copy[8 + k] = data[11 - k];
    write_all(bad, copy, size);
    refused(a, bad, SPH_ERROR_VALUE, "written on a machine of the other "
                                     "byte order");
    /* two slots with the same id, sealed again */
    memcpy(copy, data, size);
    memcpy(copy + id_at, copy + id_at + 4, 4);
    reseal(copy, size);
    write_all(bad, copy, size);
    refused(a, bad, SPH_ERROR_VALUE, "not a permutation");
    /* a position outside the container, a NaN velocity, sealed again */
    if (real_size == 8) {
        double big = 1e3, nan = strtod("nan", NULL);
        memcpy(copy, data, size);
        memcpy(copy + 84 + 3 * 8, &big, 8); /* x of slot 3 */
        reseal(copy, size);
        write_all(bad, copy, size);
        refused(a, bad, SPH_ERROR_VALUE,
                "a position of slot 3 is 1000, outside the container");
        memcpy(copy, data, size);
        memcpy(copy + 84 + (2 * n + 5) * 8, &nan, 8); /* vx of slot 5 */
        reseal(copy, size);
        write_all(bad, copy, size);
        refused(a, bad, SPH_ERROR_VALUE, "a velocity of slot 5 is nan");
    }
    free(copy);

    for (k = 0; k < sizeof others / sizeof *others; k++) {
        other = make_world(DAM_2D, &others[k][0], 1, 1);
        refused(other, FILE_A, SPH_ERROR_VALUE, others[k][1]);
        sph_world_destroy(other);
    }
    free(data);
    remove(bad);
    sph_world_destroy(a);
}

static void test_save_errors(void **state)
{
    sph_world *a = make_world(DAM_2D, NULL, 0, 1), *failed = NULL;
    sph_world_def def = sph_default_world_def();
    struct stat st;
    size_t size1, size2;
    unsigned char *d1, *d2;
    (void)state;
    assert_int_equal(sph_world_save(a, "build/tests/no/such/dir/ck.bin"),
                     SPH_ERROR_IO);
    assert_non_null(strstr(sph_world_errmsg(a), "cannot write"));
    assert_int_equal(stat("build/tests/no/such/dir/ck.bin.tmp", &st), -1);
    assert_int_equal(sph_world_save(NULL, FILE_A), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_save(a, NULL), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_restore(a, NULL), SPH_ERROR_ARGUMENT);
    assert_int_equal(sph_world_step(a), SPH_OK); /* still usable */
    /* saving over a checkpoint replaces it whole, and leaves no .tmp */
    assert_int_equal(sph_world_save(a, FILE_A), SPH_OK);
    d1 = read_all(FILE_A, &size1);
    step_n(a, 3);
    assert_int_equal(sph_world_save(a, FILE_A), SPH_OK);
    d2 = read_all(FILE_A, &size2);
    assert_int_equal(size1, size2);
    assert_true(memcmp(d1, d2, size1) != 0);
    assert_int_equal(stat(FILE_A ".tmp", &st), -1);
    free(d1);
    free(d2);
    /* a failed world can neither save nor restore */
    def.scene_text = "[simulation]\n";
    assert_int_not_equal(sph_world_create(&def, &failed), SPH_OK);
    assert_int_equal(sph_world_save(failed, FILE_A), SPH_ERROR_STATE);
    assert_int_equal(sph_world_restore(failed, FILE_A), SPH_ERROR_STATE);
    sph_world_destroy(failed);
    sph_world_destroy(a);
    remove(FILE_A);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_continue_wcsph),
        cmocka_unit_test(test_continue_walls),
        cmocka_unit_test(test_continue_corrected),
        cmocka_unit_test(test_continue_iisph),
        cmocka_unit_test(test_continue_periodic_and_3d),
        cmocka_unit_test(test_continue_moving),
        cmocka_unit_test(test_restore_longer_run),
        cmocka_unit_test(test_restore_refuses),
        cmocka_unit_test(test_save_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
