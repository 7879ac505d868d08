#include "shell_couple_partner.h"

#include <stdexcept>

#include "inprocess_transport.h"
#include "launch.h"
#include "mpi_transport.h"

namespace LAMMPS_NS {

namespace cpl = dspile::coupling;
using Mode = ShellCoupleOptions::Mode;

namespace {
std::unique_ptr<cpl::Transport> open_transport(MPI_Comm world, const ShellCoupleOptions &o, MPI_Comm &intercomm,
                                               bool &spawned) {
  if (o.mode == Mode::InProcess) {
    cpl::StructurePartner *p = cpl::find_inprocess_partner(o.command);
    if (!p) throw std::runtime_error("Fix shell/couple: no in-process structure partner named '" + o.command + "' is registered");
    return std::unique_ptr<cpl::Transport>(new cpl::InProcessTransport(*p));
  }
  if (o.mode == Mode::Mpmd) {
    intercomm = cpl::mpmd_intercomm();
    if (intercomm == MPI_COMM_NULL)
      throw std::runtime_error("Fix shell/couple: 'partner mpmd' but lmp was not started as one application of an MPMD "
                               "launch (mpirun -np N lmp ... : -np M STRUCTURE ...)");
  } else {
    std::string why;
    intercomm = cpl::spawn_structure(world, o.command, o.spawn_args, o.nprocs, &why);
    if (intercomm == MPI_COMM_NULL) throw std::runtime_error("Fix shell/couple: " + why);
    spawned = true;
  }
  return std::unique_ptr<cpl::Transport>(new cpl::IntercommTransport(intercomm, world, o.timeout, "structure partner"));
}
}  // namespace

ShellCouplePartner::ShellCouplePartner(MPI_Comm world, const ShellCoupleOptions &o) : mode_(o.mode) {
  client_.reset(new cpl::DemClient(open_transport(world, o, intercomm_, spawned_)));
}

void ShellCouplePartner::handshake(const ShellCoupleOptions &o, double dt) {
  cpl::HandshakeRequest req;
  req.interval_steps = o.every;
  req.dt = dt;
  req.extrapolated_motion = o.extrapolate;
  req.heads = o.heads;
  req.expect_nodes = o.expect_nodes;
  req.expect_elements = o.expect_elements;
  client_->handshake(req);
}

void ShellCouplePartner::close(long long step, FILE *warn) {
  try {
    if (client_) client_->shutdown(step);
  } catch (const std::exception &e) {
    if (warn) fprintf(warn, "WARNING: fix shell/couple: shutdown: %s\n", e.what());
  }
  if (spawned_ && intercomm_ != MPI_COMM_NULL) MPI_Comm_disconnect(&intercomm_);
  intercomm_ = MPI_COMM_NULL;
}

ShellCouplePartner::~ShellCouplePartner() = default;

const char *ShellCouplePartner::description() const {
  return mode_ == Mode::Spawn ? "a spawned partner" : mode_ == Mode::Mpmd ? "an MPMD partner" : "an in-process partner";
}

}  // namespace LAMMPS_NS
