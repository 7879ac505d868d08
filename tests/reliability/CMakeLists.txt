# Reliability: reproducibility, and lmp against the stock LIGGGHTS binary.
if(LIGGGHTS_EXECUTABLE)
  dspile_add_pytest(NAME reliability_identical_runs FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_identical_runs.py
    OPTIONS --stock=${LIGGGHTS_EXECUTABLE} PROCESSORS 2 LABELS reliability)
  set_tests_properties(reliability_identical_runs PROPERTIES TIMEOUT 900)
endif()
# `-screen none` with an input that reads a mesh (libliggghts 3.8 writes to the missing screen there).
dspile_add_pytest(NAME reliability_screen_none FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_screen_none.py
  LABELS reliability quick)
# scripts/resume_point.py on checkpoint folders laid out by the test: which checkpoint, what it writes
dspile_add_pytest(NAME reliability_resume_point FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_resume_point.py
  LABELS reliability quick)
