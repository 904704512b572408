/*
** fuzz_checkpoint.c - libFuzzer target for sph_world_restore
** (`make fuzz FUZZ_TARGET=checkpoint`). The input is a checkpoint file of
** scenes/single_particle_2d.ini, its last 8 bytes overwritten with the
** right checksum, so that mutations get past the checksum to the checks
** behind it. A refused file must leave a known status, a message naming
** the file, and the world where it was; a restored world must step (or
** stop as unstable). Sanitizers catch bad accesses.
*/
#define _POSIX_C_SOURCE 200809L

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sph.h"

#define SCENE "scenes/single_particle_2d.ini"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static sph_world *make_world(void)
{
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    def.scene_path = SCENE;
    def.threads = 1;
    if (sph_world_create(&def, &w) != SPH_OK)
        abort(); /* run from the repository root */
    return w;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* one world for the whole run: restores must leave it usable */
    static sph_world *w;
    char path[64];
    unsigned char *buf;
    uint64_t h = 14695981039346656037ULL;
    size_t i;
    int64_t step;
    double t;
    int32_t rc;
    FILE *f;
    if (size < 8)
        return 0;
    if (!w)
        w = make_world();
    buf = (unsigned char *)malloc(size);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    for (i = 0; i < size - 8; i++) {
        h ^= buf[i];
        h *= 1099511628211ULL;
    }
    memcpy(buf + size - 8, &h, 8);
    snprintf(path, sizeof path, "/tmp/fuzz_checkpoint_%ld.bin",
             (long)getpid());
    f = fopen(path, "wb");
    if (!f || fwrite(buf, 1, size, f) != size)
        abort();
    fclose(f);
    free(buf);
    step = sph_world_step_count(w);
    t = sph_world_time(w);
    rc = sph_world_restore(w, path);
    if (rc != SPH_OK) {
        if ((rc != SPH_ERROR_VALUE && rc != SPH_ERROR_IO) ||
            strncmp(sph_world_errmsg(w), path, strlen(path)) != 0 ||
            sph_world_step_count(w) != step || sph_world_time(w) != t)
            abort();
        return 0;
    }
    rc = sph_world_step(w);
    if (rc == SPH_ERROR_UNSTABLE) {
        sph_world_destroy(w);
        w = NULL;
    } else if (rc != SPH_OK) {
        abort();
    }
    return 0;
}
