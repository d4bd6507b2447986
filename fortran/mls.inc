! First-order (moving-least-squares) density filter (Colagrossi & Landrini 2003):
! rho_a = sum_b m W^MLS_ab with W^MLS_ab = (beta0 + beta1 x_ab + beta2 z_ab) W_ab and
! beta = A^-1 (1, 0, 0), A = sum_b V_b W_ab (1, x, z)(1, x, z)^T, V_b = m / rho_b, so a
! density field linear in x and z is kept exactly, at a free surface too. Distances are
! taken in units of h so that A is well scaled; the common mass cancels. Where A is
! close to singular (too few or collinear neighbours: Hadamard ratio det A / (A11 A22 A33)
! below MLS_MIN_RATIO) or the result is not positive, the Shepard value is used.
! docs/equations.md, "Density filters". Instantiated with MLS_NAME, KW, BC_DBC|BC_REP.
  subroutine MLS_NAME(g, prm, nact, xf, zf, rhof, cellf, cstf, xb, zb, rhob, cstb, nf, nb, rho_new)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, rhof
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, rhob
    real(dp), intent(out) :: rho_new(nf)
    integer :: a, b, row, first(STENCIL_ROWS), last(STENCIL_ROWS), firstb(STENCIL_ROWS), lastb(STENCIL_ROWS)
    real(dp) :: x, z, wk, v, hinv, a11, a12, a13, a22, a23, a33, c11, c12, c13, det, s0, sx, sz, den
    hinv = 1.0_dp / prm%h
    !$omp parallel do schedule(static) default(shared) &
    !$omp private(a, b, row, first, last, firstb, lastb, x, z, wk, v, a11, a12, a13, a22, a23, a33, &
    !$omp         c11, c12, c13, det, s0, sx, sz, den)
    do a = 1, nact
      a11 = 0; a12 = 0; a13 = 0; a22 = 0; a23 = 0; a33 = 0; s0 = 0; sx = 0; sz = 0
      call cell_ranges(g, cstf, cellf(a), first, last)
      do row = 1, STENCIL_ROWS
        do b = first(row), last(row)
          x = (xf(a) - xf(b)) * hinv
          z = (zf(a) - zf(b)) * hinv
          wk = KW(sqrt(x * x + z * z))
          v = wk / rhof(b)
          a11 = a11 + v; a12 = a12 + v * x; a13 = a13 + v * z
          a22 = a22 + v * x * x; a23 = a23 + v * x * z; a33 = a33 + v * z * z
          s0 = s0 + wk; sx = sx + wk * x; sz = sz + wk * z
        end do
      end do
#ifdef BC_DBC
      call cell_ranges(g, cstb, cellf(a), firstb, lastb)
      do row = 1, STENCIL_ROWS
        do b = firstb(row), lastb(row)
          x = (xf(a) - xb(b)) * hinv
          z = (zf(a) - zb(b)) * hinv
          wk = KW(sqrt(x * x + z * z))
          v = wk / rhob(b)
          a11 = a11 + v; a12 = a12 + v * x; a13 = a13 + v * z
          a22 = a22 + v * x * x; a23 = a23 + v * x * z; a33 = a33 + v * z * z
          s0 = s0 + wk; sx = sx + wk * x; sz = sz + wk * z
        end do
      end do
#endif
      ! first column of A^-1 (A symmetric): cofactors over det
      c11 = a22 * a33 - a23 * a23
      c12 = a13 * a23 - a12 * a33
      c13 = a12 * a23 - a13 * a22
      det = a11 * c11 + a12 * c12 + a13 * c13
      den = (c11 * s0 + c12 * sx + c13 * sz)
      if (det > MLS_MIN_RATIO * a11 * a22 * a33 .and. den > 0.0_dp) then
        rho_new(a) = den / det
      else
        rho_new(a) = s0 / a11
      end if
    end do
    !$omp end parallel do
  end subroutine MLS_NAME
