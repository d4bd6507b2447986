!> Cell-linked list kept as a counting sort: particles are reordered by cell so
!> that each cell is a contiguous index range. Cells are numbered row-major
!> (c = iz*ncx + ix), so a run of cells of one row is one index range
!> [cstart(c1), cstart(c2+1)-1] and a stencil is one contiguous loop per row.
!> Rows are as tall as the reach (ROW_REACH = 1 row per reach, reach = support +
!> skin) and columns an eighth of it wide (COL_REACH = 8): cell_ranges gives the
!> full block of 3 rows x 17 columns, clipped_ranges trims each row to the columns
!> that meet the disc of the reach around the particle, and the symmetric sweep's half
!> stencil is two rows (the rest of the own row, the row above). Rows of half the reach
!> (five trimmed rows, three in the half stencil) hold fewer candidates, but at
!> 10-20 neighbours their rows are ~5 candidates long: the vector loop's set-up,
!> remainder and per-row sums then cost more than the extra candidates of taller rows
!> (dam break mid-flow, 1 thread: 4.3-4.8e6 against 5.0-5.5e6 particle-steps/s at
!> h = 1.3 dx, 3.3-3.4e6 against 3.7-3.9e6 at 1.98 dx; benchmarks/RESULTS.md, session 27).
!> A ring of empty ghost cells lets the stencil run without bounds checks.
!> Particles outside the domain box (or with NaN positions) go to a void cell
!> numbered ncell, which sorts last and is in no stencil.
module cells
  use kinds, only: dp
  !$ use omp_lib, only: omp_get_max_threads
  implicit none
  private
  public :: grid_t, make_grid, sort_by_cell, permute_real, permute_int, cell_ranges, clipped_ranges, half_stencils
  public :: ROW_REACH, COL_REACH, STENCIL_ROWS, HALF_ROWS

  integer, parameter :: ROW_REACH = 1, COL_REACH = 8, STENCIL_ROWS = 2 * ROW_REACH + 1, HALF_ROWS = ROW_REACH + 1
  !> bins of the half-width table over 0 <= dz <= reach
  integer, parameter :: NHW = 512

  type :: grid_t
    real(dp) :: xmin, zmin, xmax, zmax, reach, size_x, size_z, inv_x, inv_z, inv_ncx
    integer :: ncx, ncz, ncell
    !> half-width of the disc in columns at row distance dz, rounded up to the bin
    !> of dz: hw_cols(k) >= sqrt(reach^2 - dz^2)/size_x for k = int(dz/reach*NHW)
    real(dp) :: hw_cols(0:NHW)
  end type grid_t

contains

  !> Grid over the box for neighbours within `support` (the reach).
  pure function make_grid(xmin, xmax, zmin, zmax, support) result(g)
    real(dp), intent(in) :: xmin, xmax, zmin, zmax, support
    type(grid_t) :: g
    integer :: k
    g%xmin = xmin
    g%xmax = xmax
    g%zmin = zmin
    g%zmax = zmax
    g%reach = support
    g%size_x = support / COL_REACH
    g%size_z = support / ROW_REACH
    g%inv_x = 1.0_dp / g%size_x
    g%inv_z = 1.0_dp / g%size_z
    g%ncx = max(1, ceiling((xmax - xmin) * g%inv_x)) + 2 * COL_REACH
    g%ncz = max(1, ceiling((zmax - zmin) * g%inv_z)) + 2 * ROW_REACH
    g%ncell = g%ncx * g%ncz
    g%inv_ncx = 1.0_dp / g%ncx
    do k = 0, NHW
      g%hw_cols(k) = (sqrt(max(0.0_dp, 1.0_dp - (real(k, dp) / NHW)**2)) * support + 1.0e-9_dp * support) * g%inv_x
    end do
  end function make_grid

  !> Cell of every particle, the counting-sort order (order(i) = old index of the
  !> particle now at i) and cstart(0:ncell+1), cstart(c) = first index in cell c.
  !> fill(0:ncell+1) and ucell(n) are scratch: a caller that sorts every step passes
  !> its own (an allocation of ncell integers per step costs page faults); without
  !> them the routine allocates.
  subroutine sort_by_cell(g, n, x, z, cell, cstart, order, fill, ucell)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: n
    real(dp), intent(in) :: x(n), z(n)
    integer, intent(out) :: cell(n), cstart(0:g%ncell + 1), order(n)
    integer, intent(inout), optional :: fill(0:g%ncell + 1), ucell(n)
    integer, allocatable :: own_fill(:), own_ucell(:)
    if (present(fill) .and. present(ucell)) then
      call counting_sort(g, n, x, z, cell, cstart, order, fill, ucell)
    else
      allocate (own_fill(0:g%ncell + 1), own_ucell(n))
      call counting_sort(g, n, x, z, cell, cstart, order, own_fill, own_ucell)
    end if
  end subroutine sort_by_cell

  subroutine counting_sort(g, n, x, z, cell, cstart, order, fill, ucell)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: n
    real(dp), intent(in) :: x(n), z(n)
    integer, intent(out) :: cell(n), cstart(0:g%ncell + 1), order(n)
    integer, intent(inout) :: fill(0:g%ncell + 1), ucell(n)
    ! The grid has many cells per particle (an eighth of the reach wide, and room above the
    ! tank for splashes), most of them empty: the cell-wise passes (count, prefix sum, fill)
    ! run over the occupied span clo..chi only, in blocks on all threads, and the cells
    ! outside it take their constant starts, also in blocks.
    ! The particle-wise count and scatter run on all threads too, each thread over its own
    ! run of cells (split where the previous order puts the thread's share of particles) and
    ! over all particles in index order, so the order within a cell is the serial one.
    integer, parameter :: NBLK = 64
    integer :: i, ix, iz, c, k, lo, hi, run, bsize, clo, chi, nvoid, nsplit, bsum(NBLK), boff(NBLK)
    integer, allocatable :: csplit(:)

    clo = g%ncell
    chi = -1
    nvoid = 0
    !$omp parallel do schedule(static) private(ix, iz, c) reduction(min:clo) reduction(max:chi) reduction(+:nvoid)
    do i = 1, n
      ! the comparisons are false for NaN, which sends such particles to the void
      if (x(i) >= g%xmin .and. x(i) <= g%xmax .and. z(i) >= g%zmin .and. z(i) <= g%zmax) then
        ix = min(COL_REACH + int((x(i) - g%xmin) * g%inv_x), g%ncx - 1 - COL_REACH)
        iz = min(ROW_REACH + int((z(i) - g%zmin) * g%inv_z), g%ncz - 1 - ROW_REACH)
        c = iz * g%ncx + ix
        clo = min(clo, c)
        chi = max(chi, c)
      else
        c = g%ncell
        nvoid = nvoid + 1
      end if
      ucell(i) = c
    end do
    if (chi < clo) then
      ! every particle in the void (or none at all)
      clo = 0
      chi = -1
    end if
    ! the threads' runs of cells: thread k takes cells csplit(k-1)+1 .. csplit(k) (the void
    ! cell with the last); split at the cells of particles n k / nsplit, which the previous
    ! step's order leaves close to the k-th share
    nsplit = 1
    !$ nsplit = max(1, min(omp_get_max_threads(), n / 1024))
    allocate (csplit(0:nsplit))
    csplit(0) = clo - 1
    do k = 1, nsplit - 1
      csplit(k) = min(chi, max(csplit(k - 1), ucell(max(1, (n * k) / nsplit))))
    end do
    csplit(nsplit) = g%ncell
    ! counts of the occupied cells, shifted by one: cstart(c + 1) counts cell c
    bsize = max(1, (chi - clo + 1 + NBLK - 1) / NBLK)
    !$omp parallel do schedule(static) private(lo, hi)
    do k = 1, NBLK
      lo = clo + (k - 1) * bsize + 1
      hi = min(chi + 1, clo + k * bsize)
      if (lo <= hi) cstart(lo:hi) = 0
    end do
    !$omp parallel do schedule(static) private(i, c)
    do k = 1, nsplit
      do i = 1, n
        c = ucell(i)
        if (c > csplit(k - 1) .and. c <= csplit(k) .and. c < g%ncell) cstart(c + 1) = cstart(c + 1) + 1
      end do
    end do
    ! inclusive prefix sum over clo+1..chi+1 in blocks: block sums, their running offsets
    ! (from cstart(clo) = 1), then each block
    !$omp parallel do schedule(static) private(lo, hi)
    do k = 1, NBLK
      lo = clo + (k - 1) * bsize + 1
      hi = min(chi + 1, clo + k * bsize)
      bsum(k) = 0
      if (lo <= hi) bsum(k) = sum(cstart(lo:hi))
    end do
    boff(1) = 1
    do k = 2, NBLK
      boff(k) = boff(k - 1) + bsum(k - 1)
    end do
    !$omp parallel do schedule(static) private(lo, hi, run, c)
    do k = 1, NBLK
      lo = clo + (k - 1) * bsize + 1
      hi = min(chi + 1, clo + k * bsize)
      run = boff(k)
      do c = lo, hi
        run = run + cstart(c)
        cstart(c) = run
        fill(c) = run
      end do
    end do
    ! below the span every cell starts at 1, above it at the first void particle
    cstart(0:clo) = 1
    fill(clo) = 1
    bsize = max(1, (g%ncell - chi - 1 + NBLK - 1) / NBLK)
    !$omp parallel do schedule(static) private(lo, hi)
    do k = 1, NBLK
      lo = chi + 2 + (k - 1) * bsize
      hi = min(g%ncell, chi + 1 + k * bsize)
      if (lo <= hi) cstart(lo:hi) = n - nvoid + 1
    end do
    cstart(g%ncell + 1) = n + 1
    fill(g%ncell) = n - nvoid + 1
    !$omp parallel do schedule(static) private(i, c)
    do k = 1, nsplit
      do i = 1, n
        c = ucell(i)
        if (c > csplit(k - 1) .and. c <= csplit(k)) then
          order(fill(c)) = i
          cell(fill(c)) = c
          fill(c) = fill(c) + 1
        end if
      end do
    end do
  end subroutine counting_sort

  subroutine permute_real(n, order, a, scratch)
    integer, intent(in) :: n, order(n)
    real(dp), intent(inout) :: a(n)
    real(dp), intent(inout) :: scratch(n)
    integer :: i
    !$omp parallel do schedule(static)
    do i = 1, n
      scratch(i) = a(order(i))
    end do
    !$omp parallel do schedule(static)
    do i = 1, n
      a(i) = scratch(i)
    end do
  end subroutine permute_real

  subroutine permute_int(n, order, a)
    integer, intent(in) :: n, order(n)
    integer, intent(inout) :: a(n)
    integer, allocatable :: scratch(:)
    allocate (scratch(n))
    scratch = a(order)
    a = scratch
  end subroutine permute_int

  !> The row ranges of the full stencil around cell c: rows iz-ROW_REACH..iz+ROW_REACH,
  !> columns ix-COL_REACH..ix+COL_REACH.
  pure subroutine cell_ranges(g, cstart, c, first, last)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: cstart(0:g%ncell + 1), c
    integer, intent(out) :: first(STENCIL_ROWS), last(STENCIL_ROWS)
    integer :: row, cc
    do row = 1, STENCIL_ROWS
      cc = c + (row - 1 - ROW_REACH) * g%ncx
      first(row) = cstart(cc - COL_REACH)
      last(row) = cstart(cc + COL_REACH + 1) - 1
    end do
  end subroutine cell_ranges

  !> The stencil rows of a particle at (xa, za) in cell c, each trimmed to the columns
  !> that meet the disc of radius g%reach around it (exact geometry with a hair of
  !> slack, so nothing within the reach is missed): all rows, for the gathering loops.
  !> nrows ranges are returned; an empty one has last < first. The symmetric sweep's
  !> half of it (the particle's own row after it, then the rows above) is half_stencils',
  !> trimmed the same way; tests/test_cells.py checks both against brute force.
  pure subroutine clipped_ranges(g, cstart, c, xa, za, nrows, first, last)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: cstart(0:g%ncell + 1), c
    real(dp), intent(in) :: xa, za
    integer, intent(out) :: nrows, first(STENCIL_ROWS), last(STENCIL_ROWS)
    integer :: ix, iz, j, base, lo, hi
    real(dp) :: zlo, dz, hw, slack, xrel, inv_reach
    ! the row by a floating-point product, not an integer division (exact: the
    ! +0.5 keeps the quotient half a cell away from an integer)
    iz = int((c + 0.5_dp) * g%inv_ncx)
    ix = c - iz * g%ncx
    slack = 1.0e-9_dp * g%reach
    inv_reach = NHW / g%reach
    xrel = (xa - g%xmin) * g%inv_x
    nrows = 0
    first = 1
    last = 0
    do j = -ROW_REACH, ROW_REACH
      ! distance from za to the z-interval of row iz+j
      zlo = g%zmin + (iz + j - ROW_REACH) * g%size_z
      dz = max(0.0_dp, zlo - za, za - (zlo + g%size_z))
      if (dz > g%reach + slack) cycle
      ! a table instead of sqrt(): the square root was most of this routine's time
      hw = g%hw_cols(min(NHW, int(dz * inv_reach)))
      base = (iz + j) * g%ncx
      ! int() truncates towards zero, which only differs from floor() left of the
      ! box, where the columns are ghosts (and lo is clamped to the block anyway)
      hi = min(ix + COL_REACH, COL_REACH + int(xrel + hw))
      lo = max(ix - COL_REACH, COL_REACH + int(xrel - hw))
      nrows = nrows + 1
      first(nrows) = cstart(base + lo)
      last(nrows) = cstart(base + hi + 1) - 1
    end do
  end subroutine clipped_ranges

  !> The half stencil of particles 1..n (clipped_ranges' rows, in the particle's own row only
  !> those after it, and no rows below) at the
  !> positions of the sort. The reach covers the support plus the skin, and no particle
  !> moves more than half the skin in a step, so these ranges serve both rate
  !> evaluations of the step: they are worked out once per step.
  subroutine half_stencils(g, cstart, n, cell, x, z, hrows, hfirst, hlast)
    type(grid_t), intent(in) :: g
    integer, intent(in) :: cstart(0:g%ncell + 1), n, cell(n)
    real(dp), intent(in) :: x(n), z(n)
    integer, intent(out) :: hrows(n), hfirst(HALF_ROWS, n), hlast(HALF_ROWS, n)
    ! a loop of its own rather than a call of clipped_ranges per particle: the call with its
    ! scratch rows cost more than the ranges themselves
    integer :: a, j, nr, ix, iz, base, lo, hi
    real(dp) :: zlo, dz, hw, slack, xrel, inv_reach
    slack = 1.0e-9_dp * g%reach
    inv_reach = NHW / g%reach
    !$omp parallel do schedule(static) private(j, nr, ix, iz, base, lo, hi, zlo, dz, hw, xrel)
    do a = 1, n
      iz = int((cell(a) + 0.5_dp) * g%inv_ncx)
      ix = cell(a) - iz * g%ncx
      xrel = (x(a) - g%xmin) * g%inv_x
      nr = 0
      do j = 0, ROW_REACH
        zlo = g%zmin + (iz + j - ROW_REACH) * g%size_z
        dz = max(0.0_dp, zlo - z(a), z(a) - (zlo + g%size_z))
        if (dz > g%reach + slack) cycle
        hw = g%hw_cols(min(NHW, int(dz * inv_reach)))
        base = (iz + j) * g%ncx
        hi = min(ix + COL_REACH, COL_REACH + int(xrel + hw))
        nr = nr + 1
        if (j == 0) then
          hfirst(nr, a) = a + 1
          hlast(nr, a) = cstart(base + max(hi, ix) + 1) - 1
        else
          lo = max(ix - COL_REACH, COL_REACH + int(xrel - hw))
          hfirst(nr, a) = cstart(base + lo)
          hlast(nr, a) = cstart(base + hi + 1) - 1
        end if
      end do
      hrows(a) = nr
      do j = nr + 1, HALF_ROWS
        hfirst(j, a) = 1
        hlast(j, a) = 0
      end do
    end do
  end subroutine half_stencils

end module cells
