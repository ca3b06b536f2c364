cmake_minimum_required(VERSION 3.20)
project(granflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANFLOW_WERROR "Treat compiler warnings as errors" OFF)
option(GRANFLOW_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(GRANFLOW_TESTS "Build the test suite" ON)
option(GRANFLOW_PYTHON "Build the Python bindings (python/; not with the sanitizers)" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET petsc)
# PETSc's HDF5 viewer header includes hdf5.h, which pkg-config for PETSc does not point to.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-mpi)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(yaml-cpp REQUIRED)

# Version string with the git commit, refreshed at every build (cmake/write_version.cmake).
add_custom_target(granflow_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBINARY_DIR=${CMAKE_BINARY_DIR}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/granflow/version.hpp
  COMMENT "Refreshing the version header")

add_library(granflow_warnings INTERFACE)
target_compile_options(granflow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion-null $<$<BOOL:${GRANFLOW_WERROR}>:-Werror>)
if(GRANFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12's instrumented code triggers false maybe-uninitialized reports inside libstdc++
  # (std::regex, std::function); the Release build keeps the warning.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

file(GLOB_RECURSE GRANFLOW_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/granflow/*.cpp)
add_library(granflow ${GRANFLOW_SOURCES})
# Position-independent, so that the Python extension module can link the library in; without
# semantic interposition, so that -fPIC costs no inlining (the library's functions are never
# interposed), and the command line's code stays that of a non-PIC build.
set_target_properties(granflow PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(granflow PRIVATE -fno-semantic-interposition)
add_dependencies(granflow granflow_version)
target_include_directories(granflow PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granflow PUBLIC PkgConfig::PETSC PkgConfig::HDF5 MPI::MPI_CXX yaml-cpp PRIVATE granflow_warnings)

add_executable(granflow_cli app/main.cpp)
set_target_properties(granflow_cli PROPERTIES OUTPUT_NAME granflow)
target_link_libraries(granflow_cli PRIVATE granflow granflow_warnings)

if(GRANFLOW_TESTS)
  enable_testing()  # before python/, which registers the Python tests
endif()
add_subdirectory(examples)
if(GRANFLOW_PYTHON AND NOT GRANFLOW_SANITIZE)
  add_subdirectory(python)
endif()
add_subdirectory(bench)
if(GRANFLOW_TESTS)
  add_subdirectory(tests)
endif()
