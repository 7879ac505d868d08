# Tests of the rrlinear contact model (normal_model_rrlinear.h, rolling_model_rrlinear.h):
# unit tests in-process against analytical values and LIGGGHTS' own hooke/stiffness + epsd2, and the
# bad-input table run out of process.
dspile_add_gtest(NAME contact_rrlinear SOURCES test_rrlinear.cpp LABELS contact quick)
target_compile_definitions(contact_rrlinear PRIVATE
  DSPILE_CONTACT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_compile_options(contact_rrlinear PRIVATE -Wno-deprecated-declarations -Wno-register)

# lmp runs through run_lmp_ascii.sh (see there why).
dspile_add_bad_input_test(NAME contact_rrlinear_bad_input TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.table
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_lmp_ascii.sh $<TARGET_FILE:lmp> {input}
  LABELS contact quick)

# 1 vs 2 MPI ranks, contacts across processor boundaries (check_ranks.py).
dspile_add_pytest(NAME contact_rrlinear_ranks FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_ranks.py
  PROCESSORS 2 LABELS contact)

# A run boundary keeps the pair contact histories (check_run_boundary.py, data/in.run_boundary): one run against
# two, with the horizontal loading test's neighbour settings.
dspile_add_pytest(NAME contact_run_boundary FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_run_boundary.py
  LABELS contact quick)
