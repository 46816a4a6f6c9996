!> One half-strength explicit pass (lambda = 0.5, one step), then a binary
!> save.
!>
!>   explicit_save IN.stl OUT.stl
program explicit_save
  use surface_fortran
  implicit none
  type(surface_stl_object) :: surface
  character(len=4096) :: file_in, file_out

  call get_command_argument(1, file_in)
  call get_command_argument(2, file_out)
  call surface%load_from_file(file_name=file_in, guess_format=.true.)
  write(*, '(a, es25.16e3)') 'volume before ', surface%get_volume()
  write(*, '(a, es25.16e3)') 'area before ', surface%get_area()
  call surface%smooth(method=SMOOTH_METHOD_EXPLICIT, lambda=0.5_R8P, iterations=1)
  write(*, '(a, es25.16e3)') 'volume after ', surface%get_volume()
  write(*, '(a, es25.16e3)') 'area after ', surface%get_area()
  call surface%save_into_file(file_name=file_out, ascii=.false.)
  write(*, '(a)') 'saved '//trim(file_out)
end program explicit_save
