!> surface_capi: the C ABI of the surface library (bindings/c/surface.h) as
!> Fortran interfaces, for the module surface_fortran built on it. Programs
!> use surface_fortran; this module is its plumbing.
module surface_capi
  use, intrinsic :: iso_c_binding, only: c_bool, c_char, c_double, c_int8_t, c_int32_t, c_int64_t, c_ptr, c_size_t
  implicit none
  public

  !> The format codes of loading and saving.
  integer(c_int32_t), parameter :: FORMAT_GUESS = 0, FORMAT_BINARY = 1, FORMAT_ASCII = 2

  !> SurfaceSmoothParams of the C ABI.
  type, bind(c) :: c_smooth_params
    integer(c_int32_t) :: method
    integer(c_int32_t) :: iterations
    real(c_double) :: lambda
    real(c_double) :: mu
    real(c_double) :: tau
    real(c_double) :: feature_angle
    ! Bytes, 0 false and anything else true: every compiler's .true. reads alike.
    integer(c_int8_t) :: fixed_boundary
    integer(c_int8_t) :: lock_features
    integer(c_int8_t) :: preserve_volume
  end type c_smooth_params

  !> What a smoothing run did (SurfaceSmoothReport of the C ABI): status is
  !> 0 ok, 1 degenerate, 2 collapsed, 3 volume not preserved.
  type, bind(c), public :: surface_smooth_report
    integer(c_int32_t) :: status
    integer(c_int64_t) :: laplacian_applications
    integer(c_int64_t) :: solves
    integer(c_int64_t) :: pinned_vertices
    integer(c_int64_t) :: degenerate_facets
    real(c_double) :: volume_scale
    logical(c_bool) :: volume_scaled
  end type surface_smooth_report


  interface
    function c_new(handle) bind(c, name='surface_new') result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), intent(out) :: handle
      integer(c_int32_t) :: status
    end function c_new
    function c_new_from_file(file, format, handle) bind(c, name='surface_new_from_file') result(status)
      import :: c_ptr, c_int32_t, c_char
      character(kind=c_char), intent(in) :: file(*)
      integer(c_int32_t), value :: format
      type(c_ptr), intent(out) :: handle
      integer(c_int32_t) :: status
    end function c_new_from_file
    function c_load(handle, file, format) bind(c, name='surface_load') result(status)
      import :: c_ptr, c_int32_t, c_char
      type(c_ptr), value :: handle
      character(kind=c_char), intent(in) :: file(*)
      integer(c_int32_t), value :: format
      integer(c_int32_t) :: status
    end function c_load
    function c_save(handle, file, format) bind(c, name='surface_save') result(status)
      import :: c_ptr, c_int32_t, c_char
      type(c_ptr), value :: handle
      character(kind=c_char), intent(in) :: file(*)
      integer(c_int32_t), value :: format
      integer(c_int32_t) :: status
    end function c_save
    function c_clone(handle, copy) bind(c, name='surface_clone') result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: handle
      type(c_ptr), intent(out) :: copy
      integer(c_int32_t) :: status
    end function c_clone
    subroutine c_free(handle) bind(c, name='surface_free')
      import :: c_ptr
      type(c_ptr), value :: handle
    end subroutine c_free
    function c_last_error(handle, buffer, capacity, length) bind(c, name='surface_last_error') result(status)
      import :: c_ptr, c_int32_t, c_char, c_size_t
      type(c_ptr), value :: handle
      character(kind=c_char), intent(out) :: buffer(*)
      integer(c_size_t), value :: capacity
      integer(c_size_t), intent(out) :: length
      integer(c_int32_t) :: status
    end function c_last_error
    function c_centroid(handle, centroid) bind(c, name='surface_centroid') result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: handle
      real(c_double), intent(out) :: centroid(3)
      integer(c_int32_t) :: status
    end function c_centroid
    function c_bounding_box(handle, bmin, bmax) bind(c, name='surface_bounding_box') result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: handle
      real(c_double), intent(out) :: bmin(3), bmax(3)
      integer(c_int32_t) :: status
    end function c_bounding_box
    function c_smooth_params_default(method, params) bind(c, name='surface_smooth_params_default') result(status)
      import :: c_int32_t, c_smooth_params
      integer(c_int32_t), value :: method
      type(c_smooth_params), intent(out) :: params
      integer(c_int32_t) :: status
    end function c_smooth_params_default
    function c_smooth(handle, params, report) bind(c, name='surface_smooth') result(status)
      import :: c_ptr, c_int32_t, c_smooth_params, surface_smooth_report
      type(c_ptr), value :: handle
      type(c_smooth_params), intent(in) :: params
      type(surface_smooth_report), intent(out) :: report
      integer(c_int32_t) :: status
    end function c_smooth
    function c_is_inside(handle, point, inside) bind(c, name='surface_is_inside') result(status)
      import :: c_ptr, c_int32_t, c_double, c_bool
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: point(3)
      logical(c_bool), intent(out) :: inside
      integer(c_int32_t) :: status
    end function c_is_inside
    function c_contains(handle, points, n, inside) bind(c, name='surface_contains') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t, c_bool
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: points(3, *)
      integer(c_size_t), value :: n
      logical(c_bool), intent(out) :: inside(*)
      integer(c_int32_t) :: status
    end function c_contains
    function c_closest_point(handle, point, closest, facet, distance) bind(c, name='surface_closest_point') &
        result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: point(3)
      real(c_double), intent(out) :: closest(3)
      integer(c_size_t), intent(out) :: facet
      real(c_double), intent(out) :: distance
      integer(c_int32_t) :: status
    end function c_closest_point
    function c_positions(handle, positions, n) bind(c, name='surface_positions') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t
      type(c_ptr), value :: handle
      real(c_double), intent(out) :: positions(3, *)
      integer(c_size_t), value :: n
      integer(c_int32_t) :: status
    end function c_positions
    function c_set_positions(handle, positions, n) bind(c, name='surface_set_positions') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: positions(3, *)
      integer(c_size_t), value :: n
      integer(c_int32_t) :: status
    end function c_set_positions
    function c_facets(handle, facets, n) bind(c, name='surface_facets') result(status)
      import :: c_ptr, c_int32_t, c_size_t
      type(c_ptr), value :: handle
      integer(c_int32_t), intent(out) :: facets(3, *)
      integer(c_size_t), value :: n
      integer(c_int32_t) :: status
    end function c_facets
    function c_facet_count(handle, count) bind(c, name='surface_facet_count') result(status)
      import :: c_ptr, c_int32_t, c_size_t
      type(c_ptr), value :: handle
      integer(c_size_t), intent(out) :: count
      integer(c_int32_t) :: status
    end function c_facet_count
    function c_vertex_count(handle, count) bind(c, name='surface_vertex_count') result(status)
      import :: c_ptr, c_int32_t, c_size_t
      type(c_ptr), value :: handle
      integer(c_size_t), intent(out) :: count
      integer(c_int32_t) :: status
    end function c_vertex_count
    function c_volume(handle, value) bind(c, name='surface_volume') result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: handle
      real(c_double), intent(out) :: value
      integer(c_int32_t) :: status
    end function c_volume
    function c_area(handle, value) bind(c, name='surface_area') result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: handle
      real(c_double), intent(out) :: value
      integer(c_int32_t) :: status
    end function c_area
    function c_is_closed(handle, flag) bind(c, name='surface_is_closed') result(status)
      import :: c_ptr, c_int32_t, c_bool
      type(c_ptr), value :: handle
      logical(c_bool), intent(out) :: flag
      integer(c_int32_t) :: status
    end function c_is_closed
    function c_is_manifold(handle, flag) bind(c, name='surface_is_manifold') result(status)
      import :: c_ptr, c_int32_t, c_bool
      type(c_ptr), value :: handle
      logical(c_bool), intent(out) :: flag
      integer(c_int32_t) :: status
    end function c_is_manifold
    function c_is_oriented(handle, flag) bind(c, name='surface_is_oriented') result(status)
      import :: c_ptr, c_int32_t, c_bool
      type(c_ptr), value :: handle
      logical(c_bool), intent(out) :: flag
      integer(c_int32_t) :: status
    end function c_is_oriented
    function c_distance(handle, point, value) bind(c, name='surface_distance') result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: point(3)
      real(c_double), intent(out) :: value
      integer(c_int32_t) :: status
    end function c_distance
    function c_signed_distance(handle, point, value) bind(c, name='surface_signed_distance') result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: point(3)
      real(c_double), intent(out) :: value
      integer(c_int32_t) :: status
    end function c_signed_distance
    function c_winding_number(handle, point, value) bind(c, name='surface_winding_number') result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: point(3)
      real(c_double), intent(out) :: value
      integer(c_int32_t) :: status
    end function c_winding_number
    function c_distances(handle, points, n, values) bind(c, name='surface_distances') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: points(3, *)
      integer(c_size_t), value :: n
      real(c_double), intent(out) :: values(*)
      integer(c_int32_t) :: status
    end function c_distances
    function c_signed_distances(handle, points, n, values) bind(c, name='surface_signed_distances') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: points(3, *)
      integer(c_size_t), value :: n
      real(c_double), intent(out) :: values(*)
      integer(c_int32_t) :: status
    end function c_signed_distances
    function c_winding_numbers(handle, points, n, values) bind(c, name='surface_winding_numbers') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t
      type(c_ptr), value :: handle
      real(c_double), intent(in) :: points(3, *)
      integer(c_size_t), value :: n
      real(c_double), intent(out) :: values(*)
      integer(c_int32_t) :: status
    end function c_winding_numbers
    function c_mean_curvature(handle, values, defined, n) bind(c, name='surface_mean_curvature') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t, c_bool
      type(c_ptr), value :: handle
      real(c_double), intent(out) :: values(*)
      logical(c_bool), intent(out) :: defined(*)
      integer(c_size_t), value :: n
      integer(c_int32_t) :: status
    end function c_mean_curvature
    function c_gaussian_curvature(handle, values, defined, n) bind(c, name='surface_gaussian_curvature') result(status)
      import :: c_ptr, c_int32_t, c_double, c_size_t, c_bool
      type(c_ptr), value :: handle
      real(c_double), intent(out) :: values(*)
      logical(c_bool), intent(out) :: defined(*)
      integer(c_size_t), value :: n
      integer(c_int32_t) :: status
    end function c_gaussian_curvature
  end interface


end module surface_capi
