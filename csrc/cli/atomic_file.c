/*
** atomic_file.c - whole-file writes by rename, and mkdir -p.
*/
#define _POSIX_C_SOURCE 200809L

#include "atomic_file.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

int atomic_open_as(atomic_file *af, const char *path, const char *suffix)
{
    af->f = NULL;
    if (strlen(path) >= sizeof af->path ||
        strlen(path) + strlen(suffix) >= sizeof af->tmp) {
        errno = ENAMETOOLONG;
        return 0;
    }
    strcpy(af->path, path);
    snprintf(af->tmp, sizeof af->tmp, "%s%s", path, suffix);
    af->f = fopen(af->tmp, "wb");
    return af->f != NULL;
}

int atomic_open(atomic_file *af, const char *path)
{
    return atomic_open_as(af, path, ".tmp");
}

int atomic_commit(atomic_file *af)
{
    /* errno of the first failure: a buffered write's (left by the fprintf
    ** that failed), fclose's flush, or rename's; removing the temporary
    ** file must not overwrite it */
    int err = ferror(af->f) ? (errno ? errno : EIO) : 0;
    if (fclose(af->f) != 0 && !err)
        err = errno;
    af->f = NULL;
    if (!err && rename(af->tmp, af->path) == 0)
        return 1;
    if (!err)
        err = errno;
    remove(af->tmp);
    errno = err;
    return 0;
}

void atomic_abort(atomic_file *af)
{
    int err = errno; /* the failure that made the caller give up */
    fclose(af->f);
    af->f = NULL;
    remove(af->tmp);
    errno = err;
}

int make_dirs(const char *dir)
{
    char buf[1024];
    size_t i, n = strlen(dir);
    if (n == 0 || n >= sizeof buf) {
        errno = ENAMETOOLONG;
        return 0;
    }
    memcpy(buf, dir, n + 1);
    for (i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != '\0')
            continue;
        buf[i] = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return 0;
        buf[i] = dir[i];
    }
    return 1;
}
