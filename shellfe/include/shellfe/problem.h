// A shell problem: mesh, section, boundary conditions, loads and analysis settings. Built by the input-file reader
// (shellfe/input.h) or directly in C++ by a partner (the coupling layer, the tests).
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "shellfe/element.h"
#include "shellfe/mesh.h"

namespace shellfe {

// Global dof components per node.
enum Dof { UX = 0, UY = 1, UZ = 2, RX = 3, RY = 4, RZ = 5 };
int dof_from_name(const std::string &name);  // "ux".."rz"; throws Error otherwise
const char *dof_name(int dof);

using Vec6 = Eigen::Matrix<double, 6, 1>;

// Prescribed value of one dof component on every node of a node set (scaled by the load factor in a static ramp).
// Rotations: in nonlinear runs a prescribed rotation component constrains that component of the incremental spin
// (exact when all three are given or the value is zero about a fixed axis, the usual cases).
struct Prescribed {
  std::string set;
  int dof = UX;
  double value = 0;
};

// Tied node sets: node k of `slave` moves with node k of `master` in the listed dofs (master-slave elimination).
// The sets must have the same size; pairs are formed in set order.
struct Tie {
  std::string master, slave;
  std::vector<int> dofs;
};

// Nodal load on a node set: `total` splits the value equally over the nodes, otherwise it is applied per node.
// Fixed global direction (dead load).
struct NodalLoad {
  std::string set;
  bool total = false;
  Vec6 value = Vec6::Zero();
};

// Load per unit area on an element set, lumped to the nodes (A/4 each) in the initial configuration.
// pressure: magnitude p acting against the element normal (-p n, n = right-hand normal of the node order),
// direction fixed at the initial normal (not a follower load). Otherwise traction q in global components.
struct SurfaceLoad {
  std::string set;
  bool pressure = true;
  double p = 0;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
};

// Support spring: a spring of stiffness k [N/m, or N m/rad for rotations] between the nodes of a set and a
// support at `anchor`, in one dof. Without `rigid` every node of the set has its own spring; with `rigid` the set
// moves as one body in that dof (its nodes tied to the set's first node, like a loading beam clamped to a plate's
// head) and one spring of stiffness k holds that body. The spring is a support: its force k (anchor - u) is what
// reaction() reports for the set, as for a prescribed dof. Rotations: the spring acts on the component of the node's
// rotation vector (small rotations about that axis). The anchor can be moved between solves
// (Solver::set_spring_anchor; the partner's `head` does that when its dof carries a spring: an actuator behind a
// compliant loading frame).
struct SupportSpring {
  std::string set;
  int dof = UX;
  double k = 0;
  bool rigid = false;
  double anchor = 0;
};

struct Analysis {
  bool nonlinear = false;
  bool dynamic = false;
  int steps = 1;          // static: load steps
  int max_iter = 30;      // Newton iterations per step
  double tol = 1e-8;      // Newton: ||free residual|| <= tol * max(||f_ext||, ||f_int||)
  int cutbacks = 0;       // static: a failed load step is retried as two half steps, up to this depth
  int tangent_reuse = 0;  // nonlinear: keep a factorised tangent for up to this many further iterations (modified
                          // Newton; a new one is formed when the residual falls by less than 4x per iteration)
  double dt = 0, end_time = 0, ramp_time = 0;  // dynamic: step, end, load ramp time (0: applied at once)
  double rho_inf = 0.9;  // generalized-alpha spectral radius at infinite frequency (1 = no numerical damping)
};

struct OutputSpec {
  std::string prefix;  // empty: no output
  int every = 1;
};

// A line of the input file kept for a layer above the FE core: the coupling partner's `partner` lines
// (shellfe/partner/partner_spec.h reads them). Its words and where it was read, for error messages.
struct InputCommand {
  std::vector<std::string> words;
  int line = 0;
  std::string origin;
};

struct Problem {
  Mesh mesh;
  Section section;
  double density = 0;  // mass per unit volume (dynamic runs)
  std::vector<Prescribed> prescribed;
  std::vector<Tie> ties;
  std::vector<SupportSpring> springs;
  std::vector<NodalLoad> loads;
  std::vector<SurfaceLoad> surface_loads;
  Analysis analysis;
  OutputSpec output;
  std::vector<InputCommand> partner_commands;  // the input's `partner` lines, in order

  // The support spring on (set, dof), or nullptr.
  const SupportSpring *spring_on(const std::string &set, int dof) const;
  // Convenience: all six dofs of a node set fixed at zero.
  void clamp(const std::string &set);
  // Throws Error with a clear message on bad data (non-positive thickness/E, nu out of range, unknown sets, ...).
  void validate() const;
};

}  // namespace shellfe
