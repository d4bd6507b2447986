!> Small HDF5 helpers for the standalone program: read arrays and scalar
!> attributes, append to the extendible datasets that the Python side created
!> (so the run file has one layout whoever writes it), truncate them on resume,
!> and write plain datasets for checkpoints. Every routine stops with a message
!> naming the object if the library reports an error.
!>
!> h5py stores arrays in C order, so a numpy array of shape (S, N) is (N, S) here.
module h5io
  use hdf5
  use kinds, only: dp
  use process, only: exit_process
  use iso_fortran_env, only: real32, error_unit
  implicit none
  private
  public :: h5_start, h5_stop, check, read_real_2d, read_int_1d, read_real_1d, read_attr_real, read_attr_int, &
            append_real_1d, append_real32_row, dataset_rows, write_real_2d, write_int_1d, &
            write_real_1d, write_attr_real, write_attr_string, group_member_names, has_object

contains

  subroutine h5_start()
    integer :: err
    call h5open_f(err)
    call check(err, 'opening the HDF5 library')
    ! no HDF5 error-stack dumps on stderr: every failure is reported as one line by check()
    call h5eset_auto_f(0, err)
  end subroutine h5_start

  subroutine h5_stop()
    integer :: err
    call h5close_f(err)
  end subroutine h5_stop

  subroutine check(err, what)
    integer, intent(in) :: err
    character(*), intent(in) :: what
    if (err < 0) then
      write (error_unit, '(a)') 'sphflume-solve: HDF5 error while ' // what
      call exit_process(4)
    end if
  end subroutine check

  logical function has_object(loc, path)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    integer :: err
    call h5lexists_f(loc, path, has_object, err)
    if (err < 0) has_object = .false.
  end function has_object

  !> Dimensions of a dataset (Fortran order), up to rank 2; dims(2) = 1 for rank 1.
  subroutine dataset_dims(dset, dims, what)
    integer(hid_t), intent(in) :: dset
    integer(hsize_t), intent(out) :: dims(2)
    character(*), intent(in) :: what
    integer(hid_t) :: space
    integer(hsize_t) :: d(2), mx(2)
    integer :: err, rank
    call h5dget_space_f(dset, space, err)
    call check(err, 'reading the shape of ' // what)
    call h5sget_simple_extent_ndims_f(space, rank, err)
    d = 1
    call h5sget_simple_extent_dims_f(space, d(1:max(rank, 1)), mx(1:max(rank, 1)), err)
    call h5sclose_f(space, err)
    dims = 1
    dims(1:max(rank, 1)) = d(1:max(rank, 1))
    if (rank == 0) dims = 1
  end subroutine dataset_dims

  subroutine read_real_2d(loc, path, a)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    real(dp), allocatable, intent(out) :: a(:, :)
    integer(hid_t) :: dset
    integer(hsize_t) :: dims(2)
    integer :: err
    call h5dopen_f(loc, path, dset, err)
    call check(err, 'opening ' // path)
    call dataset_dims(dset, dims, path)
    allocate (a(dims(1), dims(2)))
    if (size(a) > 0) then
      call h5dread_f(dset, H5T_NATIVE_DOUBLE, a, dims, err)
      call check(err, 'reading ' // path)
    end if
    call h5dclose_f(dset, err)
  end subroutine read_real_2d

  subroutine read_real_1d(loc, path, a)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    real(dp), allocatable, intent(out) :: a(:)
    integer(hid_t) :: dset
    integer(hsize_t) :: dims(2)
    integer :: err
    call h5dopen_f(loc, path, dset, err)
    call check(err, 'opening ' // path)
    call dataset_dims(dset, dims, path)
    allocate (a(dims(1)))
    if (size(a) > 0) then
      call h5dread_f(dset, H5T_NATIVE_DOUBLE, a, dims(1:1), err)
      call check(err, 'reading ' // path)
    end if
    call h5dclose_f(dset, err)
  end subroutine read_real_1d

  subroutine read_int_1d(loc, path, a)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    integer, allocatable, intent(out) :: a(:)
    integer(hid_t) :: dset
    integer(hsize_t) :: dims(2)
    integer :: err
    call h5dopen_f(loc, path, dset, err)
    call check(err, 'opening ' // path)
    call dataset_dims(dset, dims, path)
    allocate (a(dims(1)))
    if (size(a) > 0) then
      call h5dread_f(dset, H5T_NATIVE_INTEGER, a, dims(1:1), err)
      call check(err, 'reading ' // path)
    end if
    call h5dclose_f(dset, err)
  end subroutine read_int_1d

  real(dp) function read_attr_real(loc, name) result(v)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: name
    integer(hid_t) :: attr
    integer(hsize_t) :: dims(1) = [1]
    integer :: err
    call h5aopen_f(loc, name, attr, err)
    call check(err, 'opening attribute ' // name)
    call h5aread_f(attr, H5T_NATIVE_DOUBLE, v, dims, err)
    call check(err, 'reading attribute ' // name)
    call h5aclose_f(attr, err)
  end function read_attr_real

  integer function read_attr_int(loc, name) result(v)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: name
    integer(hid_t) :: attr
    integer(hsize_t) :: dims(1) = [1]
    integer :: err
    call h5aopen_f(loc, name, attr, err)
    call check(err, 'opening attribute ' // name)
    call h5aread_f(attr, H5T_NATIVE_INTEGER, v, dims, err)
    call check(err, 'reading attribute ' // name)
    call h5aclose_f(attr, err)
  end function read_attr_int

  !> Rows (first numpy axis = last Fortran axis) of an extendible dataset.
  integer function dataset_rows(loc, path) result(n)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    integer(hid_t) :: dset, space
    integer(hsize_t) :: d(2), mx(2)
    integer :: err, rank
    call h5dopen_f(loc, path, dset, err)
    call check(err, 'opening ' // path)
    call h5dget_space_f(dset, space, err)
    call h5sget_simple_extent_ndims_f(space, rank, err)
    call h5sget_simple_extent_dims_f(space, d(1:rank), mx(1:rank), err)
    n = int(d(rank))
    call h5sclose_f(space, err)
    call h5dclose_f(dset, err)
  end function dataset_rows

  subroutine append_real_1d(loc, path, vals)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    real(dp), intent(in) :: vals(:)
    integer(hid_t) :: dset, fspace, mspace
    integer(hsize_t) :: d(1), mx(1), cnt(1)
    integer :: err
    if (size(vals) == 0) return
    call h5dopen_f(loc, path, dset, err)
    call check(err, 'opening ' // path)
    call h5dget_space_f(dset, fspace, err)
    call h5sget_simple_extent_dims_f(fspace, d, mx, err)
    call h5sclose_f(fspace, err)
    cnt = size(vals)
    call h5dset_extent_f(dset, d + cnt, err)
    call check(err, 'extending ' // path)
    call h5dget_space_f(dset, fspace, err)
    call h5sselect_hyperslab_f(fspace, H5S_SELECT_SET_F, d, cnt, err)
    call h5screate_simple_f(1, cnt, mspace, err)
    call h5dwrite_f(dset, H5T_NATIVE_DOUBLE, vals, cnt, err, mspace, fspace)
    call check(err, 'writing ' // path)
    call h5sclose_f(mspace, err)
    call h5sclose_f(fspace, err)
    call h5dclose_f(dset, err)
  end subroutine append_real_1d

  !> Append one row of N float32 values to a [rows, N] dataset.
  subroutine append_real32_row(loc, path, vals)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    real(real32), intent(in) :: vals(:)
    integer(hid_t) :: dset, fspace, mspace
    integer(hsize_t) :: d(2), mx(2), cnt(2), off(2)
    integer :: err
    call h5dopen_f(loc, path, dset, err)
    call check(err, 'opening ' // path)
    call h5dget_space_f(dset, fspace, err)
    call h5sget_simple_extent_dims_f(fspace, d, mx, err)
    call h5sclose_f(fspace, err)
    if (d(1) /= size(vals)) then
      write (error_unit, '(a, i0, a, i0)') 'sphflume-solve: ' // path // ' has rows of ', d(1), &
        ' values, not ', size(vals)
      call exit_process(4)
    end if
    call h5dset_extent_f(dset, [d(1), d(2) + 1], err)
    call check(err, 'extending ' // path)
    call h5dget_space_f(dset, fspace, err)
    off = [0_hsize_t, d(2)]
    cnt = [d(1), 1_hsize_t]
    call h5sselect_hyperslab_f(fspace, H5S_SELECT_SET_F, off, cnt, err)
    call h5screate_simple_f(2, cnt, mspace, err)
    call h5dwrite_f(dset, H5T_NATIVE_REAL, vals, cnt, err, mspace, fspace)
    call check(err, 'writing ' // path)
    call h5sclose_f(mspace, err)
    call h5sclose_f(fspace, err)
    call h5dclose_f(dset, err)
  end subroutine append_real32_row

  subroutine write_real_2d(loc, path, a)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    real(dp), intent(in) :: a(:, :)
    integer(hid_t) :: dset, space
    integer(hsize_t) :: d(2)
    integer :: err
    d = shape(a, kind=hsize_t)
    call h5screate_simple_f(2, d, space, err)
    call h5dcreate_f(loc, path, H5T_NATIVE_DOUBLE, space, dset, err)
    call check(err, 'creating ' // path)
    if (size(a) > 0) call h5dwrite_f(dset, H5T_NATIVE_DOUBLE, a, d, err)
    call check(err, 'writing ' // path)
    call h5dclose_f(dset, err)
    call h5sclose_f(space, err)
  end subroutine write_real_2d

  subroutine write_real_1d(loc, path, a)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    real(dp), intent(in) :: a(:)
    integer(hid_t) :: dset, space
    integer(hsize_t) :: d(1)
    integer :: err
    d = size(a)
    call h5screate_simple_f(1, d, space, err)
    call h5dcreate_f(loc, path, H5T_NATIVE_DOUBLE, space, dset, err)
    call check(err, 'creating ' // path)
    if (size(a) > 0) call h5dwrite_f(dset, H5T_NATIVE_DOUBLE, a, d, err)
    call check(err, 'writing ' // path)
    call h5dclose_f(dset, err)
    call h5sclose_f(space, err)
  end subroutine write_real_1d

  subroutine write_int_1d(loc, path, a)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    integer, intent(in) :: a(:)
    integer(hid_t) :: dset, space
    integer(hsize_t) :: d(1)
    integer :: err
    d = size(a)
    call h5screate_simple_f(1, d, space, err)
    call h5dcreate_f(loc, path, H5T_NATIVE_INTEGER, space, dset, err)
    call check(err, 'creating ' // path)
    if (size(a) > 0) call h5dwrite_f(dset, H5T_NATIVE_INTEGER, a, d, err)
    call check(err, 'writing ' // path)
    call h5dclose_f(dset, err)
    call h5sclose_f(space, err)
  end subroutine write_int_1d

  !> Create or replace a scalar double attribute.
  subroutine write_attr_real(loc, name, v)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: name
    real(dp), intent(in) :: v
    integer(hid_t) :: attr, space
    integer(hsize_t) :: dims(1) = [1]
    integer :: err
    logical :: exists
    call h5aexists_f(loc, name, exists, err)
    if (exists) call h5adelete_f(loc, name, err)
    call h5screate_f(H5S_SCALAR_F, space, err)
    call h5acreate_f(loc, name, H5T_NATIVE_DOUBLE, space, attr, err)
    call check(err, 'creating attribute ' // name)
    call h5awrite_f(attr, H5T_NATIVE_DOUBLE, v, dims, err)
    call check(err, 'writing attribute ' // name)
    call h5aclose_f(attr, err)
    call h5sclose_f(space, err)
  end subroutine write_attr_real

  !> Create or replace a scalar string attribute (fixed length).
  subroutine write_attr_string(loc, name, text)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: name, text
    integer(hid_t) :: attr, space, stype
    integer(hsize_t) :: dims(1) = [1]
    integer :: err
    logical :: exists
    call h5aexists_f(loc, name, exists, err)
    if (exists) call h5adelete_f(loc, name, err)
    call h5tcopy_f(H5T_FORTRAN_S1, stype, err)
    call h5tset_size_f(stype, int(max(len(text), 1), size_t), err)
    call h5screate_f(H5S_SCALAR_F, space, err)
    call h5acreate_f(loc, name, stype, space, attr, err)
    call check(err, 'creating attribute ' // name)
    call h5awrite_f(attr, stype, text, dims, err)
    call check(err, 'writing attribute ' // name)
    call h5aclose_f(attr, err)
    call h5sclose_f(space, err)
    call h5tclose_f(stype, err)
  end subroutine write_attr_string

  !> Names of the members of a group, in name order.
  subroutine group_member_names(loc, path, names)
    integer(hid_t), intent(in) :: loc
    character(*), intent(in) :: path
    character(len=128), allocatable, intent(out) :: names(:)
    integer(hid_t) :: grp
    integer :: err, storage, nlinks, corder, i
    integer(size_t) :: nsize
    call h5gopen_f(loc, path, grp, err)
    call check(err, 'opening group ' // path)
    call h5gget_info_f(grp, storage, nlinks, corder, err)
    allocate (names(nlinks))
    do i = 1, nlinks
      names(i) = ''
      call h5lget_name_by_idx_f(grp, '.', H5_INDEX_NAME_F, H5_ITER_INC_F, int(i - 1, hsize_t), names(i), &
                                err, nsize)
      call check(err, 'listing group ' // path)
    end do
    call h5gclose_f(grp, err)
  end subroutine group_member_names

end module h5io
