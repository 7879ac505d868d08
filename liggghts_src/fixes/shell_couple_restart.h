// fix shell/couple's record in a LIGGGHTS restart file: the fix's state (shell_couple_state.h) and the partner's
// saved state (protocol SaveState), tied to the FE mesh by its checksum and node count and to the step it was
// written at, so that a run re-created with the same fix ID continues where it stopped. The bytes are a
// coupling/restart_record.h record behind an int length (what Fix::restart gets back).
#ifndef DSPILE_SHELL_COUPLE_RESTART_H
#define DSPILE_SHELL_COUPLE_RESTART_H

#include <cstdint>
#include <cstdio>

#include "shell_couple_state.h"
#include "shell_mesh.h"
#include "structure_partner.h"

namespace LAMMPS_NS {

// The fix's integers stored next to its state.
struct ShellCoupleSteps {
  std::int64_t every = 1;             // the coupling interval when written
  std::int64_t next_reneighbor = -1;  // Fix::next_reneighbor
};

// Writes the record (rank 0, which has the file).
void write_shell_couple_record(FILE *fp, const dspile::coupling::ShellMesh &mesh, std::int64_t step,
                               const ShellCoupleSteps &steps, const ShellCoupleState &state,
                               const dspile::coupling::PartnerStateBlob &blob);

// Reads a record into state (whose array sizes are those of this mesh), steps and blob. Throws
// dspile::coupling::CouplingError when it belongs to another mesh or step or is malformed.
void read_shell_couple_record(const char *buf, const dspile::coupling::ShellMesh &mesh, std::int64_t step,
                              ShellCoupleSteps &steps, ShellCoupleState &state,
                              dspile::coupling::PartnerStateBlob &blob);

}  // namespace LAMMPS_NS

#endif
