! DBC: density rate of boundary particles from their fluid neighbours only
! (boundary-boundary pairs are skipped, as in DualSPHysics). Instantiated per
! kernel with BCONT_NAME and KF.
  subroutine BCONT_NAME(g, prm, nb, xb, zb, ub, wb, cellb, xf, zf, uf, wf, cstf, nf, drhob)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nb, nf
    real(dp), intent(in), dimension(nb) :: xb, zb, ub, wb
    integer, intent(in) :: cellb(nb), cstf(0:g%ncell + 1)
    real(dp), intent(in), dimension(nf) :: xf, zf, uf, wf
    real(dp), intent(out) :: drhob(nb)
    integer :: a, b, row, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: dxab, dzab, r2, q, s, hinv, scale
    hinv = 1.0_dp / prm%h
    scale = prm%mass * kernel_alpha(prm%kernel, prm%h) * prm%grad_scale / (prm%h * prm%h)
    !$omp parallel do schedule(static) default(shared) private(a, b, row, first, last, dxab, dzab, r2, q, s)
    do a = 1, nb
      s = 0
      if (cellb(a) < g%ncell) then
        call cell_ranges(g, cstf, cellb(a), first, last)
        do row = 1, STENCIL_ROWS
          do b = first(row), last(row)
            dxab = xb(a) - xf(b)
            dzab = zb(a) - zf(b)
            r2 = dxab * dxab + dzab * dzab
            q = sqrt(r2) * hinv
            s = s + ((ub(a) - uf(b)) * dxab + (wb(a) - wf(b)) * dzab) * KF(q)
          end do
        end do
      end if
      drhob(a) = scale * s
    end do
    !$omp end parallel do
  end subroutine BCONT_NAME
