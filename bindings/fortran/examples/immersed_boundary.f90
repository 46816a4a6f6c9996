!> What an immersed-boundary generator does: the signed distance of every
!> cell centre of a Cartesian block around the surface (negative inside),
!> all cells in one call, then the cells flagged solid and cut.
!>
!>   immersed_boundary FILE.stl
program immersed_boundary
  use surface_fortran
  implicit none
  integer(I4P), parameter :: nx = 24, ny = 24, nz = 24
  type(surface_stl_object) :: surface
  character(len=4096) :: file_name
  real(R8P) :: bmin(3), bmax(3), origin(3), spacing(3), one
  real(R8P), allocatable :: centres(:, :), distance(:)
  integer(I4P) :: i, j, k, c, solid, cut

  call get_command_argument(1, file_name)
  call surface%load_from_file(file_name=file_name, guess_format=.true.)
  call surface%get_bounding_box(bmin, bmax)
  ! The block is the box grown by a tenth on each side.
  origin = bmin - 0.1_R8P * (bmax - bmin)
  spacing = 1.2_R8P * (bmax - bmin) / [real(nx, R8P), real(ny, R8P), real(nz, R8P)]

  allocate(centres(3, nx * ny * nz))
  c = 0
  do k = 1, nz
    do j = 1, ny
      do i = 1, nx
        c = c + 1
        centres(:, c) = origin + (real([i, j, k], R8P) - 0.5_R8P) * spacing
      end do
    end do
  end do
  distance = surface%distance(centres, signed=.true.)

  ! Solid: the centre is inside. Cut: the cell's half-diagonal reaches the wall.
  solid = count(distance < 0)
  cut = count(abs(distance) <= 0.5_R8P * norm2(spacing))
  write(*, '(a, i0)') 'cells ', size(distance)
  write(*, '(a, i0)') 'solid cells ', solid
  write(*, '(a, i0)') 'cut cells ', cut
  write(*, '(a, es25.16e3)') 'min distance ', minval(distance)
  write(*, '(a, es25.16e3)') 'max distance ', maxval(distance)
  write(*, '(a, es25.16e3)') 'distance sum ', sum(distance)
  ! Each value is the one-point query's.
  do c = 1, size(distance), 997
    one = surface%distance(centres(:, c), signed=.true.)
    if (one /= distance(c)) error stop 'an array value differs from the one-point query'
  end do
end program immersed_boundary
