!> Ending the standalone solver with an exit status and nothing else: gfortran's
!> ERROR STOP prints "Error termination" and a backtrace even with QUIET=, which a
!> user should never see for an input error or a stopped run. The caller has written
!> its one-line message and closed its files.
module process
  use iso_c_binding, only: c_int
  use iso_fortran_env, only: output_unit, error_unit
  implicit none
  private
  public :: exit_process
  interface
    subroutine c_exit(status) bind(C, name='exit')
      import :: c_int
      integer(c_int), value :: status
    end subroutine c_exit
  end interface
contains
  subroutine exit_process(code)
    integer, intent(in) :: code
    flush (output_unit)
    flush (error_unit)
    call c_exit(int(code, c_int))
  end subroutine exit_process
end module process
