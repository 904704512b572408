/*
** progress.c - the progress bar on a terminal, progress lines elsewhere.
*/
#define _POSIX_C_SOURCE 200809L

#include "progress.h"

#include <unistd.h>

#define BAR_WIDTH 28

void progress_init(progress *p, FILE *out, int enabled, double now,
                   int64_t first_step)
{
    p->first_step = first_step;
    p->out = enabled ? out : NULL;
    p->terminal = enabled && isatty(fileno(out));
    p->next_tenth = 1;
    p->start_wall = now;
    p->last_draw = -1.0;
    p->drawn = 0;
}

static void clock_text(char *buf, size_t n, double s)
{
    long t = s > 0 && s < 1e7 ? (long)(s + 0.5) : 0;
    if (t >= 3600)
        snprintf(buf, n, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        snprintf(buf, n, "%ld:%02ld", t / 60, t % 60);
}

void progress_update(progress *p, double now, double fraction,
                     double sim_time, double end_time, int64_t steps)
{
    char bar[BAR_WIDTH + 1], eta[32];
    double elapsed = now - p->start_wall;
    double rate = elapsed > 0 ? (double)(steps - p->first_step) / elapsed : 0;
    int i, filled;
    if (!p->out)
        return;
    fraction = fraction < 0 ? 0 : fraction > 1 ? 1 : fraction;
    if (!p->terminal) {
        if (fraction * 10 < p->next_tenth)
            return;
        p->next_tenth = (int)(fraction * 10) + 1;
        fprintf(p->out, "%3d%%  t %.4g/%.4g s  step %lld  %.0f steps/s\n",
                (int)(100 * fraction + 1e-9), sim_time, end_time,
                (long long)steps, rate);
        fflush(p->out);
        return;
    }
    if (p->last_draw >= 0 && now - p->last_draw < 0.1)
        return;
    p->last_draw = now;
    filled = (int)(fraction * BAR_WIDTH);
    for (i = 0; i < BAR_WIDTH; i++)
        bar[i] = i < filled ? '#' : '.';
    bar[BAR_WIDTH] = '\0';
    if (fraction > 0)
        clock_text(eta, sizeof eta, elapsed * (1.0 - fraction) / fraction);
    else
        snprintf(eta, sizeof eta, "?");
    fprintf(p->out, "\r%3d%% [%s] t %.4g/%.4g s  step %lld  %.0f steps/s  "
                    "ETA %s   ", (int)(100 * fraction), bar, sim_time,
            end_time, (long long)steps, rate, eta);
    fflush(p->out);
    p->drawn = 1;
}

void progress_done(progress *p)
{
    if (p->out && p->terminal && p->drawn) {
        fprintf(p->out, "\r%*s\r", 90, "");
        fflush(p->out);
    }
}
