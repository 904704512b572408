/*
** fuzz_scene.c - libFuzzer target for the scene reader and world builder
** (`make fuzz`). The input is scene text; after a line "%%" each line is
** an override ("section.key=value", at most 8). A world that builds is
** stepped twice, and the forces on its bodies read. Sanitizers catch bad accesses; the target aborts when a
** failure lacks a known status or a message that starts with the scene's
** name or the override's number, as tests/test_scene_mutations.c asserts.
*/
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sph.h"

#define NAME "fuzz.ini"
#define MAX_OVERRIDES 8

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = (char *)malloc(size + 1), *split, *line;
    const char *sets[MAX_OVERRIDES];
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    int32_t rc, count = 0;
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    split = strstr(text, "\n%%\n");
    if (split) {
        *split = '\0';
        for (line = split + 4; *line && count < MAX_OVERRIDES;) {
            char *end = strchr(line, '\n');
            sets[count++] = line;
            if (!end)
                break;
            *end = '\0';
            line = end + 1;
        }
    }
    def.scene_text = text;
    def.scene_path = NAME;
    def.overrides = sets;
    def.override_count = count;
    def.threads = 1;
    def.memory_limit = 4 << 20; /* small worlds: many inputs a second */
    rc = sph_world_create(&def, &w);
    if (rc != SPH_OK) {
        const char *msg = sph_world_errmsg(w);
        if (rc >= SPH_STATUS_COUNT_ || !msg ||
            (strncmp(msg, NAME ":", strlen(NAME) + 1) != 0 &&
             strncmp(msg, "override ", 9) != 0))
            abort();
    } else {
        int k;
        for (k = 0; k < 2 && rc == SPH_OK; k++)
            rc = sph_world_step(w);
        if (rc != SPH_OK && rc != SPH_ERROR_UNSTABLE)
            abort();
        for (k = 0; k < sph_world_body_count(w); k++) {
            double f[3], t[3];
            if (sph_world_body_force(w, k, f, t) != SPH_OK ||
                sph_world_body_velocity(w, k, f) != SPH_OK)
                abort();
        }
    }
    sph_world_destroy(w);
    free(text);
    return 0;
}
