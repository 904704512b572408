/*
** status.c - status names and strings from the one table in sph.h, and the
** version functions.
*/
#include "sph.h"
#include "error.h"

#include <stdarg.h>
#include <stdio.h>

int32_t sph_version(void) { return SPH_VERSION_NUMBER; }

const char *sph_version_string(void) { return SPH_VERSION_STRING; }

const char *sph_status_name(int32_t status)
{
    switch (status) {
#define NAME_CASE_(name, value, text) \
    case SPH_##name:                  \
        return "SPH_" #name;
        SPH_STATUS_MAP(NAME_CASE_)
#undef NAME_CASE_
    default:
        return "SPH_UNKNOWN_STATUS";
    }
}

const char *sph_status_string(int32_t status)
{
    switch (status) {
#define TEXT_CASE_(name, value, text) \
    case SPH_##name:                  \
        return text;
        SPH_STATUS_MAP(TEXT_CASE_)
#undef TEXT_CASE_
    default:
        return "unknown status";
    }
}

int32_t sph__fail(sph_error *e, int32_t status, const char *fmt, ...)
{
    va_list ap;
    e->status = status;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return status;
}
