! Kernel gradient correction matrices (Bonet & Lok 1999): L_a = M_a^{-1},
! M_a = sum_b V_b grad_a W_ab (x) r_ba = -sum_b V_b F_ab r_ab (x) r_ab (symmetric),
! over fluid neighbours (and, with DBC, boundary neighbours). A particle with
! too few neighbours for an invertible M (det below 1/4 of a full kernel's)
! keeps L = I. Instantiated with KGC_NAME, KF, BC_DBC|BC_REP.
  subroutine KGC_NAME(g, prm, nact, xf, zf, rhof, cellf, cstf, xb, zb, rhob, cstb, nf, nb, l11, l12, l22)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, rhof
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, rhob
    real(dp), intent(out), dimension(nf) :: l11, l12, l22
    integer :: a, b, row, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: dxab, dzab, q, fv, m11, m12, m22, det, hinv, scale
    hinv = 1.0_dp / prm%h
    scale = -prm%mass * kernel_alpha(prm%kernel, prm%h) * prm%grad_scale / (prm%h * prm%h)
    !$omp parallel do schedule(static) default(shared) &
    !$omp private(a, b, row, first, last, dxab, dzab, q, fv, m11, m12, m22, det)
    do a = 1, nact
      m11 = 0; m12 = 0; m22 = 0
      call cell_ranges(g, cstf, cellf(a), first, last)
      do row = 1, STENCIL_ROWS
        do b = first(row), last(row)
          dxab = xf(a) - xf(b)
          dzab = zf(a) - zf(b)
          q = sqrt(dxab * dxab + dzab * dzab) * hinv
          fv = KF(q) / rhof(b)
          m11 = m11 + fv * dxab * dxab
          m12 = m12 + fv * dxab * dzab
          m22 = m22 + fv * dzab * dzab
        end do
      end do
#ifdef BC_DBC
      call cell_ranges(g, cstb, cellf(a), first, last)
      do row = 1, STENCIL_ROWS
        do b = first(row), last(row)
          dxab = xf(a) - xb(b)
          dzab = zf(a) - zb(b)
          q = sqrt(dxab * dxab + dzab * dzab) * hinv
          fv = KF(q) / rhob(b)
          m11 = m11 + fv * dxab * dxab
          m12 = m12 + fv * dxab * dzab
          m22 = m22 + fv * dzab * dzab
        end do
      end do
#endif
      m11 = scale * m11; m12 = scale * m12; m22 = scale * m22
      det = m11 * m22 - m12 * m12
      if (det > 0.25_dp) then
        l11(a) = m22 / det
        l12(a) = -m12 / det
        l22(a) = m11 / det
      else
        l11(a) = 1; l12(a) = 0; l22(a) = 1
      end if
    end do
    !$omp end parallel do
  end subroutine KGC_NAME
