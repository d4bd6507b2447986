! The boundary neighbours of fluid particle a (the full block of boundary cells):
! DBC boundary particles through pair_rates.inc, Monaghan-Kos walls through the
! repulsive force and the wall friction. Included by interact_main.inc and interact_gather.inc.
      ! the full block: most particles have no boundary neighbour, and the block's
      ! empty rows cost less than trimming them
      call cell_ranges(g, cstb, cellf(a), first, last)
      do row = 1, STENCIL_ROWS
#ifdef BC_DBC
#define PX xb
#define PZ zb
#define PU ub
#define PW wb
#define PRHO rhob
#define PPO pob
#define PCS csb
#define PTN tnb
#include "pair_rates.inc"
#undef PX
#undef PZ
#undef PU
#undef PW
#undef PRHO
#undef PPO
#undef PCS
#undef PTN
#else
        do b = first(row), last(row)
          dxab = xa - xb(b)
          dzab = za - zb(b)
          if (dbb(b) <= 0.0_dp) then
            ! a pressure ghost (docs/equations.md, "Pressure ghosts"): the fluid lattice
            ! continued behind the wall, at a's pressure extrapolated hydrostatically,
            ! p_g = p_a - rho0 g.(r_a - r_g), or at the ghost's own pressure interpolated
            ! from the fluid around it (boundary.ghost_pressure); a's density and sound speed
            ! and the wall's velocity; none above the free surface (p_g < 0). Pressure (with artificial
            ! viscosity) and continuity, into the fluid pair sums, as a DBC particle would.
            if (prm%wall_ghosts == GHOSTS_INTERPOLATED) then
              pg = pob(b)
            else
              pg = ghost_pressure(poa, rhoa, prm%rho0, prm%gx, prm%gz, dxab, dzab)
            end if
            if (pg >= 0.0_dp) then
              r2 = dxab * dxab + dzab * dzab
              fk = KF(sqrt(r2) * hinv)
              duab = ua - ub(b)
              dwab = wa - wb(b)
              vdr = duab * dxab + dwab * dzab
              mu = visc_mu(h, vdr, 1.0_dp / (r2 + eta2))
#if defined(VISC_ART)
              press = ghost_press(poa, pg, rinva, alpha, ca, mu, .true.)
#elif defined(VISC_RIE)
              ! the Riemann problem with the ghost: a's density and sound speed, pressure p_g; no
              ! limiter dissipation with a wall (csum = 0), as with a DBC particle (pair_rates.inc)
              rinv = 1.0_dp / max(sqrt(r2), RIEMANN_RMIN * h)
              zinv = 0.5_dp / zra
              du = -vdr * rinv
              press = 2.0_dp * riemann_pressure(pra, pg, zra, zra, du, 0.0_dp, zinv) * rinva * rinva
              dd = riemann_flux(pra, pg, zra, zra, du, rgx * dxab + rgz * dzab, fk * r2, rinv, zinv)
#else
              press = ghost_press(poa, pg, rinva, alpha, ca, mu, .false.)
#endif
              sax = sax - press * fk * dxab
              saz = saz - press * fk * dzab
#ifdef VISC_RIE
              sdrho = sdrho + (fk * vdr + dd) * rinva
#else
              sdrho = sdrho + fk * vdr
#endif
              smu = max(smu, abs(mu))
            end if
            cycle
          end if
          psi = dxab * nxb(b) + dzab * nzb(b)
          xi = dxab * txb(b) + dzab * tzb(b)
          uperp = (ua - ub(b)) * nxb(b) + (wa - wb(b)) * nzb(b)
          fm = repulsive_magnitude(psi, xi, dbb(b), za - prm%swl_z, uperp, ca, h, prm%swl_depth, &
                                   prm%c0, prm%kperp, prm%mk_coef, prm%mk_reach, prm%mk_scaled)
          sfx = sfx + fm * nxb(b)
          sfz = sfz + fm * nzb(b)
          ! wall friction (as SPHysics's visc_wall): nu_w V_k (r.gradW)/(r^2+eta^2) v_ak, V_k = db dx
          r2 = dxab * dxab + dzab * dzab
          fk = wall_friction_weight(KF(sqrt(r2) * hinv), dbb(b), r2, eta2)
          swx = swx + fk * (ua - ub(b))
          swz = swz + fk * (wa - wb(b))
        end do
#endif
      end do
