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
  implicit none
  private
  public :: repulsive_magnitude, dbc_clamp_density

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

end module walls
