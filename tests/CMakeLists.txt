# Unit tests (GoogleTest, run in-process) and regression tests (lmp / shellfe runs checked by a pytest module,
# doc/testing.md), all registered with CTest. Each subfolder belongs to one part of the code:
#   contact/   rrlinear contact model          fixes/    damping, servo cell, measurement sphere
#   shellfe/   shell FE benchmarks             triaxial/ density and triaxial regression runs
#   inputs/    the inputs' variable tables (check_variables) and their bad values
#   fuzz/      mutation fuzzing of the readers (shellfe input and mesh, closure set-up and data, variable tables,
#              coupling messages) and of the programs
include(${CMAKE_CURRENT_SOURCE_DIR}/support/DspileTesting.cmake)

# libFuzzer builds of the reader fuzz targets (tests/fuzz/libfuzzer/, scripts/fuzz.sh): clang only, off by default.
option(DSPILE_LIBFUZZER "Build the libFuzzer targets of the readers (clang; scripts/fuzz.sh)" OFF)

# The repository is self-contained: no tracked file outside results/ reads or names the folder that used to sit
# beside the checkout (data/ and doc/reference.md hold what was there).
add_test(NAME repo_self_contained
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/check_self_contained.sh ${PROJECT_SOURCE_DIR})
dspile_test_shape(repo_self_contained LABELS quick repo)

add_library(dspile_test_support STATIC support/mpi_gtest_main.cpp support/lammps_session.cpp)
target_include_directories(dspile_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(dspile_test_support PUBLIC dspile_liggghts GTest::gtest)

foreach(sub contact fixes shellfe triaxial coupling reliability closure inputs fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
