!> The module's error paths: a missing file, a malformed file, a band-pass
!> violation and an object holding no surface each give a status and a
!> message, and change nothing.
!>
!>   errors GOOD.stl SCRATCH_DIR
program errors
  use surface_fortran
  implicit none
  type(surface_stl_object) :: surface, empty, several(2), copies(2)
  logical, allocatable :: inside(:)
  character(len=4096) :: good, scratch
  integer(I4P) :: status, failures, unit
  real(R8P) :: volume, volume_after

  failures = 0
  call get_command_argument(1, good)
  call get_command_argument(2, scratch)

  call surface%load_from_file(file_name=trim(scratch)//'/no-such-file.stl', status=status)
  call expect('missing file', status, SURFACE_ERROR_READ, surface%last_error(), 'no-such-file.stl')
  if (surface%is_loaded()) call fail('missing file: the object holds a surface')

  open(newunit=unit, file=trim(scratch)//'/malformed.stl', status='replace', action='write')
  write(unit, '(a)') 'solid broken', '  facet normal 0 0 1', '    outer loop', '      vertex 0 0 0', &
                     '      vertex 1 0 zero'
  close(unit)
  call surface%load_from_file(file_name=trim(scratch)//'/malformed.stl', status=status)
  call expect('malformed file', status, SURFACE_ERROR_READ, surface%last_error(), 'line 5')

  call surface%load_from_file(file_name=good, status=status)
  if (status /= SURFACE_OK) error stop 'cannot load the good file'
  volume = surface%get_volume()
  call surface%smooth(lambda=0.5_R8P, mu=-0.4_R8P, status=status)
  call expect('band-pass violation', status, SMOOTH_STATUS_BAD_INPUT, surface%last_error(), &
              'must be less than -lambda')
  volume_after = surface%get_volume()
  if (volume_after /= volume) call fail('band-pass violation: the surface changed')
  call surface%smooth(method=7_I4P, status=status)
  call expect('unknown method', status, SMOOTH_STATUS_BAD_INPUT, surface%last_error(), 'method 7')
  call surface%load_from_file(file_name=trim(scratch)//'/malformed.stl', status=status)
  call expect('failed load keeps the surface', status, SURFACE_ERROR_READ, surface%last_error(), 'line 5')
  volume_after = surface%get_volume()
  if (volume_after /= volume) call fail('failed load: the surface changed')

  volume = empty%get_volume(status=status)
  call expect('no surface (null handle)', status, SURFACE_ERROR_NULL_POINTER, empty%last_error(), &
              'null pointer')
  volume = empty%distance([0._R8P, 0._R8P, 0._R8P], status=status)
  call expect('no surface, distance', status, SURFACE_ERROR_NULL_POINTER, empty%last_error(), 'null pointer')

  ! Points need 3 rows: refused with a status, the result still allocated.
  inside = surface%is_inside(reshape([0._R8P, 0._R8P, 1._R8P, 1._R8P], [2, 2]), status=status)
  if (status /= SURFACE_ERROR_INVALID_ARGUMENT .or. size(inside) /= 2) call fail('points with 2 rows')

  ! Arrays of objects copy each surface and free each one.
  call several(1)%load_from_file(file_name=good)
  volume = several(1)%get_volume()
  copies = several
  call several(1)%destroy()
  volume_after = copies(1)%get_volume(status=status)
  if (status /= SURFACE_OK .or. volume_after /= volume) call fail('array assignment: the copy is not its own')
  if (copies(2)%is_loaded()) call fail('array assignment: an empty object became loaded')
  write(*, '(a)') 'ok   arrays of objects are copied element by element'

  write(*, '(i0, a)') failures, ' failure(s)'
  if (failures /= 0) error stop 1

contains

  subroutine expect(what, got, want, message, needle)
    character(*), intent(in) :: what, message, needle
    integer(I4P), intent(in) :: got, want
    if (got == want .and. index(message, needle) > 0) then
      write(*, '(a, i0, a)') 'ok   '//what//': status ', got, ': '//message
    else
      write(*, '(a, i0, a, i0, a)') 'FAIL '//what//': status ', got, ' (want ', want, '): '//message
      failures = failures + 1
    end if
  end subroutine expect

  subroutine fail(what)
    character(*), intent(in) :: what
    write(*, '(a)') 'FAIL '//what
    failures = failures + 1
  end subroutine fail
end program errors
