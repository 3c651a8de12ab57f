cmake_minimum_required(VERSION 3.25)
project(stripes VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No floating-point contraction: GCC fuses a*b+c into an FMA by default in C++ (even with
# -std=c++20) wherever the target has FMA, i.e. in the AVX2/AVX-512 clones of the DEM kernels and
# not in the baseline ones, and differently in a vector loop and its remainder. The DEM promises the
# same bits for a given thread count whatever the instruction set (tested), so every a*b+c is
# rounded twice, as written.
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)

# Every dependency comes from Debian 12 packages (see scripts/setup.sh).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(SLEPC REQUIRED IMPORTED_TARGET SLEPc)
# PETSc links the OpenMPI build of HDF5; a plain find_package(HDF5) would find the serial one and
# the binary would load both. Take HDF5 from the same pkg-config module PETSc's build uses.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
# Case files: a real YAML parser (line numbers in errors, duplicate keys detected by our walk).
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(LAPACK REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Eigen must not spawn its own OpenMP threads: MPI ranks and the DEM own the cores.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)

# Provenance: the git revision is regenerated at every build, not only at configure time.
add_custom_target(stripes_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/revision.cpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/revision.cpp
  COMMENT "git revision")

# Layering: rheology and column are pure C++ + Eigen, compiled without PETSc on the include path so
# that a stray #include <petsc.h> fails to build.
set(stripes_objects "")
function(stripes_pure_module name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(stripes_objects ${stripes_objects} $<TARGET_OBJECTS:stripes_${name}> PARENT_SCOPE)
  add_library(stripes_${name} OBJECT ${srcs})
  target_include_directories(stripes_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(stripes_${name} PUBLIC Eigen3::Eigen)
  set_target_properties(stripes_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
stripes_pure_module(rheology)
stripes_pure_module(column)

set(STRIPES_PETSC_MODULES model base stability study dem cg fit io)
set(petsc_srcs ${CMAKE_BINARY_DIR}/generated/revision.cpp)
foreach(m IN LISTS STRIPES_PETSC_MODULES)
  file(GLOB s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${m}/*.cpp)
  list(APPEND petsc_srcs ${s})
endforeach()
add_library(stripes_core OBJECT ${petsc_srcs})
add_dependencies(stripes_core stripes_revision)
target_include_directories(stripes_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(stripes_core PUBLIC PkgConfig::SLEPC PkgConfig::PETSC PkgConfig::HDF5 PkgConfig::YAMLCPP
  MPI::MPI_CXX MPI::MPI_C Eigen3::Eigen OpenMP::OpenMP_CXX ${LAPACK_LIBRARIES})

add_library(stripes STATIC ${stripes_objects} $<TARGET_OBJECTS:stripes_core>)
target_include_directories(stripes PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(stripes PUBLIC stripes_core)

# The command: thin front end, subcommands register themselves (src/apps/).
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/apps/*.cpp)
add_executable(stripes_cmd ${app_srcs})
set_target_properties(stripes_cmd PROPERTIES OUTPUT_NAME stripes RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(stripes_cmd PRIVATE stripes)

enable_testing()
add_subdirectory(tests)
