/*
** atomic_file.h - files that appear whole or not at all: written to
** NAME.tmp (or another suffix), closed, then renamed over NAME.
*/
#ifndef SPH_CLI_ATOMIC_FILE_H
#define SPH_CLI_ATOMIC_FILE_H

#include <stdio.h>

typedef struct atomic_file {
    FILE *f;
    char path[1024];
    char tmp[1040];
} atomic_file;

/* Opens path.tmp for writing; returns 0 on failure (errno set). */
int atomic_open(atomic_file *af, const char *path);
/* The same with path + suffix as the temporary file. */
int atomic_open_as(atomic_file *af, const char *path, const char *suffix);
/* Closes and renames into place; returns 0 if any write failed (the
** temporary file is removed then, errno that failure's). */
int atomic_commit(atomic_file *af);
/* Closes and removes the temporary file; errno is kept. */
void atomic_abort(atomic_file *af);
/* Creates dir and its parents (like mkdir -p); returns 0 on failure. */
int make_dirs(const char *dir);

#endif
