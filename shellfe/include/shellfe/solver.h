// shellfe::Solver: the PETSc shell solver, standalone (driven by the shellfe executable) or as a partner of the
// coupling layer. Usage:
//
//   shellfe::Problem p = ...;                       // mesh, section, BCs, loads (shellfe/problem.h)
//   shellfe::Solver s(p, comm);                     // collective on comm; the mesh is replicated on every rank,
//                                                   // the stiffness is assembled and solved in parallel
//   s.set_external_forces(f, 3);                    // partner forces, 3 (forces) or 6 (forces+moments) per node
//   s.set_prescribed("head", shellfe::UX, 0.001);   // prescribed value of a dof on a node set (total, not increment)
//   s.solve_static();  or  s.advance(dt);           // static (ramped from the last state) or one dynamic step
//   auto x = s.positions(); auto v = s.velocities(); auto r = s.reaction("head");
//
// Linear or co-rotational nonlinear according to problem.analysis.nonlinear. Linear systems are solved with a KSP
// under the options prefix "shell_" (default -shell_ksp_type preonly -shell_pc_type lu
// -shell_pc_factor_mat_solver_type mumps, set only when the user gave none of these).
// Static solves use the hand-written Newton (nonlinear_driver.cpp) or, with -shell_nonlinear snes, a PETSc SNES under
// the same prefix (snes_driver.cpp; -shell_snes_monitor, -shell_snes_lag_jacobian, ... apply).
// Dynamic steps use the hand-written generalized-alpha Newton (dynamic_driver.cpp) or, with -shell_dynamic ts, a
// PETSc TS of type TSALPHA2 under the same prefix (ts_driver.cpp; -shell_ts_monitor, -shell_snes_monitor apply).
// Errors (bad input, singular system, Newton failure) throw shellfe::Error on every rank.
#pragma once
#include <mpi.h>
#include <petscksp.h>
#include <petscsnes.h>
#include <petscts.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "shellfe/corotational.h"
#include "shellfe/problem.h"

namespace shellfe {

struct SolveInfo {
  int steps = 0;           // load steps (static) or 1 (dynamic)
  int iterations = 0;      // Newton iterations in all
  double residual = 0;     // last relative residual
  std::string ksp_reason;  // converged reason of the last linear solve
};

class Solver {
 public:
  Solver(const Problem &problem, MPI_Comm comm);
  ~Solver();
  Solver(const Solver &) = delete;
  Solver &operator=(const Solver &) = delete;

  // ---- mesh (the same on every rank) ----
  int num_nodes() const { return (int)X_.size(); }
  const std::vector<Vec3> &reference_coordinates() const { return X_; }
  const std::vector<std::array<int, 4>> &elements() const { return problem_.mesh.quads; }
  const Problem &problem() const { return problem_; }
  const std::vector<int> &node_set(const std::string &name) const { return problem_.mesh.node_set(name); }

  // ---- loads and prescribed values for the next solve / step ----
  // Partner nodal forces (global components), replacing the previous ones; per_node = 3 (fx fy fz) or 6 (+ moments).
  void set_external_forces(const std::vector<double> &f, int per_node = 3);
  // Sets the prescribed value of dof on every node of a set (the set must carry that constraint in the problem);
  // the value is absolute (not scaled by the load factor).
  void set_prescribed(const std::string &set, int dof, double value);
  // Interface springs (e.g. the linearised contact stiffness of the sand, doc/reference.md section 7): per node and
  // translational direction a stiffness k and an anchor displacement u0 add the force k (u - u0) to the internal
  // force and k to the tangent. Empty vectors remove them. Sizes 3 per node.
  void set_interface_springs(const std::vector<double> &k, const std::vector<double> &u0);
  // Moves the support of the problem's spring on (set, dof) to `value` (absolute, applied at the next solve; a
  // rotation in rad). Throws Error if the problem has no such spring.
  void set_spring_anchor(const std::string &set, int dof, double value);
  // Scales the problem's own loads and prescribed values (not the partner forces); default 1.
  void set_load_factor(double lambda);

  // ---- solving ----
  // Static equilibrium, ramping loads and prescribed values from the last solved state to the current targets in
  // `steps` load steps (<= 0: problem.analysis.steps).
  SolveInfo solve_static(int steps = 0);
  // Predictor for a sequence of small static solves (the partner's exchanges), on with -shell_predictor (default:
  // with modified Newton, tangent_reuse > 0): moves the state by s times the increment of the last static solve,
  // the starting point of the next one (the converged answer is the same within tol). No-op without a previous
  // increment (first solve, after restore_state or apply_rigid_motion).
  void predict(double s);
  // One implicit generalized-alpha step (Chung & Hulbert 1993) of length dt with the current targets: the
  // hand-written Newton (default) or, with -shell_dynamic ts, one TSStep of a PETSc TS TSALPHA2 (the same equations
  // and state; doc/shellfe.md, "The dynamic drivers").
  SolveInfo advance(double dt);
  double time() const { return time_; }

  // ---- state ----
  std::vector<Vec3> positions() const;
  std::vector<Vec3> displacements() const;
  std::vector<Vec3> velocities() const;
  std::vector<Vec3> rotation_vectors() const;  // total rotation of each node (axis * angle)
  const std::vector<Mat3> &rotations() const { return R_; }
  // Sum of the reaction forces and moments (about the origin's axes, per node, not moved) on a node set.
  Vec6 reaction(const std::string &set) const;
  // Stress resultants per element in its current local frame.
  std::vector<Resultants> element_resultants() const;
  // Local frame (rows e1, e2, n) of each element in which the resultants are given (nonlinear: current, linear: initial).
  std::vector<Mat3> element_frames() const;
  // Internal force vector of the current state (6 per node); zero for a rigid motion.
  std::vector<double> internal_force() const;
  // Moves the whole mesh rigidly (x <- Q (x - o) + o + t, R <- Q R) - for tests of objectivity.
  void apply_rigid_motion(const Mat3 &Q, const Vec3 &origin, const Vec3 &translation);
  void set_verbose(bool v) { verbose_ = v; }

  // ---- restart ----
  // Everything the next solve or step depends on, as doubles: displacements, rotations, velocities,
  // accelerations and the start-of-step forces of the dynamic scheme, time, applied and prescribed values, partner
  // forces, interface springs, load factor. restore_state on a Solver of the same problem continues bit-identically.
  // The factorised tangent is not saved but re-formed at the next solve: the same answer for full Newton and linear
  // analyses; with tangent_reuse > 0 the first iteration after a restore uses a fresh tangent (same converged answer
  // within tol, not bit-identical). restore_state throws Error if the data are not of a solver of this problem.
  std::vector<double> save_state() const;
  void restore_state(const std::vector<double> &state);
  double total_mass() const;
  // 1/2 sum m v^2 over all dofs (translations and the lumped rotary inertia); for energy checks of dynamic runs.
  double kinetic_energy() const;

 private:
  struct Dynamic;  // generalized-alpha coefficients (src/solver_detail.h)
  // A dof a support spring acts on and the node of its set it is reported under (for a rigid spring: the set's
  // first node, the dof its root master).
  struct SpringDof {
    int node, dof;
  };
  void setup_constraints();
  int root_dof(int d) const;  // the master at the end of d's chain of ties (d itself if not a slave)
  std::vector<SpringDof> spring_dofs(const SupportSpring &sp) const;
  void setup_loads();
  // Full targets of the next solve or step: the problem's loads times the load factor plus the partner forces, and
  // the prescribed values (scaled unless set by set_prescribed).
  void load_targets(std::vector<double> &fe, std::vector<double> &pv) const;
  void setup_petsc();
  double dof_value(int d) const;
  double support_force(int d) const;  // support spring force k (u - anchor) on dof d (0 without a spring)
  void internal(std::vector<double> &f, bool matrix, double c_stiff, double c_mass);
  // the message of the lowest rank whose `mine` is not empty, on every rank (collective: a failure on some ranks
  // becomes the same exception on all)
  std::string agree_on_message(const std::string &mine) const;
  // Adds c_stiff times the interface springs to the operator's rows (assembly.cpp; before MatAssembly).
  PetscErrorCode add_interface_springs(double c_stiff);
  // Modified Newton's cheaper tangent refresh: the operator without the interface springs, kept from the last
  // element tangents (A_struct_), plus the current springs; then a new factorisation, without new element tangents.
  void refresh_springs();
  // The operator c_stiff K + c_mass M for a new Newton tangent: the spring refresh above when only the interface
  // springs changed since the last full one of the same coefficients, else assembled (internal()): the hand-written
  // Newton and the TS driver.
  void form_tangent(double c_stiff, double c_mass);
  // The current state of element e's four nodes: displacements and rotations (nonlinear), or the 24 global dofs
  // u, theta per node (linear)
  void element_state(int e, std::array<Vec3, 4> &u, std::array<Mat3, 4> &R) const;
  Vec24 element_linear_dofs(int e) const;
  SolveInfo newton(const std::vector<double> &fe, const std::vector<double> &pv, const Dynamic *dyn);
  // The generalized-alpha residual of both dynamic drivers (dynamic_driver.cpp): from the step's increment inc and
  // the internal force fint of the current configuration, the end-of-step acceleration a1, the inertia and
  // r = f_ext_eff - (1 - af) f_int - inertia (free rows before constrained_residual).
  void dynamic_residual(const Dynamic &dyn, const std::vector<double> &fe, const std::vector<double> &inc,
                        const std::vector<double> &fint, std::vector<double> &r, std::vector<double> &a1,
                        std::vector<double> &inertia) const;
  // -shell_dynamic ts (ts_driver.cpp): the TS, TSALPHA2's coefficients for a step dt, one step.
  PetscErrorCode setup_ts();
  Dynamic ts_coefficients(double dt);
  SolveInfo ts_step(const std::vector<double> &fe, const std::vector<double> &pv, const Dynamic &dyn);
  // One static load step's equilibrium: newton() or, with -shell_nonlinear snes, snes_newton() (snes_driver.cpp).
  SolveInfo static_newton(const std::vector<double> &fe, const std::vector<double> &pv);
  SolveInfo snes_newton(const std::vector<double> &fe, const std::vector<double> &pv);
  PetscErrorCode setup_snes();
  PetscErrorCode snes_set_state(Vec x);  // the configuration of the SNES unknown x (snes_driver.cpp)
  // What both drivers share: the residual rr of the equations with the constraint rows from r = f_ext - f_int (free
  // rows, slaves added to their masters; constraint rows row_scale ck (value gap)); returns the squared norm of
  // the free rows and sets gap to the largest constraint gap.
  double constrained_residual(const std::vector<double> &r, const std::vector<double> &pv, double ck,
                              std::vector<double> &rr, double &gap) const;
  double model_scale() const;  // largest coordinate (at least 1), the scale of the gap and correction tests
  double residual_reference(double fe_norm, double fint_norm, double inertia_norm) const;
  SolveInfo solve_static_ramp(int steps);  // solve_static without its retry
  // Static load step from (fe0, pv0) to (fe1, pv1); on Newton failure retried as two halves, `depth` times.
  SolveInfo static_step(const std::vector<double> &fe0, const std::vector<double> &pv0, const std::vector<double> &fe1,
                        const std::vector<double> &pv1, int depth);
  void update(const std::vector<double> &dx);
  std::string linear_solve(const std::vector<double> &rhs, std::vector<double> &dx);
  // What the direct solver reports after a factorisation: MUMPS's null pivots (INFOG(28), ICNTL(24) = 1) and its
  // error code (INFOG(1) < 0, with INFOG(2)) when the analysis or factorisation failed.
  struct FactorStatus {
    bool mumps = false;
    PetscInt null_pivots = 0, infog1 = 0, infog2 = 0;
  };
  // The checks after a KSP solve of both drivers: KSP reason, MUMPS null pivots and errors, true relative residual;
  // and the message of a failed check (empty: the solve is fine).
  static PetscErrorCode linear_solve_measures(KSP ksp, Vec b, Vec x, KSPConvergedReason *reason, double *relres,
                                              FactorStatus *factor);
  static std::string linear_solve_failure(KSPConvergedReason reason, double relres, const FactorStatus &factor,
                                          bool finite);
  // The PETSc drivers' KSP post-solve hook: runs the checks on the solve just made; the first failure's message
  // is kept in *failure (for the driver's next convergence test), the KSP reason's name in *ksp_reason.
  static PetscErrorCode record_linear_solve(KSP ksp, Vec b, Vec x, std::string *failure, std::string *ksp_reason);
  PetscErrorCode petsc_solve(const std::vector<double> &rhs, std::vector<double> &dx, KSPConvergedReason *reason,
                             double *relres, FactorStatus *factor);
  void check_comm_consistency(double v) const;

  Problem problem_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  int N_ = 0, ndof_ = 0;
  int node_begin_ = 0, node_end_ = 0;  // owned node (block) rows
  int elem_begin_ = 0, elem_end_ = 0;  // elements assembled by this rank
  std::vector<Vec3> X_, u_;  // reference positions, displacements (kept apart: no round-off in X + u - X)
  std::vector<Mat3> R_;
  std::vector<Vec3> theta_;  // linear mode: additive rotation vectors
  std::vector<CorotationalQuad> elems_;
  // constraints
  std::vector<char> kind_;      // 0 free, 1 prescribed, 2 slave
  std::vector<int> master_;     // slave dof -> master dof
  std::vector<std::vector<int>> slaves_of_;  // master dof -> its slaves
  std::vector<double> pres_base_, pres_applied_;
  std::vector<char> pres_absolute_;  // set by set_prescribed: not scaled by the load factor
  // loads
  std::vector<double> load_base_, partner_, fext_applied_;
  std::vector<double> spring_k_, spring_u0_;  // interface springs, 6 per node (rotations unused)
  std::vector<double> support_k_, support_a_;  // support springs (problem.springs) on their free dofs, anchors
  std::vector<int> sprung_dofs_;  // the dofs with support_k_ != 0, ascending
  double lambda_ = 1;
  // dynamics
  std::vector<double> mass_, v_, a_, fint_prev_, fext_prev_;
  double time_ = 0;
  bool dyn_started_ = false;
  std::vector<double> reaction_full_;  // f_int + inertia - f_ext at the last converged state
  // PETSc objects
  Mat A_ = nullptr;
  Vec b_ = nullptr, x_sol_ = nullptr, x_all_ = nullptr;
  VecScatter scatter_ = nullptr;
  KSP ksp_ = nullptr;
  bool matrix_valid_ = false;  // linear mode: the assembled operator can be reused
  double matrix_cm_ = -1, matrix_ck_ = -1;
  int tangent_age_ = 0;  // modified Newton: iterations since the factorised tangent was formed
  int tangent_reuse_ = 0;  // modified Newton: problem.analysis.tangent_reuse or -shell_tangent_reuse
  bool tangent_persists_ = false;  // -shell_tangent_reuse_persists: keep the tangent when the interface springs change
  double tangent_refresh_ = 0.25;  // -shell_tangent_refresh_ratio: new tangent if the residual falls by less
  // -shell_tangent_spring_refresh (default: on with tangent_persists_): a refresh after the interface springs
  // changed first re-uses the element tangents of the last full one (A_struct_, formed with struct_ck_, struct_cm_)
  // with the new springs. In a coupled run the springs change at every exchange (contacts open and close) and are
  // the stiffest part of the operator, while the plates' own tangent changes little between exchanges; a refresh
  // with clean springs that still converges slowly forms new element tangents.
  bool spring_refresh_ = false;
  Mat A_struct_ = nullptr;
  bool struct_valid_ = false;
  double struct_ck_ = -1, struct_cm_ = -1;
  bool springs_changed_ = false;  // the interface springs changed since the operator was last formed
  bool predictor_ = false;  // -shell_predictor: predict() starts the next static solve from the extrapolated state
  bool have_conv_ = false, have_inc_ = false, predicted_ = false;
  std::vector<Vec3> conv_u_, conv_th_, inc_u_, inc_w_;  // state after the last static solve, its increment
  std::vector<Mat3> conv_R_;
  // -shell_nonlinear snes: the SNES, its residual and unknown, and what its callbacks share (snes_driver.cpp)
  struct SnesContext;
  friend struct SnesCallbacks;
  bool use_snes_ = false;
  SNES snes_ = nullptr;
  Vec snes_f_ = nullptr, snes_x_ = nullptr;
  std::unique_ptr<SnesContext> snes_ctx_;
  // -shell_dynamic ts: the TS (TSALPHA2), its unknown (the step's increment), velocity and residual, and what its
  // callbacks share (ts_driver.cpp)
  struct TsContext;
  friend struct TsCallbacks;
  bool use_ts_ = false;
  TS ts_ = nullptr;
  Vec ts_x_ = nullptr, ts_v_ = nullptr, ts_f_ = nullptr;
  std::unique_ptr<TsContext> ts_ctx_;
  bool verbose_ = false;
  double row_scale_ = 1;  // diagonal of the constraint rows (mean element stiffness diagonal)
  // MUMPS null-pivot threshold CNTL(3), relative to the norm of MUMPS's scaled matrix (mumps_checks.cpp)
  double null_pivot_cntl3_ = 0;
};

}  // namespace shellfe
