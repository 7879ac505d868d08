# Mutation fuzzing of the readers (tests/fuzz/fuzz_mutate.h; doc/testing.md): in-process, a few hundred cases per
# reader (quick), and the programs on mutated inputs (slow: shellfe, dspile-closure, lmp with dspile's fixes).
# More cases or another seed: DSPILE_FUZZ_CASES=5000 DSPILE_FUZZ_SEED=7 ctest -R fuzz_
set(FUZZ_CLOSURE_SOURCES ${PROJECT_SOURCE_DIR}/closure/src/csv_table.cpp ${PROJECT_SOURCE_DIR}/closure/src/setup_config.cpp
    ${PROJECT_SOURCE_DIR}/closure/src/measured_data.cpp)
dspile_add_gtest(NAME fuzz_readers SOURCES test_fuzz_readers.cpp ${FUZZ_CLOSURE_SOURCES}
                 LIBS shellfe_lib dspile_mock_partner LABELS fuzz quick)
target_include_directories(fuzz_readers PRIVATE ${PROJECT_SOURCE_DIR}/closure/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fuzz_readers PRIVATE DSPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
