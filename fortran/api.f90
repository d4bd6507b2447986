!> The f2py-facing entry points: plain external subroutines with explicit-shape
!> arrays, so that numpy arrays pass through without copies. Python owns every
!> array; nothing here keeps state between calls.
!> Array sizes are taken from the arrays (f2py infers them) and checked here; rp is the
!> N_REAL slots followed by any paddle modes (params.f90).

!> Advance the simulation until t_end or max_steps steps, whichever first.
!> ys holds one row per floating body (nbody may be 0).
subroutine sph_advance(nf, nfc, fs, fid, nb, nbc, bs, bid, nbody, nyc, ys, nps, ps, nrp, rp, nip, ip, t, dt, step, &
                       t_end, max_steps, dtlog, nsteps, status, ninfo, info)
  use kinds, only: dp
  use layout, only: N_INT, N_INFO, N_PADDLE_STATE, N_FLUID_COLS, N_BOUNDARY_COLS, N_BODY_COLS
  use params, only: valid_real_count
  use stepper, only: advance
  implicit none
  ! the column counts come in with the arrays (f2py takes them from their shapes)
  integer, intent(in) :: nf, nfc, nb, nbc, nbody, nyc, nps, nrp, nip, max_steps, ninfo
  real(dp), intent(inout) :: fs(nf, nfc), bs(nb, nbc), ys(nbody, nyc), ps(nps)
  integer, intent(inout) :: fid(nf), bid(nb)
  real(dp), intent(in) :: rp(nrp)
  integer, intent(in) :: ip(nip)
  real(dp), intent(inout) :: t, dt
  integer, intent(inout) :: step
  real(dp), intent(in) :: t_end
  real(dp), intent(out) :: dtlog(max_steps), info(ninfo)
  integer, intent(out) :: nsteps, status
  if ((.not. valid_real_count(nrp, ip)) .or. nip /= N_INT .or. ninfo /= N_INFO .or. nps /= N_PADDLE_STATE .or. nfc /= N_FLUID_COLS &
      .or. nbc /= N_BOUNDARY_COLS .or. nyc /= N_BODY_COLS) &
    error stop 'sph_advance: array sizes differ from the calling convention (python/sphflume/layout.py)'
  call advance(nf, fs, fid, nb, bs, bid, nbody, ys, ps, rp, ip, t, dt, step, t_end, max_steps, dtlog, nsteps, &
               status, info)
end subroutine sph_advance

!> The checksum of the calling convention this core was built with (layout.py digest()):
!> Python refuses a core built from another table.
subroutine sph_layout(digest)
  use layout, only: LAYOUT_DIGEST
  implicit none
  integer, intent(out) :: digest
  digest = LAYOUT_DIGEST
end subroutine sph_layout

!> Kernel value W and gradient factor F (grad_a W = F r_ab) at distances r.
subroutine sph_kernel(kernel, h, n, r, w, f)
  use kinds, only: dp
  use kernels, only: kernel_alpha, kernel_w, kernel_f
  implicit none
  integer, intent(in) :: kernel, n
  real(dp), intent(in) :: h, r(n)
  real(dp), intent(out) :: w(n), f(n)
  real(dp) :: alpha
  alpha = kernel_alpha(kernel, h)
  w = alpha * kernel_w(kernel, r / h)
  f = alpha / (h * h) * kernel_f(kernel, r / h)
end subroutine sph_kernel

!> Tait pressure, sound speed and elastic energy per unit mass for densities rho.
subroutine sph_eos(n, rho, rho0, c0, gamma, p, c, e)
  use kinds, only: dp
  use eos, only: tait_b, tait_pressure, tait_sound_speed, tait_internal_energy
  implicit none
  integer, intent(in) :: n
  real(dp), intent(in) :: rho(n), rho0, c0, gamma
  real(dp), intent(out) :: p(n), c(n), e(n)
  real(dp) :: b
  b = tait_b(rho0, c0, gamma)
  p = tait_pressure(rho, rho0, b, gamma)
  c = tait_sound_speed(rho, rho0, c0, gamma)
  e = tait_internal_energy(rho, rho0, b, gamma)
end subroutine sph_eos

!> Density that gives pressure p (hydrostatic start).
subroutine sph_density_for_pressure(n, p, rho0, c0, gamma, rho)
  use kinds, only: dp
  use eos, only: tait_b, tait_density
  implicit none
  integer, intent(in) :: n
  real(dp), intent(in) :: p(n), rho0, c0, gamma
  real(dp), intent(out) :: rho(n)
  rho = tait_density(p, rho0, tait_b(rho0, c0, gamma), gamma)
end subroutine sph_density_for_pressure

!> Neighbour lists from the cell-linked list: for each particle (original order)
!> the indices (1-based, original order) of all particles within radius,
!> itself included. count > maxnb means the list was cut. method picks the
!> stencil under test: 0 the full block of cells (cell_ranges), 1 the rows trimmed
!> to the disc (clipped_ranges), 2 the trimmed half stencil of the symmetric pair
!> loops (half_stencils, as the stepper builds it), each pair found once and entered
!> for both particles.
subroutine sph_neighbours(n, x, z, radius, xmin, xmax, zmin, zmax, maxnb, method, counts, nbr)
  use kinds, only: dp
  use cells, only: grid_t, make_grid, sort_by_cell, cell_ranges, clipped_ranges, half_stencils, STENCIL_ROWS, &
                   HALF_ROWS
  implicit none
  integer, intent(in) :: n, maxnb, method
  real(dp), intent(in) :: x(n), z(n), radius, xmin, xmax, zmin, zmax
  integer, intent(out) :: counts(n), nbr(maxnb, n)
  type(grid_t) :: g
  integer, allocatable :: cell(:), cstart(:), order(:), hrows(:), hfirst(:, :), hlast(:, :)
  real(dp), allocatable :: xs(:), zs(:)
  integer :: i, a, b, row, nrows, nact, first(STENCIL_ROWS), last(STENCIL_ROWS)
  g = make_grid(xmin, xmax, zmin, zmax, radius)
  allocate (cell(n), cstart(0:g%ncell + 1), order(n), xs(n), zs(n))
  call sort_by_cell(g, n, x, z, cell, cstart, order)
  xs = x(order)
  zs = z(order)
  counts = 0
  nbr = 0
  nact = cstart(g%ncell) - 1
  allocate (hrows(n), hfirst(HALF_ROWS, n), hlast(HALF_ROWS, n))
  if (method == 2) call half_stencils(g, cstart, nact, cell, xs, zs, hrows, hfirst, hlast)
  do i = 1, nact
    a = order(i)
    select case (method)
    case (0)
      call cell_ranges(g, cstart, cell(i), first, last)
      nrows = STENCIL_ROWS
    case (1)
      call clipped_ranges(g, cstart, cell(i), xs(i), zs(i), nrows, first, last)
    case default
      nrows = hrows(i)
      first(1:HALF_ROWS) = hfirst(:, i)
      last(1:HALF_ROWS) = hlast(:, i)
      call add(a, a)  ! the half stencil starts after the particle itself
    end select
    do row = 1, nrows
      do b = first(row), last(row)
        if ((xs(i) - xs(b))**2 + (zs(i) - zs(b))**2 <= radius * radius) then
          call add(a, order(b))
          if (method == 2) call add(order(b), a)
        end if
      end do
    end do
  end do
contains
  subroutine add(p, q)
    integer, intent(in) :: p, q
    counts(p) = counts(p) + 1
    if (counts(p) <= maxnb) nbr(counts(p), p) = q
  end subroutine add
end subroutine sph_neighbours


!> All rates at one state, without stepping (tests and diagnostics); bforce gets
!> the fluid force (fx, fz, moment about the centre of mass) on each body.
subroutine sph_rates(nf, nfc, fs, nb, nbc, bs, nbody, nyc, ys, nrp, rp, nip, ip, with_xsph, ax, az, drho, xsx, xsz, &
                     drhob, bforce)
  use kinds, only: dp
  use layout, only: N_INT, N_FLUID_COLS, N_BOUNDARY_COLS, N_BODY_COLS
  use params, only: valid_real_count
  use stepper, only: evaluate_rates
  implicit none
  integer, intent(in) :: nf, nfc, nb, nbc, nbody, nyc, nrp, nip
  !> 1: the loop variant with the XSPH sums (the stepper's rates at n), 0: without (at n+1/2)
  integer, intent(in) :: with_xsph
  real(dp), intent(in) :: fs(nf, nfc), bs(nb, nbc), ys(nbody, nyc), rp(nrp)
  integer, intent(in) :: ip(nip)
  real(dp), intent(out) :: ax(nf), az(nf), drho(nf), xsx(nf), xsz(nf), drhob(nb), bforce(nbody, 3)
  if ((.not. valid_real_count(nrp, ip)) .or. nip /= N_INT .or. nfc /= N_FLUID_COLS .or. nbc /= N_BOUNDARY_COLS .or. nyc /= N_BODY_COLS) &
    error stop 'sph_rates: array sizes differ from the calling convention (python/sphflume/layout.py)'
  call evaluate_rates(with_xsph /= 0, nf, fs, nb, bs, nbody, ys, rp, ip, ax, az, drho, xsx, xsz, drhob, bforce)
end subroutine sph_rates

!> Free-surface elevation at x = xg from the particles (see records.f90).
subroutine sph_surface_elevation(n, x, z, vol, xg, h, kernel, swl, dz, eta)
  use kinds, only: dp
  use records, only: surface_elevation
  implicit none
  integer, intent(in) :: n, kernel
  real(dp), intent(in) :: x(n), z(n), vol(n), xg, h, swl, dz
  real(dp), intent(out) :: eta
  logical, allocatable :: active(:)
  allocate (active(n))
  active = .true.
  eta = surface_elevation(n, x, z, vol, active, xg, h, kernel, swl, dz)
end subroutine sph_surface_elevation

!> The density the case's filter (Shepard or MLS) gives each fluid particle at this state.
subroutine sph_density_filter(nf, nfc, fs, nb, nbc, bs, nrp, rp, nip, ip, rho_new)
  use kinds, only: dp
  use layout, only: N_INT, N_FLUID_COLS, N_BOUNDARY_COLS
  use params, only: valid_real_count
  use stepper, only: filtered_density
  implicit none
  integer, intent(in) :: nf, nfc, nb, nbc, nrp, nip
  real(dp), intent(in) :: fs(nf, nfc), bs(nb, nbc), rp(nrp)
  integer, intent(in) :: ip(nip)
  real(dp), intent(out) :: rho_new(nf)
  if ((.not. valid_real_count(nrp, ip)) .or. nip /= N_INT .or. nfc /= N_FLUID_COLS .or. nbc /= N_BOUNDARY_COLS) &
    error stop 'sph_density_filter: array sizes differ from the calling convention (python/sphflume/layout.py)'
  call filtered_density(nf, fs, nb, bs, rp, ip, rho_new)
end subroutine sph_density_filter

!> Paddle particles at their positions at time t from their rest positions (the
!> scene's start for a paddle that does not start at rest).
subroutine sph_place_paddle(nb, nbc, bs, nrp, rp, nip, ip, t)
  use kinds, only: dp
  use layout, only: N_INT, N_BOUNDARY_COLS
  use params, only: valid_real_count
  use stepper, only: place_paddle
  implicit none
  integer, intent(in) :: nb, nbc, nrp, nip
  real(dp), intent(inout) :: bs(nb, nbc)
  real(dp), intent(in) :: rp(nrp), t
  integer, intent(in) :: ip(nip)
  if ((.not. valid_real_count(nrp, ip)) .or. nip /= N_INT .or. nbc /= N_BOUNDARY_COLS) &
    error stop 'sph_place_paddle: array sizes differ from the calling convention (python/sphflume/layout.py)'
  call place_paddle(nb, bs, rp, ip, t)
end subroutine sph_place_paddle

!> Contact force and moment on each body (its columns CFX, CFZ, CMOM of ys) from the
!> wall segments seg (rows of the layout's SEG_* columns) and the other bodies, at
!> spacing dx and gravity g (bodies.f90 contact_forces). For tests.
subroutine sph_contact_forces(nbody, nyc, ys, nseg, nsc, seg, dx, g)
  use kinds, only: dp
  use layout, only: N_BODY_COLS, N_SEGMENT_COLS
  use bodies, only: contact_forces
  implicit none
  integer, intent(in) :: nbody, nyc, nseg, nsc
  real(dp), intent(inout) :: ys(nbody, nyc)
  real(dp), intent(in) :: seg(nseg, nsc), dx, g
  if (nyc /= N_BODY_COLS .or. nsc /= N_SEGMENT_COLS) &
    error stop 'sph_contact_forces: array sizes differ from the calling convention (python/sphflume/layout.py)'
  call contact_forces(nbody, ys, nseg, seg, dx, g)
end subroutine sph_contact_forces

!> The paddle's face as a contact segment (one row of the layout's SEG_* columns) from the
!> boundary state bs as placed (bodies.f90 paddle_face). For tests.
subroutine sph_paddle_face(nb, nbc, bs, dx, nsc, row)
  use kinds, only: dp
  use layout, only: N_BOUNDARY_COLS, N_SEGMENT_COLS, BX0, BMOVE
  use bodies, only: paddle_face
  implicit none
  integer, intent(in) :: nb, nbc, nsc
  real(dp), intent(in) :: bs(nb, nbc), dx
  real(dp), intent(out) :: row(nsc)
  if (nbc /= N_BOUNDARY_COLS .or. nsc /= N_SEGMENT_COLS) &
    error stop 'sph_paddle_face: array sizes differ from the calling convention (python/sphflume/layout.py)'
  row = 0
  if (.not. any(abs(bs(:, BMOVE) - 1.0_dp) < 0.5_dp)) return
  call paddle_face(nb, bs, maxval(bs(:, BX0), mask=abs(bs(:, BMOVE) - 1.0_dp) < 0.5_dp), dx, row)
end subroutine sph_paddle_face
