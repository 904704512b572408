/*
** progress.h - a one-line progress bar on a terminal: simulated time,
** steps per second and the time left. Redirected to a file or a pipe, it
** writes one plain line at each tenth of the run instead, so logs of long
** runs show how far they got.
*/
#ifndef SPH_CLI_PROGRESS_H
#define SPH_CLI_PROGRESS_H

#include <stdint.h>
#include <stdio.h>

typedef struct progress {
    FILE *out;         /* NULL: off */
    int terminal;      /* redraw one line (1) or append lines (0) */
    int next_tenth;    /* lines: the next tenth of the run to report */
    double start_wall; /* s */
    double last_draw;  /* s */
    int drawn;
    int64_t first_step; /* the step the run began at (a restart's) */
} progress;

/* Draws on out when enabled is set: a bar on a terminal, else lines; the
** rate counts the steps after first_step. */
void progress_init(progress *p, FILE *out, int enabled, double now,
                   int64_t first_step);
/* fraction in [0, 1]; redraws at most ten times a second. */
void progress_update(progress *p, double now, double fraction,
                     double sim_time, double end_time, int64_t steps);
/* Clears the line. */
void progress_done(progress *p);

#endif
