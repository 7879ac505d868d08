# Helpers to register dspile tests with CTest.
#
# mpirun as root needs OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM); more ranks than cores need --oversubscribe.
# Both are set here so that no test depends on who runs it or on the machine's core count.
set(DSPILE_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
set(DSPILE_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# dspile_add_gtest(NAME name SOURCES a.cpp ... [NP n] [LIBS ...] [LABELS ...])
# A GoogleTest executable run under mpirun with NP ranks (default 1). MPI is initialised by the shared main.
function(dspile_add_gtest)
  cmake_parse_arguments(T "" "NAME;NP" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE dspile_test_support ${T_LIBS})
  add_test(NAME ${T_NAME} COMMAND ${DSPILE_MPIEXEC} -np ${T_NP} $<TARGET_FILE:${T_NAME}>
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${DSPILE_TEST_ENV}" LABELS "unit;${T_LABELS}")
endfunction()

# dspile_add_run_test(NAME name COMMAND cmd args... [LABELS ...])
# A regression test: a script or program that runs lmp / shellfe and checks the result itself.
# The command sees DSPILE_LMP, DSPILE_SHELLFE, DSPILE_MPIEXEC, DSPILE_SOURCE_DIR, DSPILE_DATA_DIR in its environment.
function(dspile_add_run_test)
  cmake_parse_arguments(T "" "NAME" "COMMAND;LABELS" ${ARGN})
  add_test(NAME ${T_NAME} COMMAND ${T_COMMAND} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  string(REPLACE ";" " " mpiexec_str "${DSPILE_MPIEXEC}")
  set(env "${DSPILE_TEST_ENV}"
      "DSPILE_LMP=$<TARGET_FILE:lmp>"
      "DSPILE_MPIEXEC=${mpiexec_str}"
      "DSPILE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "DSPILE_DATA_DIR=${DSPILE_DATA_DIR}")
  if(TARGET shellfe)
    list(APPEND env "DSPILE_SHELLFE=$<TARGET_FILE:shellfe>")
  endif()
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${env}" LABELS "regression;${T_LABELS}")
endfunction()
