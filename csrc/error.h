/*
** error.h - a status with its message, filled where an error is found and
** carried up to the world handle.
*/
#ifndef SPH_ERROR_H
#define SPH_ERROR_H

#include "config.h"

#include <stdarg.h>

#define SPH_ERRMSG_SIZE 512

typedef struct sph_error {
    int32_t status;
    char msg[SPH_ERRMSG_SIZE];
} sph_error;

/* vsnprintf with '.' for the decimal point whatever the program's locale
** (messages are read by people and parsed by tests alike). The format
** attribute (0: a va_list) lets clang's -Wformat-nonliteral see that fmt
** is its callers' checked format. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 0)))
#endif
SPH_INTERNAL void sph__vformat(char *buf, size_t size, const char *fmt,
                               va_list ap);

/* Sets status and a printf-formatted message (sph__vformat); returns
** status. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
SPH_INTERNAL int32_t sph__fail(sph_error *e, int32_t status, const char *fmt,
                               ...);

#endif /* SPH_ERROR_H */
