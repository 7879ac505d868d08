# bench/snes_driver: shellfe's hand-written Newton against the SNES static driver (run.sh). The benchmark problems
# are those of the tests (tests/shellfe/benchmarks.h, with its helpers' GoogleTest and PETSc headers).
add_executable(snes_vs_newton snes_vs_newton.cpp)
target_include_directories(snes_vs_newton PRIVATE ${PROJECT_SOURCE_DIR}/tests/shellfe ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(snes_vs_newton PRIVATE shellfe_lib GTest::gtest)
