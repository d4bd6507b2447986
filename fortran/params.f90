!> Simulation parameters, passed in as two flat arrays (reals, integers) so that
!> the Python layer and the standalone program share one calling convention: the
!> slots R_* / I_* and the option codes come from the generated module `layout`
!> (python/sphflume/layout.py is the one table).
module params
  use kinds, only: dp
  use eos, only: tait_b
  use layout
  implicit none
  private
  public :: sim_params, params_from_arrays, valid_real_count, VERLET_EULER_EVERY

  ! Verlet: one Euler step in this many (and at every density-filter step and the
  ! first step of each call) couples the leapfrog's even and odd steps (DualSPHysics's
  ! VerletSteps default)
  integer, parameter :: VERLET_EULER_EVERY = 40

  type :: sim_params
    real(dp) :: h, dx, mass, rho0, c0, gamma, b, gx, gz
    real(dp) :: alpha, nu0, xsph_eps, cfl
    real(dp) :: swl_z, swl_depth, kperp, mk_coef
    real(dp) :: xmin, xmax, zmin, zmax, skin
    real(dp) :: dt_min, dt_max, eta2, delta, wall_visc
    ! Monaghan-Kos force range and depth/speed scaling (walls.f90 repulsive_magnitude)
    real(dp) :: mk_reach, mk_scaled
    ! every kernel gradient is multiplied by this (docs/equations.md, "Kernels": 1 / the
    ! first moment's size on the start lattice, or 1 for the analytic normalisation)
    real(dp) :: grad_scale
    real(dp) :: paddle_stroke, paddle_omega, paddle_ramp, hinge_x, hinge_z, damp_x0, damp_x1, damp_rate
    ! the paddle's modes, one row (amplitude [m], omega [rad/s], phase [rad]) each (paddle.f90)
    real(dp), allocatable :: paddle_modes(:, :)
    ! active absorption at the paddle (python/sphflume/waves.py absorption_coefficients)
    real(dp) :: absorb_gain, absorb_cu, absorb_cx, absorb_two_cos, absorb_gap, absorb_tau, absorb_near
    integer :: kernel, viscosity, boundary, xsph, shepard_every, max_out, kgc, paddle, absorb, filter, dbc_every, scheme, wall_ghosts
    ! prescribed body paths, one row (body index, t [s], x, z of the centre of mass [m]) per
    ! point, each body's rows in time order; a body with rows is placed on the piecewise-
    ! linear path and moves at its slope (stepper.f90 follow_paths)
    real(dp), allocatable :: path(:, :)
    ! a paddle driven by a signal: rows (t [s], X [m] at the still-water level), followed
    ! piecewise-linearly instead of the modes (stepper.f90 paddle_motion)
    real(dp), allocatable :: paddle_signal(:, :)
    ! the solid faces bodies touch (bodies.f90 contact_forces): one row (columns SEG_*) per
    ! segment of the tank's outline and of each obstacle, the solid on its right
    real(dp), allocatable :: walls(:, :)
  end type sim_params

contains

  !> rp holds the N_REAL slots, then optionally the paddle's modes as triples
  !> (amplitude, omega, phase); without them the paddle makes the regular
  !> first-order wave of the stroke and omega slots (one mode, S/2, omega, 0).
  !> Then come ip(I_SIGNAL_POINTS) paddle-signal rows of two (t, X), then
  !> ip(I_PATH_POINTS) body-path rows of four (body, t, x, z) and last
  !> ip(I_CONTACT_SEGMENTS) wall segments of N_SEGMENT_COLS (layout's SEG_*).
  pure function params_from_arrays(rp, ip) result(prm)
    real(dp), intent(in) :: rp(:)
    integer, intent(in) :: ip(N_INT)
    type(sim_params) :: prm
    integer :: nmodes, m, npath, nsig, nseg, base
    prm%h = rp(R_H)
    prm%dx = rp(R_DX)
    prm%mass = rp(R_MASS)
    prm%rho0 = rp(R_RHO0)
    prm%c0 = rp(R_C0)
    prm%gamma = rp(R_GAMMA)
    prm%b = tait_b(prm%rho0, prm%c0, prm%gamma)
    prm%gx = rp(R_GX)
    prm%gz = rp(R_GZ)
    prm%alpha = rp(R_ALPHA)
    prm%nu0 = rp(R_NU0)
    prm%xsph_eps = rp(R_XSPH_EPS)
    prm%cfl = rp(R_CFL)
    prm%swl_z = rp(R_SWL_Z)
    prm%swl_depth = rp(R_SWL_DEPTH)
    prm%kperp = rp(R_KPERP)
    prm%mk_coef = rp(R_MK_COEF)
    prm%xmin = rp(R_XMIN)
    prm%xmax = rp(R_XMAX)
    prm%zmin = rp(R_ZMIN)
    prm%zmax = rp(R_ZMAX)
    prm%skin = rp(R_SKIN)
    prm%dt_min = rp(R_DT_MIN)
    prm%dt_max = rp(R_DT_MAX)
    prm%eta2 = rp(R_ETA2) * prm%h * prm%h
    prm%delta = rp(R_DELTA)
    prm%wall_visc = rp(R_WALL_VISC)
    prm%paddle_stroke = rp(R_PADDLE_STROKE)
    prm%paddle_omega = rp(R_PADDLE_OMEGA)
    prm%paddle_ramp = rp(R_PADDLE_RAMP)
    prm%hinge_x = rp(R_HINGE_X)
    prm%hinge_z = rp(R_HINGE_Z)
    npath = max(0, ip(I_PATH_POINTS))
    nsig = max(0, ip(I_SIGNAL_POINTS))
    nseg = max(0, ip(I_CONTACT_SEGMENTS))
    nmodes = (size(rp) - N_REAL - 2 * nsig - 4 * npath - N_SEGMENT_COLS * nseg) / 3
    if (nmodes > 0) then
      allocate (prm%paddle_modes(nmodes, 3))
      do m = 1, nmodes
        prm%paddle_modes(m, :) = rp(N_REAL + 3 * m - 2:N_REAL + 3 * m)
      end do
    else
      prm%paddle_modes = reshape([0.5_dp * prm%paddle_stroke, prm%paddle_omega, 0.0_dp], [1, 3])
    end if
    allocate (prm%paddle_signal(nsig, 2))
    base = N_REAL + 3 * nmodes
    do m = 1, nsig
      prm%paddle_signal(m, :) = rp(base + 2 * m - 1:base + 2 * m)
    end do
    allocate (prm%path(npath, 4))
    base = base + 2 * nsig
    do m = 1, npath
      prm%path(m, :) = rp(base + 4 * m - 3:base + 4 * m)
    end do
    allocate (prm%walls(nseg, N_SEGMENT_COLS))
    base = base + 4 * npath
    do m = 1, nseg
      prm%walls(m, :) = rp(base + N_SEGMENT_COLS * (m - 1) + 1:base + N_SEGMENT_COLS * m)
    end do
    prm%damp_x0 = rp(R_DAMP_X0)
    prm%damp_x1 = rp(R_DAMP_X1)
    prm%damp_rate = rp(R_DAMP_RATE)
    prm%absorb_gain = rp(R_ABSORB_GAIN)
    prm%absorb_cu = rp(R_ABSORB_CU)
    prm%absorb_cx = rp(R_ABSORB_CX)
    prm%absorb_two_cos = rp(R_ABSORB_TWO_COS)
    prm%absorb_gap = rp(R_ABSORB_GAP)
    prm%absorb_tau = rp(R_ABSORB_TAU)
    prm%absorb_near = rp(R_ABSORB_NEAR)
    prm%grad_scale = rp(R_GRAD_SCALE)
    prm%kernel = ip(I_KERNEL)
    prm%viscosity = ip(I_VISC)
    prm%boundary = ip(I_BC)
    prm%xsph = ip(I_XSPH)
    prm%shepard_every = ip(I_SHEPARD)
    prm%max_out = ip(I_MAX_OUT)
    prm%paddle = ip(I_PADDLE)
    prm%absorb = ip(I_ABSORB)
    prm%filter = ip(I_FILTER)
    prm%dbc_every = max(1, ip(I_DBC_EVERY))
    prm%scheme = ip(I_SCHEME)
    ! with pressure ghosts the wall force only keeps particles from coming closer than
    ! their stand-off dx, and depends on position alone
    prm%wall_ghosts = ip(I_WALL_GHOSTS)
    prm%mk_reach = merge(prm%dx, 2.0_dp * prm%h, prm%wall_ghosts /= 0)
    prm%mk_scaled = merge(0.0_dp, 1.0_dp, prm%wall_ghosts /= 0)
    ! only the repulsive-wall loops have a corrected variant
    prm%kgc = merge(ip(I_KGC), 0, prm%boundary == BC_REPULSIVE)
  end function params_from_arrays

  !> A real-parameter array of n entries for the integer parameters ip: the N_REAL
  !> slots, whole mode triples, the ip(I_SIGNAL_POINTS) signal rows of two and the
  !> ip(I_PATH_POINTS) path rows of four and the ip(I_CONTACT_SEGMENTS) segments of N_SEGMENT_COLS.
  pure logical function valid_real_count(n, ip)
    integer, intent(in) :: n
    integer, intent(in) :: ip(:)
    integer :: rest
    valid_real_count = .false.
    if (size(ip) /= N_INT) return
    if (ip(I_PATH_POINTS) < 0 .or. ip(I_SIGNAL_POINTS) < 0 .or. ip(I_CONTACT_SEGMENTS) < 0) return
    rest = n - N_REAL - 4 * ip(I_PATH_POINTS) - 2 * ip(I_SIGNAL_POINTS) - N_SEGMENT_COLS * ip(I_CONTACT_SEGMENTS)
    valid_real_count = rest >= 0 .and. mod(rest, 3) == 0
  end function valid_real_count

end module params
