// Starting the structure partner of fix shell/couple: spawn it, find the other application of an MPMD launch, or
// look up an in-process partner; then the protocol handshake (coupling/dem_client.h). Disconnects a spawned
// partner at the end.
#ifndef DSPILE_SHELL_COUPLE_PARTNER_H
#define DSPILE_SHELL_COUPLE_PARTNER_H

#include <mpi.h>

#include <memory>
#include <string>

#include "dem_client.h"
#include "shell_couple_options.h"

namespace LAMMPS_NS {

class ShellCouplePartner {
 public:
  // Connects (collective over world); a partner that cannot be reached throws std::runtime_error with the message
  // for the user.
  ShellCouplePartner(MPI_Comm world, const ShellCoupleOptions &options);
  // The protocol handshake (the FE mesh is then client().mesh()); a refusal throws dspile::coupling::CouplingError.
  // partner mpmd with args: first sends the structure the input file that args names (read on rank 0).
  void handshake(const ShellCoupleOptions &options, double dt);
  // Ends the session with Abort(reason) to the partner (best effort; the run stops with an error next).
  void abort(const std::string &reason);
  // Shuts the session down at `step` (a failure is only a warning on `warn`), then disconnects a spawned partner.
  void close(long long step, FILE *warn);
  ~ShellCouplePartner();

  dspile::coupling::DemClient &client() { return *client_; }
  // "a spawned partner" / "an MPMD partner" / "an in-process partner"
  const char *description() const;

 private:
  void send_structure_input(const ShellCoupleOptions &options);

  MPI_Comm world_;
  ShellCoupleOptions::Mode mode_;
  MPI_Comm intercomm_ = MPI_COMM_NULL;
  bool spawned_ = false;
  std::unique_ptr<dspile::coupling::DemClient> client_;
};

}  // namespace LAMMPS_NS

#endif
