# Mutation fuzzing of the readers (tests/fuzz/fuzz_mutate.h; doc/testing.md): in-process, 800 to 1500 cases per
# reader (quick), and the programs on mutated inputs (slow: shellfe, dspile-closure, lmp with dspile's fixes,
# contact model and fix shell/couple).
# More cases or another seed: DSPILE_FUZZ_CASES=5000 DSPILE_FUZZ_SEED=7 ctest -R fuzz_
set(FUZZ_CLOSURE_SOURCES ${PROJECT_SOURCE_DIR}/closure/src/csv_table.cpp ${PROJECT_SOURCE_DIR}/closure/src/setup_config.cpp
    ${PROJECT_SOURCE_DIR}/closure/src/measured_data.cpp)
dspile_add_gtest(NAME fuzz_readers SOURCES test_fuzz_readers.cpp ${FUZZ_CLOSURE_SOURCES}
                 LIBS shellfe_lib dspile_mock_partner dspile_common LABELS fuzz quick)
target_include_directories(fuzz_readers PRIVATE ${PROJECT_SOURCE_DIR}/closure/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fuzz_readers PRIVATE DSPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The programs on mutated input files (fuzz_programs.py): shellfe, dspile-closure check-data, lmp with the fixes'
# and the contact model's lines mutated (about 135 runs, 1 to 2 minutes); lmp with fix shell/couple lines mutated,
# the mock structure spawned as the partner (20 runs, 2 processes).
dspile_add_pytest(NAME fuzz_programs FILE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_programs.py
  OPTIONS --fuzz-only=shellfe,closure_setup,closure_data,lmp_fixes,lmp_contact --closure=$<TARGET_FILE:dspile-closure>
  PROCESSORS 1 LABELS fuzz)
dspile_add_pytest(NAME fuzz_programs_couple FILE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_programs.py
  OPTIONS --fuzz-only=lmp_couple --mock=$<TARGET_FILE:dspile-mock-structure>
  PROCESSORS 2 LABELS fuzz coupling)

# The libFuzzer targets (tests/fuzz/libfuzzer/) replayed on their committed corpus and on every crash libFuzzer
# found (tests/fuzz/corpus/<target>/, tests/fuzz/regressions/<target>/), with any compiler: fuzz_regressions.
set(FUZZ_TARGET_SOURCES libfuzzer/fuzz_shellfe_input.cpp libfuzzer/fuzz_shellfe_quad_mesh.cpp
    libfuzzer/fuzz_closure_setup.cpp libfuzzer/fuzz_closure_data.cpp libfuzzer/fuzz_coupling_mesh.cpp)
add_executable(fuzz_replay libfuzzer/fuzz_replay.cpp ${FUZZ_TARGET_SOURCES} ${FUZZ_CLOSURE_SOURCES})
target_include_directories(fuzz_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/libfuzzer ${PROJECT_SOURCE_DIR}/closure/src)
target_compile_definitions(fuzz_replay PRIVATE DSPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzz_replay PRIVATE shellfe_lib dspile_coupling dspile_common)
add_test(NAME fuzz_regressions COMMAND fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
dspile_test_shape(fuzz_regressions LABELS unit fuzz quick)

if(DSPILE_LIBFUZZER)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_subdirectory(libfuzzer)
  else()
    message(WARNING "DSPILE_LIBFUZZER=ON needs clang (CXX=clang++); the libFuzzer targets are not built")
  endif()
endif()
