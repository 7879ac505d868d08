# coupling/: the MPI protocol between LIGGGHTS (fix shell/couple) and the structure solver (shellfe in partner
# mode): handshake with the FE mesh, force / state exchange with step numbers, shutdown, abort; intercommunicator
# (spawn or MPMD) and in-process transports. No LIGGGHTS or PETSc dependency: both sides link it.
add_library(dspile_coupling STATIC
  shell_mesh.cpp
  message.cpp
  coupling_scheme.cpp
  polling.cpp
  mpi_transport.cpp
  inprocess_transport.cpp
  structure_server.cpp
  structure_input.cpp
  dem_client.cpp
  launch.cpp
  stop_signals.cpp
  nodal_forces.cpp
  restart_record.cpp)
target_include_directories(dspile_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dspile_coupling PUBLIC MPI::MPI_CXX PRIVATE dspile_common)
target_compile_options(dspile_coupling PRIVATE -Wall -Wextra)
