/* fix shell/couple: couples the contact faces of FE shell plates (a structure partner, shellfe) with LIGGGHTS.

   fix ID group-ID shell/couple partner spawn COMMAND|mpmd|inprocess NAME [keyword value ...]

   At construction it connects to the partner and runs the handshake (coupling/): it receives the FE mesh,
   builds each plate's contact face (mid-surface offset by half the thickness toward the sand) and writes it as
   an STL file, which the input's `fix mesh/surface/stress` then reads. Every `every` steps it sends the contact
   forces of those meshes as consistent nodal forces and moves the meshes to the positions and velocities the
   partner answers. See doc/fix_shell_couple.md. */
#ifdef FIX_CLASS
// Registered at run time (register_coupling_styles.cpp), not through style_fix.h.
#else

#ifndef LMP_FIX_SHELL_COUPLE_H
#define LMP_FIX_SHELL_COUPLE_H

#include <memory>
#include <string>
#include <vector>

#include "fix.h"
#include "shell_couple_meshes.h"
#include "shell_couple_options.h"
#include "shell_couple_state.h"
#include "shell_mesh.h"

namespace LAMMPS_NS {

class ShellCouplePartner;

class FixShellCouple : public Fix {
 public:
  FixShellCouple(class LAMMPS *lmp, int narg, char **arg);
  ~FixShellCouple() override;
  int setmask() override;
  void init() override;
  void initial_integrate(int vflag) override;
  void setup(int vflag) override;
  void pre_force(int vflag) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int i) override;
  // Restart (write_restart / read_restart, restart_global): the fix's own state and the partner's (protocol
  // SaveState / RestoreState), so that a run re-created with the same fix ID continues where it stopped
  // (shell_couple_restart.h).
  void write_restart(FILE *fp) override;
  void restart(char *buf) override;

  // For tests: the nodal forces [N] sent at the last exchange (3 per FE node) and the FE mesh.
  const std::vector<double> &last_forces() const { return state_.forces; }
  const std::vector<double> &last_stiffness() const { return state_.stiffness; }
  const std::vector<double> &last_positions() const { return state_.positions; }
  const dspile::coupling::ShellMesh &fe_mesh() const;
  bigint last_exchange_step() const { return state_.last_step; }

 private:
  void connect();
  void gather_forces();
  void exchange();
  void move_meshes(const std::vector<double> &before, bigint rebuild_step);
  [[noreturn]] void fail(const std::string &msg, bool local);

  ShellCoupleOptions options_;
  std::unique_ptr<ShellCouplePartner> partner_;
  dspile::coupling::ContactFaces faces_;

  ShellCoupleMeshes meshes_;

  ShellCoupleState state_;
  bool started_ = false;                // state_.start_step set (first init, or restored)
  bool restored_ = false;               // state read from a restart file: the meshes get it at the first setup
  long long run_exchanges_ = 0;         // this run's exchanges and where their time went [s] (post_run)
  double run_gather_time_ = 0, run_wait_time_ = 0, run_apply_time_ = 0;
};

}  // namespace LAMMPS_NS

#endif
#endif
