# shellfe tests: benchmarks of doc/reference.md section 6, parallel consistency, bad input.
#
# shellfe_add_gtest is dspile_add_gtest (tests/support/DspileTesting.cmake: same mpirun command, environment and
# shared MPI main) without the LIGGGHTS test-support library: the shell solver does not depend on LIGGGHTS, and its
# tests should build and run even when the LIGGGHTS add-on does not compile.
function(shellfe_add_gtest)
  cmake_parse_arguments(T "" "NAME;NP" "SOURCES;LABELS" ${ARGN})
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  add_executable(${T_NAME} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/tests/support/mpi_gtest_main.cpp)
  target_link_libraries(${T_NAME} PRIVATE shellfe_lib GTest::gtest)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # header-only helpers
  add_test(NAME ${T_NAME} COMMAND ${DSPILE_MPIEXEC} -np ${T_NP} $<TARGET_FILE:${T_NAME}>
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${DSPILE_TEST_ENV}")
  dspile_test_shape(${T_NAME} PROCESSORS ${T_NP} LABELS unit shellfe ${T_LABELS})
endfunction()

shellfe_add_gtest(NAME shellfe_linear SOURCES test_linear_benchmarks.cpp LABELS quick)
shellfe_add_gtest(NAME shellfe_element SOURCES test_element.cpp LABELS quick)
shellfe_add_gtest(NAME shellfe_nonlinear SOURCES test_nonlinear.cpp LABELS quick)
shellfe_add_gtest(NAME shellfe_dynamic SOURCES test_dynamic.cpp LABELS quick)
# the same tests on 2 ranks: the drivers' decisions and their refusals must be collective
dspile_add_mpi_test(NAME shellfe_dynamic_np2 TARGET shellfe_dynamic NP 2 LABELS shellfe quick)
foreach(np 1 2 4)
  shellfe_add_gtest(NAME shellfe_parallel_np${np} SOURCES test_parallel.cpp NP ${np} LABELS quick)
endforeach()

# executable runs: input file, pressure load, VTK/PVD/CSV output, 1 vs 2 ranks
dspile_add_pytest(NAME shellfe_run_checks FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_shellfe_checks.py
  PROCESSORS 2 LABELS shellfe quick)
# bad input: each case must stop with a clear ERROR and a non-zero exit, never hang
dspile_add_bad_input_test(NAME shellfe_bad_input TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.table
  COMMAND $<TARGET_FILE:shellfe> {input} LABELS shellfe quick)
shellfe_add_gtest(NAME shellfe_api SOURCES test_api.cpp LABELS quick)
shellfe_add_gtest(NAME shellfe_support_springs SOURCES test_support_springs.cpp LABELS quick)
# the default direct solver (MUMPS, null-pivot detection) on fine plates; its own process: the defaults are tested
shellfe_add_gtest(NAME shellfe_mumps_default SOURCES test_mumps_default.cpp LABELS quick)
dspile_add_bad_input_test(NAME shellfe_bad_input_np2 TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_parallel.table
  COMMAND ${DSPILE_MPIEXEC} -np 2 $<TARGET_FILE:shellfe> {input}
  PROCESSORS 2 LABELS shellfe quick)
