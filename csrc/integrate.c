/*
** integrate.c - symplectic Euler and the CFL time step.
*/
#include "integrate.h"

#include <math.h>

double sph__time_step(const sph_world *w)
{
    const sph_params *p = &w->p;
    /* no-slip walls act like up to 2 nu_b (the wall velocity beta <= 2) */
    double nu_f = p->nu * p->visc_scale, nu_w = 2.0 * p->nu_b * p->visc_scale;
    double dt = p->dt, nu = nu_f > nu_w ? nu_f : nu_w, h = p->dx;
    double vmax = sqrt(w->v2_max), amax = sqrt(w->a2_max);
    double cg = sqrt(w->head);
    if (!p->adaptive)
        return dt;
    if (w->body_speed > vmax) /* a moving obstacle crosses h too */
        vmax = w->body_speed;
    /* CFL: information may cross at most lambda h per step, at the flow
       speed and at the speed of sound; the force term bounds the step by
       lambda sqrt(h / a_max) (Koschier et al. 2022, sec. 3.2, eq. 13-14);
       viscous diffusion by 0.125 h^2 / nu (Morris et al. 1997, eq. 20);
       h is the particle spacing here, the smaller length. */
    if (vmax > 0 && p->cfl * h / vmax < dt)
        dt = p->cfl * h / vmax;
    if (p->sound > 0 && p->cfl * h / p->sound < dt)
        dt = p->cfl * h / p->sound;
    if (amax > 0 && p->cfl * sqrt(h / amax) < dt)
        dt = p->cfl * sqrt(h / amax);
    if (nu > 0 && 0.125 * h * h / nu < dt)
        dt = 0.125 * h * h / nu;
    /* A fluid under pressure p: the pair forces m (p_i/rho_i^2 +
       p_j/rho_j^2) grad W_ij are evaluated at the start of the step but
       turn and change as the particles move. Their derivative with
       respect to x_ij is ~ (p/rho)/h^2 per unit mass, so the
       particle-scale modes oscillate at omega ~ sqrt(p/rho)/h and
       symplectic Euler holds them only below dt ~ h / sqrt(p/rho). The
       weight of the fluid gives p/rho up to g H, H its height: bounded by
       head, the range of -g.x over the fluid, a measure that does not
       depend on dt (the pressure that corrects a density error does, as
       1/dt^2, and a bound on it would shrink the step without end). With
       a state equation the sound-speed bound is the stricter (c^2 >> g H);
       for iisph this is the bound of a fluid at rest. Measured on
       settling columns with converged solves (make validate, case 2:
       H = 0.1-0.4 m, dx = 5-10 mm, h = dx and 1.1 dx, 2-D and 3-D), the
       largest stable step is 0.71-0.79 h / sqrt(g H) (README, "The step
       of a fluid at rest"). At cfl = 0.4 this bound is at most 0.57 of
       it. */
    if (cg > 0 && p->cfl * h / cg < dt)
        dt = p->cfl * h / cg;
    return dt;
}

void sph__integrate(sph_world *w, double dt)
{
    const sph_params *p = &w->p;
    const int32_t n = w->n, nblocks = w->nblocks, dim = p->dim;
    const sph_real sdt = (sph_real)dt;
    int32_t blk;

    SPH_OMP(parallel for num_threads(w->threads) schedule(static))
    for (blk = 0; blk < nblocks; blk++) {
        int32_t begin = blk * SPH_BLOCK, i, a;
        int32_t end = begin + SPH_BLOCK < n ? begin + SPH_BLOCK : n;
        double *part = w->partial + (size_t)blk * RED_COUNT;
        double ke = 0, pe = 0, v2max = 0, mom[3] = {0, 0, 0};
        double phimax = -HUGE_VAL, phimin = HUGE_VAL;
        int32_t bad = -1;
        for (i = begin; i < end; i++) {
            double v2 = 0, gx = 0, phi = 0;
            int ok = 1;
            for (a = 0; a < dim; a++) {
                sph_real va = w->v[a][i] + sdt * w->a[a][i];
                sph_real xa = w->x[a][i] + sdt * va;
                if (p->periodic[a]) {
                    /* wrap into [lo, hi); a particle may not cross more
                       than one period in a step */
                    if (xa < (sph_real)p->lo[a])
                        xa += (sph_real)(p->hi[a] - p->lo[a]);
                    else if (xa >= (sph_real)p->hi[a])
                        xa -= (sph_real)(p->hi[a] - p->lo[a]);
                }
                /* written so that NaN fails too */
                if (!(xa >= (sph_real)p->lo[a] && xa <= (sph_real)p->hi[a]))
                    ok = 0;
                w->v[a][i] = va;
                w->x[a][i] = xa;
                v2 += (double)va * va;
                gx += p->gravity[a] * (double)xa;
                if (!p->periodic[a])
                    phi -= p->gravity[a] * (double)xa;
                mom[a] += (double)va;
            }
            if (!ok && (bad < 0 || w->id[i] < bad))
                bad = w->id[i];
            ke += v2;
            pe -= gx;
            v2max = v2 > v2max ? v2 : v2max;
            phimax = phi > phimax ? phi : phimax;
            phimin = phi < phimin ? phi : phimin;
        }
        part[RED_KE] = 0.5 * p->mass * ke;
        part[RED_PE] = p->mass * pe;
        part[RED_V2_MAX] = v2max;
        part[RED_PHI_MAX] = phimax;
        part[RED_PHI_MIN] = phimin;
        part[RED_MOM_X] = p->mass * mom[0];
        part[RED_MOM_Y] = p->mass * mom[1];
        part[RED_MOM_Z] = p->mass * mom[2];
        part[RED_BAD] = bad;
    }
}
