# dspile: coupled DEM (LIGGGHTS add-on) / shell-FE (PETSc) analysis of sand between two sheet piles.
cmake_minimum_required(VERSION 3.18)
project(dspile LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ---- dependencies: Debian packages only (see scripts/install-deps.sh) ----
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(GTest REQUIRED)

include(cmake/FindLiggghts.cmake)

# The measured data the tests compare with (data/README.md: sources); inside the repository.
set(DSPILE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
# Debian's python3 (with python3-matplotlib / numpy from apt), not whatever python3 comes first on PATH.
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

enable_testing()

add_subdirectory(common)
add_subdirectory(shellfe)
add_subdirectory(coupling)
add_subdirectory(liggghts_src)
add_subdirectory(closure)
add_subdirectory(tests)
add_subdirectory(bench/fe_exchange)
add_subdirectory(bench/snes_driver)
add_subdirectory(bench/ts_driver)
