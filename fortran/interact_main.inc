! Rates of every active fluid particle: acceleration (pressure, viscosity,
! boundary force, gravity), density rate, the largest |h v.r/(r^2+eta^2)| over
! its neighbours (viscous time-step limit) and, with XSPH, the XSPH correction.
! Instantiated in interactions.F90 with MAIN_NAME, KF, KW, VISC_ART|VISC_LAM,
! BC_DBC|BC_REP and optionally TENSILE, XSPH and DELTA (density diffusion,
! Molteni & Colagrossi 2009 with the hydrostatic correction of Fourtakas et al. 2019).
!
! Each fluid pair is evaluated once (Newton's third law): particle a visits the
! half stencil "after" it in the row-major cell order (the rest of its own cell
! and the two cells to its right, then the two rows above), which is half the
! candidates of the full 5x5 stencil. b's share goes to per-thread rows of work,
! summed after the loop in thread order. Static chunks of 256 particles (dealt
! round-robin) balance the free surface and the dry bed and keep the sums
! reproducible for a given thread count. Boundary neighbours are gathered as before.
! The sweep is its own routine (an orphaned omp do) so that its arrays are dummy
! arguments the compiler knows do not alias: inside the outlined parallel region the
! b-loop with its stores to work does not vectorise.
  subroutine MAIN_NAME(g, prm, nact, xf, zf, uf, wf, rhof, pof, csf, tnf, cellf, cstf, &
                       xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb, cstb, &
                       hrows, hfirst, hlast, nf, nb, l11, l12, l22, nwork, work, ax, az, drho, mumax, xsx, xsz)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, uf, wf, rhof, pof, csf, tnf
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb
    integer, intent(in) :: hrows(nf), hfirst(HALF_ROWS, nf), hlast(HALF_ROWS, nf)
    real(dp), intent(in), dimension(nf) :: l11, l12, l22  ! unused (no kernel correction here)
    integer, intent(in) :: nwork
    real(dp), intent(inout) :: work(nf, NACC, nwork)
    real(dp), intent(out), dimension(nf) :: ax, az, drho, mumax, xsx, xsz
    integer :: a, me, nteam
    real(dp) :: scale, xscale, dscale, h
    h = prm%h
    scale = prm%mass * kernel_alpha(prm%kernel, h) / (h * h)
    ! eps * m * alpha_D * 2 (the 2 turns 1/rho_ab into 2/(rho_a+rho_b))
    xscale = 2.0_dp * prm%xsph_eps * prm%mass * kernel_alpha(prm%kernel, h)
    ! 2 delta h c0 * m * alpha_D/h^2
    dscale = 2.0_dp * prm%delta * h * prm%c0 * scale
    nteam = 1

    !$omp parallel default(shared) private(a, me)
    me = 1
    !$ me = omp_get_thread_num() + 1
    !$omp single
    !$ nteam = omp_get_num_threads()
    if (nteam > nwork) error stop 'interactions: more threads than slabs of the work array'
    !$omp end single
    ! only the columns this variant fills
    work(1:nact, W_AX:W_MU, me) = 0.0_dp
#ifdef XSPH
    work(1:nact, W_XX:W_XZ, me) = 0.0_dp
#endif
#ifdef DELTA
    work(1:nact, W_DEL, me) = 0.0_dp
#endif
    call SWEEP_NAME(g, prm, nact, xf, zf, uf, wf, rhof, pof, csf, tnf, cellf, cstf, &
                    xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb, cstb, &
                    hrows, hfirst, hlast, nf, nb, work(:, W_AX, me), work(:, W_AZ, me), work(:, W_DRHO, me), work(:, W_MU, me), &
                    work(:, W_XX, me), work(:, W_XZ, me), work(:, W_DEL, me), ax, az)
    !$omp do schedule(static)
    do a = 1, nact
      ax(a) = ax(a) + scale * sum(work(a, W_AX, 1:nteam))
      az(a) = az(a) + scale * sum(work(a, W_AZ, 1:nteam))
#ifdef DELTA
      drho(a) = scale * sum(work(a, W_DRHO, 1:nteam)) + dscale * sum(work(a, W_DEL, 1:nteam))
#else
      drho(a) = scale * sum(work(a, W_DRHO, 1:nteam))
#endif
      mumax(a) = maxval(work(a, W_MU, 1:nteam))
#ifdef XSPH
      xsx(a) = xscale * sum(work(a, W_XX, 1:nteam))
      xsz(a) = xscale * sum(work(a, W_XZ, 1:nteam))
#else
      xsx(a) = 0.0_dp
      xsz(a) = 0.0_dp
#endif
    end do
    !$omp end do
    !$omp end parallel
  end subroutine MAIN_NAME

  !> This thread's share of the pair sweep (called inside the parallel region):
  !> its b-contributions go to the b* columns (its slab of work), the boundary-only terms and gravity to ax, az.
  subroutine SWEEP_NAME(g, prm, nact, xf, zf, uf, wf, rhof, pof, csf, tnf, cellf, cstf, &
                        xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb, cstb, &
                        hrows, hfirst, hlast, nf, nb, bax, baz, bdrho, bmu, bxx, bxz, bdel, ax, az)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, uf, wf, rhof, pof, csf, tnf
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb
    integer, intent(in) :: hrows(nf), hfirst(HALF_ROWS, nf), hlast(HALF_ROWS, nf)
    real(dp), intent(inout), dimension(nf) :: bax, baz, bdrho, bmu, bxx, bxz, bdel
    real(dp), intent(inout), dimension(nf) :: ax, az
    integer :: a, b, row, nrows, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: xa, za, ua, wa, rhoa, poa, ca, tna, rinva
    real(dp) :: dxab, dzab, r2, q, fk, gx, gz, duab, dwab, vdr, mu, mq, press, visc, wq, wk, cont, tx, tz, dd
    real(dp) :: rsum, r2e, dinv, rinv2, rsinv
    real(dp) :: sax, saz, svx, svz, sdrho, smu, sfx, sfz, sxx, sxz, sdel, swx, swz
    real(dp) :: h, hinv, eta2, alpha, nu4, winv, hydro, wscale, psi, xi, uperp, fm
    h = prm%h
    hinv = 1.0_dp / h
    eta2 = prm%eta2
    alpha = prm%alpha
    nu4 = 4.0_dp * prm%nu0
    winv = 1.0_dp / KW(prm%dx / h)
    ! hydro = rho0 |g| / c0^2
    hydro = prm%rho0 * hypot(prm%gx, prm%gz) / (prm%c0 * prm%c0)
    ! repulsive walls: nu_w * dx * alpha_D/h^2 (db is applied per wall particle)
    wscale = prm%wall_visc * prm%dx * kernel_alpha(prm%kernel, h) / (h * h)
    ! unused in some instantiations; keeps them free of warnings
    visc = 0.0_dp; wq = winv; wk = 0.0_dp; gx = 0.0_dp; gz = 0.0_dp; psi = 0.0_dp; xi = 0.0_dp; uperp = 0.0_dp
    fm = 0.0_dp; dd = 0.0_dp; rinva = 0.0_dp; svx = 0.0_dp; svz = 0.0_dp

    !$omp do schedule(static, 256)
    do a = 1, nact
      xa = xf(a); za = zf(a); ua = uf(a); wa = wf(a)
      rhoa = rhof(a); poa = pof(a); ca = csf(a); tna = tnf(a)
      rinva = 1.0_dp / rhoa
      sax = 0; saz = 0; svx = 0; svz = 0; sdrho = 0; smu = 0; sfx = 0; sfz = 0; sxx = 0; sxz = 0; sdel = 0
      swx = 0; swz = 0
      ! the half stencil (later particles of the own row, then the rows above), worked
      ! out once per step by half_stencils
      do row = 1, hrows(a)
        first(row) = hfirst(row, a)
        last(row) = hlast(row, a)
#include "pair_sym.inc"
      end do
#include "boundary_pairs.inc"
      bax(a) = bax(a) + (sax + svx)
      baz(a) = baz(a) + (saz + svz)
      bdrho(a) = bdrho(a) + sdrho
      bmu(a) = max(bmu(a), smu)
#ifdef DELTA
      bdel(a) = bdel(a) + sdel
#endif
#ifdef XSPH
      bxx(a) = bxx(a) + sxx
      bxz(a) = bxz(a) + sxz
#endif
#ifdef BC_DBC
      ax(a) = sfx + prm%gx
      az(a) = sfz + prm%gz
#else
      ax(a) = sfx + prm%gx + wscale * swx
      az(a) = sfz + prm%gz + wscale * swz
#endif
    end do
    !$omp end do
  end subroutine SWEEP_NAME
