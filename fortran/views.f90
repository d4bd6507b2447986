!> Views of one state for the particle loops: pointers into arrays that the stepper
!> owns (nothing outlives the call that made the view), and the neighbour lists. A
!> dispatch routine in interactions.F90 takes four of these instead of forty-odd arrays and
!> unpacks them into the explicit-shape dummies of the loop it picks, where the
!> compiler may assume that no two arrays alias.
module views
  use kinds, only: dp
  use cells, only: HALF_ROWS
  implicit none
  private
  public :: fluid_view, boundary_view, neighbours, rates_view, view_fluid, view_boundary, allocate_neighbours

  !> Fluid particles sorted by cell: position, velocity, density and the terms the
  !> equation of state gives for that density (p/rho^2, sound speed, tensile coefficient).
  type fluid_view
    real(dp), pointer, contiguous :: x(:) => null(), z(:) => null(), u(:) => null(), w(:) => null(), &
                                     rho(:) => null(), po(:) => null(), cs(:) => null(), tn(:) => null()
  end type fluid_view

  !> Boundary particles sorted by cell: the fluid's columns plus the wall normal and
  !> tangent and the distance to the wall (the repulsive force and the ghost pressures).
  type boundary_view
    real(dp), pointer, contiguous :: x(:) => null(), z(:) => null(), u(:) => null(), w(:) => null(), &
                                     rho(:) => null(), po(:) => null(), cs(:) => null(), tn(:) => null(), &
                                     nx(:) => null(), nz(:) => null(), tx(:) => null(), tz(:) => null(), &
                                     db(:) => null()
  end type boundary_view

  !> Who can be whose neighbour, built by the stepper's sort (so owned, not viewed): the
  !> cell of each particle, the first particle of each cell (cstf, cstb: 0:ncell+1), the
  !> active fluid count (those inside the domain, sorted first) and the fluid's half
  !> stencils (cells.f90).
  type neighbours
    integer :: nact = 0
    integer, allocatable :: cellf(:), cstf(:), cellb(:), cstb(:), hrows(:), hfirst(:, :), hlast(:, :)
  end type neighbours

  !> What the rate loops write: acceleration, density rate, the viscous time-step term,
  !> the XSPH correction; the kernel correction matrices they read (l11, l12, l22, set by
  !> compute_kgc) and the per-thread scratch of the symmetric sweeps, work(nf, NACC, threads).
  type rates_view
    real(dp), pointer, contiguous :: ax(:) => null(), az(:) => null(), drho(:) => null(), mumax(:) => null(), &
                                     xsx(:) => null(), xsz(:) => null(), l11(:) => null(), l12(:) => null(), &
                                     l22(:) => null(), work(:, :, :) => null()
  end type rates_view

contains

  !> A fluid view of the given columns: contiguous arrays (or columns) of the caller with
  !> the TARGET attribute, so that the view stays valid after the return (assumed shape
  !> without CONTIGUOUS: never a copy) while the caller keeps them.
  function view_fluid(x, z, u, w, rho, po, cs, tn) result(v)
    real(dp), intent(in), target :: x(:), z(:), u(:), w(:), rho(:)
    real(dp), intent(inout), target :: po(:), cs(:), tn(:)
    type(fluid_view) :: v
    ! a column of a section with a stride would be pointed at as if it were contiguous
    if (.not. (is_contiguous(x) .and. is_contiguous(z) .and. is_contiguous(u) .and. is_contiguous(w) &
               .and. is_contiguous(rho) .and. is_contiguous(po) .and. is_contiguous(cs) .and. is_contiguous(tn))) &
      error stop 'views: a fluid view needs contiguous arrays'
    v%x => x; v%z => z; v%u => u; v%w => w; v%rho => rho
    v%po => po; v%cs => cs; v%tn => tn
  end function view_fluid

  !> A boundary view of the given columns (as view_fluid).
  function view_boundary(x, z, u, w, rho, po, cs, tn, nx, nz, tx, tz, db) result(v)
    real(dp), intent(in), target :: x(:), z(:), u(:), w(:), rho(:), nx(:), nz(:), tx(:), tz(:), db(:)
    real(dp), intent(inout), target :: po(:), cs(:), tn(:)
    type(boundary_view) :: v
    if (.not. (is_contiguous(x) .and. is_contiguous(z) .and. is_contiguous(u) .and. is_contiguous(w) &
               .and. is_contiguous(rho) .and. is_contiguous(po) .and. is_contiguous(cs) .and. is_contiguous(tn) &
               .and. is_contiguous(nx) .and. is_contiguous(nz) .and. is_contiguous(tx) .and. is_contiguous(tz) &
               .and. is_contiguous(db))) &
      error stop 'views: a boundary view needs contiguous arrays'
    v%x => x; v%z => z; v%u => u; v%w => w; v%rho => rho
    v%po => po; v%cs => cs; v%tn => tn
    v%nx => nx; v%nz => nz; v%tx => tx; v%tz => tz; v%db => db
  end function view_boundary

  !> Room for the neighbours of nf fluid and nb boundary particles on a grid of ncell cells.
  subroutine allocate_neighbours(nv, ncell, nf, nb)
    type(neighbours), intent(out) :: nv
    integer, intent(in) :: ncell, nf, nb
    allocate (nv%cellf(nf), nv%cstf(0:ncell + 1), nv%cellb(nb), nv%cstb(0:ncell + 1), nv%hrows(nf), &
              nv%hfirst(HALF_ROWS, nf), nv%hlast(HALF_ROWS, nf))
  end subroutine allocate_neighbours

end module views
