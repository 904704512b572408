/*
** world.h - the world handle: scene, derived constants, particle arrays
** (structure of arrays) and per-step figures. Internal; the public face is
** sph.h.
*/
#ifndef SPH_WORLD_H
#define SPH_WORLD_H

#include "alloc.h"
#include "error.h"
#include "neighbor_grid.h"
#include "scene.h"
#include "sph.h"

/* Constants of the method, derived once from the scene. */
typedef struct sph_params {
    int32_t dim;
    double dx;             /* particle spacing [m] */
    double h;              /* smoothing length, smoothing_ratio * dx [m] */
    double support;        /* 2h: kernel support radius [m] */
    double alpha;          /* kernel normalisation (report 2.3) */
    double mass;           /* rho0 dx^d / S [kg] (report 2.1) */
    double lattice_volume; /* dx^d / S: a particle's volume in the lattice */
    double rho0, k, gamma; /* state equation (2.10) */
    int32_t clamp;         /* negative pressure set to 0 */
    double wall_pressure;  /* 2 mirrored (report 3.3), 1 conservative and
                              dynamic */
    int32_t dynamic_wall;  /* boundary_pressure = dynamic or extrapolated:
                              the boundary particles carry a pressure */
    int32_t extrapolated_wall; /* boundary_pressure = extrapolated */
    double nu, nu_b;       /* fluid and wall viscosity [m^2/s] */
    double visc_scale;     /* 1, or 1/C with viscosity_correction */
    int32_t correction;    /* gradient_correction: Bonet & Lok (1999) */
    double gravity[3];
    double dt;             /* fixed step, or the largest adaptive step */
    int32_t adaptive;
    double cfl;            /* lambda */
    double sound;          /* c = sqrt(gamma k / rho0) [m/s] */
    double lo[3], hi[3];   /* fluid must stay in here (container + walls) */
    int32_t periodic[3];
    int32_t solver;        /* SPH_SOLVER_WCSPH or SPH_SOLVER_IISPH */
    double tolerance;      /* iisph: mean predicted compression to reach */
    int32_t max_iterations; /* iisph: per step */
    double dshape2_lattice; /* sum_j (dW/dq / alpha)^2 over the lattice */
} sph_params;

/* A floating obstacle's state (floating.c): its displacement from its
** place at t = 0, velocity and last acceleration; mass 0 for a body that
** does not float. */
typedef struct sph_float_body {
    double mass;           /* kg (per metre of depth in 2-D) */
    double d[3], v[3], acc[3];
} sph_float_body;

/* A rotating obstacle's turn (obstacle.rotates, floating.c): principal
** moments of inertia about its centre along the box's axes, orientation
** (a unit quaternion w x y z taking the box's axes at t = 0 to its axes
** now), angular momentum about the centre and angular velocity, in the
** world's axes; inertia 0 for a body that does not turn. */
typedef struct sph_spin_body {
    double inertia[3];     /* kg m^2 (per metre of depth in 2-D) */
    double q[4];
    double L[3];           /* kg m^2/s */
    double omega[3];       /* rad/s */
} sph_spin_body;

/* Quantities reduced per block of SPH_BLOCK particles, then over blocks in
** order; the indices into a block's row of partials. */
enum {
    RED_RHO_SUM,
    RED_RHO_MAX,
    RED_RHO_MIN,
    RED_KE,
    RED_PE,
    RED_V2_MAX,
    RED_A2_MAX,
    RED_MOM_X,
    RED_MOM_Y,
    RED_MOM_Z,
    RED_WALL_X,
    RED_WALL_Y,
    RED_WALL_Z,
    RED_BAD,        /* lowest id of a particle that went astray, or -1 */
    RED_SOLVER,     /* iisph: sum of the predicted compressions */
    RED_PHI_MAX,    /* largest -g.x of a fluid particle (periodic axes */
    RED_PHI_MIN,    /* left out), and the smallest */
    RED_COUNT
};

struct sph_world {
    sph_allocator alloc;
    int32_t status;            /* SPH_OK, or why the world is unusable */
    char errmsg[SPH_ERRMSG_SIZE];
    int32_t threads;           /* resolved count, >= 1 */
    int32_t threads_asked;     /* 0 = default */
    sph_scene scene;
    sph_params p;
    sph_grid grid;

    /* fluid, reordered by cell every step */
    int32_t n;
    sph_real *x[3], *v[3], *a[3];
    sph_real *scratch;    /* spare array for reordering, swapped in */
    sph_real *rho;    /* density */
    sph_real *pterm;  /* p / rho^2, the per-particle factor of (2.7) */
    sph_real *vol;    /* m / rho, the per-particle factor of (2.8) */
    sph_real *corr[6]; /* gradient_correction only (else NULL): the
                          symmetric matrix B_i, xx xy yy in 2-D, xx
                          xy xz yy yz zz in 3-D (correction_dim.h) */
    int32_t *id, *id_next; /* creation index of each slot */
    int32_t *key, *order;
    int32_t *cell_start;   /* ncells + 1 */

    /* boundary, binned once, or every step while an obstacle moves
       (boundary.c) */
    int32_t nb;
    sph_real *bx[3];
    sph_real *bv[3];       /* velocity; NULL while no body moves */
    sph_real *bvol;        /* V_b = 1 / sum_k W_bk (Akinci et al. 2012) */
    sph_real *bn[3], *bc;  /* wall face n.x = c, n into the fluid */
    sph_real *bdepth;      /* depth behind the face, c - n.x_b [m] */
    sph_real *bpterm;      /* rho0 p_b / rho_b^2; NULL unless dynamic or
                              extrapolated */
    sph_real *brest;       /* dynamic: the walls' share of rho_b */
    sph_real *brho;        /* dynamic: rho_b, the walls' and the fluid's;
                              extrapolated: from p_b by the state equation */
    double (*body_ga)[3];  /* extrapolated: g - a_k of each body k now */
    int32_t *bid;
    int32_t *bcell_start;
    int32_t nbodies;       /* the container's walls and each obstacle */
    int64_t *body_start;   /* nbodies + 1: body k's creation indices */
    /* moving obstacles only (else NULL): the boundary at t = 0 in creation
       order, which each step's placement starts from, and a spare array */
    sph_real *b0x[3], *b0n[3], *b0c, *b0depth, *bspare;
    double body_speed;     /* largest speed of a body now [m/s] */
    sph_float_body *floats; /* floating obstacles only (else NULL): the
                              state of each body k (floating.c) */
    sph_spin_body *spins;  /* rotating obstacles only (else NULL): each
                              body k's turn (floating.c) */
    void *contacts;        /* rotating obstacles only (else NULL): room
                              for contact_room contacts (contact.c) */
    int32_t contact_room;

    /* iisph only (NULL for wcsph), in the fluid's slot order */
    sph_real *press;       /* pressure, kept for the next step's start */
    sph_real *aii;         /* diagonal of the pressure system */
    sph_real *src;         /* rho0 - predicted density */
    sph_real *ap[3];       /* pressure acceleration (first: v*) */
    sph_real *gb[3];       /* sum_b rho0 V_b grad W_ib */
    int64_t *pair_start;   /* n + 1: particle i's pairs [start_i, start_i+1) */
    int32_t *pair_j;       /* the neighbour j of each pair */
    sph_real *pair_g[3];   /* grad_i W_ij of each pair; compact pairs:
                              pair_g[0] = f_ij, grad_i W_ij = f_ij x_ij */
    int32_t pair_compact;  /* 3-D, no periodic axis: pairs hold f_ij */
    int64_t pair_cap;      /* pairs the arrays hold */
    int32_t iterations;    /* of the last step's pressure solve */
    double solver_error;   /* its mean predicted compression / rho0 */

    /* reductions */
    int32_t nblocks;
    double *partial;       /* nblocks * RED_COUNT */

    double time;
    int64_t step;
    double dt_last;
    double a2_max;         /* largest |a|^2 of the last force pass */
    double v2_max;         /* largest |v|^2 after the last step */
    double head;           /* g H: the range of -g.x over the fluid */
    sph_stats stats;
    sph_timings timings;
};

/* Records an error on the world; returns status. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
SPH_INTERNAL int32_t sph__world_fail(sph_world *w, int32_t status,
                                     const char *fmt, ...);

/* Reads the file at path whole into a NUL-terminated block of the world's
** allocator (*data; sph__free it), *size its bytes before the NUL; on
** failure records "PATH: cannot open|cannot read: REASON" and *data is
** NULL. */
SPH_INTERNAL int32_t sph__world_read_file(sph_world *w, const char *path,
                                          char **data, size_t *size);

/* Bins the fluid by cell, reordering its state to match, and sums the
** densities (and the dynamic walls' pressures) of that state. */
SPH_INTERNAL void sph__world_rebin(sph_world *w);

#endif /* SPH_WORLD_H */
