# Tests of the closure tool (dspile-closure, doc/closure.md).
# The tool is built here if the top-level build does not add closure/ itself.
if(NOT TARGET dspile-closure)
  add_subdirectory(${PROJECT_SOURCE_DIR}/closure ${CMAKE_BINARY_DIR}/closure)
endif()

# Bad measured data and bad set-up files: each case must stop the tool with an ERROR naming file/line/column or key.
dspile_add_bad_input_test(NAME closure_bad_data TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_data.table
  COMMAND $<TARGET_FILE:dspile-closure> check-data --setup ${CMAKE_CURRENT_SOURCE_DIR}/fake_triaxial.cfg --data {input}
  LABELS closure quick)
dspile_add_bad_input_test(NAME closure_bad_setup TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_setup.table
  COMMAND $<TARGET_FILE:dspile-closure> check-data --setup {input}
          --data ${DSPILE_DATA_DIR}/toyoura_triaxial_49kPa_dense.csv
  LABELS closure quick)

# The tool's logic against a closed-form stand-in model with known effect signatures (fake_lmp.py): undeclared
# effect recovered, control, out-of-catalog effect, cache reuse and invalidation.
dspile_add_pytest(NAME closure_logic_fake_model FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_fake_checks.py
  OPTIONS --closure=$<TARGET_FILE:dspile-closure> PROCESSORS 2 LABELS closure)

# Reduced validation with the real model (lmp, inputs/in.triaxial): one undeclared catalog effect on an unseen
# packing must be named, its strength recovered within 25 % and the weighted error halved; a no-effect control
# must get no effect. Small runs (a few hundred particles, a few % strain).
dspile_add_pytest(NAME closure_triaxial_reduced FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_reduced_validation.py
  OPTIONS --closure=$<TARGET_FILE:dspile-closure> PROCESSORS 2 LABELS closure)
