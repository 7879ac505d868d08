// A mock structure for the coupling tests: flat rectangular plates meshed with quads, answering either as
// independent linear springs (each contact-face node moves by f/k along the force: a diagonal stiffness, so the
// answer is known exactly) or with a prescribed rigid velocity (forces ignored). It also injects failures
// (hang, die, abort at a given step) to test the DEM side's error handling.
#ifndef DSPILE_TEST_MOCK_PARTNER_H
#define DSPILE_TEST_MOCK_PARTNER_H

#include <array>
#include <string>
#include <vector>

#include "structure_partner.h"

namespace dspile_test {

struct GridPlate {
  std::string name = "plate";
  std::array<double, 3> origin{{0, 0, 0}};  // corner of the mid-surface [m]
  std::array<double, 3> a{{1, 0, 0}};       // first edge vector [m]
  std::array<double, 3> b{{0, 1, 0}};       // second edge vector [m]
  int na = 2, nb = 2;                       // quads along a and b
  double thickness = 0.001;                 // [m]
  int sand_side = +1;                       // relative to a x b
};

// Node ids: 1000*(p+1) + i*(nb+1) + j for plate p. Reaction sets: "all" (every node of every plate).
dspile::coupling::ShellMesh make_grid_mesh(const std::vector<GridPlate> &plates);

struct MockOptions {
  enum class Mode { Spring, Prescribed } mode = Mode::Spring;
  double k = 1e5;                                // spring stiffness per node and direction [N/m]
  std::array<double, 3> velocity{{0, 0, 0}};     // prescribed mode [m/s]
  long long hang_at_step = -1, die_at_step = -1, abort_at_step = -1;
  long long nan_at_step = -1;  // answer a NaN position (z of the 8th node) at this step
};

class MockPartner : public dspile::coupling::StructurePartner {
 public:
  MockPartner(std::vector<GridPlate> plates, MockOptions opt);
  dspile::coupling::ShellMesh mesh() override { return mesh_; }
  // Spring mode with an interface stiffness K: each node solves (k + K) u = f + K u_sent (doc/reference.md section 7).
  void set_forces(std::int64_t step, const std::vector<double> &forces, const std::vector<double> &stiffness) override;
  void advance(std::int64_t step, double dt) override;
  std::vector<double> positions() override { return face_; }
  std::vector<double> velocities() override { return vel_; }
  std::array<double, 3> reaction(const std::string &set) override;
  void finish() override { finished_ = true; }
  // Restart: face, velocities, last forces and stiffness, time.
  dspile::coupling::PartnerStateBlob save_state() override;
  void restore_state(const dspile::coupling::PartnerStateBlob &b) override;

  // What the partner saw (for assertions).
  const std::vector<double> &last_forces() const { return forces_; }
  const std::vector<double> &last_stiffness() const { return stiffness_; }
  const std::vector<double> &reference_face() const { return ref_face_; }
  const std::vector<std::int64_t> &steps() const { return steps_; }
  double time() const { return time_; }
  bool finished() const { return finished_; }
  // Mesh setter for tests that need a different mesh than the one the DEM side expects.
  void replace_mesh(const dspile::coupling::ShellMesh &m) { mesh_ = m; }

 private:
  dspile::coupling::ShellMesh mesh_;
  MockOptions opt_;
  std::vector<double> ref_face_, face_, vel_, forces_, stiffness_;
  std::vector<std::int64_t> steps_;
  double time_ = 0;
  bool finished_ = false;
};

}  // namespace dspile_test

#endif
