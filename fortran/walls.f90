!> Boundary models.
!>
!> Repulsive boundary (Monaghan & Kos 1999, as modified in SPHysics): a wall
!> particle k pushes a fluid particle along the wall normal n_k with a force per
!> unit mass  n_k R(psi) P(xi) (eps(z) + eps(u_perp)), see docs/equations.md, "Walls: repulsive force".
!>
!> Dynamic boundary (DBC): wall particles are ordinary SPH particles in the
!> continuity equation and equation of state but are moved only by their
!> prescribed motion; their density is kept >= rho0 so that a wall never pulls.
module walls
  use kinds, only: dp, pi
  use cells, only: grid_t, cell_ranges, STENCIL_ROWS
  use kernels, only: kernel_w
  use layout, only: GHOSTS_NONE, GHOSTS_EXTRAPOLATED, GHOSTS_INTERPOLATED   ! codes: python/sphflume/layout.py
  implicit none
  private
  public :: repulsive_magnitude, dbc_clamp_density, interpolate_ghost_pressures
  !> boundary.pressure_ghosts / boundary.ghost_pressure (params%wall_ghosts, the codes
  !> GHOSTS_* of layout): none, each fluid neighbour's own pressure extrapolated, or one
  !> pressure per ghost interpolated from the fluid around it (docs/equations.md,
  !> "Pressure ghosts")
  public :: GHOSTS_NONE, GHOSTS_EXTRAPOLATED, GHOSTS_INTERPOLATED

  !> Below this normalised distance R(q) is evaluated at Q_MIN: a particle that
  !> reached (or slightly crossed) the wall line is pushed back, not released.
  real(dp), parameter :: Q_MIN = 0.02_dp
  !> A particle more than half a smoothing length behind the wall line is on the
  !> wall's other side (e.g. outside the tank) and feels nothing.
  real(dp), parameter :: Q_BEHIND = -0.25_dp

contains

  !> Magnitude of the Monaghan-Kos force per unit mass along n_k.
  !>   psi    perpendicular distance of the fluid particle from wall particle k
  !>   xi     distance along the wall from k
  !>   db     wall-particle spacing
  !>   zrel   elevation of the fluid particle above still water (negative below)
  !>   uperp  (v_fluid - v_wall) . n_k
  !>   ci     the fluid particle's speed of sound
  !>   h0     still-water depth; kperp the eps(u_perp) factor (20 in the paper)
  !>   coef   the 0.01 of A = coef * ci**2 / h
  !>   reach  the range of the force: 2h for the paper's wall; dx (the fluid's stand-off) when
  !>          pressure ghosts carry the wall's share of the pressure gradient
  !>   scaled 1: the paper's factor eps(z) + eps(u_perp); 0: a factor 1 (a force of position
  !>          only, which conserves energy)
  elemental real(dp) function repulsive_magnitude(psi, xi, db, zrel, uperp, ci, h, h0, c0, kperp, coef, &
                                                  reach, scaled) result(f)
    real(dp), intent(in) :: psi, xi, db, zrel, uperp, ci, h, h0, c0, kperp, coef, reach, scaled
    real(dp) :: q, qe, r, p, eps_z, eps_u, ku, in_reach
    q = psi / reach
    in_reach = merge(1.0_dp, 0.0_dp, q > Q_BEHIND .and. q < 1.0_dp .and. abs(xi) < db)
    qe = min(max(q, Q_MIN), 1.0_dp)
    r = coef * ci * ci / h * (1.0_dp - qe) / sqrt(qe)
    p = 0.5_dp * (1.0_dp + cos(pi * min(abs(xi) / db, 1.0_dp)))
    eps_z = merge(0.02_dp, merge(abs(zrel / h0) + 0.02_dp, 1.0_dp, zrel >= -h0), zrel >= 0.0_dp)
    ku = abs(kperp * uperp)
    eps_u = merge(0.0_dp, min(ku / c0, 1.0_dp), uperp >= 0.0_dp)
    f = in_reach * r * p * (scaled * (eps_z + eps_u) + (1.0_dp - scaled))
  end function repulsive_magnitude

  elemental real(dp) function dbc_clamp_density(rho, rho0) result(rc)
    real(dp), intent(in) :: rho, rho0
    rc = max(rho, rho0)
  end function dbc_clamp_density

  !> boundary.ghost_pressure = "interpolated": each pressure ghost's pressure from the fluid
  !> within its kernel, p_g = sum_f (p_f + rho_f g.(r_g - r_f)) W_gf / sum_f W_gf (Adami, Hu
  !> & Adams 2012, for a wall at rest), into po(g) in Pa; -1 (left out) with no fluid
  !> neighbour. Other boundary particles (db > 0) are not touched. The fluid's pressure
  !> is pf = p/rho^2 as the loops hold it.
  subroutine interpolate_ghost_pressures(g, kernel, h, gx, gz, nb, xb, zb, dbb, cellb, nf, nact, &
                                         xf, zf, rhof, pf, cstf, po)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: kernel, nb, nf, nact
    real(dp), intent(in) :: h, gx, gz
    real(dp), intent(in) :: xb(nb), zb(nb), dbb(nb), xf(nf), zf(nf), rhof(nf), pf(nf)
    integer, intent(in) :: cellb(nb), cstf(0:g%ncell + 1)
    real(dp), intent(inout) :: po(nb)
    integer :: k, f, row, first(STENCIL_ROWS), last(STENCIL_ROWS)
    real(dp) :: sw, sp, w, q, hinv, dxg, dzg
    hinv = 1.0_dp / h
    !$omp parallel do schedule(static) private(k, f, row, first, last, sw, sp, w, q, dxg, dzg)
    do k = 1, nb
      if (dbb(k) > 0.0_dp) cycle
      sw = 0.0_dp
      sp = 0.0_dp
      if (cellb(k) < g%ncell) then
        call cell_ranges(g, cstf, cellb(k), first, last)
        do row = 1, STENCIL_ROWS
          do f = first(row), min(last(row), nact)
            dxg = xb(k) - xf(f)
            dzg = zb(k) - zf(f)
            q = sqrt(dxg * dxg + dzg * dzg) * hinv
            if (q >= 2.0_dp) cycle
            w = kernel_w(kernel, q)
            sw = sw + w
            sp = sp + w * rhof(f) * (pf(f) * rhof(f) + gx * dxg + gz * dzg)
          end do
        end do
      end if
      po(k) = merge(sp / max(sw, tiny(sw)), -1.0_dp, sw > 0.0_dp)
    end do
    !$omp end parallel do
  end subroutine interpolate_ghost_pressures

end module walls
