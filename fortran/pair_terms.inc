! The terms of one particle pair, each written once (docs/equations.md): the symmetric
! fluid sweep (pair_sym.inc), the gathering and boundary loops (pair_rates.inc,
! boundary_pairs.inc) and the force on a body's particles (body_force.inc) all call
! these, so the fluid and a body exchange the same expression. Included by the
! interactions module, so that the loops inline them and still vectorise. The loops pass
! reciprocals, not denominators: the symmetric sweep gets 1/(r^2 + eta^2) and
! 1/(rho_a + rho_b) from one division.

  !> mu_ab = h v_ab.r_ab / (r_ab^2 + eta^2), with rinv2 = 1/(r^2 + eta^2)
  elemental real(dp) function visc_mu(h, vdr, rinv2) result(mu)
    real(dp), intent(in) :: h, vdr, rinv2
    mu = h * vdr * rinv2
  end function visc_mu

  !> Monaghan's artificial viscosity Pi_ab = -alpha c_ab mu_ab / rho_ab where the particles
  !> approach (v.r < 0), else 0; with csum = c_a + c_b and rsinv = 1/(rho_a + rho_b) the
  !> means' factors 1/2 cancel. mu has the sign of v.r and alpha >= 0 (validated), so the
  !> switch is a max with 0: no branch for the compiler to turn into masked loads
  elemental real(dp) function art_visc(alpha, csum, mu, rsinv) result(pi_ab)
    real(dp), intent(in) :: alpha, csum, mu, rsinv
    pi_ab = max(0.0_dp, -alpha * csum * mu * rsinv)
  end function art_visc

  !> Morris's laminar viscosity coefficient 4 nu0 (r.grad W) / ((rho_a + rho_b)(r^2 + eta^2)),
  !> with dinv = 1/((rho_a + rho_b)(r^2 + eta^2)); times v_ab it is the pair's acceleration
  elemental real(dp) function laminar_coef(nu4, rdotg, dinv) result(c)
    real(dp), intent(in) :: nu4, rdotg, dinv
    c = nu4 * rdotg * dinv
  end function laminar_coef

  !> Monaghan's (2000) tensile correction to the pressure factor, (R_a + R_b) f^4 with
  !> f = W(q) / W(dx) (winvq = W(q) * 1/W(dx))
  elemental real(dp) function tensile(tnsum, winvq) result(t)
    real(dp), intent(in) :: tnsum, winvq
    real(dp) :: f2
    f2 = winvq * winvq
    t = tnsum * f2 * f2
  end function tensile

  !> The Riemann solver's star pressure between particle a (left) and b (right) along
  !> e = (r_b - r_a)/r (docs/equations.md, "Riemann solver"): the linearised solver with the
  !> low-dissipation limiter of Zhang, Hu & Adams (2017), P* = (z_a p_b + z_b p_a + z_a z_b beta du)
  !> / (z_a + z_b), z = rho c, du = U_a - U_b = -v_ab.r_ab / r, beta = min(RIEMANN_ETA max(du, 0),
  !> (c_a + c_b)/2): dissipation only where the particles approach, as the artificial viscosity's.
  !> zinv = 1/(z_a + z_b), csum = c_a + c_b (0 with a wall: no dissipation there)
  elemental real(dp) function riemann_pressure(pa, pb, za, zb, du, csum, zinv) result(ps)
    real(dp), intent(in) :: pa, pb, za, zb, du, csum, zinv
    ps = (za * pb + zb * pa + za * zb * min(RIEMANN_ETA * max(du, 0.0_dp), 0.5_dp * csum) * du) * zinv
  end function riemann_pressure

  !> The Riemann solver's density flux beyond the pair's mean velocity, 2 (vbar - v*).grad_a W:
  !> vbar - v* = (Ubar - U*) e, Ubar - U* = ((z_b - z_a) du/2 + p_b - p_a + rho0 g.r_ab) / (z_a + z_b)
  !> (the pressure difference less its hydrostatic part, hydp = rho0 g.r_ab, as in the
  !> density diffusion), e.grad_a W = -(r_ab.grad_a W) / r (rdotg = r_ab.grad_a W, rinv = 1/r)
  elemental real(dp) function riemann_flux(pa, pb, za, zb, du, hydp, rdotg, rinv, zinv) result(d)
    real(dp), intent(in) :: pa, pb, za, zb, du, hydp, rdotg, rinv, zinv
    d = -2.0_dp * (0.5_dp * (zb - za) * du + pb - pa + hydp) * zinv * rdotg * rinv
  end function riemann_flux

  !> delta-SPH density diffusion (rho_a - rho_b minus its hydrostatic part,
  !> -(rho0 |g| / c0^2) z_ab) times (r.grad W) / (r^2 + eta^2); the loops divide by the
  !> neighbour's density
  elemental real(dp) function delta_diffusion(drho, hydro, dzab, rdotg, rinv2) result(d)
    real(dp), intent(in) :: drho, hydro, dzab, rdotg, rinv2
    d = (drho + hydro * dzab) * rdotg * rinv2
  end function delta_diffusion

  !> the XSPH weight W(q) / (rho_a + rho_b) (rsinv = 1/(rho_a + rho_b))
  elemental real(dp) function xsph_weight(w, rsinv) result(wk)
    real(dp), intent(in) :: w, rsinv
    wk = w * rsinv
  end function xsph_weight

  !> A pressure ghost behind a Monaghan-Kos wall at the fluid particle's pressure extrapolated
  !> hydrostatically: p_g = p_a - rho0 g.(r_a - r_g) (p_over_rho2 = p_a / rho_a^2)
  elemental real(dp) function ghost_pressure(p_over_rho2, rho, rho0, gx, gz, dxab, dzab) result(pg)
    real(dp), intent(in) :: p_over_rho2, rho, rho0, gx, gz, dxab, dzab
    pg = p_over_rho2 * rho * rho - rho0 * (gx * dxab + gz * dzab)
  end function ghost_pressure

  !> the pressure factor of a fluid particle and its ghost (which has the particle's density):
  !> p_a/rho_a^2 + p_g/rho_a^2 (rinv = 1/rho_a), plus the artificial viscosity at the
  !> particle's own sound speed and density where they approach
  elemental real(dp) function ghost_press(p_over_rho2, pg, rinv, alpha, c, mu, with_visc) result(press)
    real(dp), intent(in) :: p_over_rho2, pg, rinv, alpha, c, mu
    logical, intent(in) :: with_visc
    press = p_over_rho2 + pg * rinv * rinv
    if (with_visc) press = press + art_visc(alpha, c, mu, rinv)
  end function ghost_press

  !> the wall friction's weight per Monaghan-Kos wall particle, f(q) db r^2 / (r^2 + eta^2)
  !> (times nu_w dx alpha_D / h^2 and v_ak it is SPHysics's visc_wall)
  elemental real(dp) function wall_friction_weight(fq, db, r2, eta2) result(wt)
    real(dp), intent(in) :: fq, db, r2, eta2
    wt = fq * db * r2 / (r2 + eta2)
  end function wall_friction_weight
