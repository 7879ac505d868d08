# Regression tests of the calibration inputs (inputs/in.density, inputs/in.triaxial) on small particle counts.
dspile_add_pytest(NAME triaxial_small_physics FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_triaxial.py PROCESSORS 2 LABELS triaxial)
set_tests_properties(triaxial_small_physics PROPERTIES TIMEOUT 1200)
dspile_add_pytest(NAME density_friction_trend FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_density.py PROCESSORS 2 LABELS triaxial)
set_tests_properties(density_friction_trend PROPERTIES TIMEOUT 1200)
# The triaxial test between walls (inputs/in.triaxial_walls): static equilibrium of the walls against the contacts.
dspile_add_pytest(NAME triaxial_walls_equilibrium FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_triaxial_walls.py PROCESSORS 2 LABELS triaxial)
set_tests_properties(triaxial_walls_equilibrium PROPERTIES TIMEOUT 900)
# Grains as two-sphere clumps between walls (-var shape clump): the templates' volumes against LIGGGHTS' Monte Carlo
# masses, the solid volume, the walls' equilibrium and the confinement, on 1 and 2 ranks.
dspile_add_pytest(NAME triaxial_walls_clumps FILE ${CMAKE_CURRENT_SOURCE_DIR}/check_triaxial_walls_clumps.py PROCESSORS 2 LABELS triaxial)
set_tests_properties(triaxial_walls_clumps PROPERTIES TIMEOUT 900)
