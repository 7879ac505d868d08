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
    intercomm = cpl::spawn_structure(world, o.command, o.partner_args, o.nprocs, &why);
    if (intercomm == MPI_COMM_NULL) throw std::runtime_error("Fix shell/couple: " + why);
    spawned = true;
  }
  return std::unique_ptr<cpl::Transport>(new cpl::IntercommTransport(intercomm, world, o.timeout, "structure partner"));
}
}  // namespace

ShellCouplePartner::ShellCouplePartner(MPI_Comm world, const ShellCoupleOptions &o) : world_(world), mode_(o.mode) {
  client_.reset(new cpl::DemClient(open_transport(world, o, intercomm_, spawned_)));
}

void ShellCouplePartner::send_structure_input(const ShellCoupleOptions &o) {
  cpl::StructureInput in = cpl::structure_input_from_args(o.partner_args);
  // The file is written by the DEM input on rank 0 (print ... file) and read there only; the outcome is shared so
  // that every rank throws the same error.
  int rank = 0;
  MPI_Comm_rank(world_, &rank);
  std::string why;
  if (rank == 0) {
    try {
      cpl::read_structure_input(in);
    } catch (const cpl::CouplingError &e) {
      why = e.what();
    }
  }
  int len = static_cast<int>(why.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, world_);
  why.resize(len);
  if (len > 0) MPI_Bcast(&why[0], len, MPI_CHAR, 0, world_);
  if (!why.empty()) throw cpl::CouplingError(why);
  client_->send_input(in);  // rank 0 sends; the others hold no text and send nothing
}

void ShellCouplePartner::handshake(const ShellCoupleOptions &o, double dt) {
  if (mode_ == Mode::Mpmd && !o.partner_args.empty()) send_structure_input(o);
  cpl::HandshakeRequest req;
  req.interval_steps = o.every;
  req.dt = dt;
  req.extrapolated_motion = o.extrapolate;
  req.heads = o.heads;
  req.expect_nodes = o.expect_nodes;
  req.expect_elements = o.expect_elements;
  client_->handshake(req);
}

void ShellCouplePartner::abort(const std::string &reason) {
  if (client_) client_->abort(reason);
  if (mode_ == Mode::Mpmd) cpl::mpmd_session_ended();  // told already: lmp's MPI_Finalize need not tell it again
}

void ShellCouplePartner::close(long long step, FILE *warn) {
  try {
    if (client_) client_->shutdown(step);
  } catch (const std::exception &e) {
    if (warn) fprintf(warn, "WARNING: fix shell/couple: shutdown: %s\n", e.what());
  }
  if (mode_ == Mode::Mpmd) cpl::mpmd_session_ended();
  if (spawned_ && intercomm_ != MPI_COMM_NULL) MPI_Comm_disconnect(&intercomm_);
  intercomm_ = MPI_COMM_NULL;
}

ShellCouplePartner::~ShellCouplePartner() = default;

const char *ShellCouplePartner::description() const {
  return mode_ == Mode::Spawn ? "a spawned partner" : mode_ == Mode::Mpmd ? "an MPMD partner" : "an in-process partner";
}

}  // namespace LAMMPS_NS
