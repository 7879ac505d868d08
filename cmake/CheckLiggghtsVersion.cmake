# dspile reads members of libliggghts that are not public (liggghts_src/liggghts_internals.h), so it builds only
# against the LIGGGHTS it was written for: Debian's libliggghts 3.8.0. Two checks at configure time, each failing
# with a message that names what was found:
#  1. the version string the library carries ("LIGGGHTS-PUBLIC 3.8.0, compiled ...", what `liggghts` prints);
#  2. the header layout: liggghts_src/liggghts_internals.cpp, the one file that names those members, is compiled on
#     its own against the installed headers (a member missing or of another type fails here, not at run time).
set(DSPILE_LIGGGHTS_EXPECTED_VERSION 3.8.0)

function(dspile_check_liggghts_version library)
  get_filename_component(real "${library}" REALPATH)
  file(STRINGS "${real}" hits REGEX "LIGGGHTS-PUBLIC [0-9]+\\.[0-9]+\\.[0-9]+" LIMIT_COUNT 1)
  string(REGEX MATCH "LIGGGHTS-PUBLIC ([0-9]+\\.[0-9]+\\.[0-9]+)" match "${hits}")
  set(found "${CMAKE_MATCH_1}")
  if(NOT found)
    message(FATAL_ERROR "LIGGGHTS version check: no version string (LIGGGHTS-PUBLIC X.Y.Z) in ${real}; dspile needs "
                        "libliggghts ${DSPILE_LIGGGHTS_EXPECTED_VERSION} (Debian's libliggghts-dev)")
  endif()
  if(NOT found VERSION_EQUAL DSPILE_LIGGGHTS_EXPECTED_VERSION)
    message(FATAL_ERROR "LIGGGHTS version check: found libliggghts ${found} (${real}), dspile needs exactly "
                        "${DSPILE_LIGGGHTS_EXPECTED_VERSION}: it reads non-public members of that version "
                        "(liggghts_src/liggghts_internals.h)")
  endif()
  message(STATUS "LIGGGHTS version: ${found} (expected ${DSPILE_LIGGGHTS_EXPECTED_VERSION})")
endfunction()

# include_dirs: the LIGGGHTS headers (and the generated style_*.h); source: liggghts_internals.cpp.
function(dspile_check_liggghts_layout source include_dirs)
  set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # compile only: the file has no main and needs no linking
  try_compile(layout_ok ${CMAKE_BINARY_DIR}/liggghts_layout_check
    SOURCES ${source}
    CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${include_dirs}"
    COMPILE_DEFINITIONS -Wno-deprecated-declarations -Wno-register
    LINK_LIBRARIES MPI::MPI_CXX  # LIGGGHTS' headers include mpi.h
    CXX_STANDARD 17
    OUTPUT_VARIABLE log)
  if(NOT layout_ok)
    string(REGEX MATCHALL "[^\n]*error[^\n]*" errors "${log}")
    list(JOIN errors "\n" errors)
    message(FATAL_ERROR "LIGGGHTS layout check: ${source} does not compile against the installed LIGGGHTS headers "
                        "(${include_dirs}): a non-public member dspile reads is missing or has another type. dspile "
                        "needs libliggghts ${DSPILE_LIGGGHTS_EXPECTED_VERSION}.\n${errors}")
  endif()
  message(STATUS "LIGGGHTS layout: the non-public members dspile reads are there (${source})")
endfunction()
