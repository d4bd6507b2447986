! Zeroth-order (Shepard) density filter, rho_a = sum_b m W_ab / sum_b (m/rho_b) W_ab
! over fluid neighbours (and, with DBC, boundary neighbours), b = a included.
! The common mass cancels. Instantiated with SHEPARD_NAME, KW, BC_DBC|BC_REP.
  subroutine SHEPARD_NAME(g, prm, nact, xf, zf, rhof, cellf, cstf, xb, zb, rhob, cstb, nf, nb, rho_new)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, rhof
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, rhob
    real(dp), intent(out) :: rho_new(nf)
    integer :: a, b, row, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: dxab, dzab, q, wk, num, den, hinv
    hinv = 1.0_dp / prm%h
    !$omp parallel do schedule(static) default(shared) private(a, b, row, first, last, dxab, dzab, q, wk, num, den)
    do a = 1, nact
      num = 0; den = 0
      call cell_ranges(g, cstf, cellf(a), first, last)
      do row = 1, STENCIL_ROWS
        do b = first(row), last(row)
          dxab = xf(a) - xf(b)
          dzab = zf(a) - zf(b)
          q = sqrt(dxab * dxab + dzab * dzab) * hinv
          wk = KW(q)
          num = num + wk
          den = den + wk / rhof(b)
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
        end do
      end do
#endif
      rho_new(a) = num / den
    end do
    !$omp end parallel do
  end subroutine SHEPARD_NAME
