/*
** error.h - a status with its message, filled where an error is found and
** carried up to the world handle.
*/
#ifndef SPH_ERROR_H
#define SPH_ERROR_H

#include "config.h"

#define SPH_ERRMSG_SIZE 512

typedef struct sph_error {
    int32_t status;
    char msg[SPH_ERRMSG_SIZE];
} sph_error;

/* Sets status and a printf-formatted message; returns status. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
SPH_INTERNAL int32_t sph__fail(sph_error *e, int32_t status, const char *fmt,
                               ...);

#endif /* SPH_ERROR_H */
