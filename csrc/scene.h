/*
** scene.h - the world definition read from a scene file: every key of the
** format, checked for type and range, with defaults applied.
*/
#ifndef SPH_SCENE_H
#define SPH_SCENE_H

#include "alloc.h"
#include "error.h"

#define SPH_WHERE_SIZE 96

/* simulation.solver, in the order of its word list */
enum { SPH_SOLVER_WCSPH = 0, SPH_SOLVER_IISPH = 1 };
/* fluid.boundary_pressure, the index of its word */
enum {
    SPH_WALL_MIRRORED = 0,
    SPH_WALL_CONSERVATIVE = 1,
    SPH_WALL_DYNAMIC = 2,
    SPH_WALL_EXTRAPOLATED = 3
};

typedef struct sph_scene_box {
    double min[3], max[3];  /* m */
    double velocity[3];     /* m/s: a fluid block's initial velocity, an
                               obstacle's while it moves */
    double move_from;       /* s: an obstacle rests before move_from */
    double move_until;      /* s: and translates over [move_from,
                               move_until) */
    double amplitude[3];    /* m: an obstacle's oscillation, A sin(2 pi t/P) */
    double period;          /* s: P; 0 with no oscillation */
    double ramp;            /* s: the oscillation's amplitude grows over
                               [move_from, move_from + ramp); 0: at once */
    double density;         /* kg/m^3: an obstacle free to translate
                               under gravity and the fluid's force
                               (floating.c); 0: fixed or prescribed */
    int32_t rotates;        /* 0/1: a floating obstacle also turns under
                               the fluid's torque (floating.c) */
    double spin;            /* rad/s: its angular velocity about z at t = 0 */
    double friction;        /* Coulomb's coefficient mu of its contacts
                               with walls and obstacles (contact.c); 0:
                               frictionless */
    int32_t hydrostatic;    /* 0/1: a fluid block starts compressed to its
                               hydrostatic pressure (geometry.c) */
    char where[SPH_WHERE_SIZE]; /* location of the section, for messages */
} sph_scene_box;

typedef struct sph_scene_particle {
    double position[3], velocity[3];
    char where[SPH_WHERE_SIZE];
} sph_scene_particle;

typedef struct sph_scene {
    /* [simulation] */
    int32_t dimension;
    double spacing;      /* dx [m] */
    double smoothing_ratio; /* h / dx */
    double time_step;    /* fixed dt, or the largest dt when adaptive [s] */
    double end_time;     /* [s] */
    double gravity[3];   /* [m/s^2] */
    int32_t adaptive;    /* 0/1 */
    double cfl;          /* lambda, (0, 1] */
    int32_t threads;     /* 0: default */
    int32_t solver;      /* SPH_SOLVER_WCSPH or SPH_SOLVER_IISPH */
    double solver_tolerance;      /* iisph: mean density error to reach */
    int32_t solver_max_iterations; /* iisph: iterations a step may take */
    /* [fluid] */
    double density;      /* rho0 [kg/m^3] */
    double stiffness;    /* k [Pa] */
    double viscosity;    /* nu [m^2/s] */
    double boundary_viscosity; /* nu at walls [m^2/s] */
    double exponent;     /* Tait gamma, 1 = report (2.10) */
    int32_t clamp_negative_pressure;
    int32_t viscosity_correction;
    int32_t gradient_correction;   /* Bonet & Lok (1999), wcsph */
    int32_t boundary_pressure;     /* SPH_WALL_MIRRORED, _CONSERVATIVE,
                                      _DYNAMIC, _EXTRAPOLATED */
    /* [container] */
    double container_min[3], container_max[3];
    int32_t layers;
    int32_t periodic[3];
    /* [output] */
    double frame_interval;   /* [s]; 0 = no frames */
    int32_t stats_interval;  /* steps */
    int32_t write_boundary;  /* 0/1 */
    /* repeatable sections */
    sph_scene_box *blocks;
    int32_t block_count;
    sph_scene_particle *particles;
    int32_t particle_count;
    sph_scene_box *obstacles;
    int32_t obstacle_count;
    /* where simulation.spacing was set, for size errors */
    char spacing_where[SPH_WHERE_SIZE];
    /* numeric values of single-section keys by key index, for
       sph_world_get_number; NaN where the key is not a number */
    double numbers[64];
} sph_scene;

/* Reads text (named file in messages), applies overrides, validates. */
SPH_INTERNAL int32_t sph__scene_read(sph_scene *scene, sph_allocator *alloc,
                                     const char *file, const char *text,
                                     const char *const *overrides,
                                     int32_t override_count, sph_error *err);
SPH_INTERNAL void sph__scene_free(sph_scene *scene, sph_allocator *alloc);
/* Numeric value of "section.key" (single sections only). */
SPH_INTERNAL int32_t sph__scene_number(const sph_scene *scene,
                                       const char *key, double *out);

#endif /* SPH_SCENE_H */
