# bench/ts_driver: shellfe's hand-written generalized-alpha step against the TS dynamic driver (run.sh). The problems
# are built with the tests' helpers (tests/shellfe/benchmarks.h, with its GoogleTest and PETSc headers).
add_executable(ts_vs_native ts_vs_native.cpp)
target_include_directories(ts_vs_native PRIVATE ${PROJECT_SOURCE_DIR}/tests/shellfe ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(ts_vs_native PRIVATE shellfe_lib GTest::gtest)
