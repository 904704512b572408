/*
** libsph - Smoothed Particle Hydrodynamics for liquids in 2-D and 3-D.
**
** This header is the whole public API. Units are SI throughout: metres,
** seconds, kilograms, pascals; kinematic viscosity in m^2/s.
**
** Usage:
**
**     sph_world_def def = sph_default_world_def();
**     def.scene_path = "scenes/dam_break_2d.ini";
**     sph_world *w = NULL;
**     int32_t rc = sph_world_create(&def, &w);
**     if (rc != SPH_OK) {
**         fprintf(stderr, "%s\n", sph_world_errmsg(w));  // w may be NULL
**         sph_world_destroy(w);                           // NULL is a no-op
**         return 1;
**     }
**     while (sph_world_time(w) < 1.0 && rc == SPH_OK)
**         rc = sph_world_step(w);
**     int64_t n = sph_world_count(w, SPH_FLUID);
**     double *xyz = malloc(3 * n * sizeof *xyz);
**     sph_world_read(w, SPH_FLUID, SPH_FIELD_POSITION, xyz, 3 * n);
**     sph_world_destroy(w);
**
** Threads: one thread may call into one world at a time; different worlds
** may be used from different threads at once (there is no global state).
** sph_world_step parallelises internally with OpenMP; its results are
** bit-identical for any thread count.
**
** Particle order: every read returns particles in creation order (the order
** the scene generates them), whatever the solver does internally, so index k
** names the same particle at every step.
*/
#ifndef SPH_H
#define SPH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(SPH_BUILD_SHARED)
#define SPH_API __declspec(dllexport)
#elif defined(__GNUC__)
#define SPH_API __attribute__((visibility("default")))
#else
#define SPH_API
#endif

#define SPH_VERSION_MAJOR 1
#define SPH_VERSION_MINOR 14
#define SPH_VERSION_PATCH 0
#define SPH_VERSION_STRING "1.14.0"
/* MAJOR * 10000 + MINOR * 100 + PATCH; compare with sph_version(). */
#define SPH_VERSION_NUMBER \
    (SPH_VERSION_MAJOR * 10000 + SPH_VERSION_MINOR * 100 + SPH_VERSION_PATCH)

/* SPH_VERSION_NUMBER of the library actually loaded. */
SPH_API int32_t sph_version(void);
/* SPH_VERSION_STRING of the library actually loaded. */
SPH_API const char *sph_version_string(void);

/*
** Status codes. One table gives the enum, the names and the messages.
** Functions that can fail return one of these (as int32_t for ABI
** stability); details are in sph_world_errmsg().
*/
#define SPH_STATUS_MAP(X)                                                    \
    X(OK, 0, "no error")                                                     \
    X(ERROR_ARGUMENT, 1, "invalid argument")                                 \
    X(ERROR_IO, 2, "cannot read the scene file")                             \
    X(ERROR_SYNTAX, 3, "malformed scene line")                               \
    X(ERROR_UNKNOWN_KEY, 4, "unknown section or key")                        \
    X(ERROR_DUPLICATE, 5, "key given twice")                                 \
    X(ERROR_VALUE, 6, "value of the wrong type")                             \
    X(ERROR_RANGE, 7, "value out of range")                                  \
    X(ERROR_MISSING, 8, "required key or section missing")                   \
    X(ERROR_TOO_LARGE, 9, "scene too large for memory")                      \
    X(ERROR_NOMEM, 10, "out of memory")                                      \
    X(ERROR_UNSTABLE, 11, "simulation became unstable")                      \
    X(ERROR_STATE, 12, "world is not usable")

typedef enum sph_status {
#define SPH_STATUS_ENUM_(name, value, text) SPH_##name = value,
    SPH_STATUS_MAP(SPH_STATUS_ENUM_)
#undef SPH_STATUS_ENUM_
    SPH_STATUS_COUNT_
} sph_status;

/* "SPH_ERROR_RANGE" for SPH_ERROR_RANGE; "SPH_UNKNOWN_STATUS" otherwise. */
SPH_API const char *sph_status_name(int32_t status);
/* A short English description of a status ("value out of range"). */
SPH_API const char *sph_status_string(int32_t status);

/* Particle kinds. */
enum { SPH_FLUID = 0, SPH_BOUNDARY = 1 };

/* Fields for sph_world_read. Vector fields give 3 doubles per particle
** (z = 0 in 2-D); scalar fields 1 double per particle. */
enum {
    SPH_FIELD_POSITION = 0, /* m */
    SPH_FIELD_VELOCITY = 1, /* m/s; boundary: its body's (0 unless an
                               obstacle moves) */
    SPH_FIELD_DENSITY = 2,  /* kg/m^3; boundary: rest density, or its own
                               with fluid.boundary_pressure = dynamic or
                               extrapolated */
    SPH_FIELD_PRESSURE = 3, /* Pa, from the state equation (wcsph) or the
                               last step's solve (iisph); boundary: 0, or
                               its own with dynamic or extrapolated walls */
    SPH_FIELD_VOLUME = 4,   /* m^d; fluid m/rho, boundary V_b (Akinci 2012) */
    SPH_FIELD_SPEED = 5,    /* |v| [m/s]; boundary: its body's */
    SPH_FIELD_COUNT_
};

/*
** Allocator, Lua style: (ud, ptr, old_size, new_size). new_size == 0 frees
** ptr and returns NULL; otherwise returns a block of new_size bytes (or NULL
** when out of memory). The library only allocates (ptr == NULL) and frees.
*/
typedef void *(*sph_alloc_fn)(void *ud, void *ptr, size_t old_size,
                              size_t new_size);

/* How to create a world. Get one from sph_default_world_def(), then set
** fields; new fields will be added at the end with neutral defaults. */
typedef struct sph_world_def {
    const char *scene_path; /* INI file to read, or the name used in messages
                               when scene_text is set; NULL: "<string>" */
    const char *scene_text; /* INI text in memory; NULL: read scene_path */
    const char *const *overrides; /* "section.key=value", applied in order
                                     after the scene, before building */
    int32_t override_count;       /* entries in overrides, >= 0 */
    int32_t threads;   /* OpenMP threads for this world; 0 = OpenMP default */
    int64_t memory_limit; /* bytes a world may use; 0 = physical memory */
    sph_alloc_fn alloc;   /* NULL: malloc/free */
    void *alloc_ud;       /* passed to alloc */
} sph_world_def;

SPH_API sph_world_def sph_default_world_def(void);

typedef struct sph_world sph_world;

/*
** Reads the scene, applies the overrides and builds the world. On success
** *out is the new world. On failure *out is still a world in a failed state
** that holds the message (file:line: key: reason), unless memory for the
** handle itself was missing (then *out is NULL): read sph_world_errmsg(),
** then sph_world_destroy() it. Other calls on a failed world return
** SPH_ERROR_STATE.
*/
SPH_API int32_t sph_world_create(const sph_world_def *def, sph_world **out);
/* Frees the world and all its memory. NULL is a no-op. */
SPH_API void sph_world_destroy(sph_world *w);

/* The last error message of the world; "" when there was none. The string
** is owned by the world and valid until the next call on it. A NULL world
** gives "out of memory". */
SPH_API const char *sph_world_errmsg(const sph_world *w);

/*
** Advances the world by one time step. Returns SPH_ERROR_UNSTABLE when a
** value became NaN or infinite or a fluid particle left the container (the
** message names step, time and particle), or when the adaptive step fell
** under 1e-9 of simulation.time_step (nothing has moved; the message names
** the step and what bounded it); the world keeps the state it reached and
** can be read, but not stepped further. With solver = iisph it
** can return SPH_ERROR_NOMEM when its neighbour-pair list must grow and
** memory is short: nothing has moved, and the world can be stepped again.
*/
SPH_API int32_t sph_world_step(sph_world *w);

/*
** Checkpoints. sph_world_save writes the world's state to path (through
** path.tmp, renamed over path: path is always a whole checkpoint; native
** byte order, for this build of libsph). sph_world_restore puts a saved
** state into a world created from the same scene and overrides (only
** simulation.end_time, simulation.threads and [output] may differ); it
** then steps exactly as the saved world would have, bit for bit, on any
** thread count. A file that does not fit the world (another scene,
** particle count or solver, damaged or cut short) gives SPH_ERROR_VALUE,
** an unreadable one SPH_ERROR_IO, the message naming the file and why; the
** world is then unchanged and usable.
*/
SPH_API int32_t sph_world_save(sph_world *w, const char *path);
SPH_API int32_t sph_world_restore(sph_world *w, const char *path);

/* Number of particles of a kind (SPH_FLUID or SPH_BOUNDARY); 0 for a NULL
** or failed world. */
SPH_API int64_t sph_world_count(const sph_world *w, int32_t kind);
/* 2 or 3; 0 for a NULL or failed world. */
SPH_API int32_t sph_world_dimension(const sph_world *w);
/* Simulated time [s] reached. */
SPH_API double sph_world_time(const sph_world *w);
/* Steps taken. */
SPH_API int64_t sph_world_step_count(const sph_world *w);

/*
** Copies one field of all particles of a kind into out, in creation order:
** 3 doubles per particle for vector fields, 1 for scalars. capacity is the
** number of doubles out can hold; SPH_ERROR_ARGUMENT if it is too small.
*/
SPH_API int32_t sph_world_read(sph_world *w, int32_t kind, int32_t field,
                               double *out, int64_t capacity);

/*
** The same as float32, the particle created k-th at out + k * stride
** (stride >= 3 for vector fields, >= 1 for scalars): reads with a common
** stride and offsets interleave fields, e.g. into a point cloud. capacity
** is the number of floats from out on; SPH_ERROR_ARGUMENT if too small.
*/
SPH_API int32_t sph_world_read_f32(sph_world *w, int32_t kind, int32_t field,
                                   float *out, int64_t stride,
                                   int64_t capacity);

/* Per-step figures, all simulated quantities (identical for any thread
** count). Density figures are over fluid particles at the end of the step. */
typedef struct sph_stats {
    int64_t step;              /* steps taken */
    double time;               /* simulated time [s] */
    double dt;                 /* last time step [s] */
    int64_t n_fluid;           /* fluid particles */
    double avg_density;        /* mean density [kg/m^3] */
    double max_density;        /* largest density [kg/m^3] */
    double min_density;        /* smallest density [kg/m^3] */
    double avg_density_error;  /* mean (rho - rho0) / rho0 */
    double max_density_error;  /* largest (rho - rho0) / rho0 */
    double kinetic_energy;     /* sum m v^2 / 2 [J] (per m in 2-D) */
    double potential_energy;   /* -sum m g.x [J], zero at the origin */
    double max_speed;          /* largest |v| [m/s] */
    double max_acceleration;   /* largest |a| of the last step [m/s^2] */
    double total_mass;         /* sum of fluid masses [kg] */
    double momentum[3];        /* sum m v [kg m/s] */
    double wall_force[3];      /* force of all boundaries on the fluid [N] */
    int64_t solver_iterations; /* iisph: pressure iterations of the last
                                  step; 0 for wcsph */
    double solver_error;       /* iisph: mean predicted compression
                                  (rho - rho0)/rho0 where it stopped */
} sph_stats;

/* Copies the statistics of the last step (or of the initial state) into
** *out; size = sizeof(sph_stats) of the caller, so older callers work. */
SPH_API int32_t sph_world_stats(const sph_world *w, sph_stats *out,
                                size_t size);

/*
** Bodies: the solids the fluid pushes on. Body 0 is the container's walls,
** body k (1 <= k < sph_world_body_count) the scene's k-th [obstacle]
** section, in file order. 0 for an unusable world.
*/
SPH_API int32_t sph_world_body_count(const sph_world *w);
/*
** The force [N; N per metre of depth in 2-D] the fluid exerts on a body in
** the current state (the state of sph_world_time): pressure and wall
** friction, minus the body's share of the boundary forces the next step
** applies to the fluid; force[2] = 0 in 2-D. torque (NULL: not wanted)
** gets its moment about the origin [N m; N m/m in 2-D, only torque[2]],
** so about a point q it is torque - q x force. With wcsph the forces of
** all bodies add up to minus the next step's stats.wall_force (to
** rounding). With iisph the pressure part uses the last solve's
** pressures, which the next solve starts from. SPH_ERROR_ARGUMENT for a
** body out of range.
*/
SPH_API int32_t sph_world_body_force(sph_world *w, int32_t body,
                                     double force[3], double torque[3]);
/*
** The velocity [m/s] of a body now: an obstacle's obstacle.velocity
** from its obstacle.move_from to its obstacle.move_until (else 0), plus,
** with an obstacle.amplitude A and obstacle.period P, its oscillation's
** A (2 pi / P) cos(2 pi (t - move_from) / P) from move_from on (0
** before; while an obstacle.ramp grows the swing, the derivative of
** A r sin(2 pi (t - move_from) / P), see scenes/README.md); the
** container never moves;
** velocity[2] = 0 in 2-D. A moving obstacle translates as the scene
** prescribes, whatever the fluid does; a floating one (obstacle.density,
** since 1.11.0) at the velocity gravity and the fluid have given it.
** SPH_ERROR_ARGUMENT for a body out of range.
*/
SPH_API int32_t sph_world_body_velocity(sph_world *w, int32_t body,
                                        double velocity[3]);
/*
** Whether a body moves now or will later (since 1.6.0): *moves = 1 for an
** obstacle with an obstacle.velocity before its obstacle.move_until
** (also while it waits for its obstacle.move_from), with an
** obstacle.amplitude or floating (since 1.11.0), else 0, the container
** always 0. An output that
** sends the boundary once can ask this to send it with every state
** instead. SPH_ERROR_ARGUMENT for a body out of range or moves NULL.
*/
SPH_API int32_t sph_world_body_moves(sph_world *w, int32_t body,
                                     int32_t *moves);
/*
** The displacement [m] of a body from where the scene puts it, now (since
** 1.11.0): a prescribed obstacle's translation plus oscillation, a
** floating one's where gravity and the fluid have moved it; the
** container's is 0; displacement[2] = 0 in 2-D. SPH_ERROR_ARGUMENT for a
** body out of range or displacement NULL.
*/
SPH_API int32_t sph_world_body_displacement(sph_world *w, int32_t body,
                                            double displacement[3]);
/*
** The mass [kg; kg per metre of depth in 2-D] of a floating obstacle
** (since 1.11.0): obstacle.density times its box's volume; 0 for the
** container and for fixed or prescribed obstacles. SPH_ERROR_ARGUMENT
** for a body out of range or mass NULL.
*/
SPH_API int32_t sph_world_body_mass(sph_world *w, int32_t body,
                                    double *mass);
/*
** The box a body fills now [m] (since 1.12.0): an obstacle's obstacle.min
** and obstacle.max moved by its displacement (sph_world_body_displacement);
** on a periodic axis moved further by whole periods so that its centre
** lies in [container.min, container.max), where the box may straddle the
** seam as its particles do. The container's is container.min and
** container.max, the inside of its walls. lo[2] = hi[2] = 0 in 2-D. Its
** centre (lo + hi) / 2 is where an output places the body, e.g. as a pose.
** A rotating obstacle (obstacle.rotates) fills this box turned about its
** centre by sph_world_body_orientation.
** SPH_ERROR_ARGUMENT for a body out of range or lo or hi NULL.
*/
SPH_API int32_t sph_world_body_box(sph_world *w, int32_t body, double lo[3],
                                   double hi[3]);
/*
** Whether a body turns (since 1.13.0): *turns = 1 for a rotating obstacle
** (obstacle.rotates), else 0. SPH_ERROR_ARGUMENT for a body out of range
** or turns NULL.
*/
SPH_API int32_t sph_world_body_turns(sph_world *w, int32_t body,
                                     int32_t *turns);
/*
** The orientation of a body now (since 1.13.0), a unit quaternion q =
** (w, x, y, z) that turns the body's axes at t = 0 into its axes now,
** about its box's centre: a rotating obstacle's (obstacle.rotates) as the
** fluid's torque has turned it, in 2-D (cos(theta/2), 0, 0,
** sin(theta/2)) for a turn by theta about z; (1, 0, 0, 0) for every
** other body. SPH_ERROR_ARGUMENT for a body out of range or q NULL.
*/
SPH_API int32_t sph_world_body_orientation(sph_world *w, int32_t body,
                                           double q[4]);
/*
** The angular velocity [rad/s] of a body about its box's centre now
** (since 1.13.0): a rotating obstacle's, in the world's axes (in 2-D only
** omega[2]); 0 for every other body. A point x of the body moves at
** sph_world_body_velocity + omega x (x - centre). SPH_ERROR_ARGUMENT for
** a body out of range or omega NULL.
*/
SPH_API int32_t sph_world_body_angular_velocity(sph_world *w, int32_t body,
                                                double omega[3]);

/* Wall-clock time spent per phase since creation (not simulated data: it
** differs from run to run). */
typedef struct sph_timings {
    double neighbor_s;  /* binning and reordering [s] */
    double density_s;   /* density and pressure [s] */
    double force_s;     /* pressure, viscosity and boundary forces, the
                           time step, iisph's pressure solve [s] */
    double integrate_s; /* integration, checks [s] */
    int64_t steps;      /* steps timed */
} sph_timings;

SPH_API int32_t sph_world_timings(const sph_world *w, sph_timings *out,
                                  size_t size);

/* Threads used by sph_world_step, >= 1; 0 = OpenMP default. */
SPH_API int32_t sph_world_set_threads(sph_world *w, int32_t threads);
/* The thread count steps will use (the resolved default when 0 was set;
** always 1 in a serial build). */
SPH_API int32_t sph_world_threads(const sph_world *w);

/*
** The value of a numeric scene key after overrides and defaults, e.g.
** "simulation.end_time" or "output.frame_interval"; booleans give 0 or 1,
** words their index in the key's range of sph_scene_key ("a|b|c": a 0,
** b 1, c 2), e.g. fluid.boundary_pressure = dynamic gives 2.
** Keys of repeatable sections and vectors are not available here.
*/
SPH_API int32_t sph_world_get_number(sph_world *w, const char *key,
                                     double *out);

/* Description of one scene key, for documentation and tools. */
typedef struct sph_key_info {
    const char *section;    /* "simulation" */
    const char *key;        /* "spacing" */
    const char *type;       /* "number", "integer", "vector", "bool", "word" */
    const char *default_value; /* as written in a scene; NULL: required */
    const char *range;      /* "> 0", "2 or 3", ... */
    const char *unit;       /* "m", "s", "" */
    const char *doc;        /* one sentence */
    int32_t repeatable;     /* 1 when the section may appear many times */
} sph_key_info;

/* Fills *out for key number index (0-based); SPH_ERROR_ARGUMENT past the
** last key. */
SPH_API int32_t sph_scene_key(int32_t index, sph_key_info *out);

#ifdef __cplusplus
}
#endif
#endif /* SPH_H */
