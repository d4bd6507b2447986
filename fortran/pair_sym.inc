! One fluid-fluid pair (a, b), evaluated once for both particles: the terms are
! antisymmetric (or symmetric) in a and b with equal masses, so b's share is added
! to this thread's columns b* of work. b runs over a contiguous index range, so the
! updates of bax(b) etc. are plain vector loads and stores.
! Included by interact_main.inc; the kernel (KF/KW), the viscosity (VISC_ART,
! VISC_LAM or VISC_RIE), TENSILE, XSPH and DELTA are fixed at compile time.
        do b = hfirst(row, a), hlast(row, a)
          dxab = xa - xf(b)
          dzab = za - zf(b)
          r2 = dxab * dxab + dzab * dzab
          q = sqrt(r2) * hinv
          fk = KF(q)
          gx = fk * dxab
          gz = fk * dzab
          duab = ua - uf(b)
          dwab = wa - wf(b)
          vdr = duab * dxab + dwab * dzab
          ! v_ab . grad_a W_ab is the same seen from b (both factors change sign)
          cont = duab * gx + dwab * gz
#ifndef VISC_RIE
          sdrho = sdrho + cont
          bdrho(b) = bdrho(b) + cont
#endif
          ! one division gives both 1/(r^2 + eta^2) and 1/(rho_a + rho_b): the divider,
          ! not the candidate count, bounds this loop
          rsum = rhoa + rhof(b)
          r2e = r2 + eta2
          dinv = 1.0_dp / (r2e * rsum)
          rinv2 = dinv * rsum
          rsinv = dinv * r2e
          mu = visc_mu(h, vdr, rinv2)
#if defined(VISC_ART)
          press = poa + pof(b) + art_visc(alpha, ca + csf(b), mu, rsinv)
#elif defined(VISC_RIE)
          ! the Riemann solver in place of a viscosity: 2 P* / (rho_a rho_b) in the momentum, and
          ! 2 rho_a (m / rho_b) (v_a - v*).grad W in the continuity, b's share with a and b swapped
          ! (v* is the pair's: b sees -du along -e, the same P* and the flux with its sign changed)
          rinv = 1.0_dp / max(sqrt(r2), RIEMANN_RMIN * h)
          rpinv = 1.0_dp / (rhoa * rhof(b))
          prb = pof(b) * rhof(b) * rhof(b)
          zrb = rhof(b) * csf(b)
          zinv = 1.0_dp / (zra + zrb)
          du = -vdr * rinv
          press = 2.0_dp * riemann_pressure(pra, prb, zra, zrb, du, ca + csf(b), zinv) * rpinv
          dd = riemann_flux(pra, prb, zra, zrb, du, rgx * dxab + rgz * dzab, dxab * gx + dzab * gz, rinv, zinv)
          sdrho = sdrho + (cont + dd) * rhoa * rpinv
          bdrho(b) = bdrho(b) + (cont - dd) * rhof(b) * rpinv
#else
          press = poa + pof(b)
#endif
#ifdef TENSILE
          press = press + tensile(tna + tnf(b), KW(q) * winv)
#endif
#if defined(VISC_ART) || defined(VISC_RIE)
          tx = press * gx
          tz = press * gz
#else
          visc = laminar_coef(nu4, dxab * gx + dzab * gz, dinv)
          tx = press * gx - visc * duab
          tz = press * gz - visc * dwab
#endif
          sax = sax - tx
          saz = saz - tz
          bax(b) = bax(b) + tx
          baz(b) = baz(b) + tz
          mq = merge(abs(mu), 0.0_dp, q < 2.0_dp)
          smu = max(smu, mq)
          bmu(b) = max(bmu(b), mq)
#ifdef DELTA
          ! delta-SPH: (rho_a - rho_b) minus its hydrostatic part, -(rho0 g / c0^2) z_ab;
          ! seen from b the bracket changes sign and the 1/rho of the neighbour is 1/rho_a
          dd = delta_diffusion(rhoa - rhof(b), hydro, dzab, dxab * gx + dzab * gz, rinv2)
          sdel = sdel + dd / rhof(b)
          bdel(b) = bdel(b) - dd * rinva
#endif
#ifdef XSPH
          wk = xsph_weight(KW(q), rsinv)
          sxx = sxx - duab * wk
          sxz = sxz - dwab * wk
          bxx(b) = bxx(b) + duab * wk
          bxz(b) = bxz(b) + dwab * wk
#endif
        end do
