!> Floating rigid bodies (docs/equations.md "Floating rigid bodies"): a body is a set of
!> boundary particles moving rigidly with its centre of mass (X, Z), angle theta,
!> velocity (U, W) and angular velocity omega. The fluid force and moment come
!> from the particles' forces (summed here); Newton-Euler with gravity gives the
!> accelerations, and a degree of freedom that is off has zero acceleration and
!> zero velocity, so its coordinate never changes.
!>
!> The body state is one row per body of ys(nbody, N_BODY_COLS) (layout mirrored
!> in python/sphflume/layout.py). Body particles keep their body-frame offset from
!> the centre of mass and their body-frame normal.
module bodies
  use kinds, only: dp
  ! the body-state columns (python/sphflume/layout.py)
  use layout, only: N_BODY_COLS, YX, YZ, YTH, YU, YW, YOM, YMASS, YINERTIA, YSURGE, YHEAVE, YPITCH, YFX, YFZ, YMOM, &
                    DOF_FREE
  implicit none
  private
  public :: rigid_particle, sum_body_forces, body_accelerations

contains

  !> Position, velocity and normal of a body particle with body-frame offset
  !> (ox, oz) and normal (onx, onz), for the body at (bx, bz, th) moving with (bu, bw, om).
  elemental subroutine rigid_particle(bx, bz, th, bu, bw, om, ox, oz, onx, onz, x, z, u, w, nx, nz)
    real(dp), intent(in) :: bx, bz, th, bu, bw, om, ox, oz, onx, onz
    real(dp), intent(out) :: x, z, u, w, nx, nz
    real(dp) :: c, s, rx, rz
    c = cos(th)
    s = sin(th)
    rx = c * ox - s * oz
    rz = s * ox + c * oz
    x = bx + rx
    z = bz + rz
    u = bu - om * rz
    w = bw + om * rx
    nx = c * onx - s * onz
    nz = s * onx + c * onz
  end subroutine rigid_particle

  !> Fluid force and moment (about the centre of mass) on each body from the
  !> forces (fbx, fbz) on its particles at (x, z); owner(i) is the body of particle i.
  pure subroutine sum_body_forces(nbody, ys, nlist, owner, x, z, fbx, fbz)
    integer, intent(in) :: nbody, nlist
    real(dp), intent(inout) :: ys(nbody, N_BODY_COLS)
    integer, intent(in) :: owner(nlist)
    real(dp), intent(in), dimension(nlist) :: x, z, fbx, fbz
    integer :: i, j
    ys(:, YFX) = 0
    ys(:, YFZ) = 0
    ys(:, YMOM) = 0
    do i = 1, nlist
      j = owner(i)
      ys(j, YFX) = ys(j, YFX) + fbx(i)
      ys(j, YFZ) = ys(j, YFZ) + fbz(i)
      ys(j, YMOM) = ys(j, YMOM) + (x(i) - ys(j, YX)) * fbz(i) - (z(i) - ys(j, YZ)) * fbx(i)
    end do
  end subroutine sum_body_forces

  !> Accelerations (ax, az, angular) from the stored fluid force plus gravity,
  !> zero for each degree of freedom that is off.
  pure subroutine body_accelerations(nbody, ys, gx, gz, acc)
    integer, intent(in) :: nbody
    real(dp), intent(in) :: ys(nbody, N_BODY_COLS), gx, gz
    real(dp), intent(out) :: acc(nbody, 3)
    acc(:, 1) = merge(ys(:, YFX) / ys(:, YMASS) + gx, 0.0_dp, nint(ys(:, YSURGE)) == DOF_FREE)
    acc(:, 2) = merge(ys(:, YFZ) / ys(:, YMASS) + gz, 0.0_dp, nint(ys(:, YHEAVE)) == DOF_FREE)
    acc(:, 3) = merge(ys(:, YMOM) / ys(:, YINERTIA), 0.0_dp, nint(ys(:, YPITCH)) == DOF_FREE)
  end subroutine body_accelerations

end module bodies
