/*
** stats_csv.h - stats.csv: one row per step (or per output.stats_interval
** steps) of simulated quantities only, so two runs of a scene give the same
** bytes for any thread count. Written as stats.csv.part and renamed when the
** run ends, so a stats.csv on disk is always complete.
*/
#ifndef SPH_CLI_STATS_CSV_H
#define SPH_CLI_STATS_CSV_H

#include "atomic_file.h"
#include "sph.h"

typedef struct stats_csv {
    atomic_file af;    /* stats.csv, written as stats.csv.part */
    int open;          /* af holds an open file */
    int32_t obstacles; /* columns of the force and torque on each */
    int failed;        /* a write or the rename failed (errno set then) */
} stats_csv;

/* Creates dir/stats.csv.part with the header row, which ends with the
** force on each of w's obstacles and its torque about the origin
** (sph_world_body_force, in the state of the row's time), then the
** displacement and velocity of each floating one (obstacle.density);
** 0 on failure. */
int stats_csv_open(stats_csv *c, const char *dir, sph_world *w);
/* Appends the world's current statistics; 0 on a write error. */
int stats_csv_row(stats_csv *c, sph_world *w);
/* Closes and renames to stats.csv; 0 on failure, when stats.csv.part
** is removed (a failed write leaves no partial table; errno is kept). */
int stats_csv_close(stats_csv *c);

#endif
