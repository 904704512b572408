/*
** vtk_writer.h - ParaView output: one VTK XML PolyData file (.vtp) per
** frame with point fields density, pressure, velocity and id, the boundary
** particles once in boundary.vtp (or beside every frame, boundary_NNNNNN.vtp,
** when they have a state of their own: dynamic walls), and a .pvd series
** that lists every frame with its simulated time (the boundary as part 1
** of each time).
*/
#ifndef SPH_CLI_VTK_WRITER_H
#define SPH_CLI_VTK_WRITER_H

#include "sph.h"

#include <stdint.h>

typedef struct vtk_series {
    char dir[1024];
    int boundary;      /* the boundary is listed as part 1 */
    int boundary_frames; /* ... from boundary_NNNNNN.vtp, one a frame */
    int32_t frames;    /* frames written */
    int32_t cap;
    double *times;     /* simulated time of each frame */
    float *fbuf;       /* scratch for the float32 arrays, 3 a particle */
    int64_t buf_n;     /* particles the scratch holds */
    char failed[1100]; /* the file a write failed on, or "" */
} vtk_series;

/* Prepares a series in dir (which exists) and removes the frames and
** boundary files of an earlier run there, no other file. Returns 0 on an
** I/O error (errno set). */
int vtk_series_init(vtk_series *s, const char *dir);
void vtk_series_free(vtk_series *s);
/* Lists the boundary: writes boundary.vtp now, or, with every_frame, a
** boundary frame beside each fluid frame from then on. Returns 0 on an
** I/O error (errno set). */
int vtk_write_boundary(vtk_series *s, sph_world *w, int every_frame);
/* Writes the next fluid frame and rewrites the .pvd; 0 on an I/O error
** (errno set, and s->failed names the file unless memory ran out). */
int vtk_write_frame(vtk_series *s, sph_world *w);

#endif
