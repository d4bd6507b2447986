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
                    YHALF_W, YHALF_H, YRADIUS, YGCX, YGCZ, YFRICTION, YCFX, YCFZ, YCMOM, DOF_FREE, &
                    N_BOUNDARY_COLS, BX, BZ, BU, BW, BX0, BZ0, BMOVE, &
                    N_SEGMENT_COLS, SEG_X1, SEG_Z1, SEG_X2, SEG_Z2, SEG_CORNER, SEG_U1, SEG_W1, SEG_U2, SEG_W2
  implicit none
  private
  public :: rigid_particle, sum_body_forces, body_accelerations, contact_forces, box_distance, paddle_face
  public :: CONTACT_OVERLAP, CONTACT_SLIP

  ! Contact (docs/equations.md "Body contact"): a resting body's own weight in air
  ! presses it CONTACT_OVERLAP dx into what it stands on (the stiffness), critically
  ! damped; Coulomb friction is regularised below CONTACT_SLIP sqrt(g dx) of sliding speed.
  real(dp), parameter :: CONTACT_OVERLAP = 0.01_dp, CONTACT_SLIP = 0.01_dp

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

  !> Accelerations (ax, az, angular) from the stored fluid and contact forces plus
  !> gravity, zero for each degree of freedom that is off.
  pure subroutine body_accelerations(nbody, ys, gx, gz, acc)
    integer, intent(in) :: nbody
    real(dp), intent(in) :: ys(nbody, N_BODY_COLS), gx, gz
    real(dp), intent(out) :: acc(nbody, 3)
    acc(:, 1) = merge((ys(:, YFX) + ys(:, YCFX)) / ys(:, YMASS) + gx, 0.0_dp, nint(ys(:, YSURGE)) == DOF_FREE)
    acc(:, 2) = merge((ys(:, YFZ) + ys(:, YCFZ)) / ys(:, YMASS) + gz, 0.0_dp, nint(ys(:, YHEAVE)) == DOF_FREE)
    acc(:, 3) = merge((ys(:, YMOM) + ys(:, YCMOM)) / ys(:, YINERTIA), 0.0_dp, nint(ys(:, YPITCH)) == DOF_FREE)
  end subroutine body_accelerations

  !> Signed distance of the world point (px, pz) from body j's outline (a rectangle
  !> with rounded corners; negative inside) and the outline's outward normal there.
  pure subroutine box_distance(nbody, ys, j, px, pz, d, nx, nz)
    integer, intent(in) :: nbody, j
    real(dp), intent(in) :: ys(nbody, N_BODY_COLS), px, pz
    real(dp), intent(out) :: d, nx, nz
    real(dp) :: c, s, gx, gz, lx, lz, qx, qz, ox, oz, r, e
    c = cos(ys(j, YTH))
    s = sin(ys(j, YTH))
    r = ys(j, YRADIUS)
    gx = ys(j, YX) + c * ys(j, YGCX) - s * ys(j, YGCZ)
    gz = ys(j, YZ) + s * ys(j, YGCX) + c * ys(j, YGCZ)
    ! into the body frame about the geometric centre; q > 0 beyond the corner circles' centres
    lx = c * (px - gx) + s * (pz - gz)
    lz = -s * (px - gx) + c * (pz - gz)
    qx = abs(lx) - (ys(j, YHALF_W) - r)
    qz = abs(lz) - (ys(j, YHALF_H) - r)
    if (qx > 0 .or. qz > 0) then
      ox = max(qx, 0.0_dp)
      oz = max(qz, 0.0_dp)
      e = hypot(ox, oz)
      d = e - r
      ox = ox / e
      oz = oz / e
    else if (qx > qz) then
      d = qx - r
      ox = 1; oz = 0
    else
      d = qz - r
      ox = 0; oz = 1
    end if
    ox = sign(ox, lx)
    oz = sign(oz, lz)
    nx = c * ox - s * oz
    nz = s * ox + c * oz
  end subroutine box_distance

  !> Contact force and moment (YCFX, YCFZ, YCMOM) on each free body from the wall
  !> segments and the other bodies (docs/equations.md "Body contact"). A segment row is
  !> (x1, z1, x2, z2, corner, u1, w1, u2, w2), walked with the solid on its right (the water
  !> on its left), corner = 1 where its first point is a convex corner of the solid, moving
  !> with its end points' velocities (the paddle's face; the tank's are at rest). A body's four
  !> corner circles (radius YRADIUS, 0 for a sharp box) are tested against each segment
  !> (within dx behind its face) and against each other body's outline, and each convex
  !> corner of the walls against the body's outline. An overlap p pushes along the normal
  !> with k p - c v_n (never pulling), k = m g / 2 / (CONTACT_OVERLAP dx) per contact
  !> (two carry a resting box) and c = sqrt(2 k m) (the two critically damped), with
  !> Coulomb friction -mu F_n v_t / sqrt(v_t^2 + v_s^2), v_s = CONTACT_SLIP sqrt(g dx).
  !> Between two bodies m is the reduced mass of the free ones and mu the larger.
  subroutine contact_forces(nbody, ys, nseg, seg, dx, g)
    integer, intent(in) :: nbody, nseg
    real(dp), intent(inout) :: ys(nbody, N_BODY_COLS)
    real(dp), intent(in) :: seg(nseg, N_SEGMENT_COLS), dx, g
    integer :: j, i, k, m
    real(dp) :: c, s, r, cx, cz, ex, ez, el, f, sd, qx, qz, d, nx, nz, mass, sx, sz, a, su, sw
    ys(:, YCFX) = 0
    ys(:, YCFZ) = 0
    ys(:, YCMOM) = 0
    if (g <= 0 .or. dx <= 0) return
    do j = 1, nbody
      c = cos(ys(j, YTH))
      s = sin(ys(j, YTH))
      r = ys(j, YRADIUS)
      do m = 1, 4
        ! corner circle m's centre (world)
        sx = merge(1.0_dp, -1.0_dp, m == 1 .or. m == 4) * (ys(j, YHALF_W) - r) + ys(j, YGCX)
        sz = merge(1.0_dp, -1.0_dp, m <= 2) * (ys(j, YHALF_H) - r) + ys(j, YGCZ)
        cx = ys(j, YX) + c * sx - s * sz
        cz = ys(j, YZ) + s * sx + c * sz
        if (free(j)) then
          do k = 1, nseg
            ex = seg(k, SEG_X2) - seg(k, SEG_X1)
            ez = seg(k, SEG_Z2) - seg(k, SEG_Z1)
            el = hypot(ex, ez)
            if (el <= 0) cycle
            ex = ex / el
            ez = ez / el
            ! along the segment, and the signed distance to the water's side (left) of its face
            f = (cx - seg(k, SEG_X1)) * ex + (cz - seg(k, SEG_Z1)) * ez
            sd = ex * (cz - seg(k, SEG_Z1)) - ez * (cx - seg(k, SEG_X1))
            ! the segment's velocity at the nearest point (linear along it: rigid motion)
            a = min(1.0_dp, max(0.0_dp, f / el))
            su = (1 - a) * seg(k, SEG_U1) + a * seg(k, SEG_U2)
            sw = (1 - a) * seg(k, SEG_W1) + a * seg(k, SEG_W2)
            if (f >= 0 .and. f <= el) then
              if (sd >= r .or. sd < -dx) cycle
              call push(j, 0, r - sd, -ez, ex, cx + r * ez, cz - r * ex, ys(j, YMASS), ys(j, YFRICTION), su, sw)
            else if (r > 0 .and. sd > 0) then
              ! a rounded corner beyond the segment's end, against that end point
              qx = cx - merge(seg(k, SEG_X1), seg(k, SEG_X2), f < 0)
              qz = cz - merge(seg(k, SEG_Z1), seg(k, SEG_Z2), f < 0)
              d = hypot(qx, qz)
              if (d >= r .or. d <= 0) cycle
              call push(j, 0, r - d, qx / d, qz / d, cx - r * qx / d, cz - r * qz / d, ys(j, YMASS), &
                        ys(j, YFRICTION), su, sw)
            end if
          end do
        end if
        ! against every other body's outline (one of the two free)
        do i = 1, nbody
          if (i == j .or. .not. (free(i) .or. free(j))) cycle
          if (hypot(ys(i, YX) - ys(j, YX), ys(i, YZ) - ys(j, YZ)) > reach(i) + reach(j)) cycle
          call box_distance(nbody, ys, i, cx, cz, d, nx, nz)
          if (d >= r) cycle
          mass = merge(ys(i, YMASS), ys(j, YMASS), free(i) .and. .not. free(j))
          if (free(i) .and. free(j)) mass = ys(i, YMASS) * ys(j, YMASS) / (ys(i, YMASS) + ys(j, YMASS))
          call push(j, i, r - d, nx, nz, cx - r * nx, cz - r * nz, mass, max(ys(i, YFRICTION), ys(j, YFRICTION)), &
                    0.0_dp, 0.0_dp)
        end do
      end do
      if (.not. free(j)) cycle
      ! the walls' convex corners into the body
      do k = 1, nseg
        if (seg(k, SEG_CORNER) < 0.5_dp) cycle
        call box_distance(nbody, ys, j, seg(k, SEG_X1), seg(k, SEG_Z1), d, nx, nz)
        if (d >= 0 .or. d < -dx) cycle
        call push(j, 0, -d, -nx, -nz, seg(k, SEG_X1), seg(k, SEG_Z1), ys(j, YMASS), ys(j, YFRICTION), &
                  seg(k, SEG_U1), seg(k, SEG_W1))
      end do
    end do

  contains

    logical function free(b)
      integer, intent(in) :: b
      free = nint(ys(b, YSURGE)) == DOF_FREE .or. nint(ys(b, YHEAVE)) == DOF_FREE .or. nint(ys(b, YPITCH)) == DOF_FREE
    end function free

    !> Distance from body b's centre of mass that bounds its outline.
    real(dp) function reach(b)
      integer, intent(in) :: b
      reach = hypot(ys(b, YHALF_W), ys(b, YHALF_H)) + hypot(ys(b, YGCX), ys(b, YGCZ))
    end function reach

    !> Overlap p at the world point (px, pz), pushing body a along the unit (ux, uz) and
    !> body b (0: a wall moving at (wu, ww) there) the other way, with the stiffness and
    !> damping of the mass given.
    subroutine push(a, b, p, ux, uz, px, pz, mass, mu, wu, ww)
      integer, intent(in) :: a, b
      real(dp), intent(in) :: p, ux, uz, px, pz, mass, mu, wu, ww
      real(dp) :: k, damp, vx, vz, vn, vt, fn, ft, fx, fz
      k = 0.5_dp * mass * g / (CONTACT_OVERLAP * dx)
      damp = sqrt(2.0_dp * k * mass)
      ! velocity of a's point relative to b's (or the wall's)
      vx = ys(a, YU) - ys(a, YOM) * (pz - ys(a, YZ)) - wu
      vz = ys(a, YW) + ys(a, YOM) * (px - ys(a, YX)) - ww
      if (b > 0) then
        vx = vx - (ys(b, YU) - ys(b, YOM) * (pz - ys(b, YZ)))
        vz = vz - (ys(b, YW) + ys(b, YOM) * (px - ys(b, YX)))
      end if
      vn = vx * ux + vz * uz
      vt = -vx * uz + vz * ux
      fn = max(0.0_dp, k * p - damp * vn)
      ft = -mu * fn * vt / sqrt(vt * vt + (CONTACT_SLIP * sqrt(g * dx))**2)
      fx = fn * ux - ft * uz
      fz = fn * uz + ft * ux
      ys(a, YCFX) = ys(a, YCFX) + fx
      ys(a, YCFZ) = ys(a, YCFZ) + fz
      ys(a, YCMOM) = ys(a, YCMOM) + (px - ys(a, YX)) * fz - (pz - ys(a, YZ)) * fx
      if (b > 0) then
        ys(b, YCFX) = ys(b, YCFX) - fx
        ys(b, YCFZ) = ys(b, YCFZ) - fz
        ys(b, YCMOM) = ys(b, YCMOM) - ((px - ys(b, YX)) * fz - (pz - ys(b, YZ)) * fx)
      end if
    end subroutine push

  end subroutine contact_forces

  !> The paddle's face as a contact segment row: the front chain of paddle particles
  !> (BMOVE = 1 and the largest rest x, front_x0) from its highest particle to its lowest,
  !> moved dx/2 forward along the chain's normal (the face is dx/2 in front of the particle
  !> line, as every wall's), with those two particles' velocities; zero length if the
  !> boundary holds no paddle.
  pure subroutine paddle_face(nb, bs, front_x0, dx, row)
    integer, intent(in) :: nb
    real(dp), intent(in) :: bs(nb, N_BOUNDARY_COLS), front_x0, dx
    real(dp), intent(out) :: row(N_SEGMENT_COLS)
    integer :: k, top, low
    real(dp) :: ex, ez, el
    row = 0
    top = 0
    low = 0
    do k = 1, nb
      if (abs(bs(k, BMOVE) - 1.0_dp) > 0.5_dp .or. bs(k, BX0) < front_x0 - 1e-9_dp * max(1.0_dp, abs(front_x0))) cycle
      if (top == 0) then
        top = k
        low = k
      end if
      if (bs(k, BZ0) > bs(top, BZ0)) top = k
      if (bs(k, BZ0) < bs(low, BZ0)) low = k
    end do
    if (top == 0 .or. top == low) return
    ex = bs(low, BX) - bs(top, BX)
    ez = bs(low, BZ) - bs(top, BZ)
    el = hypot(ex, ez)
    ! walked down the face: the water is on the left, (-ez, ex) / el
    row(SEG_X1) = bs(top, BX) - 0.5_dp * dx * ez / el
    row(SEG_Z1) = bs(top, BZ) + 0.5_dp * dx * ex / el
    row(SEG_X2) = bs(low, BX) - 0.5_dp * dx * ez / el
    row(SEG_Z2) = bs(low, BZ) + 0.5_dp * dx * ex / el
    row(SEG_U1) = bs(top, BU)
    row(SEG_W1) = bs(top, BW)
    row(SEG_U2) = bs(low, BU)
    row(SEG_W2) = bs(low, BW)
  end subroutine paddle_face

end module bodies
