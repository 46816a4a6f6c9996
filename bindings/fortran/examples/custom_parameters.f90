!> Custom parameters: lambda = 0.7, mu = -0.75 for 10 pairs, then
!> lambda = 0.5, mu = -0.4, which is not a band-pass pair (mu must be below
!> -lambda): refused with SMOOTH_STATUS_BAD_INPUT, the surface unchanged.
!>
!>   custom_parameters FILE.stl
program custom_parameters
  use surface_fortran
  implicit none
  type(surface_stl_object) :: surface
  character(len=4096) :: file_name
  real(R8P) :: volume, area
  real(R8P), allocatable :: before(:, :), after(:, :)
  integer(I4P) :: status

  call get_command_argument(1, file_name)
  call surface%load_from_file(file_name=file_name, guess_format=.true.)
  write(*, '(a, es25.16e3)') 'volume before ', surface%get_volume()
  write(*, '(a, es25.16e3)') 'area before ', surface%get_area()

  call surface%smooth(method=SMOOTH_METHOD_TAUBIN, lambda=0.7_R8P, mu=-0.75_R8P, iterations=10, status=status)
  write(*, '(a, i0)') 'status lambda 0.7 mu -0.75 ', status
  if (status /= SMOOTH_STATUS_OK) error stop 'the custom pair should smooth'
  volume = surface%get_volume()
  area = surface%get_area()
  write(*, '(a, es25.16e3)') 'volume after ', volume
  write(*, '(a, es25.16e3)') 'area after ', area

  call surface%get_vertices(before)
  call surface%smooth(method=SMOOTH_METHOD_TAUBIN, lambda=0.5_R8P, mu=-0.4_R8P, iterations=10, status=status)
  write(*, '(a, i0)') 'status lambda 0.5 mu -0.4 ', status
  write(*, '(a)') 'message '//surface%last_error()
  if (status /= SMOOTH_STATUS_BAD_INPUT) error stop 'mu >= -lambda must be refused'
  call surface%get_vertices(after)
  if (any(before /= after) .or. surface%get_volume() /= volume .or. surface%get_area() /= area) then
    error stop 'a refused call changed the surface'
  end if
  write(*, '(a)') 'unchanged yes'
end program custom_parameters
