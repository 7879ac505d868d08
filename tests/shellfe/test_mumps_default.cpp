// shellfe's default linear solver (MUMPS LU through PETSc, null-pivot detection ICNTL(24) = 1) on fine plate meshes:
// the plate pair of the horizontal loading test (in.hload's plates, 2 x 1200 elements: the mesh on which the coupled
// benchmark had stopped) solved with the defaults agrees with PETSc's own LU on the same system and lies between
// the beam and the plate-strip solution of a fixed-guided strip; under-supported plates, fine and coarse, are
// reported with their number of null pivots (rigid-body modes and mechanisms);
// a PETSc ordering option with MUMPS (what had stopped the benchmark: MUMPS INFOG(1) = -4) is refused with a clear
// message before anything is solved; a failed MUMPS factorisation names its MUMPS error code.
// Its own executable: the first Solver of the process must see an options database without solver options, so
// that the defaults are what is tested.
#include <cstdio>
#include <optional>

#include "benchmarks.h"
#include "shellfe/input.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

namespace {
const double E = 7e10, nu = 0.3, t = 5e-4, W = 0.06, L = 0.2, head_ux = 5e-4;  // in.hload's plates [Pa, m]

// The two sheet piles of shellfe/examples/paper_pair.in at div_w x div_h elements each, held as there (bottoms
// clamped, heads held in rotation about Y (fixed-guided), head of B tied to head of A in X, head of A moved head_ux
// in X) or under-supported.
enum class Support { held, pinned_bottoms, pinned_bottoms_inplane_load, free };
Problem plate_pair(int div_w, int div_h, Support support = Support::held) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "material E %g nu %g thickness %g\n"
                "plate A origin 0 0 0 axis_u 0 1 0 axis_v 0 0 1 size %g %g divisions %d %d\n"
                "plate B origin %g 0 0 axis_u 0 1 0 axis_v 0 0 1 size %g %g divisions %d %d\n",
                E, nu, t, W, L, div_w, div_h, W, W, L, div_w, div_h);
  std::string in = buf;
  switch (support) {
    case Support::held:
      std::snprintf(buf, sizeof buf,
                    "fix A.v0 clamp\nfix B.v0 clamp\nfix A.v1 ux %g ry 0\nfix B.v1 ry 0\ntie A.v1 B.v1 ux\n", head_ux);
      in += buf;
      break;
    case Support::pinned_bottoms:  // each plate turns about its bottom edge (one mechanism each), the load turns A
      in += "fix A.v0 pin\nfix B.v0 pin\nforce A.v1 total 1 0 0\n";
      break;
    case Support::pinned_bottoms_inplane_load:  // the same mechanisms, a load along the plates that does not move them
      in += "fix A.v0 pin\nfix B.v0 pin\nforce A.v1 total 0 0 1\n";
      break;
    case Support::free:  // 6 rigid-body modes per plate
      in += "force A.v1 total 1 0 0\n";
      break;
  }
  in += "analysis static linear\n";
  return parse_input(in);
}

// Sets a PETSc option for the lifetime of the guard and restores the previous value (or its absence).
class OptionGuard {
 public:
  OptionGuard(const char *name, const char *value) : name_(name) {
    char old[256];
    PetscBool set = PETSC_FALSE;
    PetscOptionsGetString(NULL, NULL, name, old, sizeof old, &set);
    if (set) old_ = std::string(old);
    PetscOptionsSetValue(NULL, name, value);
  }
  ~OptionGuard() {
    if (old_) PetscOptionsSetValue(NULL, name_.c_str(), old_->c_str());
    else PetscOptionsClearValue(NULL, name_.c_str());
  }

 private:
  std::string name_;
  std::optional<std::string> old_;
};

std::string option(const char *name) {
  char v[256] = "";
  PetscBool set = PETSC_FALSE;
  PetscOptionsGetString(NULL, NULL, name, v, sizeof v, &set);
  return set ? v : "(unset)";
}

double max_norm(const std::vector<Vec3> &u) {
  double m = 0;
  for (const Vec3 &a : u) m = std::max(m, a.norm());
  return m;
}

double max_diff(const std::vector<Vec3> &a, const std::vector<Vec3> &b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}

std::string solve_error(const Problem &p) {
  try {
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static(1);
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}
}  // namespace

// First test of the executable: the defaults, then PETSc's LU on the same problem.
TEST(ShellMumpsDefault, FinePlatePairMatchesPetscLU) {
  const Problem p = plate_pair(20, 60);
  Solver mumps(p, PETSC_COMM_WORLD);
  // the defaults the solver set (solver.cpp): MUMPS LU with null-pivot detection
  EXPECT_EQ(option("-shell_pc_type"), "lu");
  EXPECT_EQ(option("-shell_pc_factor_mat_solver_type"), "mumps");
  EXPECT_EQ(option("-shell_mat_mumps_icntl_24"), "1");
  mumps.solve_static(1);
  std::vector<Vec3> u_petsc;
  Vec6 r_petsc;
  {
    OptionGuard petsc_lu("-shell_pc_factor_mat_solver_type", "petsc");
    Solver petsc(p, PETSC_COMM_WORLD);
    petsc.solve_static(1);
    u_petsc = petsc.displacements();
    r_petsc = petsc.reaction("A.v1");
  }
  const double scale = max_norm(u_petsc), diff = max_diff(mumps.displacements(), u_petsc);
  const double F = mumps.reaction("A.v1")(0);
  // fixed-guided strip of width W: between the beam (E I) and the plate strip (E I / (1 - nu^2)) solution
  const double I = W * t * t * t / 12, F_beam = 12 * E * I * head_ux / (L * L * L), F_strip = F_beam / (1 - nu * nu);
  if (rank() == 0)
    std::printf("2 x 1200 elements: MUMPS vs PETSc LU max |du| %.3e (of %.3e), head force %.6e vs %.6e; beam %.6e, "
                "plate strip %.6e\n",
                diff, scale, F, r_petsc(0), F_beam, F_strip);
  EXPECT_LT(diff, 1e-9 * scale);
  // the reaction is K u at the head: sums of terms up to 1e5 times the result (membrane stiffness 1e8 N/m times
  // 5e-4 m against 0.034 N) cancel, so the solvers' round-off in u is amplified in it
  EXPECT_NEAR(F, r_petsc(0), 1e-7 * std::abs(r_petsc(0)));
  EXPECT_GT(F, F_beam);
  EXPECT_LT(F, F_strip);
  // the tie carries the head force to B: both plates bend alike
  EXPECT_NEAR(mumps.reaction("B.v1")(0), F, 1e-6 * F);
}

// Under-supported plates are reported by the null-pivot detection with the right number of null pivots, on the fine
// mesh and on a coarse one (the threshold scales with (t / h)^2, mumps_checks.cpp), also when the load does not
// excite the mechanism (then the residual check cannot see it). With MUMPS's own round-off threshold the counts
// were 0 (mechanisms, all meshes) and 1 or 0 of the 6 rigid-body modes of a free plate.
TEST(ShellMumpsDefault, UnderSupportedPlatesAreReported) {
  struct Case {
    Support support;
    int div_w, div_h, null_pivots;
  };
  for (const Case &c : {Case{Support::pinned_bottoms, 20, 60, 2}, Case{Support::pinned_bottoms_inplane_load, 20, 60, 2},
                        Case{Support::pinned_bottoms, 4, 8, 2}, Case{Support::free, 20, 60, 12},
                        Case{Support::free, 4, 8, 12}}) {
    const std::string msg = solve_error(plate_pair(c.div_w, c.div_h, c.support));
    if (rank() == 0) std::printf("under-supported %d x %d: %s\n", c.div_w, c.div_h, msg.c_str());
    EXPECT_NE(msg.find("found " + std::to_string(c.null_pivots) + " null pivot(s)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("supports"), std::string::npos) << msg;
  }
}

// A PETSc fill-reducing ordering is passed to MUMPS as a given pivot order, which MUMPS rejected for these plates
// (INFOG(1) = -4, reported as a "singular system"): refused when the solver is set up, with PETSc's LU allowed.
TEST(ShellMumpsDefault, PetscOrderingWithMumpsIsRefused) {
  const Problem p = plate_pair(10, 30);
  std::vector<Vec3> u_ref;
  {
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static(1);
    u_ref = s.displacements();
  }
  for (const char *ordering : {"nd", "rcm", "qmd", "1wd"}) {
    OptionGuard ord("-shell_pc_factor_mat_ordering_type", ordering);
    std::string msg;
    try {
      Solver s(p, PETSC_COMM_WORLD);
    } catch (const Error &e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find(std::string("-shell_pc_factor_mat_ordering_type ") + ordering), std::string::npos) << msg;
    EXPECT_NE(msg.find("MUMPS"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-shell_pc_factor_mat_solver_type petsc"), std::string::npos) << msg;
    // the allowed alternative: the same ordering with PETSc's LU gives MUMPS's answer
    OptionGuard petsc_lu("-shell_pc_factor_mat_solver_type", "petsc");
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static(1);
    EXPECT_LT(max_diff(s.displacements(), u_ref), 1e-9 * max_norm(u_ref)) << ordering;
  }
  // 'external' (MUMPS orders: PETSc's default with MUMPS) and 'natural' (the identity) are allowed
  for (const char *ordering : {"external", "natural"}) {
    OptionGuard ord("-shell_pc_factor_mat_ordering_type", ordering);
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static(1);
    EXPECT_LT(max_diff(s.displacements(), u_ref), 1e-9 * max_norm(u_ref)) << ordering;
  }
}

// A MUMPS failure that is not a singular matrix says what it is: a working-memory limit of 1 MB (ICNTL(23)).
TEST(ShellMumpsDefault, MumpsErrorIsNamed) {
  OptionGuard mem("-shell_mat_mumps_icntl_23", "1");
  const std::string msg = solve_error(plate_pair(10, 30));
  if (rank() == 0) std::printf("MUMPS with 1 MB: %s\n", msg.c_str());
  EXPECT_NE(msg.find("INFOG(1) = -19"), std::string::npos) << msg;
  EXPECT_NE(msg.find("icntl_23"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("singular"), std::string::npos) << msg;
}
