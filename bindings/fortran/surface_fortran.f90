!> surface_fortran: the surface library for Fortran programs, through its C ABI
!> (crates/surface-capi, declared in bindings/c/surface.h).
!>
!> The derived type surface_stl_object holds one surface and mirrors the
!> names and keyword arguments of FOSSIL's STL object, so that a program
!> written against FOSSIL compiles against this module with its `use` line
!> changed:
!>
!>   use surface_fortran
!>   type(surface_stl_object) :: s
!>   call s%load_from_file(file_name='part.stl', guess_format=.true.)
!>   call s%smooth(method=SMOOTH_METHOD_TAUBIN, lambda=0.5_R8P, mu=-0.53_R8P, iterations=5)
!>   print *, s%get_volume(), s%distance([0._R8P, 0._R8P, 0._R8P], signed=.true.)
!>
!> Every procedure that can fail takes an optional `status`. When it is
!> present it receives the code (SURFACE_OK on success; for smooth, one of
!> the SMOOTH_STATUS_* values) and a failure changes nothing; s%last_error()
!> then says what went wrong. When it is absent, a failure writes the
!> message to the error unit and stops the program, as a Fortran I/O
!> statement without iostat= does.
!>
!> Points are real(R8P) :: point(3) or points(3, n); facet indices are
!> 1-based here (the C ABI's are 0-based). Objects are deep-copied by
!> assignment and freed by finalisation (or by s%destroy()).
module surface_fortran
  use, intrinsic :: iso_c_binding, only: c_bool, c_char, c_int8_t, c_int32_t, c_null_char, c_null_ptr, c_ptr, &
                                         c_size_t, &
                                         c_associated
  use surface_capi
  use, intrinsic :: iso_fortran_env, only: int32, real64, error_unit
  use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
  implicit none
  private
  public :: surface_smooth_report

  !> 32-bit integers and 64-bit reals, the kinds of FOSSIL's interfaces.
  integer, parameter, public :: I4P = int32
  integer, parameter, public :: R8P = real64

  !> Status codes of the C ABI (bindings/c/surface.h).
  integer(I4P), parameter, public :: SURFACE_OK = 0
  integer(I4P), parameter, public :: SURFACE_ERROR_NULL_POINTER = 1
  integer(I4P), parameter, public :: SURFACE_ERROR_INVALID_ARGUMENT = 2
  integer(I4P), parameter, public :: SURFACE_ERROR_READ = 3
  integer(I4P), parameter, public :: SURFACE_ERROR_WRITE = 4
  integer(I4P), parameter, public :: SURFACE_ERROR_MESH = 5
  integer(I4P), parameter, public :: SURFACE_ERROR_BAD_PARAMETERS = 6
  integer(I4P), parameter, public :: SURFACE_ERROR_DIVERGED = 7
  integer(I4P), parameter, public :: SURFACE_ERROR_EMPTY = 8
  integer(I4P), parameter, public :: SURFACE_ERROR_PANIC = 9
  integer(I4P), parameter, public :: SURFACE_ERROR_OTHER = 10

  !> Smoothing methods.
  integer(I4P), parameter, public :: SMOOTH_METHOD_EXPLICIT = 0
  integer(I4P), parameter, public :: SMOOTH_METHOD_TAUBIN = 1
  integer(I4P), parameter, public :: SMOOTH_METHOD_IMPLICIT = 2
  !> Smoothing outcomes: done; parameters refused (nothing changed);
  !> done, but degenerate triangles were met or are left (or the surface
  !> collapsed, or its volume could not be preserved); the result blew up
  !> and was not kept; any other failure (no surface, an empty one).
  integer(I4P), parameter, public :: SMOOTH_STATUS_OK = 0
  integer(I4P), parameter, public :: SMOOTH_STATUS_BAD_INPUT = 1
  integer(I4P), parameter, public :: SMOOTH_STATUS_DEGENERATE = 2
  integer(I4P), parameter, public :: SMOOTH_STATUS_DIVERGED = 3
  integer(I4P), parameter, public :: SMOOTH_STATUS_FAILED = 4
  !> Smoothing defaults: Taubin when no method is given; iterations count
  !> Taubin pairs and explicit steps (an implicit run defaults to 1 solve).
  real(R8P), parameter, public :: SMOOTH_DEFAULT_LAMBDA = 0.5_R8P
  real(R8P), parameter, public :: SMOOTH_DEFAULT_MU = -0.53_R8P
  integer(I4P), parameter, public :: SMOOTH_DEFAULT_ITERATIONS = 5
  real(R8P), parameter, public :: SMOOTH_DEFAULT_TAU = 1._R8P

  !> One surface: a handle on the library's welded mesh with its
  !> connectivity, tree and pseudo-normals, kept current by every mutation.
  type, public :: surface_stl_object
    private
    type(c_ptr) :: handle = c_null_ptr
  contains
    procedure, pass(self) :: load_from_file
    procedure, pass(self) :: save_into_file
    procedure, pass(self) :: get_facets_number
    procedure, pass(self) :: get_vertices_number
    procedure, pass(self) :: get_volume
    procedure, pass(self) :: get_area
    procedure, pass(self) :: get_centroid
    procedure, pass(self) :: get_bounding_box
    procedure, pass(self) :: is_closed
    procedure, pass(self) :: is_manifold
    procedure, pass(self) :: is_oriented
    procedure, pass(self) :: smooth
    procedure, pass(self), private :: distance_one
    procedure, pass(self), private :: distance_many
    generic :: distance => distance_one, distance_many
    procedure, pass(self), private :: winding_number_one
    procedure, pass(self), private :: winding_number_many
    generic :: winding_number => winding_number_one, winding_number_many
    procedure, pass(self), private :: is_inside_one
    procedure, pass(self), private :: is_inside_many
    generic :: is_inside => is_inside_one, is_inside_many
    procedure, pass(self) :: closest_point
    procedure, pass(self) :: mean_curvature
    procedure, pass(self) :: gaussian_curvature
    procedure, pass(self) :: get_vertices
    procedure, pass(self) :: set_vertices
    procedure, pass(self) :: get_facets
    procedure, pass(self) :: last_error
    procedure, pass(self) :: is_loaded
    procedure, pass(self) :: destroy
    procedure, pass(lhs), private :: assign_surface
    generic :: assignment(=) => assign_surface
    final :: finalize
  end type surface_stl_object



contains

  !> Hands `code` to `status` when present; otherwise a failure stops the
  !> program with the message of `self`'s last error.
  subroutine settle(self, code, status, call)
    class(surface_stl_object), intent(in) :: self
    integer(c_int32_t), intent(in) :: code
    integer(I4P), intent(out), optional :: status
    character(*), intent(in) :: call
    if (present(status)) then
      status = code
    else if (code /= SURFACE_OK) then
      write(error_unit, '(a)') 'surface_fortran: '//call//': '//self%last_error()
      error stop 1
    end if
  end subroutine settle

  !> Whether an array of points has its 3 rows; if not, SURFACE_ERROR_INVALID_ARGUMENT
  !> goes to `status` when present, or the program stops with the reason.
  logical function three_rows(rows, status, what) result(ok)
    integer, intent(in) :: rows
    integer(I4P), intent(out), optional :: status
    character(*), intent(in) :: what
    ok = rows == 3
    if (ok) return
    if (present(status)) then
      status = SURFACE_ERROR_INVALID_ARGUMENT
    else
      write(error_unit, '(a, i0, a)') 'surface_fortran: '//what//' must have 3 rows, not ', rows, ''
      error stop 1
    end if
  end function three_rows

  !> `name` as a NUL-terminated C string.
  pure function c_string(name) result(c)
    character(*), intent(in) :: name
    character(kind=c_char, len=:), allocatable :: c
    c = trim(name)//c_null_char
  end function c_string

  !> Loads an STL file, replacing the surface held (unchanged on failure),
  !> reading strictly (a malformed file is refused, its line or byte named)
  !> and welding exactly. The format is detected from the content when
  !> `guess_format` is .true. or neither option is given; otherwise
  !> `is_ascii` says which it is (binary when absent).
  subroutine load_from_file(self, file_name, is_ascii, guess_format, status)
    class(surface_stl_object), intent(inout) :: self
    character(*), intent(in) :: file_name
    logical, intent(in), optional :: is_ascii
    logical, intent(in), optional :: guess_format
    integer(I4P), intent(out), optional :: status
    integer(c_int32_t) :: format, code
    format = FORMAT_GUESS
    if (present(is_ascii)) format = merge(FORMAT_ASCII, FORMAT_BINARY, is_ascii)
    if (present(guess_format)) then
      if (guess_format) then
        format = FORMAT_GUESS
      else if (.not. present(is_ascii)) then
        format = FORMAT_BINARY
      end if
    end if
    if (c_associated(self%handle)) then
      code = c_load(self%handle, c_string(file_name), format)
    else
      code = c_new_from_file(c_string(file_name), format, self%handle)
    end if
    call settle(self, code, status, 'load_from_file('//trim(file_name)//')')
  end subroutine load_from_file

  !> Saves the surface as STL, binary unless `ascii` is .true.; the save is
  !> atomic, so a failure leaves an existing file intact.
  subroutine save_into_file(self, file_name, ascii, status)
    class(surface_stl_object), intent(in) :: self
    character(*), intent(in) :: file_name
    logical, intent(in), optional :: ascii
    integer(I4P), intent(out), optional :: status
    integer(c_int32_t) :: format
    integer(c_int32_t) :: code
    format = FORMAT_BINARY
    if (present(ascii)) then
      if (ascii) format = FORMAT_ASCII
    end if
    code = c_save(self%handle, c_string(file_name), format)
    call settle(self, code, status, 'save_into_file('//trim(file_name)//')')
  end subroutine save_into_file

  integer(I4P) function get_facets_number(self, status) result(n)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    integer(c_size_t) :: count
    integer(c_int32_t) :: code
    count = 0
    code = c_facet_count(self%handle, count)
    call settle(self, code, status, 'get_facets_number')
    n = int(count, I4P)
  end function get_facets_number

  integer(I4P) function get_vertices_number(self, status) result(n)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    integer(c_size_t) :: count
    integer(c_int32_t) :: code
    count = 0
    code = c_vertex_count(self%handle, count)
    call settle(self, code, status, 'get_vertices_number')
    n = int(count, I4P)
  end function get_vertices_number

  !> The signed volume (positive for a closed outward surface).
  real(R8P) function get_volume(self, status) result(volume)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    integer(c_int32_t) :: code
    volume = 0._R8P
    code = c_volume(self%handle, volume)
    call settle(self, code, status, 'get_volume')
  end function get_volume

  real(R8P) function get_area(self, status) result(area)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    integer(c_int32_t) :: code
    area = 0._R8P
    code = c_area(self%handle, area)
    call settle(self, code, status, 'get_area')
  end function get_area

  !> The area-weighted centroid.
  function get_centroid(self, status) result(centroid)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    real(R8P) :: centroid(3)
    integer(c_int32_t) :: code
    centroid = 0._R8P
    code = c_centroid(self%handle, centroid)
    call settle(self, code, status, 'get_centroid')
  end function get_centroid

  subroutine get_bounding_box(self, bmin, bmax, status)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(out) :: bmin(3), bmax(3)
    integer(I4P), intent(out), optional :: status
    integer(c_int32_t) :: code
    bmin = 0._R8P
    bmax = 0._R8P
    code = c_bounding_box(self%handle, bmin, bmax)
    call settle(self, code, status, 'get_bounding_box')
  end subroutine get_bounding_box

  logical function is_closed(self, status) result(flag)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    logical(c_bool) :: c_flag_value
    integer(c_int32_t) :: code
    c_flag_value = .false.
    code = c_is_closed(self%handle, c_flag_value)
    call settle(self, code, status, 'is_closed')
    flag = c_flag_value
  end function is_closed

  logical function is_manifold(self, status) result(flag)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    logical(c_bool) :: c_flag_value
    integer(c_int32_t) :: code
    c_flag_value = .false.
    code = c_is_manifold(self%handle, c_flag_value)
    call settle(self, code, status, 'is_manifold')
    flag = c_flag_value
  end function is_manifold

  logical function is_oriented(self, status) result(flag)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), intent(out), optional :: status
    logical(c_bool) :: c_flag_value
    integer(c_int32_t) :: code
    c_flag_value = .false.
    code = c_is_oriented(self%handle, c_flag_value)
    call settle(self, code, status, 'is_oriented')
    flag = c_flag_value
  end function is_oriented

  !> Smooths the surface, keeping the vertex numbering. Taubin when `method`
  !> is absent; `lambda`, `mu` and `iterations` default to
  !> SMOOTH_DEFAULT_LAMBDA, SMOOTH_DEFAULT_MU and SMOOTH_DEFAULT_ITERATIONS
  !> (Taubin pairs, explicit steps; 1 solve for the implicit method, whose
  !> step is `tau`). `fixed_boundary` pins boundary vertices,
  !> `feature_angle` (degrees) pins the vertices of sharper edges and
  !> `preserve_volume` rescales to the volume before. `status` receives a
  !> SMOOTH_STATUS_* value: with SMOOTH_STATUS_BAD_INPUT (μ ≥ −λ among
  !> the reasons), SMOOTH_STATUS_DIVERGED or SMOOTH_STATUS_FAILED nothing
  !> changed. `report`, when present, receives what the run did.
  subroutine smooth(self, method, lambda, mu, iterations, status, tau, fixed_boundary, feature_angle, &
                    preserve_volume, report)
    class(surface_stl_object), intent(inout) :: self
    integer(I4P), intent(in), optional :: method
    real(R8P), intent(in), optional :: lambda
    real(R8P), intent(in), optional :: mu
    integer(I4P), intent(in), optional :: iterations
    integer(I4P), intent(out), optional :: status
    real(R8P), intent(in), optional :: tau
    logical, intent(in), optional :: fixed_boundary
    real(R8P), intent(in), optional :: feature_angle
    logical, intent(in), optional :: preserve_volume
    type(surface_smooth_report), intent(out), optional :: report
    type(c_smooth_params) :: params
    type(surface_smooth_report) :: done
    integer(c_int32_t) :: code
    integer(I4P) :: outcome
    code = c_smooth_params_default(SMOOTH_METHOD_TAUBIN, params)
    if (present(method)) then
      ! An unknown method keeps its code, so that the run refuses it with a
      ! message kept in this object.
      code = c_smooth_params_default(method, params)
      if (code /= SURFACE_OK) params%method = method
    end if
    if (present(lambda)) params%lambda = lambda
    if (present(mu)) params%mu = mu
    if (present(iterations)) params%iterations = iterations
    if (present(tau)) params%tau = tau
    if (present(fixed_boundary)) params%fixed_boundary = merge(1_c_int8_t, 0_c_int8_t, fixed_boundary)
    if (present(feature_angle)) then
      params%lock_features = 1_c_int8_t
      params%feature_angle = feature_angle
    end if
    if (present(preserve_volume)) params%preserve_volume = merge(1_c_int8_t, 0_c_int8_t, preserve_volume)
    code = c_smooth(self%handle, params, done)
    if (present(report)) report = surface_smooth_report(0, 0, 0, 0, 0, 1._R8P, .false._c_bool)
    select case (code)
    case (SURFACE_OK)
      outcome = merge(SMOOTH_STATUS_OK, SMOOTH_STATUS_DEGENERATE, done%status == 0)
      if (present(report)) report = done
    case (SURFACE_ERROR_BAD_PARAMETERS, SURFACE_ERROR_INVALID_ARGUMENT)
      outcome = SMOOTH_STATUS_BAD_INPUT
    case (SURFACE_ERROR_DIVERGED)
      outcome = SMOOTH_STATUS_DIVERGED
    case default
      outcome = SMOOTH_STATUS_FAILED
    end select
    if (present(status)) then
      status = outcome
    else if (code /= SURFACE_OK) then
      write(error_unit, '(a)') 'surface_fortran: smooth: '//self%last_error()
      error stop 1
    end if
  end subroutine smooth

  !> The distance from `point` to the surface, signed (negative inside) when
  !> `signed` is .true.
  real(R8P) function distance_one(self, point, signed, status) result(d)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(in) :: point(3)
    logical, intent(in), optional :: signed
    integer(I4P), intent(out), optional :: status
    logical :: is_signed
    integer(c_int32_t) :: code
    is_signed = .false.
    if (present(signed)) is_signed = signed
    d = 0._R8P
    if (is_signed) then
      code = c_signed_distance(self%handle, point, d)
    else
      code = c_distance(self%handle, point, d)
    end if
    call settle(self, code, status, 'distance')
  end function distance_one

  !> The distances of the points `points(:, i)`, in parallel; each equals
  !> the one-point call's.
  function distance_many(self, points, signed, status) result(d)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(in) :: points(:, :)
    logical, intent(in), optional :: signed
    integer(I4P), intent(out), optional :: status
    real(R8P), allocatable :: d(:)
    logical :: is_signed
    integer(c_int32_t) :: code
    is_signed = .false.
    if (present(signed)) is_signed = signed
    allocate(d(size(points, 2)))
    d = 0._R8P
    if (.not. three_rows(size(points, 1), status, 'points')) return
    if (is_signed) then
      code = c_signed_distances(self%handle, points, size(points, 2, c_size_t), d)
    else
      code = c_distances(self%handle, points, size(points, 2, c_size_t), d)
    end if
    call settle(self, code, status, 'distance')
  end function distance_many

  !> The generalized winding number at `point`: about 1 inside a closed
  !> outward surface, 0 outside.
  real(R8P) function winding_number_one(self, point, status) result(w)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(in) :: point(3)
    integer(I4P), intent(out), optional :: status
    integer(c_int32_t) :: code
    w = 0._R8P
    code = c_winding_number(self%handle, point, w)
    call settle(self, code, status, 'winding_number')
  end function winding_number_one

  function winding_number_many(self, points, status) result(w)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(in) :: points(:, :)
    integer(I4P), intent(out), optional :: status
    real(R8P), allocatable :: w(:)
    integer(c_int32_t) :: code
    allocate(w(size(points, 2)))
    w = 0._R8P
    if (.not. three_rows(size(points, 1), status, 'points')) return
    code = c_winding_numbers(self%handle, points, size(points, 2, c_size_t), w)
    call settle(self, code, status, 'winding_number')
  end function winding_number_many

  !> Whether `point` is inside (winding number above 1/2: robust on open and
  !> non-manifold surfaces).
  logical function is_inside_one(self, point, status) result(inside)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(in) :: point(3)
    integer(I4P), intent(out), optional :: status
    logical(c_bool) :: flag
    integer(c_int32_t) :: code
    flag = .false.
    code = c_is_inside(self%handle, point, flag)
    call settle(self, code, status, 'is_inside')
    inside = flag
  end function is_inside_one

  function is_inside_many(self, points, status) result(inside)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(in) :: points(:, :)
    integer(I4P), intent(out), optional :: status
    logical, allocatable :: inside(:)
    logical(c_bool), allocatable :: flags(:)
    integer(c_int32_t) :: code
    allocate(flags(size(points, 2)), inside(size(points, 2)))
    flags = .false.
    inside = .false.
    if (.not. three_rows(size(points, 1), status, 'points')) return
    code = c_contains(self%handle, points, size(points, 2, c_size_t), flags)
    call settle(self, code, status, 'is_inside')
    inside = logical(flags)
  end function is_inside_many

  !> The closest point of the surface to `point`, with the (1-based) facet
  !> holding it and the distance.
  subroutine closest_point(self, point, closest, facet, distance, status)
    class(surface_stl_object), intent(in) :: self
    real(R8P), intent(in) :: point(3)
    real(R8P), intent(out) :: closest(3)
    integer(I4P), intent(out), optional :: facet
    real(R8P), intent(out), optional :: distance
    integer(I4P), intent(out), optional :: status
    integer(c_size_t) :: f
    real(R8P) :: d
    integer(c_int32_t) :: code
    closest = 0._R8P
    f = 0
    d = 0._R8P
    code = c_closest_point(self%handle, point, closest, f, d)
    call settle(self, code, status, 'closest_point')
    if (present(facet)) facet = int(f, I4P) + 1
    if (present(distance)) distance = d
  end subroutine closest_point

  !> One value per vertex of the mean (`gaussian` false) or Gaussian
  !> curvature into `values`, NaN (and .false. in `defined`) where a vertex
  !> has none.
  subroutine curvature_into(self, gaussian, values, defined, status)
    class(surface_stl_object), intent(in) :: self
    logical, intent(in) :: gaussian
    real(R8P), allocatable, intent(out) :: values(:)
    logical, allocatable, intent(out), optional :: defined(:)
    integer(I4P), intent(out), optional :: status
    logical(c_bool), allocatable :: flags(:)
    integer(c_size_t) :: n
    integer(c_int32_t) :: code
    n = 0
    code = c_vertex_count(self%handle, n)
    allocate(values(n), flags(n))
    values = ieee_value(0._R8P, ieee_quiet_nan)
    flags = .false.
    if (code == SURFACE_OK) then
      if (gaussian) then
        code = c_gaussian_curvature(self%handle, values, flags, n)
      else
        code = c_mean_curvature(self%handle, values, flags, n)
      end if
    end if
    if (present(defined)) defined = logical(flags)
    call settle(self, code, status, 'curvature')
  end subroutine curvature_into

  !> The mean curvature at each vertex (positive on a sphere with outward
  !> facets); NaN where a vertex has none (the boundary, non-manifold edges,
  !> no area), as `defined` says when present.
  subroutine mean_curvature(self, values, defined, status)
    class(surface_stl_object), intent(in) :: self
    real(R8P), allocatable, intent(out) :: values(:)
    logical, allocatable, intent(out), optional :: defined(:)
    integer(I4P), intent(out), optional :: status
    call curvature_into(self, .false., values, defined, status)
  end subroutine mean_curvature

  !> The Gaussian curvature at each vertex, as mean_curvature.
  subroutine gaussian_curvature(self, values, defined, status)
    class(surface_stl_object), intent(in) :: self
    real(R8P), allocatable, intent(out) :: values(:)
    logical, allocatable, intent(out), optional :: defined(:)
    integer(I4P), intent(out), optional :: status
    call curvature_into(self, .true., values, defined, status)
  end subroutine gaussian_curvature

  !> The vertex positions as positions(3, vertices), in vertex order.
  subroutine get_vertices(self, positions, status)
    class(surface_stl_object), intent(in) :: self
    real(R8P), allocatable, intent(out) :: positions(:, :)
    integer(I4P), intent(out), optional :: status
    integer(c_size_t) :: n
    integer(c_int32_t) :: code
    n = 0
    code = c_vertex_count(self%handle, n)
    allocate(positions(3, n))
    positions = 0._R8P
    if (code == SURFACE_OK) code = c_positions(self%handle, positions, n)
    call settle(self, code, status, 'get_vertices')
  end subroutine get_vertices

  !> Moves the vertices to positions(3, vertices), keeping the facets and
  !> the numbering; refused (nothing changed) for a wrong count or a
  !> coordinate that is not finite.
  subroutine set_vertices(self, positions, status)
    class(surface_stl_object), intent(inout) :: self
    real(R8P), intent(in) :: positions(:, :)
    integer(I4P), intent(out), optional :: status
    integer(c_int32_t) :: code
    if (.not. three_rows(size(positions, 1), status, 'positions')) return
    code = c_set_positions(self%handle, positions, size(positions, 2, c_size_t))
    call settle(self, code, status, 'set_vertices')
  end subroutine set_vertices

  !> The facets' 1-based vertex indices as facets(3, facets).
  subroutine get_facets(self, facets, status)
    class(surface_stl_object), intent(in) :: self
    integer(I4P), allocatable, intent(out) :: facets(:, :)
    integer(I4P), intent(out), optional :: status
    integer(c_size_t) :: n
    integer(c_int32_t) :: code
    n = 0
    code = c_facet_count(self%handle, n)
    allocate(facets(3, n))
    facets = 0
    if (code == SURFACE_OK) code = c_facets(self%handle, facets, n)
    if (code == SURFACE_OK) facets = facets + 1
    call settle(self, code, status, 'get_facets')
  end subroutine get_facets

  !> The message of the last failed call on this object (for an object
  !> holding no surface, of the calling thread's last call without one).
  function last_error(self) result(message)
    class(surface_stl_object), intent(in) :: self
    character(len=:), allocatable :: message
    character(kind=c_char) :: probe(1)
    character(kind=c_char), allocatable :: buffer(:)
    integer(c_size_t) :: length
    integer(c_int32_t) :: code
    integer :: i
    code = c_last_error(self%handle, probe, 0_c_size_t, length)
    allocate(buffer(length + 1))
    code = c_last_error(self%handle, buffer, size(buffer, kind=c_size_t), length)
    ! Another thread may have kept a longer message in between: what fitted.
    length = min(length, size(buffer, kind=c_size_t) - 1)
    allocate(character(len=length) :: message)
    do i = 1, int(length)
      message(i:i) = buffer(i)
    end do
  end function last_error

  !> Whether the object holds a surface (a successful load, or a copy of one).
  logical function is_loaded(self)
    class(surface_stl_object), intent(in) :: self
    is_loaded = c_associated(self%handle)
  end function is_loaded

  !> Frees the surface; the object can be loaded again.
  impure elemental subroutine destroy(self)
    class(surface_stl_object), intent(inout) :: self
    if (c_associated(self%handle)) call c_free(self%handle)
    self%handle = c_null_ptr
  end subroutine destroy

  !> `lhs = rhs` copies the surface (same numbering, facets and name).
  impure elemental subroutine assign_surface(lhs, rhs)
    class(surface_stl_object), intent(inout) :: lhs
    type(surface_stl_object), intent(in) :: rhs
    type(c_ptr) :: copy
    integer(c_int32_t) :: code
    copy = c_null_ptr
    if (c_associated(rhs%handle)) then
      code = c_clone(rhs%handle, copy)
      if (code /= SURFACE_OK) then
        write(error_unit, '(a)') 'surface_fortran: assignment: '//rhs%last_error()
        error stop 1
      end if
    end if
    call lhs%destroy()
    lhs%handle = copy
  end subroutine assign_surface

  impure elemental subroutine finalize(self)
    type(surface_stl_object), intent(inout) :: self
    call self%destroy()
  end subroutine finalize

end module surface_fortran
