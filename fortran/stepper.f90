!> Symplectic time stepping with variable dt, SPHysics/DualSPHysics form
!> (docs/equations.md "Time stepping"), many steps per call.
!>
!> One step:
!>   1. sort fluid by cell at r^n; density filter (Shepard or MLS) when due;
!>   2. rates at n: a^n, drho^n, XSPH correction; dt from the Monaghan-Kos force
!>      and viscous limits of these rates;
!>   3. half step: r^{n+1/2} = r^n + dt/2 (v^n + xsph^n), v^{n+1/2} = v^n + dt/2 a^n,
!>      rho^{n+1/2} = rho^n + dt/2 drho^n;
!>   4. rates at n+1/2: a^{n+1/2}, drho^{n+1/2};
!>   5. v^{n+1} = v^n + dt a^{n+1/2}; r^{n+1} = r^{n+1/2} + dt/2 v^{n+1};
!>      rho^{n+1} = rho^n (2 - e dt)/(2 + e dt), e = -drho^{n+1/2}/rho^{n+1/2}.
!> The half-step velocity matters: evaluating the half-step continuity with v^n
!> instead makes the density/velocity coupling explicit-Euler-like, and still
!> water goes unstable at CFL 0.2.
!> The cells and half stencils of step 1 serve both neighbour loops: they reach
!> 2h + skin and dt is also limited so that no particle moves more than skin/2
!> within a step.
!>
!> time.scheme = "verlet" stops after step 2 and completes the step from the rates at n
!> alone (docs/equations.md "Time stepping"); "predictor_corrector" differs in step 5.
!>
!> Guards: a non-finite rate stops the step before the state is touched (the
!> state stays at the last good step); dt below dt_min, or more than max_out
!> particles out of the domain, stops after the last good step.
module stepper
  use kinds, only: dp
  use params, only: sim_params, params_from_arrays, VERLET_EULER_EVERY
  ! slots, columns and codes: the one table, python/sphflume/layout.py
  use layout
  use cells, only: grid_t, make_grid, sort_by_cell, permute_real, permute_int, half_stencils
  use eos, only: tait_pressure, tait_sound_speed
  use walls, only: dbc_clamp_density, interpolate_ghost_pressures
  use paddle, only: paddle_state, paddle_displacement, signal_displacement
  use records, only: line_surface
  use interactions, only: NACC, compute_rates, compute_density_filter, compute_boundary_continuity, compute_kgc, &
                          compute_body_forces
  use views, only: fluid_view, boundary_view, neighbours, rates_view, view_fluid, view_boundary, allocate_neighbours
  !$ use omp_lib, only: omp_get_max_threads
  use bodies, only: rigid_particle, sum_body_forces, body_accelerations, contact_forces, paddle_face
  implicit none
  private
  public :: advance, sort_boundary, evaluate_rates, filtered_density, place_paddle

  ! cut-off of the absorbing paddle's high-pass of its correction displacement, in units of
  ! the design frequency (absorb_update; python/sphflume/waves.py ABSORB_HIGH_PASS)
  real(dp), parameter :: absorb_high_pass = 2.0_dp

contains

  !> Reorder boundary particles by cell (boundary particles do not move here).
  !> fill(0:ncell+1) is the caller's scratch for the sort.
  !> extra (optional) is a per-particle array reordered with them.
  subroutine sort_boundary(g, nb, bs, bid, cellb, cstb, fill, extra)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: nb
    real(dp), intent(inout) :: bs(nb, N_BOUNDARY_COLS)
    integer, intent(inout) :: bid(nb)
    integer, intent(out) :: cellb(nb), cstb(0:g%ncell + 1)
    integer, intent(inout) :: fill(0:g%ncell + 1)
    real(dp), intent(inout), optional :: extra(nb)
    integer, allocatable :: order(:), ucell(:)
    real(dp), allocatable :: scratch(:)
    integer :: k
    allocate (order(nb), scratch(nb), ucell(nb))
    call sort_by_cell(g, nb, bs(:, BX), bs(:, BZ), cellb, cstb, order, fill, ucell)
    do k = 1, N_BOUNDARY_COLS
      call permute_real(nb, order, bs(:, k), scratch)
    end do
    call permute_int(nb, order, bid)
    if (present(extra)) call permute_real(nb, order, extra, scratch)
  end subroutine sort_boundary

  subroutine advance(nf, fs, fid, nb, bs, bid, nbody, ys, ps, rp, ip, t, dt, step, t_end, max_steps, &
                     dtlog, nsteps, status, info)
    integer, intent(in) :: nf, nb, nbody, max_steps
    real(dp), intent(inout), target :: fs(nf, N_FLUID_COLS), bs(nb, N_BOUNDARY_COLS)
    real(dp), intent(inout) :: ys(nbody, N_BODY_COLS), ps(N_PADDLE_STATE)
    integer, intent(inout) :: fid(nf), bid(nb)
    real(dp), intent(in) :: rp(:)
    integer, intent(in) :: ip(N_INT)
    real(dp), intent(inout) :: t, dt
    integer, intent(inout) :: step
    real(dp), intent(in) :: t_end
    real(dp), intent(out) :: dtlog(max_steps), info(N_INFO)
    integer, intent(out) :: nsteps, status

    type(sim_params) :: prm
    type(grid_t) :: g
    real(dp), allocatable, target, dimension(:) :: xh, zh, uh, wh, rhoh, drho, xsx, xsz, ax, az, mumax, pof, csf, tnf
    real(dp), allocatable, target, dimension(:) :: rhobh, pob, csb, tnb, l11, l12, l22
    real(dp), allocatable, target :: work(:, :, :)
    real(dp), allocatable :: scratch(:), drhob(:)
    integer, allocatable :: order(:), blist(:), bowner(:)
    real(dp), allocatable :: fbx(:), fbz(:), yn(:, :), yacc(:, :)
    integer, allocatable :: sfill(:), ucell(:)
    integer :: nwork
    ! the two fluid states a step evaluates (at n and n+1/2), the walls with the densities
    ! of each, the neighbour lists of r^n that serve both, and the rates
    type(fluid_view) :: fn, fh
    type(boundary_view) :: bn, bh
    type(neighbours) :: nv
    type(rates_view) :: r
    integer :: a, k, nact, nout, nbl
    real(dp) :: half, dt_step, vmax, dt_f, dt_cv, dt_skin, decay, e
    logical :: dbc, clipped, moving, paddles, floating, absorbing, wall_update
    ! Verlet: the previous step's velocities and densities, the span they are advanced over
    logical :: verlet, euler, filtered
    real(dp), allocatable :: uprev(:), wprev(:), rhoprev(:), rhobprev(:), yuprev(:, :)
    real(dp) :: dt_prev, span, ubase, wbase, rbase
    real(dp) :: vpaddle
    ! the faces bodies touch: the case's, then the paddle's (moved at every evaluation)
    real(dp), allocatable :: contact_walls(:, :)
    real(dp) :: paddle_front_x0

    prm = params_from_arrays(rp, ip)
    g = make_grid(prm%xmin, prm%xmax, prm%zmin, prm%zmax, 2.0_dp * prm%h + prm%skin)
    dbc = prm%boundary == BC_DBC
    allocate (xh(nf), zh(nf), uh(nf), wh(nf), rhoh(nf), drho(nf), xsx(nf), xsz(nf), ax(nf), az(nf), mumax(nf), &
              pof(nf), csf(nf), tnf(nf), scratch(nf), order(nf), l11(nf), l12(nf), l22(nf))
    allocate (rhobh(nb), drhob(nb), pob(nb), csb(nb), tnb(nb))
    allocate (sfill(0:g%ncell + 1), ucell(nf))
    call allocate_neighbours(nv, g%ncell, nf, nb)
    nwork = 1
    !$ nwork = omp_get_max_threads()
    allocate (work(nf, NACC, nwork))
    fn = view_fluid(fs(:, FX), fs(:, FZ), fs(:, FU), fs(:, FW), fs(:, FRHO), pof, csf, tnf)
    fh = view_fluid(xh, zh, uh, wh, rhoh, pof, csf, tnf)
    bn = view_boundary(bs(:, BX), bs(:, BZ), bs(:, BU), bs(:, BW), bs(:, BRHO), pob, csb, tnb, &
                       bs(:, BNX), bs(:, BNZ), bs(:, BTX), bs(:, BTZ), bs(:, BDB))
    bh = bn
    bh%rho => rhobh
    r = rates_view(ax, az, drho, mumax, xsx, xsz, l11, l12, l22, work)

    info = 0
    dtlog = 0
    nsteps = 0
    status = STATUS_DONE
    paddles = prm%paddle /= PADDLE_NONE .and. any(abs(bs(:, BMOVE) - 1.0_dp) < 0.5_dp)
    floating = nbody > 0
    moving = paddles .or. floating
    absorbing = paddles .and. prm%absorb /= 0
    allocate (blist(nb), bowner(nb), fbx(nb), fbz(nb), yn(max(nbody, 1), YOM - YX + 1), yacc(max(nbody, 1), 3))
    nbl = 0
    verlet = prm%scheme == SCHEME_VERLET
    allocate (uprev(nf), wprev(nf), rhoprev(nf), rhobprev(nb), yuprev(max(nbody, 1), 3))
    uprev = 0; wprev = 0; rhoprev = 0; rhobprev = 0; yuprev = 0
    dt_prev = 0
    if (floating) then
      allocate (contact_walls(size(prm%walls, 1) + merge(1, 0, paddles), N_SEGMENT_COLS))
      contact_walls(1:size(prm%walls, 1), :) = prm%walls
      paddle_front_x0 = 0
      if (paddles) paddle_front_x0 = maxval(bs(:, BX0), mask=abs(bs(:, BMOVE) - 1.0_dp) < 0.5_dp)
    end if
    if (floating) then
      ! a degree of freedom that is fixed starts (and stays) at rest; a driven one keeps its velocity
      ys(:, YU) = merge(ys(:, YU), 0.0_dp, nint(ys(:, YSURGE)) /= DOF_FIXED)
      ys(:, YU + 1) = merge(ys(:, YU + 1), 0.0_dp, nint(ys(:, YSURGE + 1)) /= DOF_FIXED)
      ys(:, YOM) = merge(ys(:, YOM), 0.0_dp, nint(ys(:, YPITCH)) /= DOF_FIXED)
    end if
    if (floating) call follow_paths(t)
    if (moving) call place_moving(t)
    call sort_boundary(g, nb, bs, bid, nv%cellb, nv%cstb, sfill)
    if (floating) call list_body_particles
    drhob = 0
    l11 = 1; l12 = 0; l22 = 1
    vpaddle = 0

    do while (t < t_end)
      if (nsteps >= max_steps) then
        status = STATUS_MAX_STEPS
        exit
      end if

      ! 1. cells at r^n (moving boundaries placed at t and re-binned); an absorbing
      ! paddle first sets its correction velocity for this step from the surface
      if (absorbing) call absorb_update(t)
      if (moving) then
        call place_moving(t)
        call sort_boundary(g, nb, bs, bid, nv%cellb, nv%cstb, sfill, rhobprev)
        if (floating) call list_body_particles
      end if
      call sort_fluid(g, nf, fs, fid, nv, order, scratch, sfill, ucell)
      if (verlet .and. nsteps > 0) then
        call permute_real(nf, order, uprev, scratch)
        call permute_real(nf, order, wprev, scratch)
        call permute_real(nf, order, rhoprev, scratch)
      end if
      nact = nv%nact
      nout = nf - nact
      info(INFO_NOUT) = nout
      info(INFO_NACT) = nact
      if (nout > prm%max_out) then
        status = STATUS_LOST
        call report_first_out(nf, nact, fs, fid, t, info)
        exit
      end if

      filtered = prm%shepard_every > 0 .and. step > 0 .and. mod(step, max(prm%shepard_every, 1)) == 0
      if (filtered) then
        call compute_density_filter(g, prm, fn, bn, nv, rhoh)
        fs(1:nact, FRHO) = rhoh(1:nact)
        info(INFO_SHEPARD) = info(INFO_SHEPARD) + 1
      end if

      ! 2. rates at n; DBC wall densities advance on every dbc_every-th step only (Hughes &
      ! Graham 2010, SPHysics's ndt_DBCPerform), else they stay as they are
      wall_update = dbc .and. mod(step, prm%dbc_every) == 0
      call state_rates(g, prm, .true., wall_update, fn, bn, nv, r, drhob)
      if (first_nonfinite(nact, ax, az, drho) > 0) then
        call report_nonfinite(first_nonfinite(nact, ax, az, drho))
        exit
      end if
      if (floating) call body_forces(fn, bn)

      ! dt from the rates at n, the skin limit, the cap, and the end of this call
      dt_f = huge(1.0_dp)
      dt_cv = huge(1.0_dp)
      vmax = 0
      !$omp parallel do schedule(static) reduction(min:dt_f, dt_cv) reduction(max:vmax)
      do a = 1, nact
        dt_f = min(dt_f, sqrt(prm%h / max(hypot(ax(a), az(a)), tiny(1.0_dp))))
        dt_cv = min(dt_cv, prm%h / (csf(a) + mumax(a)))
        vmax = max(vmax, hypot(fs(a, FU) + xsx(a), fs(a, FW) + xsz(a)), hypot(fs(a, FU), fs(a, FW)))
      end do
      info(INFO_DT_F) = dt_f
      info(INFO_DT_CV) = dt_cv
      info(INFO_VMAX) = vmax
      dt = prm%cfl * min(dt_f, dt_cv)
      info(INFO_DT_NEXT) = dt
      ! positions move about vmax*dt per step; keep that inside half the skin
      dt_skin = 0.5_dp * prm%skin / max(max(vmax, vpaddle) + 0.5_dp * dt * hypot(prm%gx, prm%gz), tiny(1.0_dp))
      info(INFO_DT_SKIN) = dt_skin
      if (min(dt, dt_skin) < prm%dt_min .and. nact > 0) then
        status = STATUS_DT_COLLAPSE
        info(INFO_BAD_T) = t
        exit
      end if
      dt_step = min(dt, dt_skin)
      if (prm%dt_max > 0.0_dp) dt_step = min(dt_step, prm%dt_max)
      clipped = t + dt_step >= t_end
      if (clipped) dt_step = t_end - t
      half = 0.5_dp * dt_step

      if (verlet) then
        ! Verlet (docs/equations.md): r^{n+1} = r^n + dt (v^n + xsph^n) + dt^2/2 a^n,
        ! v^{n+1} = v^{n-1} + (dt^{n-1} + dt) a^n, likewise rho; an Euler step
        ! (v^{n+1} = v^n + dt a^n) in every VERLET_EULER_EVERY, at a filter step (the
        ! filtered density is rho^n; rho^{n-1} is not) and at the first step of a call
        euler = nsteps == 0 .or. filtered .or. mod(step, VERLET_EULER_EVERY) == 0
        span = merge(dt_step, dt_prev + dt_step, euler)
        !$omp parallel do schedule(static) private(ubase, wbase, rbase)
        do a = 1, nact
          fs(a, FX) = fs(a, FX) + dt_step * (fs(a, FU) + xsx(a)) + half * dt_step * ax(a)
          fs(a, FZ) = fs(a, FZ) + dt_step * (fs(a, FW) + xsz(a)) + half * dt_step * az(a)
          ubase = merge(fs(a, FU), uprev(a), euler)
          wbase = merge(fs(a, FW), wprev(a), euler)
          rbase = merge(fs(a, FRHO), rhoprev(a), euler)
          uprev(a) = fs(a, FU)
          wprev(a) = fs(a, FW)
          rhoprev(a) = fs(a, FRHO)
          fs(a, FU) = ubase + span * ax(a)
          fs(a, FW) = wbase + span * az(a)
          fs(a, FRHO) = rbase + span * drho(a)
        end do
        if (wall_update) then
          ! walls updated only every dbc_every-th step take an Euler step when they are
          if (euler .or. prm%dbc_every > 1) rhobprev = bs(:, BRHO)
          do k = 1, nb
            rbase = rhobprev(k)
            rhobprev(k) = bs(k, BRHO)
            bs(k, BRHO) = dbc_clamp_density(rbase + merge(dt_step, span, prm%dbc_every > 1) * drhob(k), &
                                            prm%rho0)
          end do
        end if
        if (floating) then
          ys(:, YX:YTH) = ys(:, YX:YTH) + dt_step * ys(:, YU:YOM) + half * dt_step * yacc(1:nbody, :)
          if (euler) yuprev(1:nbody, :) = ys(:, YU:YOM)
          yn(1:nbody, :) = ys(:, YX:YOM)
          ys(:, YU:YOM) = yuprev(1:nbody, :) + span * yacc(1:nbody, :)
          yuprev(1:nbody, :) = yn(1:nbody, YU - YX + 1:)
        end if
        dt_prev = dt_step
      else

      ! 3. half step
      !$omp parallel do schedule(static)
      do a = 1, nact
        xh(a) = fs(a, FX) + half * (fs(a, FU) + xsx(a))
        zh(a) = fs(a, FZ) + half * (fs(a, FW) + xsz(a))
        uh(a) = fs(a, FU) + half * ax(a)
        wh(a) = fs(a, FW) + half * az(a)
        rhoh(a) = fs(a, FRHO) + half * drho(a)
      end do
      ! the boundary cells of step 1 stay valid: the skin limit covers the paddle and body speeds
      if (floating) then
        yn = ys(:, YX:YOM)
        ys(:, YX:YTH) = ys(:, YX:YTH) + half * ys(:, YU:YOM)
        ys(:, YU:YOM) = ys(:, YU:YOM) + half * yacc(1:nbody, :)
        call follow_paths(t + half)
      end if
      if (moving) call place_moving(t + half, ps(PS_XC) + half * ps(PS_UC))
      if (wall_update) then
        do k = 1, nb
          rhobh(k) = dbc_clamp_density(bs(k, BRHO) + half * drhob(k), prm%rho0)
        end do
      else
        rhobh = bs(:, BRHO)
      end if

      ! 4. rates at n+1/2 (the predictor-corrector moves particles with the XSPH velocity of n+1/2)
      call state_rates(g, prm, prm%scheme == SCHEME_PC, wall_update, fh, bh, nv, r, drhob)
      if (first_nonfinite(nact, ax, az, drho) > 0) then
        if (floating) ys(:, YX:YOM) = yn
        call report_nonfinite(first_nonfinite(nact, ax, az, drho))
        exit
      end if
      if (floating) call body_forces(fh, bh)

      ! 5. complete the step
      if (prm%scheme == SCHEME_PC) then
        ! predictor-corrector (Monaghan 1989, SPHysics's default): every quantity advanced by
        ! dt with its rate at n+1/2, positions with the predicted velocity plus XSPH at n+1/2
        !$omp parallel do schedule(static)
        do a = 1, nact
          fs(a, FX) = fs(a, FX) + dt_step * (uh(a) + xsx(a))
          fs(a, FZ) = fs(a, FZ) + dt_step * (wh(a) + xsz(a))
          fs(a, FU) = fs(a, FU) + dt_step * ax(a)
          fs(a, FW) = fs(a, FW) + dt_step * az(a)
          fs(a, FRHO) = fs(a, FRHO) + dt_step * drho(a)
        end do
        if (wall_update) then
          do k = 1, nb
            bs(k, BRHO) = dbc_clamp_density(bs(k, BRHO) + dt_step * drhob(k), prm%rho0)
          end do
        end if
      else
        !$omp parallel do schedule(static) private(e)
        do a = 1, nact
          fs(a, FU) = fs(a, FU) + dt_step * ax(a)
          fs(a, FW) = fs(a, FW) + dt_step * az(a)
          fs(a, FX) = xh(a) + half * fs(a, FU)
          fs(a, FZ) = zh(a) + half * fs(a, FW)
          e = -drho(a) / rhoh(a)
          fs(a, FRHO) = fs(a, FRHO) * (2.0_dp - e * dt_step) / (2.0_dp + e * dt_step)
        end do
      end if
      if (wall_update .and. prm%scheme /= SCHEME_PC) then
        do k = 1, nb
          e = -drhob(k) / rhobh(k)
          bs(k, BRHO) = dbc_clamp_density(bs(k, BRHO) * (2.0_dp - e * dt_step) / (2.0_dp + e * dt_step), &
                                          prm%rho0)
        end do
      end if

      if (floating) then
        ys(:, YU:YOM) = yn(:, YU - YX + 1:) + dt_step * yacc(1:nbody, :)
        ys(:, YX:YTH) = ys(:, YX:YTH) + half * ys(:, YU:YOM)
      end if
      end if

      if (prm%damp_rate > 0.0_dp) then
        call damp_velocities(prm, nact, fs(:, FX), fs(:, FU), fs(:, FW), dt_step)
        ! Verlet's other velocity level (v^n, the base of v^{n+2}) is relaxed too: each
        ! leapfrog chain then feels the zone at every step of its 2 dt, not at every other
        ! one (before session 30 the zone damped at half its rate with Verlet)
        if (verlet) call damp_velocities(prm, nact, fs(:, FX), uprev, wprev, dt_step)
      end if

      if (absorbing) then
        ! the correction's displacement and its high-pass (cut-off absorb_high_pass w,
        ! integrated exactly over the step: stable at any dt)
        decay = exp(-absorb_high_pass * prm%paddle_omega * dt_step)
        ps(PS_XC_HP) = ps(PS_XC_HP) * decay + ps(PS_UC) * (1.0_dp - decay) / (absorb_high_pass * prm%paddle_omega)
        ps(PS_XC) = ps(PS_XC) + dt_step * ps(PS_UC)
      end if
      t = merge(t_end, t + dt_step, clipped)
      if (floating) call follow_paths(t)
      step = step + 1
      nsteps = nsteps + 1
      dtlog(nsteps) = dt_step
    end do
    ! leave moving boundaries where they are at the returned time
    if (moving) call place_moving(t)

  contains

    !> Bodies with a prescribed path (prm%path, rows (body, t, x, z) in time order per
    !> body) are put on it at t_at: on the piecewise-linear path, moving at the slope of
    !> the segment that holds t_at; after the last point they stay there at rest. The
    !> scheme's own update in between moves them at that slope (they have no
    !> acceleration: DOF_DRIVEN), so placing them again each step only removes rounding.
    subroutine follow_paths(t_at)
      real(dp), intent(in) :: t_at
      integer :: r0, r1, k, j, np
      real(dp) :: dtk, s
      np = size(prm%path, 1)
      r0 = 1
      do while (r0 <= np)
        j = nint(prm%path(r0, 1))
        r1 = r0
        do while (r1 < np)
          if (nint(prm%path(r1 + 1, 1)) /= j) exit
          r1 = r1 + 1
        end do
        if (r1 == r0 .or. t_at >= prm%path(r1, 2)) then
          ys(j, YX) = prm%path(r1, 3)
          ys(j, YZ) = prm%path(r1, 4)
          ys(j, YU) = 0
          ys(j, YW) = 0
        else
          k = r0
          do while (k < r1 - 1)
            if (t_at < prm%path(k + 1, 2)) exit
            k = k + 1
          end do
          dtk = prm%path(k + 1, 2) - prm%path(k, 2)
          s = max(0.0_dp, t_at - prm%path(k, 2))
          ys(j, YU) = (prm%path(k + 1, 3) - prm%path(k, 3)) / dtk
          ys(j, YW) = (prm%path(k + 1, 4) - prm%path(k, 4)) / dtk
          ys(j, YX) = prm%path(k, 3) + s * ys(j, YU)
          ys(j, YZ) = prm%path(k, 4) + s * ys(j, YW)
        end if
        r0 = r1 + 1
      end do
    end subroutine follow_paths

    !> Paddle particles at t_place (with the absorbing correction xc_place, else the
    !> current one), body particles at the current body state; vpaddle gets the
    !> largest boundary speed.
    subroutine place_moving(t_place, xc_place)
      real(dp), intent(in) :: t_place
      real(dp), intent(in), optional :: xc_place
      real(dp) :: vbody, xc
      integer :: kk, j
      vpaddle = 0
      xc = ps(PS_XC)
      if (present(xc_place)) xc = xc_place
      if (paddles) call move_boundary(prm, nb, bs, t_place, xc, ps(PS_UC), vpaddle)
      if (.not. floating) return
      vbody = 0
      do kk = 1, nb
        if (bs(kk, BMOVE) > 1.5_dp) then
          j = nint(bs(kk, BMOVE)) - 1
          call rigid_particle(ys(j, YX), ys(j, YX + 1), ys(j, YTH), ys(j, YU), ys(j, YU + 1), ys(j, YOM), &
                              bs(kk, BX0), bs(kk, BZ0), bs(kk, BNX0), bs(kk, BNZ0), &
                              bs(kk, BX), bs(kk, BZ), bs(kk, BU), bs(kk, BW), bs(kk, BNX), bs(kk, BNZ))
          bs(kk, BTX) = bs(kk, BNZ)
          bs(kk, BTZ) = -bs(kk, BNX)
          vbody = max(vbody, hypot(bs(kk, BU), bs(kk, BW)))
        end if
      end do
      vpaddle = max(vpaddle, vbody)
    end subroutine place_moving

    !> Active absorption (first order, at the design frequency; docs/equations.md):
    !> the surface eta_m measured absorb_gap in front of the paddle's face at the
    !> still-water level, less what the paddle's own motion makes there (target and
    !> correction, near field included), is the incoming wave and its reflection; the
    !> correction velocity cancels that reflection. The surface's slow mean is removed
    !> first: a two-stage running mean (absorb_tau/5, two periods, each) of the surface
    !> less its design-frequency part (a running lock-in estimate), extrapolated as
    !> 2 m1 - m2 so that a rising mean level (the wave train's set-up, a reflection's
    !> standing pattern) is followed without lag: the lag of a one-stage mean walked
    !> the correction half a stroke behind (RESULTS session 16). The correction's own
    !> near field needs its displacement at the design frequency, X_c,w: from the
    !> high-passed displacement X_hp (cut-off r w, r = absorb_high_pass) corrected to be
    !> exact at w, X_c,w = (1 + r^2) X_hp - (r / w) U_c, which follows a change of the
    !> correction with a group delay of 0.13 T (the lock-in it replaced in session 32: a
    !> lag of 2 T, which let the outgoing wave swing 0.81-1.20 H while a reflection built up) and
    !> whose zero-frequency part, U_c / (r w), feeds back less than the correction itself
    !> whenever r > G c_x / (w (2 cos kd - G c_u)) (0.78 for the breakwater's flap).
    !> U_c enters X_c,w, so U_c is solved for. A pull (absorb_tau/10, one period) on the
    !> correction less its design-frequency part keeps it centred, and the correction
    !> stays within one stroke (the floor reaches that far behind the target's own half stroke).
    subroutine absorb_update(t_now)
      real(dp), intent(in) :: t_now
      real(dp) :: xt, ut, xm, eta_m, eta_hp, eta_w, xc_hp_w, lag_w, reach, rate, w, pull, den, lhs, rhs
      complex(dp) :: rot, amp
      integer, allocatable :: near(:)
      integer :: aa
      call paddle_motion(prm, t_now, xt, ut)
      xm = prm%hinge_x + xt + ps(PS_XC) + prm%absorb_gap
      near = pack([(aa, aa = 1, nf)], abs(fs(:, FX) - xm) < 2.0_dp * prm%h .and. fs(:, FX) >= prm%xmin &
                  .and. fs(:, FX) <= prm%xmax .and. fs(:, FZ) >= prm%zmin .and. fs(:, FZ) <= prm%zmax)
      eta_m = line_surface(size(near), fs(near, FX), fs(near, FZ), prm%mass / fs(near, FRHO), xm, prm%h, &
                           prm%kernel, prm%swl_z, prm%dx / 5.0_dp)
      w = prm%paddle_omega
      ! X_c,w = xc_hp_w - lag_w U_c (U_c the velocity being solved for)
      xc_hp_w = (1.0_dp + absorb_high_pass**2) * ps(PS_XC_HP)
      lag_w = absorb_high_pass / w
      pull = 10.0_dp / prm%absorb_tau
      den = prm%absorb_two_cos - prm%absorb_gain * prm%absorb_cu
      ! the pull towards the centre acts on the correction less its design-frequency part
      ! (one period, absorb_tau/10): the drift is held tight, the absorbing motion is not damped
      lhs = 1.0_dp + pull * lag_w
      rhs = -pull * (ps(PS_XC) - xc_hp_w)
      if (eta_m == eta_m) then
        ps(PS_ETA) = eta_m
        ! the surface's design-frequency part, so that the mean below does not hold the wave
        rot = exp(cmplx(0.0_dp, w * t_now, dp))
        rate = min(1.0_dp, 5.0_dp * dt / prm%absorb_tau)
        amp = cmplx(ps(PS_ETA_RE), ps(PS_ETA_IM), dp)
        amp = amp + (2.0_dp * eta_m * conjg(rot) - amp) * rate
        ps(PS_ETA_RE) = real(amp, dp)
        ps(PS_ETA_IM) = aimag(amp)
        eta_w = real(amp * rot, dp)
        ps(PS_ETA_MEAN) = ps(PS_ETA_MEAN) + (eta_m - eta_w - ps(PS_ETA_MEAN)) * rate
        ps(PS_ETA_MEAN2) = ps(PS_ETA_MEAN2) + (ps(PS_ETA_MEAN) - ps(PS_ETA_MEAN2)) * rate
        eta_hp = eta_m - (2.0_dp * ps(PS_ETA_MEAN) - ps(PS_ETA_MEAN2))
        lhs = lhs + prm%absorb_gain * prm%absorb_cx * prm%absorb_near * lag_w / den
        rhs = rhs - prm%absorb_gain * (eta_hp - prm%absorb_cu * ut - prm%absorb_cx * (xt + prm%absorb_near * xc_hp_w)) &
              / den
      end if
      ps(PS_UC) = rhs / lhs
      reach = prm%paddle_stroke
      if ((ps(PS_XC) >= reach .and. ps(PS_UC) > 0.0_dp) .or. (ps(PS_XC) <= -reach .and. ps(PS_UC) < 0.0_dp)) &
        ps(PS_UC) = 0
      ps(PS_XC_W) = xc_hp_w - lag_w * ps(PS_UC)   ! with the U_c the step uses; recorded for traces, not read back
    end subroutine absorb_update

    !> The body particles (in the current boundary order) and their bodies.
    subroutine list_body_particles
      integer :: kk
      nbl = 0
      do kk = 1, nb
        if (bs(kk, BMOVE) > 1.5_dp) then
          nbl = nbl + 1
          blist(nbl) = kk
          bowner(nbl) = nint(bs(kk, BMOVE)) - 1
        end if
      end do
    end subroutine list_body_particles

    !> Fluid force on every body at the fluid state fq (boundary state bq as placed), the
    !> contact forces at the body state, then the body accelerations into yacc.
    subroutine body_forces(fq, bq)
      type(fluid_view), intent(in) :: fq
      type(boundary_view), intent(in) :: bq
      call compute_body_forces(g, prm, nbl, blist(1:nbl), fq, bq, nv, fbx(1:nbl), fbz(1:nbl))
      call sum_body_forces(nbody, ys, nbl, bowner(1:nbl), bs(blist(1:nbl), BX), bs(blist(1:nbl), BZ), &
                           fbx(1:nbl), fbz(1:nbl))
      if (paddles) call paddle_face(nb, bs, paddle_front_x0, prm%dx, contact_walls(size(contact_walls, 1), :))
      call contact_forces(nbody, ys, size(contact_walls, 1), contact_walls, prm%dx, hypot(prm%gx, prm%gz))
      call body_accelerations(nbody, ys, prm%gx, prm%gz, yacc(1:nbody, :))
    end subroutine body_forces

    subroutine report_nonfinite(bad)
      integer, intent(in) :: bad
      status = STATUS_NONFINITE
      info(INFO_BAD_ID) = fid(bad)
      info(INFO_BAD_X) = fs(bad, FX)
      info(INFO_BAD_Z) = fs(bad, FZ)
      info(INFO_BAD_T) = t
    end subroutine report_nonfinite

  end subroutine advance

  !> Sorts the fluid state fs and its ids fid by cell at its positions and builds the
  !> fluid's cells, active count and half stencils in nv (the boundary's are sort_boundary's).
  !> order returns the permutation, for the caller's own per-particle arrays; scratch(nf)
  !> is the caller's, fill and ucell the sort's optional scratch.
  subroutine sort_fluid(g, nf, fs, fid, nv, order, scratch, fill, ucell)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: nf
    real(dp), intent(inout) :: fs(nf, N_FLUID_COLS)
    integer, intent(inout) :: fid(nf)
    type(neighbours), intent(inout) :: nv
    integer, intent(out) :: order(nf)
    real(dp), intent(inout) :: scratch(nf)
    integer, intent(inout), optional :: fill(0:g%ncell + 1), ucell(nf)
    integer :: k
    call sort_by_cell(g, nf, fs(:, FX), fs(:, FZ), nv%cellf, nv%cstf, order, fill, ucell)
    do k = 1, N_FLUID_COLS
      call permute_real(nf, order, fs(:, k), scratch)
    end do
    call permute_int(nf, order, fid)
    nv%nact = nv%cstf(g%ncell) - 1
    call half_stencils(g, nv%cstf, nv%nact, nv%cellf, fs(:, FX), fs(:, FZ), nv%hrows, nv%hfirst, nv%hlast)
  end subroutine sort_fluid

  !> Every rate at one state: the equation-of-state terms of the active fluid f and the
  !> walls b (into their po, cs, tn), the walls' interpolated pressures, the kernel
  !> correction, the pair sums into r and, with wall_update, the DBC wall density rates.
  !> advance calls it at n (and n+1/2), evaluate_rates once.
  subroutine state_rates(g, prm, with_xsph, wall_update, f, b, nv, r, drhob)
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    logical, intent(in) :: with_xsph, wall_update
    type(fluid_view), intent(in) :: f
    type(boundary_view), intent(in) :: b
    type(neighbours), intent(in) :: nv
    type(rates_view), intent(in) :: r
    real(dp), intent(inout), contiguous :: drhob(:)
    integer :: nb
    nb = size(b%x)
    call particle_terms(prm, nv%nact, f%rho, f%po, f%cs, f%tn)
    call particle_terms(prm, nb, b%rho, b%po, b%cs, b%tn)
    if (prm%wall_ghosts == GHOSTS_INTERPOLATED) &
      call interpolate_ghost_pressures(g, prm%kernel, prm%h, prm%gx, prm%gz, nb, b%x, b%z, b%db, nv%cellb, &
                                       size(f%x), nv%nact, f%x, f%z, f%rho, f%po, nv%cstf, b%po)
    if (prm%kgc /= 0) call compute_kgc(g, prm, f, b, nv, r)
    call compute_rates(with_xsph, g, prm, f, b, nv, r)
    if (wall_update) call compute_boundary_continuity(g, prm, f, b, nv, drhob)
  end subroutine state_rates

  !> One evaluation of every rate at the given state, without stepping, returned
  !> in the callers' particle order: acceleration, density rate, XSPH correction,
  !> and the boundary density rate (DBC). For tests and diagnostics.
  subroutine evaluate_rates(with_xsph, nf, fs, nb, bs, nbody, ys, rp, ip, ax, az, drho, xsx, xsz, drhob, yforce)
    logical, intent(in) :: with_xsph
    integer, intent(in) :: nf, nb, nbody
    real(dp), intent(in) :: fs(nf, N_FLUID_COLS), bs(nb, N_BOUNDARY_COLS), rp(:), ys(nbody, N_BODY_COLS)
    integer, intent(in) :: ip(N_INT)
    real(dp), intent(out), dimension(nf) :: ax, az, drho, xsx, xsz
    real(dp), intent(out) :: drhob(nb), yforce(nbody, 3)
    type(sim_params) :: prm
    type(grid_t) :: g
    type(neighbours) :: nv
    real(dp), allocatable, target :: f(:, :), b(:, :), w(:, :), pof(:), csf(:), tnf(:), pob(:), csb(:), tnb(:), &
                                     mumax(:), l11(:), l12(:), l22(:), work(:, :, :)
    real(dp), allocatable :: dummy(:), y(:, :), fbx(:), fbz(:)
    integer, allocatable :: fid(:), bid(:), blist(:), bowner(:)
    type(fluid_view) :: fv
    type(boundary_view) :: bv
    integer :: k, nact, nbl, nwork
    prm = params_from_arrays(rp, ip)
    g = make_grid(prm%xmin, prm%xmax, prm%zmin, prm%zmax, 2.0_dp * prm%h + prm%skin)
    call sorted_copy(g, nf, fs, nb, bs, f, b, fid, bid, nv)
    nact = nv%nact
    allocate (w(nf, 6), pof(nf), csf(nf), tnf(nf), pob(nb), csb(nb), tnb(nb), mumax(nf), dummy(nb))
    allocate (l11(nf), l12(nf), l22(nf))
    w = 0
    l11 = 1; l12 = 0; l22 = 1
    nwork = 1
    !$ nwork = omp_get_max_threads()
    allocate (work(nf, NACC, nwork))
    fv = view_fluid(f(:, FX), f(:, FZ), f(:, FU), f(:, FW), f(:, FRHO), pof, csf, tnf)
    bv = view_boundary(b(:, BX), b(:, BZ), b(:, BU), b(:, BW), b(:, BRHO), pob, csb, tnb, &
                       b(:, BNX), b(:, BNZ), b(:, BTX), b(:, BTZ), b(:, BDB))
    call state_rates(g, prm, with_xsph, prm%boundary == BC_DBC, fv, bv, nv, &
                     rates_view(w(:, 1), w(:, 2), w(:, 3), mumax, w(:, 5), w(:, 6), l11, l12, l22, work), dummy)
    drhob = 0
    if (prm%boundary == BC_DBC) drhob(bid) = dummy
    ! fluid force on each body (fx, fz, moment about its centre of mass)
    allocate (y, source=ys)
    blist = pack([(k, k = 1, nb)], b(:, BMOVE) > 1.5_dp)
    nbl = size(blist)
    allocate (fbx(nbl), fbz(nbl))
    bowner = nint(b(blist, BMOVE)) - 1
    call compute_body_forces(g, prm, nbl, blist, fv, bv, nv, fbx, fbz)
    if (nbody > 0) call sum_body_forces(nbody, y, nbl, bowner, b(blist, BX), b(blist, BZ), fbx, fbz)
    yforce(:, 1) = y(:, YFX)
    yforce(:, 2) = y(:, YFX + 1)
    yforce(:, 3) = y(:, YFX + 2)
    ax = 0; az = 0; drho = 0; xsx = 0; xsz = 0
    ax(fid(1:nact)) = w(1:nact, 1)
    az(fid(1:nact)) = w(1:nact, 2)
    drho(fid(1:nact)) = w(1:nact, 3)
    xsx(fid(1:nact)) = w(1:nact, 5)
    xsz(fid(1:nact)) = w(1:nact, 6)
  end subroutine evaluate_rates

  !> Copies f, b of the caller's fluid and boundary states sorted by cell as the stepper
  !> keeps them (sort_boundary, sort_fluid), with their neighbours nv: fid, bid map each
  !> sorted row to the caller's (1-based) index. For the one-off evaluations here.
  subroutine sorted_copy(g, nf, fs, nb, bs, f, b, fid, bid, nv)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: nf, nb
    real(dp), intent(in) :: fs(nf, N_FLUID_COLS), bs(nb, N_BOUNDARY_COLS)
    real(dp), allocatable, intent(out) :: f(:, :), b(:, :)
    integer, allocatable, intent(out) :: fid(:), bid(:)
    type(neighbours), intent(out) :: nv
    real(dp), allocatable :: scratch(:)
    integer, allocatable :: order(:), sfill(:)
    integer :: i
    allocate (f, source=fs)
    allocate (b, source=bs)
    allocate (fid(nf), bid(nb), order(nf), scratch(nf), sfill(0:g%ncell + 1))
    call allocate_neighbours(nv, g%ncell, nf, nb)
    fid = [(i, i = 1, nf)]
    bid = [(i, i = 1, nb)]
    call sort_boundary(g, nb, b, bid, nv%cellb, nv%cstb, sfill)
    call sort_fluid(g, nf, f, fid, nv, order, scratch)
  end subroutine sorted_copy

  !> The density the case's filter (Shepard or MLS, whatever its period) would give
  !> each fluid particle at this state, in the caller's particle order; a particle
  !> outside the domain keeps its density.
  subroutine filtered_density(nf, fs, nb, bs, rp, ip, rho_new)
    integer, intent(in) :: nf, nb
    real(dp), intent(in) :: fs(nf, N_FLUID_COLS), bs(nb, N_BOUNDARY_COLS), rp(:)
    integer, intent(in) :: ip(N_INT)
    real(dp), intent(out) :: rho_new(nf)
    type(sim_params) :: prm
    type(grid_t) :: g
    type(neighbours) :: nv
    real(dp), allocatable, target :: f(:, :), b(:, :), none_f(:), none_b(:)
    real(dp), allocatable :: rho_sorted(:)
    integer, allocatable :: fid(:), bid(:)
    prm = params_from_arrays(rp, ip)
    g = make_grid(prm%xmin, prm%xmax, prm%zmin, prm%zmax, 2.0_dp * prm%h + prm%skin)
    call sorted_copy(g, nf, fs, nb, bs, f, b, fid, bid, nv)
    allocate (rho_sorted, source=f(:, FRHO))
    ! the filters read positions and densities only: the views' EOS columns are left empty
    allocate (none_f(nf), none_b(nb))
    call compute_density_filter(g, prm, &
      view_fluid(f(:, FX), f(:, FZ), f(:, FU), f(:, FW), f(:, FRHO), none_f, none_f, none_f), &
      view_boundary(b(:, BX), b(:, BZ), b(:, BU), b(:, BW), b(:, BRHO), none_b, none_b, none_b, &
                    b(:, BNX), b(:, BNZ), b(:, BTX), b(:, BTZ), b(:, BDB)), nv, rho_sorted)
    rho_new(fid) = rho_sorted
  end subroutine filtered_density

  !> Paddle particles where the paddle's own motion puts them at time t (no absorbing
  !> correction): the scene's start, so that a paddle starting away from its rest
  !> position (wavemaker.start = "full_stroke", or a signal whose X(0) is not 0) is
  !> written and filled around there.
  subroutine place_paddle(nb, bs, rp, ip, t)
    integer, intent(in) :: nb
    real(dp), intent(inout) :: bs(nb, N_BOUNDARY_COLS)
    real(dp), intent(in) :: rp(:), t
    integer, intent(in) :: ip(N_INT)
    real(dp) :: vmax
    call move_boundary(params_from_arrays(rp, ip), nb, bs, t, 0.0_dp, 0.0_dp, vmax)
  end subroutine place_paddle

  !> The paddle's own motion at the still-water level: its signal if it has one
  !> (wavemaker.signal), else its modes under the ramp.
  pure subroutine paddle_motion(prm, t, disp, vel)
    type(sim_params), intent(in) :: prm
    real(dp), intent(in) :: t
    real(dp), intent(out) :: disp, vel
    if (size(prm%paddle_signal, 1) > 0) then
      call signal_displacement(prm%paddle_signal, t, disp, vel)
    else
      call paddle_displacement(prm%paddle_modes, prm%paddle_ramp, t, disp, vel)
    end if
  end subroutine paddle_motion

  !> Place every moving boundary particle at time t; vmax gets their largest speed.
  subroutine move_boundary(prm, nb, bs, t, xc, uc, vmax)
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nb
    real(dp), intent(inout) :: bs(nb, N_BOUNDARY_COLS)
    real(dp), intent(in) :: t, xc, uc
    real(dp), intent(out) :: vmax
    integer :: k
    real(dp) :: disp, vel
    vmax = 0
    ! the motion at the still-water level once per call, then each particle from it
    call paddle_motion(prm, t, disp, vel)
    disp = disp + xc
    vel = vel + uc
    do k = 1, nb
      if (bs(k, BMOVE) > 0.5_dp) then
        call paddle_state(prm%paddle, disp, vel, prm%hinge_x, prm%hinge_z, prm%swl_z, bs(k, BX0), bs(k, BZ0), &
                          bs(k, BNX0), bs(k, BNZ0), bs(k, BX), bs(k, BZ), bs(k, BU), bs(k, BW), bs(k, BNX), bs(k, BNZ))
        ! tangent from the normal, n = (-t_z, t_x)
        bs(k, BTX) = bs(k, BNZ)
        bs(k, BTZ) = -bs(k, BNX)
        vmax = max(vmax, hypot(bs(k, BU), bs(k, BW)))
      end if
    end do
  end subroutine move_boundary

  !> Damping zone (an absorbing flume end): in damp_x0 <= x <= damp_x1 the fluid
  !> velocity (u, w) of the particles at x is relaxed towards zero over dt at a rate
  !> growing quadratically across the zone.
  subroutine damp_velocities(prm, nact, x, u, w, dt)
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact
    real(dp), intent(in) :: x(:)
    real(dp), intent(inout) :: u(:), w(:)
    real(dp), intent(in) :: dt
    integer :: a
    real(dp) :: s, f
    !$omp parallel do schedule(static) private(s, f)
    do a = 1, nact
      s = (x(a) - prm%damp_x0) / (prm%damp_x1 - prm%damp_x0)
      if (s > 0.0_dp) then
        f = max(0.0_dp, 1.0_dp - prm%damp_rate * min(s, 1.0_dp)**2 * dt)
        u(a) = u(a) * f
        w(a) = w(a) * f
      end if
    end do
  end subroutine damp_velocities

  !> Index of the first particle with a non-finite rate, 0 if all are finite.
  integer function first_nonfinite(n, ax, az, drho) result(bad)
    integer, intent(in) :: n
    real(dp), intent(in) :: ax(n), az(n), drho(n)
    integer :: a
    bad = huge(0)
    !$omp parallel do schedule(static) reduction(min:bad)
    do a = 1, n
      if (.not. (abs(ax(a)) <= huge(1.0_dp) .and. abs(az(a)) <= huge(1.0_dp) &
                 .and. abs(drho(a)) <= huge(1.0_dp))) bad = min(bad, a)
    end do
    if (bad == huge(0)) bad = 0
  end function first_nonfinite

  !> p/rho^2, sound speed and Monaghan's tensile coefficient for each particle.
  subroutine particle_terms(prm, n, rho, po, cs, tn)
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: n
    real(dp), intent(in) :: rho(n)
    real(dp), intent(out) :: po(n), cs(n), tn(n)
    integer :: a
    real(dp) :: p, x, x3
    if (prm%gamma == 7.0_dp) then
      ! the usual gamma = 7 by multiplication: pow() was a tenth of the step
      !$omp parallel do schedule(static) private(p, x, x3)
      do a = 1, n
        x = rho(a) / prm%rho0
        x3 = x * x * x
        p = prm%b * (x3 * x3 * x - 1.0_dp)
        po(a) = p / (rho(a) * rho(a))
        cs(a) = prm%c0 * x3
        ! Monaghan (2000): 0.2|p|/rho^2 in tension, 0.01 p/rho^2 in compression
        tn(a) = merge(0.2_dp * abs(po(a)), 0.01_dp * po(a), p < 0.0_dp)
      end do
    else
      !$omp parallel do schedule(static) private(p)
      do a = 1, n
        p = tait_pressure(rho(a), prm%rho0, prm%b, prm%gamma)
        po(a) = p / (rho(a) * rho(a))
        cs(a) = tait_sound_speed(rho(a), prm%rho0, prm%c0, prm%gamma)
        tn(a) = merge(0.2_dp * abs(po(a)), 0.01_dp * po(a), p < 0.0_dp)
      end do
    end if
  end subroutine particle_terms

  subroutine report_first_out(nf, nact, fs, fid, t, info)
    integer, intent(in) :: nf, nact
    real(dp), intent(in) :: fs(nf, N_FLUID_COLS), t
    integer, intent(in) :: fid(nf)
    real(dp), intent(inout) :: info(N_INFO)
    if (nact < nf) then
      info(INFO_BAD_ID) = fid(nact + 1)
      info(INFO_BAD_X) = fs(nact + 1, FX)
      info(INFO_BAD_Z) = fs(nact + 1, FZ)
    end if
    info(INFO_BAD_T) = t
  end subroutine report_first_out

end module stepper
