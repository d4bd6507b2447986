!> sphflume-solve: the standalone solver for long runs, no Python at run time.
!>
!>   sphflume prepare CASE.toml -o RUN.h5      (Python: scene, run-file skeleton, /solver)
!>   sphflume-solve RUN.h5 [--resume] [--checkpoint-every SECONDS] [--quiet]
!>
!> It reads the initial state and output schedule from /solver, advances with the
!> same stepper as the Python driver, in the same chunks between output times (so
!> the records agree to round-off), and appends to the same datasets: snapshots,
!> series, gauges, bodies. After a snapshot, when --checkpoint-every seconds of
!> wall time have passed (default 60; 0 = every snapshot), the full state goes to
!> RUN.h5.checkpoint (written beside it, then renamed into place). --resume
!> restores the last checkpoint; `sphflume solve --resume` first cuts every record
!> back to it, so a killed run continues as if it had never stopped (this program
!> checks that the records end where the checkpoint does). Exit status: 0 done,
!> 2 bad arguments, 3 numerical failure (the last good state is the last snapshot),
!> 4 I/O error. The solver writes numbers only: on a failure advance()'s status and
!> info go to /solver/failure, on a signal its number to the attribute stop_signal;
!> `sphflume solve` (python/sphflume/standalone.py) writes the message from them,
!> and the XDMF sidecar.
!> SIGINT and SIGTERM only raise a flag here; the run loop reads it between advance()
!> calls and stops at a record boundary with a checkpoint (the process's one piece of
!> global state: a signal handler has nowhere else to put it).
module solver_signals
  use iso_c_binding, only: c_int, c_funptr, c_funloc
  implicit none
  private
  public :: install_stop_handlers, stop_signal
  integer(c_int), parameter :: SIGINT = 2, SIGTERM = 15
  integer(c_int), volatile, save :: stop_signal = 0
  interface
    function c_signal(signum, handler) bind(C, name='signal') result(previous)
      import :: c_int, c_funptr
      integer(c_int), value :: signum
      type(c_funptr), value :: handler
      type(c_funptr) :: previous
    end function c_signal
  end interface
contains
  subroutine on_stop_signal(signum) bind(C)
    integer(c_int), value :: signum
    stop_signal = signum
  end subroutine on_stop_signal

  subroutine install_stop_handlers()
    type(c_funptr) :: previous
    previous = c_signal(SIGINT, c_funloc(on_stop_signal))
    previous = c_signal(SIGTERM, c_funloc(on_stop_signal))
  end subroutine install_stop_handlers
end module solver_signals

program sphflume_solve
  use hdf5
  use iso_fortran_env, only: real32, error_unit, output_unit
  use kinds, only: dp
  use stepper, only: advance
  use params, only: valid_real_count
  ! slots, columns and codes: the one table, python/sphflume/layout.py
  use layout
  use eos, only: tait_b, tait_pressure
  use records, only: surface_elevation, fluid_energies
  use h5io
  use solver_signals, only: install_stop_handlers, stop_signal
  use process, only: exit_process
  implicit none

  character(len=4096) :: run_path, arg, ckpt_path
  logical :: resume, quiet
  real(dp) :: ckpt_interval
  integer(hid_t) :: file, solver
  integer :: err, nf, nb, nbody, ngauge, status, nsteps, step, nargs
  real(dp), allocatable :: fs(:, :), bs(:, :), ys(:, :), rp(:), gauge_x(:), dtlog(:), ps(:)
  integer, allocatable :: fid(:), bid(:), ip(:), body_row(:)
  character(len=128), allocatable :: gauge_names(:), body_names(:)
  real(dp) :: t, dt, t_end, snap_dt, sample_dt, gauge_dt, body_dt, next_snap, next_sample, next_gauge, next_body
  real(dp) :: target, t0, eps, info(N_INFO), wall_start, wall_ckpt, progress_next, t_resume
  integer(8) :: clock0, clock_rate, clock_now
  logical :: has_gauges, has_bodies

  call parse_arguments()
  call h5_start()
  call h5fopen_f(trim(run_path), H5F_ACC_RDWR_F, file, err)
  if (err < 0) call usage_error('cannot open ' // trim(run_path) // ' (write it with: sphflume prepare CASE.toml -o RUN.h5)')
  if (.not. has_object(file, 'solver')) &
    call usage_error(trim(run_path) // ' has no /solver group (write it with: sphflume prepare)')
  call h5gopen_f(file, 'solver', solver, err)
  call read_solver_input()
  wall_start = 0   ! the wall time already spent: restored from a checkpoint on --resume
  if (resume) call restore_checkpoint()

  allocate (dtlog(ADVANCE_MAX_STEPS))
  eps = 1.0e-12_dp * max(1.0_dp, t_end)
  call system_clock(clock0, clock_rate)
  wall_ckpt = wall_start
  t_resume = t
  progress_next = 0.1_dp
  do while (progress_next <= t / t_end + 1.0e-12_dp)
    progress_next = progress_next + 0.1_dp
  end do
  call write_attr_string(file, 'status', 'running')
  call install_stop_handlers()

  ! the same loop as python/sphflume/run.py, so both call advance() with the same targets
  do while (t < t_end)
    if (stop_signal /= 0) call stop_on_signal()
    target = min(next_snap, next_sample, merge(next_gauge, t_end, has_gauges), &
                 merge(next_body, t_end, has_bodies), t_end)
    t0 = t
    call advance(nf, fs, fid, nb, bs, bid, nbody, ys, ps, rp, ip, t, dt, step, target, ADVANCE_MAX_STEPS, dtlog, nsteps, &
                 status, info)
    call write_steps(t0, dtlog(1:nsteps))
    if (status >= STATUS_NONFINITE) then
      call write_snapshot()
      call write_checkpoint()   ! the last good state, for a resume with changed settings
      ! (a bare --resume of a failed run: its old numbers give way to the new ones)
      if (has_object(solver, 'failure')) call h5ldelete_f(solver, 'failure', err)
      call write_real_1d(solver, 'failure', [real(status, dp), info])
      call write_attr_string(file, 'status', 'failed')
      call h5fflush_f(file, H5F_SCOPE_GLOBAL_F, err)
      write (error_unit, '(a, i0, a, es13.6, a)') 'sphflume-solve: advance() status ', status, ' at t = ', t, &
        ' s (numbers in /solver/failure)'
      call finish_file()
      call exit_process(3)
    end if
    if (t >= next_sample - eps) then
      call write_sample()
      next_sample = next_sample + sample_dt
    end if
    if (has_gauges .and. t >= next_gauge - eps) then
      call write_gauges()
      next_gauge = next_gauge + gauge_dt
    end if
    if (has_bodies .and. t >= next_body - eps) then
      call write_bodies()
      next_body = next_body + body_dt
    end if
    if (t >= next_snap - eps .or. t >= t_end) then
      call write_snapshot()
      next_snap = next_snap + snap_dt
      call h5fflush_f(file, H5F_SCOPE_GLOBAL_F, err)
      if (wall_seconds() - wall_ckpt >= ckpt_interval .and. t < t_end) then
        call write_checkpoint()
        wall_ckpt = wall_seconds()
      end if
    end if
    call report_progress()
  end do

  call write_attr_string(file, 'status', 'completed')
  call write_attr_string(file, 'message', '')
  call write_attr_real(file, 'wall_seconds', wall_seconds())
  call write_attr_real(file, 'steps', real(step, dp))
  call write_attr_string(file, 'solver', 'sphflume-solve')
  call finish_file()
  call remove_checkpoint()   ! a completed run needs none; a failed or interrupted one keeps it
  if (.not. quiet) write (output_unit, '(a, i0, a, f0.1, a)') 'wrote ' // trim(run_path) // ' (', step, &
    ' steps, ', wall_seconds(), ' s wall)'

contains

  subroutine parse_arguments()
    character(len=64) :: val
    integer :: k, ios
    resume = .false.
    quiet = .false.
    ckpt_interval = 60.0_dp
    run_path = ''
    nargs = command_argument_count()
    k = 1
    do while (k <= nargs)
      call get_command_argument(k, arg)
      select case (trim(arg))
      case ('--resume')
        resume = .true.
      case ('--quiet')
        quiet = .true.
      case ('--checkpoint-every')
        k = k + 1
        call get_command_argument(k, val)
        read (val, *, iostat=ios) ckpt_interval
        if (ios /= 0 .or. ckpt_interval < 0) call usage_error('--checkpoint-every: expected seconds >= 0, got "' &
                                                             // trim(val) // '"')
      case ('-h', '--help')
        write (output_unit, '(a)') 'usage: sphflume-solve RUN.h5 [--resume] [--checkpoint-every SECONDS] [--quiet]'
        write (output_unit, '(a)') '  RUN.h5 is written by: sphflume prepare CASE.toml -o RUN.h5'
        write (output_unit, '(a)') '  --resume            continue from RUN.h5.checkpoint after an interruption'
        write (output_unit, '(a)') '  --checkpoint-every  wall seconds between checkpoints (default 60, 0 = every snapshot)'
        stop
      case default
        if (arg(1:1) == '-' .or. len_trim(run_path) > 0) call usage_error('unknown argument "' // trim(arg) // '"')
        run_path = arg
      end select
      k = k + 1
    end do
    if (len_trim(run_path) == 0) call usage_error('missing RUN.h5 (see --help)')
    ckpt_path = trim(run_path) // '.checkpoint'
  end subroutine parse_arguments

  !> After SIGINT/SIGTERM, at a record boundary: checkpoint first (so that --resume
  !> continues bit for bit), then the state as a last snapshot, status "interrupted",
  !> the signal's number, exit 128 + signal number (the shell's convention).
  subroutine stop_on_signal()
    integer :: code
    code = int(stop_signal)
    call write_checkpoint()
    call write_snapshot()
    call write_attr_string(file, 'status', 'interrupted')
    call write_attr_real(file, 'stop_signal', real(code, dp))
    call h5fflush_f(file, H5F_SCOPE_GLOBAL_F, err)
    call finish_file()
    call exit_process(128 + code)
  end subroutine stop_on_signal

  subroutine remove_checkpoint()
    integer :: u, ios
    open (newunit=u, file=trim(ckpt_path), status='old', iostat=ios)
    if (ios == 0) close (u, status='delete')
  end subroutine remove_checkpoint

  subroutine usage_error(msg)
    character(*), intent(in) :: msg
    write (error_unit, '(a)') 'error: ' // msg
    call exit_process(2)
  end subroutine usage_error

  real(dp) function wall_seconds()
    call system_clock(clock_now)
    wall_seconds = real(clock_now - clock0, dp) / real(clock_rate, dp) + wall_start
  end function wall_seconds

  subroutine read_solver_input()
    real(dp), allocatable :: a(:, :)
    integer(hid_t) :: grp
    integer :: j
    call read_real_2d(solver, 'fluid', fs)
    call read_int_1d(solver, 'fluid_id', fid)
    call read_real_2d(solver, 'boundary', bs)
    call read_int_1d(solver, 'boundary_id', bid)
    call read_real_2d(solver, 'bodies', a)
    call read_real_1d(solver, 'rp', rp)
    call read_int_1d(solver, 'ip', ip)
    if (.not. has_object(solver, 'paddle')) &
      call usage_error('the /solver layout of ' // trim(run_path) // ' is not this build''s; prepare it again')
    call read_real_1d(solver, 'paddle', ps)
    nf = size(fs, 1)
    nb = size(bs, 1)
    if (size(fs, 2) /= N_FLUID_COLS .or. size(bs, 2) /= N_BOUNDARY_COLS .or. (.not. valid_real_count(size(rp), ip)) .or. size(ip) /= N_INT &
        .or. size(ps) /= N_PADDLE_STATE) &
      call usage_error('the /solver layout of ' // trim(run_path) // ' is not this build''s; prepare it again')
    nbody = size(a, 1)
    ! bodies with another column count are another build's layout: refused, not dropped
    if (nbody > 0 .and. size(a, 2) /= N_BODY_COLS) &
      call usage_error('the /solver/bodies of ' // trim(run_path) // ' are not this build''s layout; prepare it again')
    if (size(a, 2) /= N_BODY_COLS) nbody = 0
    allocate (ys(nbody, N_BODY_COLS))
    if (nbody > 0) ys = a
    t = read_attr_real(solver, 't')
    dt = read_attr_real(solver, 'dt')
    step = read_attr_int(solver, 'step')
    t_end = read_attr_real(solver, 't_end')
    snap_dt = read_attr_real(solver, 'snapshot_every')
    sample_dt = read_attr_real(solver, 'sample_every')
    gauge_dt = read_attr_real(solver, 'gauge_every')
    body_dt = read_attr_real(solver, 'body_every')
    next_snap = read_attr_real(solver, 'next_snapshot')
    next_sample = read_attr_real(solver, 'next_sample')
    next_gauge = read_attr_real(solver, 'next_gauge')
    next_body = read_attr_real(solver, 'next_body')
    call group_member_names(file, 'gauges', gauge_names)
    ngauge = size(gauge_names)
    allocate (gauge_x(ngauge))
    do j = 1, ngauge
      call h5gopen_f(file, 'gauges/' // trim(gauge_names(j)), grp, err)
      gauge_x(j) = read_attr_real(grp, 'x')
      call h5gclose_f(grp, err)
    end do
    call group_member_names(file, 'bodies', body_names)
    allocate (body_row(size(body_names)))
    do j = 1, size(body_names)
      call h5gopen_f(file, 'bodies/' // trim(body_names(j)), grp, err)
      body_row(j) = read_attr_int(grp, 'index') + 1
      call h5gclose_f(grp, err)
    end do
    has_gauges = ngauge > 0
    has_bodies = nbody > 0
  end subroutine read_solver_input

  ! ------------------------------------------------------------------ output
  subroutine write_steps(t_start, dts)
    real(dp), intent(in) :: t_start, dts(:)
    real(dp) :: times(size(dts)), s
    integer :: k
    s = 0
    do k = 1, size(dts)
      s = s + dts(k)
      times(k) = t_start + s
    end do
    call append_real_1d(file, 'series/step_time', times)
    call append_real_1d(file, 'series/dt', dts)
  end subroutine write_steps

  logical function active(a)
    integer, intent(in) :: a
    active = fs(a, FX) >= rp(R_XMIN) .and. fs(a, FX) <= rp(R_XMAX) .and. fs(a, FZ) >= rp(R_ZMIN) &
             .and. fs(a, FZ) <= rp(R_ZMAX)
  end function active

  subroutine write_snapshot()
    real(real32), allocatable :: row(:)
    real(dp) :: b
    integer :: col, k
    character(len=3), parameter :: names(5) = ['x  ', 'z  ', 'u  ', 'w  ', 'rho']
    integer, parameter :: fcols(5) = [FX, FZ, FU, FW, FRHO], bcols(5) = [BX, BZ, BU, BW, BRHO]
    allocate (row(nf + nb))
    call append_real_1d(file, 'snapshots/time', [t])
    do col = 1, 5
      do k = 1, nf
        row(fid(k)) = real(fs(k, fcols(col)), real32)
      end do
      do k = 1, nb
        row(nf + bid(k)) = real(bs(k, bcols(col)), real32)
      end do
      call append_real32_row(file, 'snapshots/' // trim(names(col)), row)
    end do
    b = tait_b(rp(R_RHO0), rp(R_C0), rp(R_GAMMA))
    do k = 1, nf
      row(fid(k)) = real(tait_pressure(fs(k, FRHO), rp(R_RHO0), b, rp(R_GAMMA)), real32)
    end do
    do k = 1, nb
      row(nf + bid(k)) = real(tait_pressure(bs(k, BRHO), rp(R_RHO0), b, rp(R_GAMMA)), real32)
    end do
    call append_real32_row(file, 'snapshots/p', row)
  end subroutine write_snapshot

  subroutine write_sample()
    logical :: act(nf)
    real(dp) :: ke, pe, el
    integer :: k
    do k = 1, nf
      act(k) = active(k)
    end do
    call fluid_energies(nf, fs(:, FU), fs(:, FW), fs(:, FZ), fs(:, FRHO), act, rp(R_MASS), -rp(R_GZ), rp(R_RHO0), &
                        rp(R_C0), rp(R_GAMMA), ke, pe, el)
    call append_real_1d(file, 'series/time', [t])
    call append_real_1d(file, 'series/kinetic', [ke])
    call append_real_1d(file, 'series/potential', [pe])
    call append_real_1d(file, 'series/elastic', [el])
    call append_real_1d(file, 'series/total', [ke + pe + el])
    call append_real_1d(file, 'series/front_x', [maxval(fs(:, FX), mask=act)])
    call append_real_1d(file, 'series/top_z', [maxval(fs(:, FZ), mask=act)])
  end subroutine write_sample

  subroutine write_gauges()
    logical :: act(nf)
    real(dp) :: vol(nf), eta
    integer :: k, j
    do k = 1, nf
      act(k) = active(k)
    end do
    vol = rp(R_MASS) / fs(:, FRHO)
    do j = 1, ngauge
      eta = surface_elevation(nf, fs(:, FX), fs(:, FZ), vol, act, gauge_x(j), rp(R_H), ip(I_KERNEL), &
                              rp(R_SWL_Z), rp(R_DX) / real(GAUGE_DZ_DIVISOR, dp))
      call append_real_1d(file, 'gauges/' // trim(gauge_names(j)) // '/time', [t])
      call append_real_1d(file, 'gauges/' // trim(gauge_names(j)) // '/eta', [eta])
    end do
  end subroutine write_gauges

  subroutine write_bodies()
    ! columns of fortran/bodies.f90 in the order of python/sphflume/output.py BODY_FIELDS
    character(len=14), parameter :: names(12) = [character(len=14) :: 'x', 'z', 'theta', 'u', 'w', 'omega', &
                                                  'fx', 'fz', 'moment', 'contact_fx', 'contact_fz', 'contact_moment']
    integer, parameter :: cols(12) = [YX, YZ, YTH, YU, YW, YOM, YFX, YFZ, YMOM, YCFX, YCFZ, YCMOM]
    integer :: j, c
    character(len=:), allocatable :: base
    do j = 1, size(body_names)
      base = 'bodies/' // trim(body_names(j)) // '/'
      call append_real_1d(file, base // 'time', [t])
      do c = 1, size(cols)
        call append_real_1d(file, base // trim(names(c)), [ys(body_row(j), cols(c))])
      end do
    end do
  end subroutine write_bodies

  subroutine report_progress()
    real(dp) :: el, eta
    if (quiet) return
    if (t / t_end + 1.0e-12_dp < progress_next .and. t < t_end) return
    ! from the rate since this process started (a resumed run's earlier rate may differ)
    el = wall_seconds() - wall_start
    eta = merge(el * (t_end - t) / max(t - t_resume, 1.0e-30_dp), 0.0_dp, t > t_resume)
    write (output_unit, '(f6.1, a, es11.4, a, es11.4, a, i0, a, es9.2, a, f0.0, a)') 100 * t / t_end, &
      '%  t = ', t, ' / ', t_end, ' s  steps ', step, '  dt ', dt, '  ETA ', eta, ' s'
    flush (output_unit)
    do while (progress_next <= t / t_end + 1.0e-12_dp)
      progress_next = progress_next + 0.1_dp
    end do
  end subroutine report_progress

  subroutine finish_file()
    call h5gclose_f(solver, err)
    call h5fclose_f(file, err)
    call h5_stop()
  end subroutine finish_file

  ! ------------------------------------------------------------------ checkpoints
  !> Row counts of every record, so that a resume cuts them back to this moment.
  subroutine record_counts(counts)
    integer, intent(out) :: counts(5)
    counts(1) = dataset_rows(file, 'snapshots/time')
    counts(2) = dataset_rows(file, 'series/step_time')
    counts(3) = dataset_rows(file, 'series/time')
    counts(4) = 0
    if (ngauge > 0) counts(4) = dataset_rows(file, 'gauges/' // trim(gauge_names(1)) // '/time')
    counts(5) = 0
    if (size(body_names) > 0) counts(5) = dataset_rows(file, 'bodies/' // trim(body_names(1)) // '/time')
  end subroutine record_counts

  subroutine write_checkpoint()
    integer(hid_t) :: ck
    integer :: counts(5), ios
    character(len=4200) :: tmp
    tmp = trim(ckpt_path) // '.tmp'
    call record_counts(counts)
    call h5fcreate_f(trim(tmp), H5F_ACC_TRUNC_F, ck, err)
    call check(err, 'creating ' // trim(tmp))
    call write_real_2d(ck, 'fluid', fs)
    call write_int_1d(ck, 'fluid_id', fid)
    call write_real_2d(ck, 'boundary', bs)
    call write_int_1d(ck, 'boundary_id', bid)
    call write_real_2d(ck, 'bodies', ys)
    call write_real_1d(ck, 'paddle', ps)
    call write_int_1d(ck, 'counts', counts)
    call write_int_1d(ck, 'step', [step])
    call write_real_1d(ck, 'clock', [t, dt, next_snap, next_sample, next_gauge, next_body, wall_seconds()])
    call h5fclose_f(ck, err)
    call check(err, 'closing ' // trim(tmp))
    ! rename into place (POSIX rename is atomic): a kill mid-write leaves the old checkpoint
    call rename(trim(tmp), trim(ckpt_path), ios)
    if (ios /= 0) then
      write (error_unit, '(a)') 'sphflume-solve: cannot rename ' // trim(tmp) // ' to ' // trim(ckpt_path)
      call exit_process(4)
    end if
  end subroutine write_checkpoint

  subroutine restore_checkpoint()
    integer(hid_t) :: ck
    integer, allocatable :: counts(:), st(:)
    real(dp), allocatable :: clock(:), a(:, :), old_ps(:)
    logical :: exists
    inquire (file=trim(ckpt_path), exist=exists)
    if (.not. exists) then
      write (output_unit, '(a)') 'no checkpoint ' // trim(ckpt_path) // '; starting from the beginning'
      call check_record_counts([1, 0, 1, merge(1, 0, ngauge > 0), merge(1, 0, size(body_names) > 0)])
      return
    end if
    call h5fopen_f(trim(ckpt_path), H5F_ACC_RDONLY_F, ck, err)
    call check(err, 'opening ' // trim(ckpt_path))
    call read_real_2d(ck, 'fluid', fs)
    call read_int_1d(ck, 'fluid_id', fid)
    call read_real_2d(ck, 'boundary', bs)
    call read_int_1d(ck, 'boundary_id', bid)
    call read_real_2d(ck, 'bodies', a)
    if (has_object(ck, 'paddle')) then   ! older checkpoints: no absorbing paddle, or fewer slots
      call read_real_1d(ck, 'paddle', old_ps)
      ps = 0
      ps(1:min(size(old_ps), N_PADDLE_STATE)) = old_ps(1:min(size(old_ps), N_PADDLE_STATE))
    end if
    if (nbody > 0) ys = a
    call read_int_1d(ck, 'counts', counts)
    call read_int_1d(ck, 'step', st)
    call read_real_1d(ck, 'clock', clock)
    call h5fclose_f(ck, err)
    step = st(1)
    t = clock(1); dt = clock(2); next_snap = clock(3); next_sample = clock(4); next_gauge = clock(5)
    next_body = clock(6); wall_start = clock(7)
    call check_record_counts(counts(1:5))
    if (.not. quiet) write (output_unit, '(a, es13.6, a, i0)') 'resumed from ' // trim(ckpt_path) // ' at t = ', &
      t, ' s, step ', step
  end subroutine restore_checkpoint

  !> The records must end where the state being resumed was recorded (counts c: snapshots,
  !> steps, samples, gauges, bodies); `sphflume solve --resume` cuts them back first.
  subroutine check_record_counts(c)
    integer, intent(in) :: c(5)
    integer :: now(5)
    character(len=200) :: msg
    call record_counts(now)
    if (any(now /= c)) then
      write (msg, '(a, 5(1x, i0), a, 5(1x, i0), a)') 'the records (', now, ') run past the state being resumed (', &
        c, '); resume with: sphflume solve --resume'
      call usage_error(trim(run_path) // ': ' // trim(msg))
    end if
  end subroutine check_record_counts

end program sphflume_solve
