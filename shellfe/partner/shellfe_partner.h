// shellfe as the structure partner of the coupling (library shellfe_partner, used by `shellfe -partner` and the
// coupling tests): a StructurePartner around shellfe::Solver: the FE mesh of the plates' element sets, partner
// forces and interface springs into the solver, prescribed head motion u = velocity * t (t = DEM time since the
// coupling started, the sum of the exchange intervals the DEM side sends), static or dynamic steps, contact-face
// positions x + R (t/2 s n0).
#ifndef SHELLFE_PARTNER_SHELLFE_PARTNER_H
#define SHELLFE_PARTNER_SHELLFE_PARTNER_H

#include <memory>
#include <optional>

#include "partner_spec.h"
#include "shellfe/solver.h"
#include "structure_partner.h"

namespace shellfe {

struct ShellfePlate {
  std::string element_set;  // shellfe element set of the plate (e.g. the PlateSpec name)
  int sand_side = +1;       // relative to shellfe's element normal (u x v)
};

struct PrescribedMotion {
  std::string set;      // node set carrying the prescribed dof in the problem
  int dof = shellfe::UX;
  double velocity = 0;  // [m/s]: prescribed value = velocity * time
};

class ShellfePartner : public dspile::coupling::StructurePartner {
 public:
  ShellfePartner(const shellfe::Problem &problem, std::vector<ShellfePlate> plates,
                 std::vector<std::string> reaction_sets, std::vector<PrescribedMotion> motions, MPI_Comm comm);
  // Plates, heads and reaction sets from the input's `partner` commands (read_partner_spec, doc/shellfe.md);
  // throws shellfe::Error if no plate is named.
  ShellfePartner(const shellfe::Problem &problem, MPI_Comm comm);
  ShellfePartner(const shellfe::Problem &problem, const PartnerSpec &spec, MPI_Comm comm);
  dspile::coupling::ShellMesh mesh() override { return mesh_; }
  void set_forces(std::int64_t step, const std::vector<double> &f, const std::vector<double> &k) override;
  void advance(std::int64_t step, double dt) override;
  std::vector<double> positions() override;
  std::vector<double> velocities() override;
  std::array<double, 3> reaction(const std::string &set) override;
  // Restart: the solver's state (Solver::save_state), the coupling time, the last interval and the contact face
  // before it (the static velocities), the pending interface stiffness. Kind "shellfe 1".
  dspile::coupling::PartnerStateBlob save_state() override;
  void restore_state(const dspile::coupling::PartnerStateBlob &b) override;

  shellfe::Solver &solver() { return *solver_; }
  // Contact-face position of FE node i for a solver state (shared with the tests' standalone reference).
  static std::vector<double> contact_face(const shellfe::Solver &s, const std::vector<double> &offsets);
  const std::vector<double> &offsets() const { return offsets_; }
  double time() const { return time_; }
  // The DEM face moves on with the sent velocities between exchanges (fix shell/couple motion extrapolate):
  // anchor the interface springs at the extrapolated state (default: at the sent state). Stating it here, as the
  // input's `partner motion` does, makes a DEM side that states the other law be refused at the handshake.
  void set_extrapolated_motion(bool on) { stated_motion_ = extrapolated_motion_ = on; }
  // The DEM side's scheme (Hello): refuses (shellfe::Error naming both values) a motion law or heads other than
  // this partner's own; takes the DEM side's where this partner states none.
  void accept_scheme(const dspile::coupling::CouplingScheme &scheme) override;

 private:
  void take_heads(const std::vector<PrescribedMotion> &heads);

  MPI_Comm comm_;
  std::unique_ptr<shellfe::Solver> solver_;
  dspile::coupling::ShellMesh mesh_;
  std::vector<PrescribedMotion> motions_;
  std::vector<double> offsets_;  // reference contact face - mid-surface, 3 per node
  double time_ = 0, last_dt_ = 0;
  std::vector<double> prev_face_;
  bool extrapolated_motion_ = false;
  std::optional<bool> stated_motion_;  // the motion law this partner's input states, if any
  std::vector<double> pending_k_;   // interface stiffness of the last set_forces, applied in advance
};

// The input's partner spec as constructor arguments.
std::vector<ShellfePlate> partner_plates(const PartnerSpec &spec);
std::vector<PrescribedMotion> partner_motions(const PartnerSpec &spec);

}  // namespace shellfe

// The coupling tests' name for it.
namespace dspile_test {
using shellfe::PrescribedMotion;
using shellfe::ShellfePartner;
using shellfe::ShellfePlate;
}  // namespace dspile_test

#endif
