!> Run diagnostics shared by the Python driver and the standalone program, so
!> both write the same numbers: wave-gauge elevation and the energy series.
module diagnostics
  use kinds, only: dp
  use kernels, only: kernel_alpha, kernel_w
  use eos, only: tait_b, tait_internal_energy
  implicit none
  private
  public :: surface_elevation, fluid_energies

contains

  !> Free-surface elevation above swl at x = xg: where the kernel-interpolated
  !> fluid fraction phi(z) = sum_b V_b W(r - r_b) on a vertical line, sampled every
  !> dz, falls through 1/2 for the last time going up (linear interpolation).
  !> Only particles with active(b) and |x_b - xg| < 2h take part. NaN if none.
  function surface_elevation(n, x, z, vol, active, xg, h, kernel, swl, dz) result(eta)
    integer, intent(in) :: n, kernel
    real(dp), intent(in) :: x(n), z(n), vol(n), xg, h, swl, dz
    logical, intent(in) :: active(n)
    real(dp) :: eta
    real(dp) :: zlo, zhi, zi, phi, phi_prev, alpha, r
    integer :: b, i, nline, last
    logical, allocatable :: near(:)
    real(dp), allocatable :: phis(:)
    allocate (near(n))
    near = active .and. abs(x - xg) < 2.0_dp * h
    eta = ieee_nan()
    if (.not. any(near)) return
    zlo = minval(z, mask=near) - 2.0_dp * h
    zhi = maxval(z, mask=near) + 2.0_dp * h + dz
    ! as numpy.arange(zlo, zhi, dz)
    nline = max(0, ceiling((zhi - zlo) / dz))
    allocate (phis(nline))
    alpha = kernel_alpha(kernel, h)
    last = 0
    do i = 1, nline
      zi = zlo + (i - 1) * dz
      phi = 0
      do b = 1, n
        if (near(b)) then
          r = hypot(x(b) - xg, z(b) - zi)
          phi = phi + vol(b) * alpha * kernel_w(kernel, r / h)
        end if
      end do
      phis(i) = phi
      if (phi >= 0.5_dp) last = i
    end do
    if (last == 0) return
    if (last + 1 > nline) then
      eta = zlo + (last - 1) * dz - swl
      return
    end if
    phi = phis(last)
    phi_prev = phis(last + 1)
    eta = zlo + (last - 1) * dz + (phi - 0.5_dp) / (phi - phi_prev) * dz - swl
  end function surface_elevation

  !> Kinetic, potential (above z = 0) and elastic energy [J/m] of the active fluid.
  pure subroutine fluid_energies(n, u, w, z, rho, active, mass, g, rho0, c0, gamma, ke, pe, el)
    integer, intent(in) :: n
    real(dp), intent(in) :: u(n), w(n), z(n), rho(n), mass, g, rho0, c0, gamma
    logical, intent(in) :: active(n)
    real(dp), intent(out) :: ke, pe, el
    real(dp) :: b
    b = tait_b(rho0, c0, gamma)
    ke = 0.5_dp * mass * sum(u**2 + w**2, mask=active)
    pe = mass * g * sum(z, mask=active)
    el = mass * sum(tait_internal_energy(rho, rho0, b, gamma), mask=active)
  end subroutine fluid_energies

  pure real(dp) function ieee_nan()
    use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
    ieee_nan = ieee_value(1.0_dp, ieee_quiet_nan)
  end function ieee_nan

end module diagnostics
