# The LIGGGHTS add-on: dspile's contact models, fixes, computes and commands, compiled against Debian's libliggghts,
# and `lmp`, the LIGGGHTS executable with them registered at run time.
include(${PROJECT_SOURCE_DIR}/cmake/GenerateLiggghtsStyles.cmake)
set(DSPILE_STYLE_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
dspile_generate_liggghts_styles(${LIGGGHTS_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/models ${DSPILE_STYLE_DIR})
# Regenerate when a model header is added or removed.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models)

file(GLOB DSPILE_LIGGGHTS_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/fixes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/computes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/models/*.cpp)

# dspile reads non-public members of libliggghts 3.8.0 (liggghts_internals.h): stop here on another version.
include(${PROJECT_SOURCE_DIR}/cmake/CheckLiggghtsVersion.cmake)
dspile_check_liggghts_version(${LIGGGHTS_LIBRARY})
dspile_check_liggghts_layout(${CMAKE_CURRENT_SOURCE_DIR}/liggghts_internals.cpp
                             "${CMAKE_CURRENT_SOURCE_DIR};${DSPILE_STYLE_DIR};${LIGGGHTS_INCLUDE_DIR}")

add_library(dspile_liggghts STATIC
  liggghts_internals.cpp
  register_contact_styles.cpp
  register_fix_styles.cpp
  register_coupling_styles.cpp
  register_command_styles.cpp
  ${DSPILE_LIGGGHTS_SOURCES})
target_include_directories(dspile_liggghts PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/models
  ${CMAKE_CURRENT_SOURCE_DIR}/fixes
  ${CMAKE_CURRENT_SOURCE_DIR}/computes
  ${CMAKE_CURRENT_SOURCE_DIR}/commands
  ${DSPILE_STYLE_DIR}            # before the system headers: our generated style_*.h
  ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(dspile_liggghts PUBLIC ${LIGGGHTS_LIBRARY} MPI::MPI_CXX PRIVATE dspile_common)
if(TARGET dspile_coupling)
  target_link_libraries(dspile_liggghts PUBLIC dspile_coupling)
endif()
# LIGGGHTS 3.8 headers predate C++17 and warn a lot; keep our own warnings readable.
target_compile_options(dspile_liggghts PRIVATE -Wno-deprecated-declarations -Wno-register)

add_executable(lmp lmp_main.cpp)
target_link_libraries(lmp PRIVATE dspile_liggghts)
# Make `lmp` findable from the build tree root (build/lmp), as the README uses it.
set_target_properties(lmp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
