!> Taubin denoising of a scan at the defaults (5 pairs, lambda = 0.5,
!> mu = -0.53): the volume and area before and after, the volume drift and
!> the area drop.
!>
!>   taubin_bunny FILE.stl
program taubin_bunny
  use surface_fortran
  implicit none
  type(surface_stl_object) :: bunny
  character(len=4096) :: file_name
  real(R8P) :: volume_before, area_before, volume_after, area_after
  integer(I4P) :: status

  call get_command_argument(1, file_name)
  call bunny%load_from_file(file_name=file_name, guess_format=.true.)
  volume_before = bunny%get_volume()
  area_before = bunny%get_area()

  call bunny%smooth(method=SMOOTH_METHOD_TAUBIN, status=status)
  if (status /= SMOOTH_STATUS_OK) error stop 'smoothing did not finish cleanly'
  volume_after = bunny%get_volume()
  area_after = bunny%get_area()

  write(*, '(a, i0)') 'facets ', bunny%get_facets_number()
  write(*, '(a, i0)') 'vertices ', bunny%get_vertices_number()
  write(*, '(a, es25.16e3)') 'volume before ', volume_before
  write(*, '(a, es25.16e3)') 'area before ', area_before
  write(*, '(a, es25.16e3)') 'volume after ', volume_after
  write(*, '(a, es25.16e3)') 'area after ', area_after
  write(*, '(a, f9.4, a)') 'volume drift ', 100 * (volume_after - volume_before) / volume_before, ' %'
  write(*, '(a, f9.4, a)') 'area drop ', 100 * (area_before - area_after) / area_before, ' %'
end program taubin_bunny
