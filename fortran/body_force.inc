! Force of the fluid on each body particle: minus the sum, over its fluid
! neighbours a, of m_a times the acceleration that particle k contributes to a in
! the fluid pair loop (same pair expression, same operand order), so that the
! fluid and the body exchange equal and opposite forces (action and reaction).
! Instantiated with BFORCE_NAME, KF, KW, VISC_ART|VISC_LAM|VISC_RIE, BC_DBC|BC_REP, TENSILE.
  subroutine BFORCE_NAME(g, prm, nlist, list, xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb, &
                         cellb, xf, zf, uf, wf, rhof, pof, csf, tnf, cstf, nf, nb, fbx, fbz)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nlist, nf, nb
    integer, intent(in) :: list(nlist), cellb(nb), cstf(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb
    real(dp), intent(in), dimension(nf) :: xf, zf, uf, wf, rhof, pof, csf, tnf
    real(dp), intent(out) :: fbx(nlist), fbz(nlist)
    integer :: i, k, a, row, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: dxab, dzab, r2, q, fk, gx, gz, duab, dwab, vdr, mu, press, visc, sx, sz, h, hinv
    real(dp) :: winv, scale, wscale, psi, xi, uperp, fm, pg, rinv2, rsinv, rsum, r2e, dinv, pra, zra, zrb, rinv
    h = prm%h
    hinv = 1.0_dp / h
    winv = 1.0_dp / KW(prm%dx / h)
    scale = prm%mass * kernel_alpha(prm%kernel, h) * prm%grad_scale / (h * h)
    wscale = prm%wall_visc * prm%dx * kernel_alpha(prm%kernel, h) * prm%grad_scale / (h * h)
    visc = 0.0_dp; psi = 0.0_dp; xi = 0.0_dp; uperp = 0.0_dp; fm = 0.0_dp; mu = 0.0_dp
    pra = 0.0_dp; zra = 0.0_dp; zrb = 0.0_dp; rinv = 0.0_dp
    !$omp parallel do schedule(static) default(shared) &
    !$omp private(i, k, a, row, first, last, dxab, dzab, r2, q, fk, gx, gz, duab, dwab, vdr, mu, press, visc, &
    !$omp         sx, sz, psi, xi, uperp, fm, pg, rinv2, rsinv, rsum, r2e, dinv, pra, zra, zrb, rinv)
    do i = 1, nlist
      k = list(i)
      sx = 0; sz = 0
      if (cellb(k) < g%ncell) then
        call cell_ranges(g, cstf, cellb(k), first, last)
        do row = 1, STENCIL_ROWS
          do a = first(row), last(row)
            dxab = xf(a) - xb(k)
            dzab = zf(a) - zb(k)
            r2 = dxab * dxab + dzab * dzab
#ifdef BC_DBC
            q = sqrt(r2) * hinv
            fk = KF(q)
            gx = fk * dxab
            gz = fk * dzab
            duab = uf(a) - ub(k)
            dwab = wf(a) - wb(k)
            vdr = duab * dxab + dwab * dzab
            rsum = rhof(a) + rhob(k)
            r2e = r2 + prm%eta2
            dinv = 1.0_dp / (r2e * rsum)
            rinv2 = dinv * rsum
            rsinv = dinv * r2e
            mu = visc_mu(h, vdr, rinv2)
#if defined(VISC_ART)
            press = pof(a) + pob(k) + art_visc(prm%alpha, csf(a) + csb(k), mu, rsinv)
#elif defined(VISC_RIE)
            ! the Riemann pressure of pair_rates.inc, the fluid particle on the left
            pra = pof(a) * rhof(a) * rhof(a)
            zra = rhof(a) * csf(a)
            zrb = rhob(k) * csb(k)
            rinv = 1.0_dp / max(sqrt(r2), RIEMANN_RMIN * h)
            press = 2.0_dp * riemann_pressure(pra, pob(k) * rhob(k) * rhob(k), zra, zrb, -vdr * rinv, &
                                              0.0_dp, 1.0_dp / (zra + zrb)) * (1.0_dp / (rhof(a) * rhob(k)))
#else
            press = pof(a) + pob(k)
            visc = laminar_coef(4.0_dp * prm%nu0, dxab * gx + dzab * gz, dinv)
            sx = sx + scale * visc * duab
            sz = sz + scale * visc * dwab
#endif
#ifdef TENSILE
            press = press + tensile(tnf(a) + tnb(k), KW(q) * winv)
#endif
            sx = sx - scale * press * gx
            sz = sz - scale * press * gz
#else
            if (dbb(k) <= 0.0_dp) then
              ! a pressure ghost of the body: the reaction of its terms in boundary_pairs.inc
              if (prm%wall_ghosts == GHOSTS_INTERPOLATED) then
                pg = pob(k)
              else
                pg = ghost_pressure(pof(a), rhof(a), prm%rho0, prm%gx, prm%gz, dxab, dzab)
              end if
              if (pg >= 0.0_dp) then
                fk = KF(sqrt(r2) * hinv)
                vdr = (uf(a) - ub(k)) * dxab + (wf(a) - wb(k)) * dzab
                mu = visc_mu(h, vdr, 1.0_dp / (r2 + prm%eta2))
#if defined(VISC_ART)
                press = ghost_press(pof(a), pg, 1.0_dp / rhof(a), prm%alpha, csf(a), mu, .true.)
#elif defined(VISC_RIE)
                pra = pof(a) * rhof(a) * rhof(a)
                zra = rhof(a) * csf(a)
                rinv = 1.0_dp / max(sqrt(r2), RIEMANN_RMIN * h)
                press = 2.0_dp * riemann_pressure(pra, pg, zra, zra, -vdr * rinv, 0.0_dp, 0.5_dp / zra) &
                        * (1.0_dp / rhof(a)) * (1.0_dp / rhof(a))
#else
                press = ghost_press(pof(a), pg, 1.0_dp / rhof(a), prm%alpha, csf(a), mu, .false.)
#endif
                sx = sx - scale * press * fk * dxab
                sz = sz - scale * press * fk * dzab
              end if
              cycle
            end if
            psi = dxab * nxb(k) + dzab * nzb(k)
            xi = dxab * txb(k) + dzab * tzb(k)
            uperp = (uf(a) - ub(k)) * nxb(k) + (wf(a) - wb(k)) * nzb(k)
            fm = repulsive_magnitude(psi, xi, dbb(k), zf(a) - prm%swl_z, uperp, csf(a), h, prm%swl_depth, &
                                     prm%c0, prm%kperp, prm%mk_coef, prm%mk_reach, prm%mk_scaled)
            fk = wall_friction_weight(KF(sqrt(r2) * hinv), dbb(k), r2, prm%eta2)
            sx = sx + fm * nxb(k) + wscale * fk * (uf(a) - ub(k))
            sz = sz + fm * nzb(k) + wscale * fk * (wf(a) - wb(k))
#endif
          end do
        end do
      end if
      fbx(i) = -prm%mass * sx
      fbz(i) = -prm%mass * sz
    end do
    !$omp end parallel do
  end subroutine BFORCE_NAME
