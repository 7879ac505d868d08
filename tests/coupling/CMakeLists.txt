# Coupling tests (LIGGGHTS <-> shellfe): protocol, transports, fix shell/couple.
add_library(dspile_mock_partner STATIC mock_partner.cpp)
target_include_directories(dspile_mock_partner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dspile_mock_partner PUBLIC dspile_coupling)

# The mock structure as an executable, for spawn and MPMD runs of lmp.
add_executable(dspile-mock-structure mock_structure_main.cpp)
target_link_libraries(dspile-mock-structure PRIVATE dspile_mock_partner)

dspile_add_gtest(NAME coupling_protocol SOURCES test_protocol.cpp LIBS dspile_mock_partner LABELS coupling quick)
dspile_add_gtest(NAME coupling_fix_shell_couple SOURCES test_fix_shell_couple.cpp NP 2 LIBS dspile_mock_partner LABELS coupling)
dspile_add_pytest(NAME coupling_spawn_mpmd_errors FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_coupled_cases.py
  OPTIONS --mock=$<TARGET_FILE:dspile-mock-structure> PROCESSORS 3 LABELS coupling)
# Restart of a coupled run: restarted = same process continuing, bit for bit (mock and shellfe partners).
dspile_add_pytest(NAME coupling_restart FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_restart_cases.py
  OPTIONS --mock=$<TARGET_FILE:dspile-mock-structure> PROCESSORS 3 LABELS coupling)
dspile_add_gtest(NAME coupling_intercomm SOURCES test_intercomm.cpp NP 2 LIBS dspile_mock_partner LABELS coupling quick)
dspile_add_bad_input_test(NAME coupling_bad_input TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.table
  COMMAND ${DSPILE_MPIEXEC} -np 1 $<TARGET_FILE:lmp> -in {input} -var mock $<TARGET_FILE:dspile-mock-structure>
  PROCESSORS 2 LABELS coupling)

# The prepared specimen of in.hload by force balance on horizontal sections, measure/sphere and the whole-specimen
# average against the dumped contacts (rigid plates: no shellfe). 2000 particles x36 fill the 60 x 60 x 160 mm box
# at the test's porosity, as 10000 x21 do.
dspile_add_pytest(NAME coupling_hload_specimen FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_specimen.py
  OPTIONS --particles=2000 --psd=toyoura_psd_x36 PROCESSORS 1 LABELS coupling)

# With shellfe as the partner (test adapter ShellfePartner, in-process): needs the shell solver library.
if(TARGET shellfe_lib)
  dspile_add_gtest(NAME coupling_shellfe_partner SOURCES test_shellfe_partner.cpp LIBS shellfe_partner LABELS coupling)
  dspile_add_gtest(NAME coupling_partner_restart SOURCES test_partner_restart.cpp
                   LIBS shellfe_partner dspile_mock_partner LABELS coupling quick)
  dspile_add_pytest(NAME coupling_shellfe_partner_mode FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_shellfe_partner_cases.py
    PROCESSORS 3 LABELS coupling quick)
  dspile_add_pytest(NAME coupling_hload_shell FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_shell.py
    OPTIONS --particles=1000 --d-end=0.003 --dem-ranks=2 PROCESSORS 3 LABELS coupling)
  dspile_add_pytest(NAME coupling_hload_ranks FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_ranks.py
    OPTIONS --particles=800 --d-end=0.002 PROCESSORS 3 LABELS coupling)
  dspile_add_pytest(NAME coupling_hload_effects FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_effects.py
    OPTIONS --particles=800 --d-end=0.002 PROCESSORS 2 LABELS coupling)
  dspile_add_pytest(NAME coupling_hload_heads FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_heads.py
    OPTIONS --particles=800 --d-end=0.002 PROCESSORS 2 LABELS coupling)
  dspile_add_pytest(NAME coupling_hload_resume FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_resume.py
    OPTIONS --particles=800 --d-end=0.002 --ckpt-every=4000 PROCESSORS 2 LABELS coupling)
  dspile_add_pytest(NAME coupling_hload_resume_prep FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_resume_prep.py
    OPTIONS --particles=2000 --d-end=0.001 --ckpt-every=4000 PROCESSORS 3 LABELS coupling)
  # the same for the wall compression (prep_method walls, gravity 0: the other coupled tests' preparation)
  dspile_add_pytest(NAME coupling_hload_resume_prep_walls FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_resume_prep.py
    OPTIONS --particles=800 --d-end=0.002 --ckpt-every=4000 --prep-method=walls PROCESSORS 3 LABELS coupling)
  dspile_add_pytest(NAME coupling_hload_signal FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_hload_signal.py
    OPTIONS --particles=800 --d-end=0.002 --ckpt-every=4000 PROCESSORS 3 LABELS coupling)
  dspile_add_pytest(NAME coupling_interval_convergence FILE ${CMAKE_CURRENT_SOURCE_DIR}/run_interval_convergence.py
    PROCESSORS 2 LABELS coupling)
endif()
