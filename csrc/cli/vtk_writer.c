/*
** vtk_writer.c - VTK XML PolyData with raw appended binary data (VTK file
** formats, "XML File Formats": header_type UInt64, each array preceded by
** its byte count). Values are written as float32 to keep frames small.
*/
#define _POSIX_C_SOURCE 200809L

#include "vtk_writer.h"
#include "atomic_file.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* The files of a series: FRAME_PREFIX, the frame number in six or more
   digits, ".vtp"; the boundary in BOUNDARY_NAME, or in frames of its own
   (BOUNDARY_PREFIX and the number). */
#define FRAME_PREFIX "fluid_"
#define BOUNDARY_PREFIX "boundary_"
#define BOUNDARY_NAME "boundary.vtp"

enum { ARRAY_DENSITY, ARRAY_PRESSURE, ARRAY_VOLUME, ARRAY_VELOCITY, ARRAY_ID,
       ARRAY_POINTS, ARRAY_CONNECTIVITY, ARRAY_OFFSETS, ARRAY_COUNT };

static const struct {
    const char *name, *type;
    int comps, field; /* field: sph field to read, or -1 */
} ARRAYS[ARRAY_COUNT] = {
    {"density", "Float32", 1, SPH_FIELD_DENSITY},
    {"pressure", "Float32", 1, SPH_FIELD_PRESSURE},
    {"volume", "Float32", 1, SPH_FIELD_VOLUME},
    {"velocity", "Float32", 3, SPH_FIELD_VELOCITY},
    {"id", "Int32", 1, -1},
    {"", "Float32", 3, SPH_FIELD_POSITION},
    {"connectivity", "Int32", 1, -1},
    {"offsets", "Int32", 1, -1},
};

static int little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

/* A frame file: prefix, six or more digits, ".vtp". */
static int frame_file(const char *name, const char *prefix)
{
    size_t p = strlen(prefix), i = p, n = strlen(name);
    if (n < p + 10 || strncmp(name, prefix, p) != 0 ||
        strcmp(name + n - 4, ".vtp") != 0)
        return 0;
    for (; i < n - 4; i++)
        if (name[i] < '0' || name[i] > '9')
            return 0;
    return 1;
}

/* A file this writer names (FRAME_PREFIX, BOUNDARY_PREFIX, BOUNDARY_NAME). */
static int own_file(const char *name)
{
    return strcmp(name, BOUNDARY_NAME) == 0 ||
           frame_file(name, FRAME_PREFIX) || frame_file(name, BOUNDARY_PREFIX);
}

/* Frames of an earlier run in dir would sit beside this run's (a longer
   run leaves fluid_ files past this run's last): remove them, and nothing
   this writer does not name. */
static int remove_earlier_frames(const char *dir)
{
    char path[1100];
    struct dirent *e;
    int ok = 1;
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    while ((e = readdir(d)) != NULL) {
        if (!own_file(e->d_name))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (remove(path) != 0 && errno != ENOENT)
            ok = 0;
    }
    closedir(d);
    return ok;
}

int vtk_series_init(vtk_series *s, const char *dir)
{
    memset(s, 0, sizeof *s);
    snprintf(s->dir, sizeof s->dir, "%s", dir);
    return remove_earlier_frames(dir);
}

void vtk_series_free(vtk_series *s)
{
    free(s->times);
    free(s->fbuf);
    memset(s, 0, sizeof *s);
}

static int reserve(vtk_series *s, int64_t n)
{
    float *f;
    if (n <= s->buf_n)
        return 1;
    f = (float *)malloc((size_t)(3 * n) * sizeof *f);
    if (!f)
        return 0;
    free(s->fbuf);
    s->fbuf = f;
    s->buf_n = n;
    return 1;
}

static void write_header(FILE *f, int64_t n)
{
    uint64_t offset = 0;
    int k;
    fprintf(f,
            "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"%s\" "
            "header_type=\"UInt64\">\n  <PolyData>\n"
            "    <Piece NumberOfPoints=\"%lld\" NumberOfVerts=\"%lld\" "
            "NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
            "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n",
            little_endian() ? "LittleEndian" : "BigEndian", (long long)n,
            (long long)n);
    for (k = 0; k < ARRAY_COUNT; k++) {
        if (k == ARRAY_POINTS)
            fprintf(f, "      </PointData>\n      <Points>\n");
        if (k == ARRAY_CONNECTIVITY)
            fprintf(f, "      </Points>\n      <Verts>\n");
        fprintf(f, "        <DataArray type=\"%s\"", ARRAYS[k].type);
        if (ARRAYS[k].name[0])
            fprintf(f, " Name=\"%s\"", ARRAYS[k].name);
        fprintf(f, " NumberOfComponents=\"%d\" format=\"appended\" "
                   "offset=\"%llu\"/>\n", ARRAYS[k].comps,
                (unsigned long long)offset);
        offset += 8 + (uint64_t)n * (uint64_t)ARRAYS[k].comps * 4;
    }
    fprintf(f, "      </Verts>\n    </Piece>\n  </PolyData>\n"
               "  <AppendedData encoding=\"raw\">\n   _");
}

static int write_array(vtk_series *s, FILE *f, sph_world *w, int32_t kind,
                       int64_t n, int k)
{
    uint64_t bytes = (uint64_t)n * (uint64_t)ARRAYS[k].comps * 4;
    int64_t i, m = n * ARRAYS[k].comps;
    fwrite(&bytes, sizeof bytes, 1, f);
    if (ARRAYS[k].field >= 0) {
        if (sph_world_read_f32(w, kind, ARRAYS[k].field, s->fbuf,
                               ARRAYS[k].comps, 3 * s->buf_n) != SPH_OK)
            return 0;
        fwrite(s->fbuf, sizeof(float), (size_t)m, f);
    } else {
        /* id and connectivity are 0..n-1, offsets 1..n (one vertex per
           cell): reads come in creation order */
        int32_t *ib = (int32_t *)(void *)s->fbuf, add = k == ARRAY_OFFSETS;
        for (i = 0; i < n; i++)
            ib[i] = (int32_t)i + add;
        fwrite(ib, sizeof(int32_t), (size_t)n, f);
    }
    return 1;
}

/* 0, with s->failed naming path: a write to path failed (errno set). */
static int failed(vtk_series *s, const char *path)
{
    snprintf(s->failed, sizeof s->failed, "%s", path);
    return 0;
}

static int write_vtp(vtk_series *s, const char *path, sph_world *w,
                     int32_t kind)
{
    atomic_file af;
    int64_t n = sph_world_count(w, kind);
    int k, ok = 1;
    if (!reserve(s, n > 0 ? n : 1))
        return 0;
    if (!atomic_open(&af, path))
        return failed(s, path);
    write_header(af.f, n);
    for (k = 0; k < ARRAY_COUNT && ok; k++)
        ok = write_array(s, af.f, w, kind, n, k);
    if (!ok) {
        atomic_abort(&af);
        return 0;
    }
    fprintf(af.f, "\n  </AppendedData>\n</VTKFile>\n");
    return atomic_commit(&af) || failed(s, path);
}

static int write_pvd(vtk_series *s)
{
    char path[1100];
    atomic_file af;
    int32_t i;
    snprintf(path, sizeof path, "%s/particles.pvd", s->dir);
    if (!atomic_open(&af, path))
        return failed(s, path);
    fprintf(af.f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
                  "version=\"0.1\" byte_order=\"%s\">\n  <Collection>\n",
            little_endian() ? "LittleEndian" : "BigEndian");
    for (i = 0; i < s->frames; i++) {
        fprintf(af.f, "    <DataSet timestep=\"%.9g\" part=\"0\" "
                      "file=\"" FRAME_PREFIX "%06d.vtp\"/>\n",
                s->times[i], (int)i);
        if (s->boundary_frames)
            fprintf(af.f, "    <DataSet timestep=\"%.9g\" part=\"1\" "
                          "file=\"" BOUNDARY_PREFIX "%06d.vtp\"/>\n",
                    s->times[i], (int)i);
        else if (s->boundary)
            fprintf(af.f, "    <DataSet timestep=\"%.9g\" part=\"1\" "
                          "file=\"" BOUNDARY_NAME "\"/>\n", s->times[i]);
    }
    fprintf(af.f, "  </Collection>\n</VTKFile>\n");
    return atomic_commit(&af) || failed(s, path);
}

int vtk_write_boundary(vtk_series *s, sph_world *w, int every_frame)
{
    char path[1100];
    if (every_frame) {
        s->boundary = s->boundary_frames = 1;
        return 1; /* written with each frame */
    }
    snprintf(path, sizeof path, "%s/" BOUNDARY_NAME, s->dir);
    if (!write_vtp(s, path, w, SPH_BOUNDARY))
        return 0;
    s->boundary = 1;
    return 1;
}

int vtk_write_frame(vtk_series *s, sph_world *w)
{
    char path[1100];
    if (s->frames == s->cap) {
        int32_t cap = s->cap ? 2 * s->cap : 64;
        double *t = (double *)realloc(s->times, (size_t)cap * sizeof *t);
        if (!t)
            return 0;
        s->times = t;
        s->cap = cap;
    }
    snprintf(path, sizeof path, "%s/" FRAME_PREFIX "%06d.vtp", s->dir,
             (int)s->frames);
    if (!write_vtp(s, path, w, SPH_FLUID))
        return 0;
    if (s->boundary_frames) {
        snprintf(path, sizeof path, "%s/" BOUNDARY_PREFIX "%06d.vtp", s->dir,
                 (int)s->frames);
        if (!write_vtp(s, path, w, SPH_BOUNDARY))
            return 0;
    }
    s->times[s->frames++] = sph_world_time(w);
    return write_pvd(s);
}
