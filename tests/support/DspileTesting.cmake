# Helpers to register dspile tests with CTest.
#
# mpirun as root needs OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM); more ranks than cores need --oversubscribe.
# Both are set here so that no test depends on who runs it or on the machine's core count.
set(DSPILE_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
# One BLAS thread per process (scripts/env.sh says why: a threaded OpenBLAS made the same solve differ at 1e-13).
set(DSPILE_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")

# The suite's shape. Every test declares
#  - PROCESSORS: how many processes it keeps busy at once (MPI ranks, a spawned or MPMD partner, runs side by side),
#    so that `ctest -j2` does not put two 2-rank tests on a 2-core machine at the same time (ctest counts a test
#    with more PROCESSORS than its -j level as taking every slot);
#  - one of the labels `quick` (the subset that together runs in under 2 minutes: `bash scripts/test.sh -L quick`)
#    or `slow` (everything else). A test that does not say `quick` is `slow`.
# dspile_test_shape(name [PROCESSORS n] [LABELS ...]) sets both on a test that exists; the helpers below call it.
function(dspile_test_shape name)
  cmake_parse_arguments(S "" "PROCESSORS" "LABELS" ${ARGN})
  if(S_PROCESSORS AND S_PROCESSORS GREATER 1)
    set_property(TEST ${name} PROPERTY PROCESSORS ${S_PROCESSORS})
  endif()
  set(labels ${S_LABELS})
  if(NOT "quick" IN_LIST labels AND NOT "slow" IN_LIST labels)
    list(APPEND labels slow)
  endif()
  set_property(TEST ${name} APPEND PROPERTY LABELS ${labels})
endfunction()

# dspile_add_gtest(NAME name SOURCES a.cpp ... [NP n] [LIBS ...] [LABELS ...])
# A GoogleTest executable run under mpirun with NP ranks (default 1; PROCESSORS = NP). MPI is initialised by the
# shared main.
function(dspile_add_gtest)
  cmake_parse_arguments(T "" "NAME;NP" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE dspile_test_support ${T_LIBS})
  dspile_add_mpi_test(NAME ${T_NAME} TARGET ${T_NAME} NP ${T_NP} LABELS ${T_LABELS})
endfunction()

# dspile_add_mpi_test(NAME name TARGET exe [NP n] [LABELS ...])
# A GoogleTest executable that exists already, run under mpirun with NP ranks (default 1; PROCESSORS = NP): for
# the same unit tests on more ranks.
function(dspile_add_mpi_test)
  cmake_parse_arguments(T "" "NAME;TARGET;NP" "LABELS" ${ARGN})
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${DSPILE_MPIEXEC} -np ${T_NP} $<TARGET_FILE:${T_TARGET}>
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${DSPILE_TEST_ENV}")
  dspile_test_shape(${T_NAME} PROCESSORS ${T_NP} LABELS unit ${T_LABELS})
endfunction()

# dspile_add_run_test(NAME name COMMAND cmd args... [PROCESSORS n] [LABELS ...])
# A regression test: a script or program that runs lmp / shellfe and checks the result itself; PROCESSORS (default
# 1) is the most processes it runs at once.
# The command sees DSPILE_LMP, DSPILE_SHELLFE, DSPILE_MPIEXEC, DSPILE_SOURCE_DIR, DSPILE_DATA_DIR in its environment.
function(dspile_add_run_test)
  cmake_parse_arguments(T "" "NAME;PROCESSORS" "COMMAND;LABELS" ${ARGN})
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
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${env}")
  dspile_test_shape(${T_NAME} PROCESSORS ${T_PROCESSORS} LABELS regression ${T_LABELS})
endfunction()

# dspile_add_pytest(NAME name FILE module.py [OPTIONS --option=value ...] [PROCESSORS n] [LABELS ...])
# A regression test written as a pytest module (doc/testing.md): `python3 -m pytest -q` on FILE with the module's
# options (defined in tests/support/dspile_checks.py), in the environment of dspile_add_run_test. It writes nothing
# into the source tree: no cache (-p no:cacheprovider) and no byte code (PYTHONDONTWRITEBYTECODE).
function(dspile_add_pytest)
  cmake_parse_arguments(T "" "NAME;FILE;PROCESSORS" "OPTIONS;LABELS" ${ARGN})
  if(NOT T_PROCESSORS)
    set(T_PROCESSORS 1)
  endif()
  dspile_add_run_test(NAME ${T_NAME}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${T_FILE} ${T_OPTIONS}
    PROCESSORS ${T_PROCESSORS} LABELS ${T_LABELS})
  set_property(TEST ${T_NAME} APPEND PROPERTY ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
endfunction()

# dspile_add_bad_input_test(NAME name TABLE file.table COMMAND cmd ... {input} ... [PROCESSORS n] [LABELS ...])
# A table of bad-input cases (tests/support/expect_error.py): every case must stop COMMAND, run with {input}
# replaced by the case's file, with a clear ERROR. The command's words must not contain spaces.
function(dspile_add_bad_input_test)
  cmake_parse_arguments(T "" "NAME;TABLE;PROCESSORS" "COMMAND;LABELS" ${ARGN})
  string(REPLACE ";" " " command "${T_COMMAND}")
  dspile_add_pytest(NAME ${T_NAME} FILE ${PROJECT_SOURCE_DIR}/tests/support/expect_error.py
    OPTIONS --table=${T_TABLE} "--command=${command}" PROCESSORS ${T_PROCESSORS} LABELS ${T_LABELS})
endfunction()
