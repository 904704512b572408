/*
** ini.h - the INI syntax of scene files: sections, key = value lines,
** comments; every entry remembers where it came from for error messages.
** Meaning (which keys exist, their types and ranges) is scene.c's business.
*/
#ifndef SPH_INI_H
#define SPH_INI_H

#include "alloc.h"
#include "error.h"

typedef struct sph_ini_entry {
    int32_t section;   /* index into sph_ini.sections */
    const char *key;
    const char *value;
    int32_t line;      /* 1-based line in the file; 0 for an override */
    int32_t override;  /* 1-based override number; 0 for a file line */
} sph_ini_entry;

typedef struct sph_ini_section {
    const char *name;
    int32_t instance;  /* how many sections of this name came before */
    int32_t line;      /* line of the [name] header; 0 if made by an override */
} sph_ini_section;

typedef struct sph_ini {
    sph_allocator *alloc;
    const char *file;        /* name used in messages */
    char *text;              /* owned copy of the text, split in place */
    const char *const *overrides;
    sph_ini_entry *entries;
    int32_t entry_count, entry_cap;
    sph_ini_section *sections;
    int32_t section_count, section_cap;
    char **strings;          /* owned copies of override keys and values */
    int32_t string_count, string_cap;
} sph_ini;

/* Parses text (copied) into ini. file names the source in messages. */
SPH_INTERNAL int32_t sph__ini_parse(sph_ini *ini, sph_allocator *alloc,
                                    const char *file, const char *text,
                                    sph_error *err);
/* Applies "section.key=value" or "section[N].key=value" (N 0-based). The
** caller keeps the override strings alive while ini lives. */
SPH_INTERNAL int32_t sph__ini_override(sph_ini *ini, const char *override,
                                       int32_t number, sph_error *err);
/* Frees what ini owns. */
SPH_INTERNAL void sph__ini_free(sph_ini *ini);
/* Writes "file:line" or "override N 'text'" for an entry into buf. */
SPH_INTERNAL void sph__ini_where(const sph_ini *ini, const sph_ini_entry *e,
                                 char *buf, size_t size);

#endif /* SPH_INI_H */
