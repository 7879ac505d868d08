# common/: small header-only pieces that more than one room uses (today: the one hash, dspile/fnv1a.h).
add_library(dspile_common INTERFACE)
target_include_directories(dspile_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
