# The inputs' variable tables (inputs/checks/*.vars, read by the command check_variables, doc/check_variables.md):
# the tables against the inputs (every index variable has a row, every row a bad-value case in
# bad_variables.table), and every bad value stopping lmp before anything is made with
# "ERROR: INPUT: variable NAME = VALUE; allowed: ...".
# quick: the bad values of one input in one run (the command reports each), plus one run on 2 ranks.
dspile_add_pytest(NAME inputs_variable_tables FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_variable_tables.py
  OPTIONS --np2 PROCESSORS 2 LABELS inputs quick)
# every bad value in a run of its own (about 120 runs of lmp, each stopping in under a second)
dspile_add_pytest(NAME inputs_bad_variables_each FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_variable_tables.py
  OPTIONS --each PROCESSORS 1 LABELS inputs)
# the table reader itself: strict numbers, each type's check and message, malformed tables
dspile_add_gtest(NAME inputs_variable_table_reader SOURCES test_variable_table.cpp LABELS inputs quick)
# in.hload refuses an N that does not fill its box at a porosity the preparation can reach (two runs, seconds each)
dspile_add_pytest(NAME inputs_hload_fill FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_hload_fill.py
  PROCESSORS 1 LABELS inputs quick)
