! Body of one particle-pair evaluation of the momentum and continuity rates at
! the half step, for the neighbour arrays named by the PX..PTN macros.
! PAIR_XSPH adds the XSPH sum and PAIR_DELTA the density diffusion (fluid neighbours only);
! PAIR_KGC uses the corrected kernel gradient; PAIR_FLUID says the neighbours are fluid
! (the Riemann solver treats wall particles apart). Included by interact_main.inc and
! boundary_pairs.inc; the kernel (KF/KW), the viscosity (VISC_ART, VISC_LAM or VISC_RIE)
! and TENSILE are fixed at compile time.
        do b = first(row), last(row)
          dxab = xa - PX(b)
          dzab = za - PZ(b)
          r2 = dxab * dxab + dzab * dzab
          q = sqrt(r2) * hinv
          fk = KF(q)
#ifdef PAIR_KGC
          ! corrected gradient L_a grad W (Bonet & Lok 1999)
          gx = (l11a * dxab + l12a * dzab) * fk
          gz = (l12a * dxab + l22a * dzab) * fk
#else
          gx = fk * dxab
          gz = fk * dzab
#endif
          duab = ua - PU(b)
          dwab = wa - PW(b)
          vdr = duab * dxab + dwab * dzab
#ifndef VISC_RIE
          sdrho = sdrho + duab * gx + dwab * gz
#endif
          ! one division for 1/(r^2 + eta^2) and 1/(rho_a + rho_b), as in pair_sym.inc
          rsum = rhoa + PRHO(b)
          r2e = r2 + eta2
          dinv = 1.0_dp / (r2e * rsum)
          rinv2 = dinv * rsum
          rsinv = dinv * r2e
          mu = visc_mu(h, vdr, rinv2)
#if defined(VISC_ART)
          press = poa + PPO(b) + art_visc(alpha, ca + PCS(b), mu, rsinv)
#elif defined(VISC_RIE)
          ! the Riemann solver, as in pair_sym.inc (a's side)
          rinv = 1.0_dp / max(sqrt(r2), RIEMANN_RMIN * h)
          rpinv = 1.0_dp / (rhoa * PRHO(b))
          prb = PPO(b) * PRHO(b) * PRHO(b)
          zrb = PRHO(b) * PCS(b)
          zinv = 1.0_dp / (zra + zrb)
          du = -vdr * rinv
#ifdef PAIR_FLUID
          press = 2.0_dp * riemann_pressure(pra, prb, zra, zrb, du, ca + PCS(b), zinv) * rpinv
          dd = riemann_flux(pra, prb, zra, zrb, du, rgx * dxab + rgz * dzab, dxab * gx + dzab * gz, rinv, zinv)
          sdrho = sdrho + (duab * gx + dwab * gz + dd) * rhoa * rpinv
#else
          ! a DBC wall particle: its pressure in P*, without the limiter's dissipation (csum = 0
          ! gives beta = 0: fluid sliding along a wall approaches the wall particles ahead of it,
          ! and would be braked as by a friction) and without a density flux (its density is its
          ! own continuity's, not the fluid's state; as delta-SPH, fluid pairs only)
          press = 2.0_dp * riemann_pressure(pra, prb, zra, zrb, du, 0.0_dp, zinv) * rpinv
          sdrho = sdrho + (duab * gx + dwab * gz) * rinva
#endif
#else
          press = poa + PPO(b)
          visc = laminar_coef(nu4, dxab * gx + dzab * gz, dinv)
          svx = svx + visc * duab
          svz = svz + visc * dwab
#endif
#ifdef TENSILE
          press = press + tensile(tna + PTN(b), KW(q) * winv)
#endif
          sax = sax - press * gx
          saz = saz - press * gz
          smu = max(smu, merge(abs(mu), 0.0_dp, q < 2.0_dp))
#ifdef PAIR_DELTA
          ! delta-SPH: (rho_a - rho_b) minus its hydrostatic part, -(rho0 g / c0^2) z_ab
          sdel = sdel + delta_diffusion(rhoa - PRHO(b), hydro, dzab, dxab * gx + dzab * gz, rinv2) / PRHO(b)
#endif
#ifdef PAIR_XSPH
          wk = xsph_weight(KW(q), rsinv)
          sxx = sxx - duab * wk
          sxz = sxz - dwab * wk
#endif
        end do
