! Zeroth-order (Shepard) density filter, rho_a = sum_b m W_ab / sum_b (m/rho_b) W_ab
! over fluid neighbours (and, with DBC, boundary neighbours), b = a included.
! The common mass cancels. Instantiated with SHEPARD_NAME, KW, BC_DBC|BC_REP.
! With SHEPARD_HYDRO each rho_b is first carried hydrostatically to a's height,
! rho_b + (rho0/c0^2) g.(r_a - r_b), so that a hydrostatic density field comes back
! unchanged even where the sum is one-sided (the free surface): the plain filter
! averages the denser water below into the top layers, and their pressure then lifts
! them a little at every filter step (docs/equations.md, "Density filters").
  subroutine SHEPARD_NAME(g, prm, nact, xf, zf, rhof, cellf, cstf, xb, zb, rhob, cstb, nf, nb, rho_new)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, rhof
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, rhob
    real(dp), intent(out) :: rho_new(nf)
    integer :: a, b, row, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: dxab, dzab, q, wk, num, den, hinv, hyd, ghyd
    hinv = 1.0_dp / prm%h
    ghyd = prm%rho0 / (prm%c0 * prm%c0)
    !$omp parallel do schedule(static) default(shared) private(a, b, row, first, last, dxab, dzab, q, wk, num, den, hyd)
    do a = 1, nact
      num = 0; den = 0; hyd = 0
      call cell_ranges(g, cstf, cellf(a), first, last)
      do row = 1, STENCIL_ROWS
        do b = first(row), last(row)
          dxab = xf(a) - xf(b)
          dzab = zf(a) - zf(b)
          q = sqrt(dxab * dxab + dzab * dzab) * hinv
          wk = KW(q)
          num = num + wk
          den = den + wk / rhof(b)
#ifdef SHEPARD_HYDRO
          hyd = hyd + wk / rhof(b) * (prm%gx * dxab + prm%gz * dzab)
#endif
        end do
      end do
#ifdef BC_DBC
      call cell_ranges(g, cstb, cellf(a), first, last)
      do row = 1, STENCIL_ROWS
        do b = first(row), last(row)
          dxab = xf(a) - xb(b)
          dzab = zf(a) - zb(b)
          q = sqrt(dxab * dxab + dzab * dzab) * hinv
          wk = KW(q)
          num = num + wk
          den = den + wk / rhob(b)
#ifdef SHEPARD_HYDRO
          hyd = hyd + wk / rhob(b) * (prm%gx * dxab + prm%gz * dzab)
#endif
        end do
      end do
#endif
      rho_new(a) = (num + ghyd * hyd) / den
    end do
    !$omp end parallel do
  end subroutine SHEPARD_NAME
