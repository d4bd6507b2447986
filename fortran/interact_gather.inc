! Dynamic chunks of 256 particles balance the threads where neighbour counts vary
! (free surface, dry bed): 1.90x on two threads at 1M particles against 1.79x static.
! The gathering form of the pair loop: each particle sums over its whole stencil, so
! each pair is evaluated twice. Used where the pair terms are not antisymmetric (kernel
! gradient correction); interact_main.inc has the symmetric form.
! Rates of every active fluid particle: acceleration (pressure, viscosity,
! boundary force, gravity), density rate, the largest |h v.r/(r^2+eta^2)| over
! its neighbours (viscous time-step limit) and, with XSPH, the XSPH correction.
! Instantiated in interactions.F90 with MAIN_NAME, KF, KW, VISC_ART|VISC_LAM|VISC_RIE,
! BC_DBC|BC_REP and optionally TENSILE, XSPH and DELTA (density diffusion,
! Molteni & Colagrossi 2009 with the hydrostatic correction of Fourtakas et al. 2019)
! and KGC (kernel gradient correction, with the matrices in l11/l12/l22).
  subroutine MAIN_NAME(MAIN_DUMMIES)
#include "rates_dummies.inc"
    integer :: a, b, row, nrows, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: xa, za, ua, wa, rhoa, poa, ca, tna
    real(dp) :: dxab, dzab, r2, q, fk, gx, gz, duab, dwab, vdr, mu, press, visc, wk, l11a, l12a, l22a, pg, rinva
    real(dp) :: rinv2, rsinv, rsum, r2e, dinv, pra, zra, prb, zrb, rinv, rpinv, zinv, du, rgx, rgz, dd
    real(dp) :: sax, saz, svx, svz, sdrho, smu, sfx, sfz, sxx, sxz, sdel, swx, swz
    real(dp) :: h, hinv, eta2, alpha, nu4, winv, scale, xscale, dscale, hydro, wscale, psi, xi, uperp, fm
    h = prm%h
    hinv = 1.0_dp / h
    eta2 = prm%eta2
    alpha = prm%alpha
    nu4 = 4.0_dp * prm%nu0
    winv = 1.0_dp / KW(prm%dx / h)
    scale = prm%mass * kernel_alpha(prm%kernel, h) * prm%grad_scale / (h * h)
    ! eps * m * alpha_D * 2 (the 2 turns 1/rho_ab into 2/(rho_a+rho_b))
    xscale = 2.0_dp * prm%xsph_eps * prm%mass * kernel_alpha(prm%kernel, h)
    ! 2 delta h c0 * m * alpha_D/h^2; hydro = rho0 |g| / c0^2
    dscale = 2.0_dp * prm%delta * h * prm%c0 * scale
    hydro = prm%rho0 * hypot(prm%gx, prm%gz) / (prm%c0 * prm%c0)
    ! repulsive walls: nu_w * dx * alpha_D/h^2 (db is applied per wall particle)
    wscale = prm%wall_visc * prm%dx * kernel_alpha(prm%kernel, h) * prm%grad_scale / (h * h)
    ! unused in some instantiations; keeps them free of warnings
    visc = 0.0_dp; wk = 0.0_dp; gx = 0.0_dp; gz = 0.0_dp; psi = 0.0_dp; xi = 0.0_dp; uperp = 0.0_dp; fm = 0.0_dp
    rgx = prm%rho0 * prm%gx
    rgz = prm%rho0 * prm%gz
    pra = 0.0_dp; zra = 0.0_dp; prb = 0.0_dp; zrb = 0.0_dp; rinv = 0.0_dp; rpinv = 0.0_dp; zinv = 0.0_dp; du = 0.0_dp
    dd = 0.0_dp

    !$omp parallel do schedule(dynamic, 256) default(shared) &
    !$omp private(a, b, row, nrows, first, last, xa, za, ua, wa, rhoa, poa, ca, tna, dxab, dzab, r2, q, fk, gx, gz, &
    !$omp         l11a, l12a, l22a, &
    !$omp         duab, dwab, vdr, mu, press, visc, wk, sax, saz, svx, svz, sdrho, smu, sfx, sfz, sxx, sxz, sdel, swx, swz, &
    !$omp         psi, xi, uperp, fm, pg, rinva, rinv2, rsinv, rsum, r2e, dinv, pra, zra, prb, zrb, rinv, rpinv, zinv, &
    !$omp         du, dd)
    do a = 1, nact
      xa = xf(a); za = zf(a); ua = uf(a); wa = wf(a)
      rhoa = rhof(a); poa = pof(a); ca = csf(a); tna = tnf(a); rinva = 1.0_dp / rhoa
      pra = poa * rhoa * rhoa; zra = rhoa * ca
      l11a = l11(a); l12a = l12(a); l22a = l22(a)
      sax = 0; saz = 0; svx = 0; svz = 0; sdrho = 0; smu = 0; sfx = 0; sfz = 0; sxx = 0; sxz = 0; sdel = 0; swx = 0; swz = 0
      call clipped_ranges(g, cstf, cellf(a), xa, za, nrows, first, last)
      do row = 1, nrows
#define PX xf
#define PZ zf
#define PU uf
#define PW wf
#define PRHO rhof
#define PPO pof
#define PCS csf
#define PTN tnf
#ifdef XSPH
#define PAIR_XSPH
#endif
#ifdef DELTA
#define PAIR_DELTA
#endif
#ifdef KGC
#define PAIR_KGC
#endif
#define PAIR_FLUID
#include "pair_rates.inc"
#undef PAIR_FLUID
#undef PAIR_XSPH
#undef PAIR_DELTA
#undef PAIR_KGC
#undef PX
#undef PZ
#undef PU
#undef PW
#undef PRHO
#undef PPO
#undef PCS
#undef PTN
      end do
#include "boundary_pairs.inc"
#ifdef BC_DBC
      ax(a) = scale * (sax + svx) + sfx + prm%gx
      az(a) = scale * (saz + svz) + sfz + prm%gz
#else
      ax(a) = scale * (sax + svx) + sfx + prm%gx + wscale * swx
      az(a) = scale * (saz + svz) + sfz + prm%gz + wscale * swz
#endif
#ifdef VISC_RIE
      drho(a) = scale * rhoa * sdrho
#else
      drho(a) = scale * sdrho + dscale * sdel
#endif
      mumax(a) = smu
      xsx(a) = xscale * sxx
      xsz(a) = xscale * sxz
    end do
    !$omp end parallel do
  end subroutine MAIN_NAME
