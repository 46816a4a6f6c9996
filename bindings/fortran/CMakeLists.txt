# The surface library for Fortran programs.
#
# A solver adds it with
#     add_subdirectory(path/to/surface/bindings/fortran surface)
#     target_link_libraries(my_solver PRIVATE surface_fortran)
# and `use surface_fortran` in its sources. The build runs cargo for the
# static library target/release/libsurface_capi.a of the workspace, then
# compiles the module against it.
#
# Standalone, the examples and the error test are built and registered with
# CTest (SURFACE_FORTRAN_EXAMPLES, on by default then):
#     cmake -S bindings/fortran -B target/fortran && cmake --build target/fortran
#     ctest --test-dir target/fortran --output-on-failure
cmake_minimum_required(VERSION 3.18)
project(surface_fortran LANGUAGES C Fortran)

get_filename_component(_surface_root "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
set(SURFACE_ROOT "${_surface_root}" CACHE PATH "The surface Cargo workspace")
set(SURFACE_CARGO_TARGET_DIR "${SURFACE_ROOT}/target" CACHE PATH "Cargo's target folder for surface-capi")
option(SURFACE_FORTRAN_EXAMPLES "Build the examples and the error test" ${PROJECT_IS_TOP_LEVEL})

find_program(CARGO_EXECUTABLE cargo HINTS "$ENV{HOME}/.cargo/bin" REQUIRED)
set(SURFACE_CAPI_LIBRARY
    "${SURFACE_CARGO_TARGET_DIR}/release/${CMAKE_STATIC_LIBRARY_PREFIX}surface_capi${CMAKE_STATIC_LIBRARY_SUFFIX}")

# Always run: cargo decides what is out of date.
add_custom_target(surface_capi_cargo
  COMMAND "${CARGO_EXECUTABLE}" build --release --locked -p surface-capi --target-dir "${SURFACE_CARGO_TARGET_DIR}"
  WORKING_DIRECTORY "${SURFACE_ROOT}"
  BYPRODUCTS "${SURFACE_CAPI_LIBRARY}"
  COMMENT "cargo build --release -p surface-capi"
  USES_TERMINAL)

# What a Rust static library needs from the system (rustc's native-static-libs).
find_package(Threads REQUIRED)
add_library(surface_capi STATIC IMPORTED GLOBAL)
set_target_properties(surface_capi PROPERTIES IMPORTED_LOCATION "${SURFACE_CAPI_LIBRARY}")
target_link_libraries(surface_capi INTERFACE Threads::Threads ${CMAKE_DL_LIBS} m)

add_library(surface_fortran STATIC surface_capi.f90 surface_fortran.f90)
add_dependencies(surface_fortran surface_capi_cargo)
set_target_properties(surface_fortran PROPERTIES Fortran_MODULE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/modules")
target_include_directories(surface_fortran PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/modules>")
target_link_libraries(surface_fortran PUBLIC surface_capi)
if(CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
  target_compile_options(surface_fortran PRIVATE -std=f2008 -Wall -Wextra -Werror -Wno-maybe-uninitialized)
endif()

if(SURFACE_FORTRAN_EXAMPLES)
  enable_testing()
  set(_bunny "${SURFACE_ROOT}/fixtures/bunny-noisy.stl")
  set(_scratch "${CMAKE_CURRENT_BINARY_DIR}/scratch")
  file(MAKE_DIRECTORY "${_scratch}")
  foreach(_program taubin_bunny explicit_save custom_parameters immersed_boundary)
    add_executable(${_program} examples/${_program}.f90)
    target_link_libraries(${_program} PRIVATE surface_fortran)
  endforeach()
  add_executable(errors tests/errors.f90)
  target_link_libraries(errors PRIVATE surface_fortran)
  add_test(NAME taubin_bunny COMMAND taubin_bunny "${_bunny}")
  add_test(NAME explicit_save COMMAND explicit_save "${_bunny}" "${_scratch}/explicit.stl")
  add_test(NAME custom_parameters COMMAND custom_parameters "${_bunny}")
  add_test(NAME immersed_boundary COMMAND immersed_boundary "${_bunny}")
  add_test(NAME errors COMMAND errors "${_bunny}" "${_scratch}")
endif()
