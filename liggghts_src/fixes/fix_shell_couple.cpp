// fix shell/couple's life cycle: connect at construction, bind the meshes at the first init, check them at setup,
// then every `every` steps gather the contact forces, exchange them for the partner's positions and move the
// meshes. The pieces it calls each have their own file (shell_couple_*.h, shell_mesh_*.h).
#include "fix_shell_couple.h"

#include <cstdio>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "comm.h"
#include "error.h"
#include "interface_stiffness_model.h"
#include "neighbor.h"
#include "shell_couple_log.h"
#include "shell_couple_nodal_forces.h"
#include "shell_couple_partner.h"
#include "shell_couple_rebuild.h"
#include "shell_couple_restart.h"
#include "shell_couple_stl.h"
#include "shell_mesh_contact_tap.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;
namespace cpl = dspile::coupling;

FixShellCouple::FixShellCouple(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  try {
    options_ = parse_shell_couple_options(narg, arg);
  } catch (const std::invalid_argument &e) {
    error->all(FLERR, e.what());
  }
  if (strcmp(update->unit_style, "si") != 0) {
    std::string msg = std::string("Fix shell/couple needs 'units si' (the coupling protocol is SI), have units ") +
                      update->unit_style;
    error->all(FLERR, msg.c_str());
  }
  force_reneighbor = 1;
  next_reneighbor = -1;
  vector_flag = 1;
  restart_global = 1;
  global_freq = 1;
  extvector = 0;
  connect();
  const cpl::ShellMesh &mesh = fe_mesh();
  faces_ = cpl::build_contact_faces(mesh);
  state_.positions = faces_.face_coords;
  state_.velocities.assign(state_.positions.size(), 0.0);
  state_.forces.assign(state_.positions.size(), 0.0);
  state_.reactions.assign(3 * mesh.reaction_sets.size(), 0.0);
  size_vector = 6 + static_cast<int>(state_.reactions.size());
  std::vector<std::string> &ids = options_.mesh_ids;
  if (ids.empty())
    for (const cpl::Plate &p : mesh.plates) ids.push_back(p.name);
  if (ids.size() != mesh.plates.size())
    fail("Fix shell/couple: keyword 'meshes' lists " + std::to_string(ids.size()) + " mesh fixes, the FE mesh has " +
             std::to_string(mesh.plates.size()) + " plates",
         false);
  std::string bad;
  if (!write_contact_face_files(world, mesh, faces_, options_.stl_prefix, screen, logfile, bad))
    fail("cannot write the contact-face file " + bad + " (keyword stl_prefix)", comm->me == 0);
}

const cpl::ShellMesh &FixShellCouple::fe_mesh() const { return partner_->client().mesh(); }

void FixShellCouple::fail(const std::string &msg, bool local) {
  if (partner_) partner_->abort("DEM side: " + msg);
  std::string full = msg.compare(0, 10, "Fix shell/") == 0 ? msg : "Fix shell/couple: " + msg;
  if (local) {
    // error->one writes the message to the screen only and ends with MPI_Abort, which does not flush stdio:
    // without this the log lost its last lines (thermo rows) and never had the reason; fix print and dumps
    // flush their own files
    if (logfile) std::fprintf(logfile, "ERROR on proc %d: %s\n", comm->me, full.c_str());
    std::fflush(nullptr);
    error->one(FLERR, full.c_str());
  }
  else
    error->all(FLERR, full.c_str());
  std::exit(1);  // not reached: error->one/all end the run
}

void FixShellCouple::connect() {
  try {
    partner_.reset(new ShellCouplePartner(world, options_));
  } catch (const std::runtime_error &e) {
    error->all(FLERR, e.what());
  }
  try {
    partner_->handshake(options_, update->dt);
  } catch (const cpl::CouplingError &e) {
    fail(std::string("handshake failed: ") + e.what(), e.local());
  }
  if (comm->me == 0) {
    const cpl::ShellMesh &m = fe_mesh();
    char buf[256];
    std::snprintf(buf, sizeof buf, "fix shell/couple: coupled to %s: %zu FE nodes, %zu elements, %zu plates, every %lld steps\n",
                  partner_->description(), m.num_nodes(), m.num_elements(), m.plates.size(), options_.every);
    shell_couple_log(screen, logfile, buf);
  }
}

FixShellCouple::~FixShellCouple() {
  meshes_.unbind(lmp, options_.mesh_ids);
  if (partner_)
    partner_->close(state_.last_step < 0 ? update->ntimestep : state_.last_step, comm->me == 0 ? screen : nullptr);
}

int FixShellCouple::setmask() { return INITIAL_INTEGRATE | PRE_FORCE | END_OF_STEP; }

void FixShellCouple::initial_integrate(int) {
  // motion extrapolate: between exchanges the nodes move on with the velocities of the last answer, so that the
  // face is where the structure's velocity puts it at every step (a plate moving at constant velocity is followed
  // exactly; with `hold` it jumps at each exchange).
  if (!options_.extrapolate || state_.last_step < 0) return;
  const std::vector<double> before = state_.positions;
  for (std::size_t i = 0; i < state_.positions.size(); ++i) state_.positions[i] += state_.velocities[i] * update->dt;
  const std::string why = meshes_.map(before);
  if (!why.empty()) fail("internal: " + why, true);
  // Neighbour lists are decided after initial_integrate: a rebuild can still happen on this step.
  move_meshes(before, update->ntimestep);
}

void FixShellCouple::move_meshes(const std::vector<double> &before, bigint rebuild_step) {
  meshes_.apply(state_.positions, state_.velocities);
  if (needs_rebuild(state_, before, neighbor->lastcall, neighbor->skin, options_.rebuild_fraction))
    next_reneighbor = rebuild_step;
}

void FixShellCouple::init() {
  // Before the first run's setup: the meshes must be registered as moving before LIGGGHTS distributes them
  // (setup_pre_force of fix mesh/surface), so that the node positions at each neighbour build are stored.
  if (!meshes_.bound()) {
    const std::string why =
        meshes_.bind(lmp, options_.mesh_ids, fe_mesh(), faces_, groupbit, options_.stl_prefix);
    if (!why.empty()) fail(why, false);
  }
  // Every run: the contact model's tables may have been redefined since the last one.
  const std::string why = bind_interface_stiffness(lmp, meshes_.taps(), options_.mesh_ids, options_.stiffness);
  if (!why.empty()) fail(why, false);
  if (!started_) {
    state_.start_step = update->ntimestep;
    started_ = true;
  }
}

void FixShellCouple::setup(int) {
  // The meshes are distributed now: check that they are exactly the FE contact faces.
  bool local = false;
  const std::string why = meshes_.check(world, options_.mesh_ids, fe_mesh(), faces_, state_.positions, local);
  if (!why.empty()) fail(why, local);
  // Once the fix has moved the meshes (a later run, or a run read from a restart file, where LIGGGHTS restores the
  // node positions but not the node velocities), the same positions and velocities are written again before the
  // first force computation, the same way in both cases, so that a restarted run continues as the same process
  // would.
  if (state_.last_step >= 0 || restored_) meshes_.apply(state_.positions, state_.velocities);
  restored_ = false;
}

void FixShellCouple::pre_force(int) {
  const bool record = options_.average || update->ntimestep % options_.every == 0;
  for (ShellMeshContactTap *t : meshes_.taps()) {
    t->clear();
    t->set_recording(record);
  }
}

void FixShellCouple::gather_forces() {
  std::vector<double> local;
  if (options_.average) {
    // Mean over the steps since the last exchange (accumulated in end_of_step, this step included).
    local.swap(state_.accum);
    if (state_.accum_steps > 0)
      for (double &v : local) v /= state_.accum_steps;
    state_.accum_steps = 0;
  } else {
    const std::string why = add_contacts_to_nodes(meshes_.taps(), meshes_.deformers(), state_.positions, options_.stiffness, local);
    if (!why.empty()) fail("internal: " + why, true);
  }
  sum_nodal_loads(world, std::move(local), state_.positions.size(), options_.stiffness.active(), state_.forces,
                  state_.stiffness);
  force_and_moment(state_.forces, state_.positions, state_.sent_total);
}

void FixShellCouple::exchange() {
  const bigint step = update->ntimestep;
  const double dt = (step - (state_.last_step < 0 ? state_.start_step : state_.last_step)) * update->dt;
  cpl::PartnerState s;
  try {
    s = partner_->client().exchange(step, dt, state_.forces, state_.stiffness);
  } catch (const cpl::CouplingError &e) {
    fail(e.what(), e.local());
  }
  state_.last_step = step;
  state_.positions = s.positions;
  state_.velocities = s.velocities;
  state_.reactions = s.reactions;
}

void FixShellCouple::end_of_step() {
  const bigint step = update->ntimestep;
  if (options_.average && step != state_.last_step) {
    const std::string why = add_contacts_to_nodes(meshes_.taps(), meshes_.deformers(), state_.positions, options_.stiffness, state_.accum);
    if (!why.empty()) fail("internal: " + why, true);
    ++state_.accum_steps;
  }
  if (step % options_.every != 0 || step == state_.last_step) return;
  const double t0 = MPI_Wtime();
  gather_forces();  // maps the elements with the positions they have now
  const double t1 = MPI_Wtime();
  const std::vector<double> before = state_.positions;
  exchange();
  const double t2 = MPI_Wtime();
  move_meshes(before, step + 1);
  const double t3 = MPI_Wtime();
  ++run_exchanges_;
  run_gather_time_ += t1 - t0;
  run_wait_time_ += t2 - t1;
  run_apply_time_ += t3 - t2;
}

// Where the coupling's time went in the run just ended (bench/coupling_overhead.sh reads this line): forces
// gathered to nodal forces, the wait for the partner's answer (its solve plus the transfer), the meshes moved.
void FixShellCouple::post_run() {
  if (comm->me == 0 && run_exchanges_ > 0) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "fix shell/couple: %lld exchanges, gather %.3f s, partner wait %.3f s (%.3f ms per exchange), "
                  "mesh update %.3f s\n",
                  run_exchanges_, run_gather_time_, run_wait_time_, 1000.0 * run_wait_time_ / run_exchanges_,
                  run_apply_time_);
    shell_couple_log(screen, logfile, buf);
  }
  run_exchanges_ = 0;
  run_gather_time_ = run_wait_time_ = run_apply_time_ = 0;
}

double FixShellCouple::compute_vector(int i) {
  if (i < 6) return state_.sent_total[i];
  return state_.reactions[i - 6];
}

void FixShellCouple::write_restart(FILE *fp) {
  // Collective (LIGGGHTS calls it on every rank; only rank 0 has the file): the partner's state first.
  const bigint step = update->ntimestep;
  cpl::PartnerStateBlob blob;
  try {
    blob = partner_->client().save_state(step);
  } catch (const cpl::CouplingError &e) {
    fail("write_restart at step " + std::to_string(step) + ": " + e.what(), e.local());
  }
  if (comm->me != 0) return;
  const ShellCoupleSteps steps{options_.every, next_reneighbor};
  write_shell_couple_record(fp, fe_mesh(), step, steps, state_, blob);
}

void FixShellCouple::restart(char *buf) {
  // Called on every rank right after the constructor (handshake done, meshes not yet defined) when the restart
  // file holds data of a fix with this ID and style.
  const bigint step = update->ntimestep;
  cpl::PartnerStateBlob blob;
  ShellCoupleSteps saved;
  try {
    read_shell_couple_record(buf, fe_mesh(), step, saved, state_, blob);
  } catch (const cpl::CouplingError &e) {
    fail(std::string("read_restart: ") + e.what(), false);
  }
  next_reneighbor = saved.next_reneighbor;
  if (saved.every != options_.every && comm->me == 0 && screen)
    fprintf(screen, "WARNING: fix shell/couple: coupling interval changed at the restart from %lld to %lld steps\n",
            static_cast<long long>(saved.every), options_.every);
  try {
    partner_->client().restore_state(step, blob);
  } catch (const cpl::CouplingError &e) {
    fail("read_restart: the structure partner could not restore its state of step " + std::to_string(step) + ": " +
             e.what(),
         e.local());
  }
  started_ = true;
  restored_ = true;
  if (comm->me == 0) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "fix shell/couple: restored the fix and the structure partner (%s) at step %lld, last exchange at step %lld\n",
                  blob.kind.c_str(), static_cast<long long>(step), static_cast<long long>(state_.last_step));
    shell_couple_log(screen, logfile, line);
  }
}
