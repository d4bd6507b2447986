!> Wavemaker kinematics (first-order theory, docs/equations.md "First-order wavemaker theory").
!> The displacement at the still-water level is X(t) = ramp(t) sum_m a_m sin(w_m t + phi_m),
!> (a regular first-order wave: one mode, a = S/2, phi = 0), with a smooth ramp
!> 0.5 (1 - cos(pi t / t_ramp)) over t_ramp. A piston translates
!> by X(t); a flap rotates about a hinge at z = hinge_z (at or below the bed) by
!> theta(t) = atan(X(t) / (swl_z - hinge_z)), so that the still-water level moves
!> by X(t); the hinge is at (hinge_x, hinge_z). Positions follow from each
!> particle's rest position (x0, z0). An absorbing paddle adds a correction
!> displacement xc and velocity uc (at the still-water level) to the target motion.
module paddle
  use kinds, only: dp, pi
  use layout, only: PADDLE_NONE, PADDLE_PISTON, PADDLE_FLAP   ! codes: python/sphflume/layout.py
  implicit none
  private
  public :: PADDLE_NONE, PADDLE_PISTON, PADDLE_FLAP, paddle_displacement, signal_displacement, paddle_state

contains

  !> X(t) and dX/dt at the still-water level: the ramp times a sum of modes
  !> a sin(w t + phi), one row (a, w, phi) of modes per mode (one for a regular
  !> first-order wave; a bound second harmonic or a spectrum's components add rows).
  pure subroutine paddle_displacement(modes, t_ramp, t, disp, vel)
    real(dp), intent(in) :: modes(:, :), t_ramp, t
    real(dp), intent(out) :: disp, vel
    real(dp) :: r, dr, ph
    integer :: m
    if (t < t_ramp .and. t_ramp > 0.0_dp) then
      r = 0.5_dp * (1.0_dp - cos(pi * t / t_ramp))
      dr = 0.5_dp * pi / t_ramp * sin(pi * t / t_ramp)
    else
      r = 1.0_dp
      dr = 0.0_dp
    end if
    disp = 0
    vel = 0
    do m = 1, size(modes, 1)
      ph = modes(m, 2) * t + modes(m, 3)
      disp = disp + r * modes(m, 1) * sin(ph)
      vel = vel + (dr * modes(m, 1) * sin(ph) + r * modes(m, 1) * modes(m, 2) * cos(ph))
    end do
  end subroutine paddle_displacement

  !> X(t) and dX/dt of a paddle driven by a signal, rows (t, X) in time order: linear
  !> between rows (the segment's slope as the velocity), the first value before the
  !> first row and the last, at rest, after the last (wavemaker.signal).
  pure subroutine signal_displacement(signal, t, disp, vel)
    real(dp), intent(in) :: signal(:, :), t
    real(dp), intent(out) :: disp, vel
    integer :: k, n
    n = size(signal, 1)
    if (t >= signal(n, 1)) then
      disp = signal(n, 2)
      vel = 0
      return
    end if
    if (t <= signal(1, 1)) then
      disp = signal(1, 2)
      vel = 0
      return
    end if
    k = 1
    do while (k < n - 1)
      if (t < signal(k + 1, 1)) exit
      k = k + 1
    end do
    vel = (signal(k + 1, 2) - signal(k, 2)) / (signal(k + 1, 1) - signal(k, 1))
    disp = signal(k, 2) + (t - signal(k, 1)) * vel
  end subroutine signal_displacement

  !> Position, velocity and normal of a paddle particle with rest position
  !> (x0, z0) and rest normal (nx0, nz0), for the displacement disp and velocity
  !> vel at the still-water level (the target motion plus any absorbing correction).
  pure subroutine paddle_state(kind, disp, vel, hinge_x, hinge_z, swl_z, x0, z0, nx0, nz0, x, z, u, w, nx, nz)
    integer, intent(in) :: kind
    real(dp), intent(in) :: disp, vel, hinge_x, hinge_z, swl_z, x0, z0, nx0, nz0
    real(dp), intent(out) :: x, z, u, w, nx, nz
    real(dp) :: arm, theta, dtheta, c, s, rx, rz
    select case (kind)
    case (PADDLE_PISTON)
      x = x0 + disp
      z = z0
      u = vel
      w = 0
      nx = nx0
      nz = nz0
    case (PADDLE_FLAP)
      arm = swl_z - hinge_z
      theta = atan(disp / arm)
      dtheta = vel * arm / (arm * arm + disp * disp)
      c = cos(theta)
      s = sin(theta)
      ! rotate the rest offset from the hinge (positive theta tilts the top towards +x)
      rx = x0 - hinge_x
      rz = z0 - hinge_z
      x = hinge_x + c * rx + s * rz
      z = hinge_z - s * rx + c * rz
      u = dtheta * (z - hinge_z)
      w = -dtheta * (x - hinge_x)
      nx = c * nx0 + s * nz0
      nz = -s * nx0 + c * nz0
    case default
      x = x0; z = z0; u = 0; w = 0; nx = nx0; nz = nz0
    end select
  end subroutine paddle_state

end module paddle
