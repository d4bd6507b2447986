!> Run records shared by the Python driver and the standalone program, so
!> both write the same numbers: wave-gauge elevation and the energy series.
module records
  use kinds, only: dp
  use kernels, only: kernel_alpha, kernel_w
  use eos, only: tait_b, tait_internal_energy
  implicit none
  private
  public :: surface_elevation, line_surface, fluid_energies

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
    integer, allocatable :: near(:)
    integer :: b
    near = pack([(b, b = 1, n)], active .and. abs(x - xg) < 2.0_dp * h)
    eta = line_surface(size(near), x(near), z(near), vol(near), xg, h, kernel, swl, dz)
  end function surface_elevation

  !> surface_elevation for the particles of one column (all within 2h of xg).
  !> The line is sampled on the grid zlo + (i - 1) dz, zlo = min z - 2h, from the
  !> top down: the first sample with phi >= 1/2 is the last crossing going up, so
  !> only the samples above the surface are summed (the sums, in particle order, are
  !> those of a full sweep of the line).
  function line_surface(m, x, z, vol, xg, h, kernel, swl, dz) result(eta)
    integer, intent(in) :: m, kernel
    real(dp), intent(in) :: x(m), z(m), vol(m), xg, h, swl, dz
    real(dp) :: eta
    real(dp) :: zlo, zhi, zi, phi, phi_above, alpha, r
    integer :: b, i, nline
    eta = ieee_nan()
    if (m == 0) return
    zlo = minval(z) - 2.0_dp * h
    zhi = maxval(z) + 2.0_dp * h + dz
    ! as numpy.arange(zlo, zhi, dz)
    nline = max(0, ceiling((zhi - zlo) / dz))
    alpha = kernel_alpha(kernel, h)
    phi_above = -1
    do i = nline, 1, -1
      zi = zlo + (i - 1) * dz
      phi = 0
      do b = 1, m
        r = hypot(x(b) - xg, z(b) - zi)
        phi = phi + vol(b) * alpha * kernel_w(kernel, r / h)
      end do
      if (phi >= 0.5_dp) then
        if (i == nline) then
          eta = zi - swl
        else
          eta = zi + (phi - 0.5_dp) / (phi - phi_above) * dz - swl
        end if
        return
      end if
      phi_above = phi
    end do
  end function line_surface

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

end module records
