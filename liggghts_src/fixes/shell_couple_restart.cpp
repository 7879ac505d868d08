#include "shell_couple_restart.h"

#include <string>

#include "message.h"
#include "restart_record.h"

namespace LAMMPS_NS {

namespace cpl = dspile::coupling;

namespace {
const char *const kRestartTag = "dspile fix shell/couple restart 1";
}

// Layout: mesh checksum, node count, step; every, last exchange, start step, next_reneighbor, last build,
// accumulated steps; the six sent totals; the seven arrays; the partner's blob (kind, ints, reals).
void write_shell_couple_record(FILE *fp, const cpl::ShellMesh &mesh, std::int64_t step, const ShellCoupleSteps &steps,
                               const ShellCoupleState &s, const cpl::PartnerStateBlob &blob) {
  cpl::RecordWriter w(kRestartTag);
  w.i64(static_cast<std::int64_t>(mesh.checksum()));
  w.i64(static_cast<std::int64_t>(mesh.num_nodes()));
  w.i64(step);
  for (std::int64_t v : {steps.every, s.last_step, s.start_step, steps.next_reneighbor, s.last_build,
                         static_cast<std::int64_t>(s.accum_steps)})
    w.i64(v);
  for (double v : s.sent_total) w.f64(v);
  for (const std::vector<double> *v : {&s.forces, &s.stiffness, &s.positions, &s.velocities, &s.reactions, &s.accum,
                                       &s.positions_at_build})
    w.f64s(*v);
  w.str(blob.kind);
  w.i64s(blob.ints);
  w.f64s(blob.reals);
  const std::string bytes = w.bytes();
  const int n = static_cast<int>(bytes.size());
  fwrite(&n, sizeof(int), 1, fp);
  fwrite(bytes.data(), 1, bytes.size(), fp);
}

void read_shell_couple_record(const char *buf, const cpl::ShellMesh &mesh, std::int64_t step, ShellCoupleSteps &steps,
                              ShellCoupleState &s, cpl::PartnerStateBlob &blob) {
  cpl::RecordReader r(buf, kRestartTag);
  const std::uint64_t sum = static_cast<std::uint64_t>(r.i64("the mesh checksum"));
  const std::int64_t nodes = r.i64("the node count");
  if (sum != mesh.checksum() || nodes != static_cast<std::int64_t>(mesh.num_nodes()))
    throw cpl::CouplingError("the restart file belongs to another FE mesh (" + std::to_string(nodes) + " nodes, checksum " +
                             std::to_string(sum) + "; the partner has " + std::to_string(mesh.num_nodes()) +
                             " nodes, checksum " + std::to_string(mesh.checksum()) + ")");
  const std::int64_t saved_step = r.i64("the step");
  if (saved_step != step)
    throw cpl::CouplingError("the restart data were written at step " + std::to_string(saved_step) +
                             ", the run is at step " + std::to_string(step) +
                             " (reset_timestep after read_restart is not supported with a coupled run)");
  steps.every = r.i64("every");
  std::int64_t *ints[] = {&s.last_step, &s.start_step, &steps.next_reneighbor, &s.last_build};
  for (std::int64_t *v : ints) *v = r.i64("the fix's steps");
  s.accum_steps = static_cast<int>(r.i64("the accumulated steps"));
  for (double &v : s.sent_total) v = r.f64("the sent totals");
  const std::size_t n3 = s.positions.size(), nr = s.reactions.size();
  s.forces = r.f64s("the forces");
  s.stiffness = r.f64s("the interface stiffness");
  s.positions = r.f64s("the positions");
  s.velocities = r.f64s("the velocities");
  s.reactions = r.f64s("the reactions");
  s.accum = r.f64s("the accumulated forces");
  s.positions_at_build = r.f64s("the positions at the last neighbour build");
  if (s.forces.size() != n3 || s.positions.size() != n3 || s.velocities.size() != n3 || s.reactions.size() != nr)
    throw cpl::CouplingError("the restart data have arrays of other sizes than the FE mesh");
  blob.kind = r.str("the partner's state kind");
  blob.ints = r.i64s("the partner's state");
  blob.reals = r.f64s("the partner's state");
  if (!r.at_end()) throw cpl::CouplingError("the restart data have bytes left over");
}

}  // namespace LAMMPS_NS
