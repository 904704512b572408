/*
** iisph_dim.h - the pair loops of iisph.c for one dimension, included with
** DIM defined as 2 or 3 (one source, two instantiations, as wcsph_dim.h).
**
** Notation as in wcsph_dim.h: x_ij = x_i - x_j, q = |x_ij|/h, and
** grad_i W_ij = G g_ij x_ij with G = alpha/h and g_ij = (dW/dq)/(alpha r).
** Masses: m for fluid, rho0 V_b for boundary particles (Akinci et al.
** 2012). gamma_w is the wall factor of the pressure force: 2 for the
** mirrored pressure (report 3.3), 1 for the conservative one.
**
** The pressure acceleration (report 2.7, 3.3):
**     a^p_i = -m sum_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij
**             - gamma_w (p_i/rho_i^2) gb_i,  gb_i = sum_b rho0 V_b grad W_ib.
** The density the continuity equation predicts after a step dt with
** v = v* + dt a^p (the continuity equation, as Ihmsen et al. 2014 use it):
**     rho_i(t + dt) = rho_i + dt [m sum_j v_ij.grad W_ij + v_i.gb_i],
** a moving obstacle's particles taking v_i - v_b for v_i in the last
** term (v_ib; gb_i itself is over the boundary as it is now).
** Setting it to rho0 gives the linear system (A p)_i = s_i with
**     (A p)_i = dt^2 [m sum_j (a^p_i - a^p_j).grad W_ij + a^p_i.gb_i],
**     s_i = rho0 - rho*_i,  rho*_i the prediction with v*,
** and its diagonal, from d a^p_i / d p_i = -(m sum_j grad W_ij +
** gamma_w gb_i) / rho_i^2 and d a^p_j / d p_i = m grad W_ij / rho_i^2:
**     a_ii = -dt^2/rho_i^2 [(m sum_j grad W_ij + gamma_w gb_i) .
**                           (m sum_j grad W_ij + gb_i)
**                           + m^2 sum_j |grad W_ij|^2].
**
** The fluid neighbours and grad W_ij do not change during the iteration:
** the prepare pass stores them once per step as a pair list (for particle
** i, pairs pair_start[i] .. pair_start[i+1] - 1, in the grid's order), and
** the two passes of every round read the list instead of searching cells.
**
** Included with DIM and PAIRS_COMPACT 0 or 1 (1 only in 3-D; PNAME(f) is
** f_full_2d, f_full_3d or f_compact_3d). Full pairs store grad_i W_ij =
** f_ij x_ij; compact pairs store only the factor f_ij = G (dW/dq)/(alpha
** r) and take x_ij = x_i - x_j from the positions, which do not move
** during the solve: the same numbers from a third of the pair memory.
** iisph.c uses them in 3-D without a periodic axis (with one, x_ij may be
** an image's): there they took the dam break of the bench from 1482 to
** 946 bytes a particle for 4 % more instructions (the gathers of x_j) and
** time; in 2-D they took 466 to 365 bytes for 19 % more instructions and
** about 20 % more time, so 2-D keeps full pairs.
*/
#include "dim.h"

#undef PNAME
#undef PAIR_LOCALS
#undef PAIR_I
#undef GX
#undef GY
#undef GZ
#if PAIRS_COMPACT
#if DIM != 3
#error "compact pairs are instantiated for 3-D only"
#endif
#define PNAME(name) NAME(name##_compact)
#define GX(k, j) (pf[k] * (qi0 - q0[j]))
#define GY(k, j) (pf[k] * (qi1 - q1[j]))
#define GZ(k, j) (pf[k] * (qi2 - q2[j]))
#define PAIR_LOCALS                                                     \
    const sph_real *restrict pf = w->pair_g[0];                         \
    const sph_real *restrict q0 = w->x[0], *restrict q1 = w->x[1],      \
                   *restrict q2 = w->x[2]
#define PAIR_I(i) const sph_real qi0 = q0[i], qi1 = q1[i], qi2 = q2[i]
#else
#define PNAME(name) NAME(name##_full)
#define GX(k, j) (g0[k])
#define GY(k, j) (g1[k])
#define GZ(k, j) (g2[k])
#define PAIR_I(i) (void)0
#if DIM == 3
#define PAIR_LOCALS                                                     \
    const sph_real *restrict g0 = w->pair_g[0],                         \
                   *restrict g1 = w->pair_g[1], *restrict g2 = w->pair_g[2]
#else
#define PAIR_LOCALS                                                     \
    const sph_real *restrict g0 = w->pair_g[0], *restrict g1 = w->pair_g[1]
#endif
#endif

/* Stores the fluid neighbours j of particle i in segments fs and their
** grad W_ij (full) or f_ij (compact) from slot k on. A pair is a
** neighbour when 0 < |x_ij| < 2h (j = i and coincident particles add
** nothing to any sum); the count pass below tests the same condition on
** the same numbers. */
static inline void PNAME(iisph_pairs)(sph_world *w, int32_t i,
                                      const sph_segment *fs, int32_t nfs,
                                      int64_t k)
{
    const sph_real *const *x = (const sph_real *const *)w->x;
    const sph_real inv_h = (sph_real)(1.0 / w->p.h);
    const sph_real four_h2 = (sph_real)(4.0 * w->p.h * w->p.h);
    const sph_real G = (sph_real)(w->p.alpha / w->p.h);
    int32_t s, j;
    for (s = 0; s < nfs; s++) {
        const sph_real px = x[0][i] - fs[s].shift[0];
        const sph_real py = x[1][i] - fs[s].shift[1];
#if DIM == 3
        const sph_real pz = x[2][i] - fs[s].shift[2];
#endif
        for (j = fs[s].begin; j < fs[s].end; j++) {
            sph_real dx = px - x[0][j], dy = py - x[1][j];
#if DIM == 3
            sph_real dz = pz - x[2][j];
#endif
            sph_real r2 = DIST2(dx, dy, dz), r, f;
            if (!((r2 > 0) & (r2 < four_h2)))
                continue;
            r = SPH_SQRT(r2);
            f = G * sph_pair_dshape(r * inv_h) / r;
            w->pair_j[k] = j;
#if PAIRS_COMPACT
            w->pair_g[0][k] = f;
#else
            w->pair_g[0][k] = f * dx;
            w->pair_g[1][k] = f * dy;
#if DIM == 3
            w->pair_g[2][k] = f * dz;
#endif
#endif
            k++;
        }
    }
}

#if !PAIRS_COMPACT
/* The fluid neighbour counts of block blk into pair_start[i + 1], with
** the condition of iisph_pairs in a loop that vectorises. */
SPH_CLONES static void NAME(iisph_count_block)(sph_world *w, int32_t blk)
{
    const sph_grid *g = &w->grid;
    const sph_real *const *x = (const sph_real *const *)w->x;
    const sph_real four_h2 = (sph_real)(4.0 * w->p.h * w->p.h);
    const int32_t n = w->n;
    sph_segment fs[SPH_MAX_SEGMENTS];
    int32_t nfs = 0, cell = -1, i, s, j;
    int32_t end = (blk + 1) * SPH_BLOCK < n ? (blk + 1) * SPH_BLOCK : n;
    for (i = blk * SPH_BLOCK; i < end; i++) {
        int32_t c = sph__grid_cell(g, x, i), count = 0;
        if (c != cell) {
            cell = c;
            nfs = sph__grid_segments(g, w->cell_start, c, fs);
        }
        for (s = 0; s < nfs; s++) {
            const sph_real px = x[0][i] - fs[s].shift[0];
            const sph_real py = x[1][i] - fs[s].shift[1];
            const sph_real *restrict x0 = x[0], *restrict x1 = x[1];
#if DIM == 3
            const sph_real pz = x[2][i] - fs[s].shift[2];
            const sph_real *restrict x2 = x[2];
#endif
            const int32_t e = fs[s].end;
            SPH_SIMD(reduction(+ : count))
            for (j = fs[s].begin; j < e; j++) {
                sph_real dx = px - x0[j], dy = py - x1[j];
#if DIM == 3
                sph_real dz = pz - x2[j];
#endif
                sph_real r2 = DIST2(dx, dy, dz);
                count += (r2 > 0) & (r2 < four_h2);
            }
        }
        w->pair_start[i + 1] = count;
    }
}
#endif

/* Once per step, after the counts: the pair list, the source term s_i,
** the diagonal a_ii and gb_i from the predicted velocities v* (held in
** w->ap), and the pressure's start value p_i / 2 of the last step's
** (Ihmsen et al. 2014). */
SPH_CLONES static void PNAME(iisph_prepare_block)(sph_world *w,
                                                  int32_t blk, double dt)
{
    const sph_params *p = &w->p;
    const sph_grid *g = &w->grid;
    const sph_real *const *x = (const sph_real *const *)w->x;
    const sph_real *const *vs = (const sph_real *const *)w->ap;
    const sph_real *const *bx = (const sph_real *const *)w->bx;
    const sph_real *restrict bvol = w->bvol;
    const sph_real inv_h = (sph_real)(1.0 / p->h);
    const sph_real four_h2 = (sph_real)(4.0 * p->h * p->h);
    const double G = p->alpha / p->h, m = p->mass, rho0 = p->rho0;
    const double gw = p->wall_pressure;
    const int32_t n = w->n;
    const int moving = w->bv[0] != NULL; /* an obstacle moves */
    PAIR_LOCALS;
    sph_segment fs[SPH_MAX_SEGMENTS], bs[SPH_MAX_SEGMENTS];
    int32_t nfs = 0, nbs = 0, cell = -1, i, s, j;
    int32_t end = (blk + 1) * SPH_BLOCK < n ? (blk + 1) * SPH_BLOCK : n;

    for (i = blk * SPH_BLOCK; i < end; i++) {
        const sph_real vx = vs[0][i], vy = vs[1][i];
        const sph_real vz = DIM == 3 ? vs[2][i] : 0;
        const int64_t k0 = w->pair_start[i], k1 = w->pair_start[i + 1];
        double rho = w->rho[i], gf[3] = {0, 0, 0}, b[3], sq = 0, div = 0;
        double gm2 = 0, rho_star, pr;
        sph_real bgx = 0, bgy = 0, bgz = 0, bdiv = 0, bmov = 0;
        int32_t a, c = sph__grid_cell(g, x, i);
        int64_t k;
        if (c != cell) {
            cell = c;
            nfs = sph__grid_segments(g, w->cell_start, c, fs);
            nbs = sph__grid_segments(g, w->bcell_start, c, bs);
        }
        PAIR_I(i);
        PNAME(iisph_pairs)(w, i, fs, nfs, k0);
        (void)vz;
        for (k = k0; k < k1; k++) {
            const int32_t jj = w->pair_j[k];
            double gx = (double)GX(k, jj), gy = (double)GY(k, jj);
#if DIM == 3
            double gz = (double)GZ(k, jj);
            gf[2] += gz;
            div += (double)(vx - vs[0][jj]) * gx +
                   (double)(vy - vs[1][jj]) * gy +
                   (double)(vz - vs[2][jj]) * gz;
            sq += gx * gx + gy * gy + gz * gz;
#else
            div += (double)(vx - vs[0][jj]) * gx +
                   (double)(vy - vs[1][jj]) * gy;
            sq += gx * gx + gy * gy;
#endif
            gf[0] += gx;
            gf[1] += gy;
        }
        for (s = 0; s < nbs; s++) {
            const sph_real px = x[0][i] - bs[s].shift[0];
            const sph_real py = x[1][i] - bs[s].shift[1];
            const sph_real pz = DIM == 3 ? x[2][i] - bs[s].shift[2] : 0;
            const sph_real *restrict x0 = bx[0], *restrict x1 = bx[1];
            const sph_real *restrict u0 = w->bv[0], *restrict u1 = w->bv[1];
#if DIM == 3
            const sph_real *restrict x2 = bx[2], *restrict u2 = w->bv[2];
#endif
            const int32_t e = bs[s].end;
            (void)pz;
            SPH_SIMD(reduction(+ : bgx, bgy, bgz, bdiv, bmov))
            for (j = bs[s].begin; j < e; j++) {
                sph_real dx = px - x0[j], dy = py - x1[j];
#if DIM == 3
                sph_real dz = pz - x2[j];
#endif
                sph_real r2 = DIST2(dx, dy, dz), r, f;
                /* r = 0 (a particle on a boundary particle): moved past
                   the support, where every term is 0 */
                r2 = r2 > 0 ? r2 : four_h2;
                r = SPH_SQRT(r2);
                f = bvol[j] * sph_pair_dshape(r * inv_h) / r;
                bgx += f * dx;
                bgy += f * dy;
#if DIM == 3
                bgz += f * dz;
                bdiv += f * (vx * dx + vy * dy + vz * dz);
                if (moving)
                    bmov += f * (u0[j] * dx + u1[j] * dy + u2[j] * dz);
#else
                bdiv += f * (vx * dx + vy * dy);
                if (moving)
                    bmov += f * (u0[j] * dx + u1[j] * dy);
#endif
            }
        }
        bdiv -= bmov; /* v*_i - v_b: a moving wall's share */
        b[0] = rho0 * G * (double)bgx;
        b[1] = rho0 * G * (double)bgy;
        b[2] = rho0 * G * (double)bgz;
        for (a = 0; a < DIM; a++) {
            w->gb[a][i] = (sph_real)b[a];
            gm2 += (m * gf[a] + gw * b[a]) * (m * gf[a] + b[a]);
        }
        /* continuity with v*: rho*_i = rho_i + dt sum_j m_j v*_ij.grad W */
        rho_star = rho + dt * (m * div + rho0 * G * (double)bdiv);
        w->src[i] = (sph_real)(rho0 - rho_star);
        w->aii[i] = (sph_real)(-dt * dt / (rho * rho) * (gm2 + m * m * sq));
        pr = 0.5 * (double)w->press[i];
        w->press[i] = (sph_real)pr;
        w->pterm[i] = (sph_real)(pr / (rho * rho));
    }
}

/* a^p of the fluid particles of block blk from p_i/rho_i^2 in w->pterm.
** With final set, adds it to w->a and writes the wall-force (added to the
** viscous one) and |a|^2 partials. */
SPH_CLONES static void PNAME(iisph_pressure_block)(sph_world *w,
                                                   int32_t blk, int final)
{
    const sph_params *p = &w->p;
    const sph_real *restrict pterm = w->pterm;
    const int32_t *restrict pj = w->pair_j;
    PAIR_LOCALS;
    const double m = p->mass, gw = p->wall_pressure;
    const int32_t n = w->n;
    int32_t i, a;
    int32_t end = (blk + 1) * SPH_BLOCK < n ? (blk + 1) * SPH_BLOCK : n;
    double wall[3] = {0, 0, 0}, a2max = 0;
    double *part = w->partial + (size_t)blk * RED_COUNT;

    for (i = blk * SPH_BLOCK; i < end; i++) {
        const sph_real pti = pterm[i];
        const int64_t k1 = w->pair_start[i + 1];
        sph_real fx = 0, fy = 0, fz = 0;
        double f[3], acc, a2 = 0;
        int64_t k;
        PAIR_I(i);
        SPH_SIMD(reduction(+ : fx, fy, fz))
        for (k = w->pair_start[i]; k < k1; k++) {
            const int32_t j = pj[k];
            sph_real t = pti + pterm[j];
            fx += t * GX(k, j);
            fy += t * GY(k, j);
#if DIM == 3
            fz += t * GZ(k, j);
#endif
        }
        f[0] = (double)fx;
        f[1] = (double)fy;
        f[2] = (double)fz;
        for (a = 0; a < DIM; a++) {
            double wb = -gw * (double)pti * (double)w->gb[a][i];
            acc = -m * f[a] + wb;
            if (final) {
                acc += (double)w->a[a][i];
                w->a[a][i] = (sph_real)acc;
                a2 += acc * acc;
                wall[a] += wb;
            } else {
                w->ap[a][i] = (sph_real)acc;
            }
        }
        a2max = a2 > a2max ? a2 : a2max;
    }
    if (final) {
        part[RED_A2_MAX] = a2max;
        part[RED_WALL_X] += p->mass * wall[0];
        part[RED_WALL_Y] += p->mass * wall[1];
        part[RED_WALL_Z] += p->mass * wall[2];
    }
}

/* One relaxed Jacobi update of the pressures of block blk from a^p in
** w->ap (Ihmsen et al. 2014, omega = 0.5 as they use): the residual
** r_i = s_i - (A p)_i is rho0 minus the density p would reach, so the
** predicted compression is -r_i; p_i += omega r_i / a_ii, clamped at 0
** when clamping is on. Writes the block's sum of compressions. */
SPH_CLONES static void PNAME(iisph_jacobi_block)(sph_world *w, int32_t blk,
                                                 double dt, double aii_min)
{
    const sph_params *p = &w->p;
    const int32_t *restrict pj = w->pair_j;
    const sph_real *restrict a0 = w->ap[0], *restrict a1 = w->ap[1];
#if DIM == 3
    const sph_real *restrict a2 = w->ap[2];
#endif
    PAIR_LOCALS;
    const double m = p->mass, omega = 0.5;
    const int32_t n = w->n;
    int32_t i;
    int32_t end = (blk + 1) * SPH_BLOCK < n ? (blk + 1) * SPH_BLOCK : n;
    double compression = 0;

    for (i = blk * SPH_BLOCK; i < end; i++) {
        const sph_real ax = a0[i], ay = a1[i];
#if DIM == 3
        const sph_real az = a2[i];
#endif
        const int64_t k1 = w->pair_start[i + 1];
        sph_real sum = 0;
        double Ap, r, pr, rho = w->rho[i];
        int64_t k;
        PAIR_I(i);
        SPH_SIMD(reduction(+ : sum))
        for (k = w->pair_start[i]; k < k1; k++) {
            const int32_t j = pj[k];
#if DIM == 3
            sum += (ax - a0[j]) * GX(k, j) + (ay - a1[j]) * GY(k, j) +
                   (az - a2[j]) * GZ(k, j);
#else
            sum += (ax - a0[j]) * GX(k, j) + (ay - a1[j]) * GY(k, j);
#endif
        }
        Ap = m * (double)sum + (double)ax * (double)w->gb[0][i] +
             (double)ay * (double)w->gb[1][i];
#if DIM == 3
        Ap += (double)az * (double)w->gb[2][i];
#endif
        Ap *= dt * dt;
        r = (double)w->src[i] - Ap;
        if (p->clamp)
            compression += r < 0 ? -r : 0;
        else
            compression += fabs(r);
        /* a particle with (almost) no neighbours has a_ii ~ 0: free */
        pr = (double)w->aii[i] < -aii_min
                 ? (double)w->press[i] + omega * r / (double)w->aii[i]
                 : 0.0;
        if (p->clamp && pr < 0)
            pr = 0;
        w->press[i] = (sph_real)pr;
        w->pterm[i] = (sph_real)(pr / (rho * rho));
    }
    w->partial[(size_t)blk * RED_COUNT + RED_SOLVER] = compression;
}
