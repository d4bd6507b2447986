! Rates of every active fluid particle: acceleration (pressure, viscosity,
! boundary force, gravity), density rate, the largest |h v.r/(r^2+eta^2)| over
! its neighbours (viscous time-step limit) and, with XSPH, the XSPH correction.
! Instantiated in interactions.F90 with MAIN_NAME, KF, KW, VISC_ART|VISC_LAM|VISC_RIE,
! BC_DBC|BC_REP and optionally TENSILE, XSPH and DELTA (density diffusion,
! Molteni & Colagrossi 2009 with the hydrostatic correction of Fourtakas et al. 2019).
!
! Each fluid pair is evaluated once (Newton's third law): particle a visits the
! half stencil "after" it in the row-major cell order (the rest of its own cell and
! the columns to its right, then the rows above, each row trimmed to the disc; see
! cells.f90), half the candidates of the full stencil. b's share goes to per-thread
! columns of work, summed after the sweep in thread order. Each thread takes one
! contiguous run of particles of about equal cost (candidate pairs counted from the
! half stencils): balanced across the free surface and the dry bed, and a function of
! the state alone, so the sums are reproducible for a given thread count. Boundary
! neighbours are gathered as before.
! The sweep is its own routine so that its arrays are dummy arguments the compiler
! knows do not alias: inside the outlined parallel region the b-loop with its stores
! to work does not vectorise.
  subroutine MAIN_NAME(MAIN_DUMMIES)
#include "rates_dummies.inc"
    integer :: a, me, nteam, k, t, row, a0, a1, cost, tp, bsz, nblk
    integer :: alo(nwork), ahi(nwork), atop(nwork), bfirst(STENCIL_ROWS), blast(STENCIL_ROWS)
    integer, allocatable :: bcost(:), btop(:)
    real(dp) :: scale, xscale, dscale, h, acc, tgt, sx, sz, sd, sm, s1, s2, s3
    h = prm%h
    scale = prm%mass * kernel_alpha(prm%kernel, h) * prm%grad_scale / (h * h)
    ! eps * m * alpha_D * 2 (the 2 turns 1/rho_ab into 2/(rho_a+rho_b))
    xscale = 2.0_dp * prm%xsph_eps * prm%mass * kernel_alpha(prm%kernel, h)
    ! 2 delta h c0 * m * alpha_D/h^2
    dscale = 2.0_dp * prm%delta * h * prm%c0 * scale
    nteam = 1
    ! blocks of particles for the cost-balanced split below
    bsz = max(1, (nact + MAX_BLOCKS - 1) / MAX_BLOCKS)
    nblk = (nact + bsz - 1) / bsz
    allocate (bcost(max(nblk, 1)), btop(max(nblk, 1)))

    !$omp parallel default(shared) private(a, me, k, t, row, a0, a1, cost, tp, bfirst, blast, sx, sz, sd, sm, s1, s2, s3)
    me = 1
    !$ me = omp_get_thread_num() + 1
    !$omp single
    !$ nteam = omp_get_num_threads()
    if (nteam > nwork) error stop 'interactions: more threads than slabs of the work array'
    !$omp end single
    ! one thread takes every particle; more share them by cost
    if (nteam == 1) then
      !$omp single
      alo(1) = 1
      ahi(1) = nact
      ! the sweep writes a's own row for every a, and b > a only up to nact
      atop(1) = nact
      !$omp end single
    else
      ! the cost of each block: its candidate pairs (half stencils and boundary) plus a fixed
      ! per-particle share, and the highest index its particles write to
      !$omp do schedule(static)
      do k = 1, nblk
        a0 = (k - 1) * bsz + 1
        a1 = min(nact, k * bsz)
        cost = PARTICLE_COST * (a1 - a0 + 1)
        tp = a1
        do a = a0, a1
          do row = 1, hrows(a)
            cost = cost + max(0, hlast(row, a) - hfirst(row, a) + 1)
            tp = max(tp, hlast(row, a))
          end do
          ! the boundary candidates too: the rows next to a wall carry most of them
          call cell_ranges(g, cstb, cellf(a), bfirst, blast)
          do row = 1, STENCIL_ROWS
            cost = cost + max(0, blast(row) - bfirst(row) + 1)
          end do
        end do
        bcost(k) = cost
        btop(k) = tp
      end do
      !$omp end do
      ! one contiguous run of blocks per thread, of about equal cost: balanced like dynamic
      ! scheduling, but a function of the state alone, so the sums are reproducible
      !$omp single
      tgt = real(sum(bcost(1:nblk)), dp) / nteam
      k = 1
      acc = 0
      do t = 1, nteam
        alo(t) = (k - 1) * bsz + 1
        atop(t) = 0
        do while (k <= nblk)
          if (t < nteam .and. acc + 0.5_dp * bcost(k) > t * tgt) exit
          acc = acc + bcost(k)
          atop(t) = max(atop(t), btop(k))
          k = k + 1
        end do
        ahi(t) = min(nact, (k - 1) * bsz)
      end do
      !$omp end single
    end if
    ! only the rows this thread writes, only the columns this variant fills
    if (atop(me) >= alo(me)) then
      work(alo(me):atop(me), W_AX:W_MU, me) = 0.0_dp
#ifdef XSPH
      work(alo(me):atop(me), W_XX:W_XZ, me) = 0.0_dp
#endif
#ifdef DELTA
      work(alo(me):atop(me), W_DEL, me) = 0.0_dp
#endif
    end if
    call SWEEP_NAME(g, prm, alo(me), ahi(me), xf, zf, uf, wf, rhof, pof, csf, tnf, cellf, cstf, &
                    xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb, cstb, &
                    hrows, hfirst, hlast, nf, nb, work(:, W_AX, me), work(:, W_AZ, me), work(:, W_DRHO, me), &
                    work(:, W_MU, me), work(:, W_XX, me), work(:, W_XZ, me), work(:, W_DEL, me), ax, az)
    !$omp barrier
    ! a's sums over the slabs that hold it, in thread order
    !$omp do schedule(static)
    do a = 1, nact
      sx = 0; sz = 0; sd = 0; sm = 0; s1 = 0; s2 = 0; s3 = 0
      do t = 1, nteam
        if (a < alo(t) .or. a > atop(t)) cycle
        sx = sx + work(a, W_AX, t)
        sz = sz + work(a, W_AZ, t)
        sd = sd + work(a, W_DRHO, t)
        sm = max(sm, work(a, W_MU, t))
#ifdef XSPH
        s1 = s1 + work(a, W_XX, t)
        s2 = s2 + work(a, W_XZ, t)
#endif
#ifdef DELTA
        s3 = s3 + work(a, W_DEL, t)
#endif
      end do
      ax(a) = ax(a) + scale * sx
      az(a) = az(a) + scale * sz
#ifdef VISC_RIE
      ! the Riemann solver's continuity sums (v_a - v*).grad W / rho_b: times m rho_a
      drho(a) = scale * rhof(a) * sd
#else
      drho(a) = scale * sd + dscale * s3
#endif
      mumax(a) = sm
      xsx(a) = xscale * s1
      xsz(a) = xscale * s2
    end do
    !$omp end do
    !$omp end parallel
  end subroutine MAIN_NAME

  !> This thread's share of the pair sweep, particles alo..ahi (called inside the parallel region):
  !> its b-contributions go to the b* columns (its slab of work), the boundary-only terms and gravity to ax, az.
  subroutine SWEEP_NAME(g, prm, alo, ahi, xf, zf, uf, wf, rhof, pof, csf, tnf, cellf, cstf, &
                        xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb, cstb, &
                        hrows, hfirst, hlast, nf, nb, bax, baz, bdrho, bmu, bxx, bxz, bdel, ax, az)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: alo, ahi, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, uf, wf, rhof, pof, csf, tnf
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb
    integer, intent(in) :: hrows(nf), hfirst(HALF_ROWS, nf), hlast(HALF_ROWS, nf)
    real(dp), intent(inout), dimension(nf) :: bax, baz, bdrho, bmu, bxx, bxz, bdel
    real(dp), intent(inout), dimension(nf) :: ax, az
    integer :: a, b, row, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: xa, za, ua, wa, rhoa, poa, ca, tna, rinva
    real(dp) :: dxab, dzab, r2, q, fk, gx, gz, duab, dwab, vdr, mu, mq, press, visc, wk, cont, tx, tz, dd, pg
    real(dp) :: rsum, r2e, dinv, rinv2, rsinv, pra, zra, prb, zrb, rinv, rpinv, zinv, du, rgx, rgz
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
    wscale = prm%wall_visc * prm%dx * kernel_alpha(prm%kernel, h) * prm%grad_scale / (h * h)
    ! unused in some instantiations; keeps them free of warnings
    visc = 0.0_dp; wk = 0.0_dp; gx = 0.0_dp; gz = 0.0_dp; psi = 0.0_dp; xi = 0.0_dp; uperp = 0.0_dp
    fm = 0.0_dp; dd = 0.0_dp; rinva = 0.0_dp; svx = 0.0_dp; svz = 0.0_dp
    ! the Riemann solver's hydrostatic part of a pressure difference, rho0 g.r_ab
    rgx = prm%rho0 * prm%gx
    rgz = prm%rho0 * prm%gz
    pra = 0.0_dp; zra = 0.0_dp; prb = 0.0_dp; zrb = 0.0_dp; rinv = 0.0_dp; rpinv = 0.0_dp; zinv = 0.0_dp; du = 0.0_dp

    do a = alo, ahi
      xa = xf(a); za = zf(a); ua = uf(a); wa = wf(a)
      rhoa = rhof(a); poa = pof(a); ca = csf(a); tna = tnf(a)
      rinva = 1.0_dp / rhoa
      pra = poa * rhoa * rhoa
      zra = rhoa * ca
      sax = 0; saz = 0; svx = 0; svz = 0; sdrho = 0; smu = 0; sfx = 0; sfz = 0; sxx = 0; sxz = 0; sdel = 0
      swx = 0; swz = 0
      ! the half stencil (later particles of the own row, then the rows above), worked
      ! out once per step by half_stencils
      do row = 1, hrows(a)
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
  end subroutine SWEEP_NAME
