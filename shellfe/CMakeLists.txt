# shellfe: PETSc shell finite-element solver for the sheet piles (doc/shellfe.md): library `shellfe_lib` (static,
# output name libshellfe.a) and the executable `shellfe` (at the build root).
add_library(shellfe_lib STATIC
  src/element.cpp
  src/corotational.cpp
  src/mesh.cpp
  src/problem.cpp
  src/input.cpp
  src/solver.cpp
  src/constraints.cpp
  src/loads.cpp
  src/assembly.cpp
  src/linear_solver.cpp
  src/mumps_checks.cpp
  src/nonlinear_driver.cpp
  src/snes_driver.cpp
  src/dynamic_driver.cpp
  src/ts_driver.cpp
  src/state_io.cpp
  src/output.cpp)
set_target_properties(shellfe_lib PROPERTIES OUTPUT_NAME shellfe)
target_include_directories(shellfe_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shellfe_lib PUBLIC PkgConfig::PETSC Eigen3::Eigen MPI::MPI_CXX
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
vtk_module_autoinit(TARGETS shellfe_lib MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# the library is also known as shellfe::shellfe for partners
add_library(shellfe::shellfe ALIAS shellfe_lib)

# shellfe as the structure partner of the coupling (StructurePartner adapter). dspile_coupling is defined later
# (coupling/ is added after shellfe/); target names in target_link_libraries are resolved at generation time.
add_library(shellfe_partner STATIC partner/shellfe_partner.cpp partner/partner_spec.cpp)
target_include_directories(shellfe_partner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/partner)
target_link_libraries(shellfe_partner PUBLIC shellfe_lib dspile_coupling)

add_executable(shellfe app/shellfe_main.cpp)
target_link_libraries(shellfe PRIVATE shellfe_lib shellfe_partner)
# Note: the binary stays in build/shellfe/shellfe: build/shellfe is this folder's binary directory, so a file of that
# name cannot be put at the build root (tests use $<TARGET_FILE:shellfe>).
