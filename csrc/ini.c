/*
** ini.c - a strict INI reader.
**
** Grammar, one construct a line:
**     [section]            section names: letters, digits, '_'
**     key = value          keys likewise; value runs to the end of the line
**     # comment  ; comment whole-line comments; " #" or " ;" starts an
**                          inline comment after a value
** Anything else is a syntax error naming file:line.
*/
#include "ini.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int is_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
           (c >= '0' && c <= '9') || c == '_';
}

static char *trim(char *s)
{
    char *end;
    while (*s == ' ' || *s == '\t')
        s++;
    end = s + strlen(s);
    while (end > s && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r'))
        *--end = '\0';
    return s;
}

static int is_name(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++)
        if (!is_name_char(*s))
            return 0;
    return 1;
}

/* Grows *array (elements of size) to hold one more than *count. */
static int grow(sph_allocator *a, void **array, int32_t *cap, int32_t count,
                size_t size)
{
    void *bigger;
    int32_t new_cap;
    if (count < *cap)
        return 1;
    new_cap = *cap ? *cap * 2 : 32;
    bigger = sph__alloc(a, (size_t)new_cap * size);
    if (!bigger)
        return 0;
    if (*array) {
        memcpy(bigger, *array, (size_t)count * size);
        sph__free(a, *array);
    }
    *array = bigger;
    *cap = new_cap;
    return 1;
}

static int32_t add_section(sph_ini *ini, const char *name, int32_t line,
                           sph_error *err)
{
    int32_t i, instance = 0;
    sph_ini_section *s;
    if (!grow(ini->alloc, (void **)&ini->sections, &ini->section_cap,
              ini->section_count, sizeof *ini->sections))
        return sph__fail(err, SPH_ERROR_NOMEM, "%s: out of memory",
                         ini->file);
    for (i = 0; i < ini->section_count; i++)
        if (strcmp(ini->sections[i].name, name) == 0)
            instance++;
    s = &ini->sections[ini->section_count++];
    s->name = name;
    s->instance = instance;
    s->line = line;
    return SPH_OK;
}

static int32_t add_entry(sph_ini *ini, const char *key, const char *value,
                         int32_t line, int32_t override, sph_error *err)
{
    sph_ini_entry *e;
    if (!grow(ini->alloc, (void **)&ini->entries, &ini->entry_cap,
              ini->entry_count, sizeof *ini->entries))
        return sph__fail(err, SPH_ERROR_NOMEM, "%s: out of memory",
                         ini->file);
    e = &ini->entries[ini->entry_count++];
    e->section = ini->section_count - 1;
    e->key = key;
    e->value = value;
    e->line = line;
    e->override = override;
    return SPH_OK;
}

/* Cuts an inline comment: '#' or ';' preceded by a blank. */
static void cut_comment(char *v)
{
    char *p;
    for (p = v; *p; p++)
        if ((*p == '#' || *p == ';') &&
            (p == v || p[-1] == ' ' || p[-1] == '\t')) {
            *p = '\0';
            return;
        }
}

static int32_t parse_line(sph_ini *ini, char *raw, int32_t line,
                          sph_error *err)
{
    char *s = trim(raw), *eq, *key, *value;
    int32_t rc;
    if (*s == '\0' || *s == '#' || *s == ';')
        return SPH_OK;
    if (*s == '[') {
        char *close = strchr(s, ']');
        char *name;
        if (close)
            cut_comment(close + 1);
        if (!close || *trim(close + 1) != '\0')
            return sph__fail(err, SPH_ERROR_SYNTAX,
                             "%s:%d: malformed section header '%s' "
                             "(expected [name])", ini->file, line, s);
        *close = '\0';
        name = trim(s + 1);
        if (!is_name(name))
            return sph__fail(err, SPH_ERROR_SYNTAX,
                             "%s:%d: bad section name '%s' (letters, "
                             "digits and '_' only)", ini->file, line, name);
        return add_section(ini, name, line, err);
    }
    eq = strchr(s, '=');
    if (!eq)
        return sph__fail(err, SPH_ERROR_SYNTAX,
                         "%s:%d: malformed line '%s' (expected key = value)",
                         ini->file, line, s);
    *eq = '\0';
    key = trim(s);
    value = eq + 1;
    cut_comment(value);
    value = trim(value);
    if (!is_name(key))
        return sph__fail(err, SPH_ERROR_SYNTAX,
                         "%s:%d: bad key name '%s' (letters, digits and '_' "
                         "only)", ini->file, line, key);
    if (ini->section_count == 0)
        return sph__fail(err, SPH_ERROR_SYNTAX,
                         "%s:%d: key '%s' before any [section]", ini->file,
                         line, key);
    if (*value == '\0')
        return sph__fail(err, SPH_ERROR_VALUE, "%s:%d: %s.%s: empty value",
                         ini->file, line,
                         ini->sections[ini->section_count - 1].name, key);
    rc = add_entry(ini, key, value, line, 0, err);
    return rc;
}

/* Reports a key that appears twice in one section instance. */
static int32_t check_duplicates(const sph_ini *ini, sph_error *err)
{
    int32_t i, j;
    for (i = 0; i < ini->entry_count; i++)
        for (j = i + 1; j < ini->entry_count; j++) {
            const sph_ini_entry *a = &ini->entries[i], *b = &ini->entries[j];
            if (b->section != a->section)
                break; /* entries of one section are contiguous */
            if (strcmp(a->key, b->key) == 0)
                return sph__fail(err, SPH_ERROR_DUPLICATE,
                                 "%s:%d: %s.%s: given twice (first at line "
                                 "%d)", ini->file, b->line,
                                 ini->sections[b->section].name, b->key,
                                 a->line);
        }
    return SPH_OK;
}

int32_t sph__ini_parse(sph_ini *ini, sph_allocator *alloc, const char *file,
                       const char *text, sph_error *err)
{
    size_t len = strlen(text);
    char *p, *next;
    int32_t line = 1, rc;

    memset(ini, 0, sizeof *ini);
    ini->alloc = alloc;
    ini->file = file;
    ini->text = (char *)sph__alloc(alloc, len + 1);
    if (!ini->text)
        return sph__fail(err, SPH_ERROR_NOMEM, "%s: out of memory", file);
    memcpy(ini->text, text, len + 1);
    for (p = ini->text; p; p = next, line++) {
        next = strchr(p, '\n');
        if (next)
            *next++ = '\0';
        rc = parse_line(ini, p, line, err);
        if (rc != SPH_OK)
            return rc;
    }
    return check_duplicates(ini, err);
}

static char *copy_string(sph_ini *ini, const char *s, size_t n)
{
    char *c;
    if (!grow(ini->alloc, (void **)&ini->strings, &ini->string_cap,
              ini->string_count, sizeof *ini->strings))
        return NULL;
    c = (char *)sph__alloc(ini->alloc, n + 1);
    if (!c)
        return NULL;
    memcpy(c, s, n);
    c[n] = '\0';
    ini->strings[ini->string_count++] = c;
    return c;
}

int32_t sph__ini_override(sph_ini *ini, const char *text, int32_t number,
                          sph_error *err)
{
    const char *dot = strchr(text, '.'), *eq = strchr(text, '=');
    const char *bracket, *name_end;
    char *section, *key, *value;
    long want = -1;
    int32_t i, found = -1, matches = 0, rc;

    if (!dot || !eq || dot > eq)
        return sph__fail(err, SPH_ERROR_SYNTAX,
                         "override '%s': expected section.key=value", text);
    bracket = memchr(text, '[', (size_t)(dot - text));
    name_end = bracket ? bracket : dot;
    if (bracket) {
        char *end;
        want = strtol(bracket + 1, &end, 10);
        if (end == bracket + 1 || *end != ']' || end + 1 != dot || want < 0)
            return sph__fail(err, SPH_ERROR_SYNTAX,
                             "override '%s': expected section[N].key=value "
                             "with N >= 0", text);
    }
    section = copy_string(ini, text, (size_t)(name_end - text));
    key = copy_string(ini, dot + 1, (size_t)(eq - dot - 1));
    value = copy_string(ini, eq + 1, strlen(eq + 1));
    if (!section || !key || !value)
        return sph__fail(err, SPH_ERROR_NOMEM, "out of memory");
    key = trim(key);
    value = trim(value);
    if (!is_name(section) || !is_name(key))
        return sph__fail(err, SPH_ERROR_SYNTAX,
                         "override '%s': bad section or key name", text);
    if (*value == '\0')
        return sph__fail(err, SPH_ERROR_VALUE,
                         "override '%s': %s.%s: empty value", text, section,
                         key);
    for (i = 0; i < ini->section_count; i++) {
        if (strcmp(ini->sections[i].name, section) != 0)
            continue;
        matches++;
        if (want < 0 || ini->sections[i].instance == want)
            found = i;
    }
    if (want >= 0 && found < 0)
        return sph__fail(err, SPH_ERROR_RANGE,
                         "override '%s': the scene has %d [%s] section(s); "
                         "no instance %ld", text, matches, section, want);
    if (want < 0 && matches > 1)
        return sph__fail(err, SPH_ERROR_SYNTAX,
                         "override '%s': the scene has %d [%s] sections; "
                         "name one as %s[N].%s=... (N from 0)", text,
                         matches, section, section, key);
    if (found < 0) {
        rc = add_section(ini, section, 0, err);
        if (rc != SPH_OK)
            return rc;
        found = ini->section_count - 1;
    }
    for (i = 0; i < ini->entry_count; i++) {
        sph_ini_entry *e = &ini->entries[i];
        if (e->section == found && strcmp(e->key, key) == 0) {
            e->value = value;
            e->line = 0;
            e->override = number;
            return SPH_OK;
        }
    }
    rc = add_entry(ini, key, value, 0, number, err);
    if (rc == SPH_OK)
        ini->entries[ini->entry_count - 1].section = found;
    return rc;
}

void sph__ini_where(const sph_ini *ini, const sph_ini_entry *e, char *buf,
                    size_t size)
{
    if (e->override > 0 && ini->overrides)
        snprintf(buf, size, "override %d '%s'", e->override,
                 ini->overrides[e->override - 1]);
    else if (e->override > 0)
        snprintf(buf, size, "override %d", e->override);
    else
        snprintf(buf, size, "%s:%d", ini->file, e->line);
}

void sph__ini_free(sph_ini *ini)
{
    int32_t i;
    for (i = 0; i < ini->string_count; i++)
        sph__free(ini->alloc, ini->strings[i]);
    SPH_FREE(ini->alloc, ini->strings);
    SPH_FREE(ini->alloc, ini->entries);
    SPH_FREE(ini->alloc, ini->sections);
    SPH_FREE(ini->alloc, ini->text);
}
