# Tests of dspile's fixes and computes: damping/local, multisphere/damping/local, servo/periodic, measure/sphere.
add_library(dspile_test_fixes STATIC test_fix_support.cpp)
target_link_libraries(dspile_test_fixes PUBLIC dspile_test_support)
target_include_directories(dspile_test_fixes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dspile_test_fixes PRIVATE -Wno-deprecated-declarations -Wno-register)

dspile_add_gtest(NAME fixes_damping_local SOURCES test_damping_local.cpp LIBS dspile_test_fixes LABELS fixes quick)
dspile_add_gtest(NAME fixes_multisphere_damping_local SOURCES test_multisphere_damping_local.cpp LIBS dspile_test_fixes LABELS fixes quick)
# a clump across the processor boundary (its body on one rank, a sphere on the other)
dspile_add_mpi_test(NAME fixes_multisphere_damping_local_np2 TARGET fixes_multisphere_damping_local NP 2 LABELS fixes quick)
dspile_add_gtest(NAME fixes_measure_sphere SOURCES test_measure_sphere.cpp LIBS dspile_test_fixes LABELS fixes quick)
# the same executable on 2 ranks (domain decomposition, ghost atoms, reverse communication)
dspile_add_mpi_test(NAME fixes_measure_sphere_np2 TARGET fixes_measure_sphere NP 2 LABELS fixes quick)
dspile_add_gtest(NAME fixes_servo_periodic SOURCES test_servo_periodic.cpp LIBS dspile_test_fixes LABELS fixes)

# Bad input for damping/local, servo/periodic, measure/sphere: each case must stop lmp with an ERROR naming the
# style and keyword (tests/support/expect_error.py).
dspile_add_bad_input_test(NAME fixes_bad_input TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.table
  COMMAND $<TARGET_FILE:lmp> -in {input}
  LABELS fixes)
dspile_add_mpi_test(NAME fixes_servo_periodic_np2 TARGET fixes_servo_periodic NP 2 LABELS fixes)
# fix checkpoint's wall-clock trigger (seconds T) on 2 ranks: the run unchanged, the files at poll steps
dspile_add_pytest(NAME fixes_checkpoint_seconds FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_checkpoint_seconds.py PROCESSORS 2 LABELS fixes)
# fix checkpoint between two reneighbourings: the contact histories as the step left them (a resumed run follows)
dspile_add_pytest(NAME fixes_checkpoint_history FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_checkpoint_history.py PROCESSORS 2 LABELS fixes quick)
