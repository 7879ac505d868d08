// shellfe::Solver, set-up and accessors: the mesh split over the ranks, the PETSc objects and options, and what
// callers read of the state. The rest of the class is in constraints.cpp, loads.cpp, assembly.cpp,
// linear_solver.cpp, nonlinear_driver.cpp, snes_driver.cpp, dynamic_driver.cpp, ts_driver.cpp and state_io.cpp
// (solver_detail.h: what they share).
#include <algorithm>
#include <cmath>
#include <set>

#include "solver_detail.h"

namespace shellfe {

namespace detail {
PetscLogEvent ev_force = 0, ev_tangent = 0, ev_spring_refresh = 0;
}  // namespace detail

namespace {
// Sets an option under the prefix only if the user gave none of the related ones, so that the default
// (direct solve with MUMPS) never overrides an explicit choice.
PetscErrorCode default_solver_options() {
  PetscBool has_ksp, has_pc, has_type, has_null;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, "shell_", "-ksp_type", &has_ksp));
  PetscCall(PetscOptionsHasName(NULL, "shell_", "-pc_type", &has_pc));
  PetscCall(PetscOptionsHasName(NULL, "shell_", "-pc_factor_mat_solver_type", &has_type));
  PetscCall(PetscOptionsHasName(NULL, "shell_", "-mat_mumps_icntl_24", &has_null));
  if (!has_ksp && !has_pc && !has_type) {
    PetscCall(PetscOptionsSetValue(NULL, "-shell_ksp_type", "preonly"));
    PetscCall(PetscOptionsSetValue(NULL, "-shell_pc_type", "lu"));
    PetscCall(PetscOptionsSetValue(NULL, "-shell_pc_factor_mat_solver_type", "mumps"));
  }
  // MUMPS null-pivot detection: a stiffness without enough supports is reported instead of solved with a
  // meaningless huge answer.
  if (!has_null) PetscCall(PetscOptionsSetValue(NULL, "-shell_mat_mumps_icntl_24", "1"));
  PetscFunctionReturn(0);
}

PetscErrorCode register_events() {
  PetscFunctionBeginUser;
  if (!detail::ev_force) {
    PetscCall(PetscLogEventRegister("ShellIntForce", KSP_CLASSID, &detail::ev_force));
    PetscCall(PetscLogEventRegister("ShellTangent", KSP_CLASSID, &detail::ev_tangent));
    PetscCall(PetscLogEventRegister("ShellSpringRefresh", KSP_CLASSID, &detail::ev_spring_refresh));
  }
  PetscFunctionReturn(0);
}
}  // namespace

using detail::petsc_check;

Solver::Solver(const Problem &problem, MPI_Comm comm) : problem_(problem), comm_(comm) {
  problem_.validate();
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  X_ = problem_.mesh.nodes;
  N_ = (int)X_.size();
  ndof_ = 6 * N_;
  u_.assign(N_, Vec3::Zero());
  R_.assign(N_, Mat3::Identity());
  theta_.assign(N_, Vec3::Zero());
  // contiguous node rows and element ranges per rank
  auto split = [&](int n, int r, int &b, int &e) {
    const int q = n / size_, m = n % size_;
    b = r * q + std::min(r, m);
    e = b + q + (r < m ? 1 : 0);
  };
  split(N_, rank_, node_begin_, node_end_);
  split((int)problem_.mesh.quads.size(), rank_, elem_begin_, elem_end_);
  elems_.reserve(problem_.mesh.quads.size());
  for (size_t e = 0; e < problem_.mesh.quads.size(); ++e) {
    const auto &q = problem_.mesh.quads[e];
    std::array<Vec3, 4> X0 = {X_[q[0]], X_[q[1]], X_[q[2]], X_[q[3]]};
    try {
      elems_.emplace_back(X0, problem_.section);
    } catch (const std::exception &ex) {
      throw Error("element " + std::to_string(e) + ": " + ex.what());
    }
  }
  setup_constraints();
  setup_loads();
  // mean diagonal entry of the element stiffnesses: the scale of the constraint rows
  double dsum = 0;
  for (const auto &e : elems_) dsum += e.linear_stiffness().diagonal().cwiseAbs().sum();
  row_scale_ = elems_.empty() ? 1.0 : dsum / (24.0 * elems_.size());
  // the null-pivot threshold scales with the bending-to-membrane ratio (t / h)^2 of the coarsest element
  double h_max = 0;
  for (const auto &q : problem_.mesh.quads)
    for (int a = 0; a < 4; ++a) h_max = std::max(h_max, (X_[q[(a + 1) % 4]] - X_[q[a]]).norm());
  null_pivot_cntl3_ = detail::mumps_null_pivot_threshold(problem_.section.thickness, h_max);
  v_.assign(ndof_, 0.0);
  a_.assign(ndof_, 0.0);
  reaction_full_.assign(ndof_, 0.0);
  setup_petsc();
}

Solver::~Solver() {
  // destructors must not throw; errors here are ignored on purpose
  if (ts_) (void)TSDestroy(&ts_);
  if (ts_x_) (void)VecDestroy(&ts_x_);
  if (ts_v_) (void)VecDestroy(&ts_v_);
  if (ts_f_) (void)VecDestroy(&ts_f_);
  if (snes_) (void)SNESDestroy(&snes_);
  if (snes_ctx_ && snes_ctx_->x_eval) (void)VecDestroy(&snes_ctx_->x_eval);
  if (snes_f_) (void)VecDestroy(&snes_f_);
  if (snes_x_) (void)VecDestroy(&snes_x_);
  if (ksp_) (void)KSPDestroy(&ksp_);
  if (A_) (void)MatDestroy(&A_);
  if (A_struct_) (void)MatDestroy(&A_struct_);
  if (b_) (void)VecDestroy(&b_);
  if (x_sol_) (void)VecDestroy(&x_sol_);
  if (x_all_) (void)VecDestroy(&x_all_);
  if (scatter_) (void)VecScatterDestroy(&scatter_);
}

void Solver::setup_petsc() {
  const int nloc = node_end_ - node_begin_;
  // block (node) sparsity: element neighbours; master rows also get their slaves' neighbours; slave rows their master
  std::vector<std::set<int>> adj(N_);
  for (const auto &q : problem_.mesh.quads)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) adj[q[a]].insert(q[b]);
  std::vector<std::set<int>> rows(N_);
  for (int n = 0; n < N_; ++n) rows[n] = adj[n], rows[n].insert(n);
  for (int d = 0; d < ndof_; ++d)
    if (kind_[d] == 2) {
      const int sn = d / 6, mn = master_[d] / 6;
      rows[mn].insert(adj[sn].begin(), adj[sn].end());
      rows[mn].insert(sn);
      rows[sn].insert(mn);
    }
  std::vector<PetscInt> dnnz(nloc), onnz(nloc);
  for (int n = node_begin_; n < node_end_; ++n) {
    int d = 0, o = 0;
    for (int c : rows[n]) (c >= node_begin_ && c < node_end_) ? ++d : ++o;
    dnnz[n - node_begin_] = d;
    onnz[n - node_begin_] = o;
  }
  auto setup = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(default_solver_options());
    PetscCall(MatCreate(comm_, &A_));
    PetscCall(MatSetSizes(A_, 6 * nloc, 6 * nloc, ndof_, ndof_));
    PetscCall(MatSetBlockSize(A_, 6));
    PetscCall(MatSetType(A_, MATAIJ));
    PetscCall(MatSetOptionsPrefix(A_, "shell_"));
    PetscCall(MatSetFromOptions(A_));
    PetscCall(MatXAIJSetPreallocation(A_, 6, dnnz.data(), onnz.data(), NULL, NULL));
    PetscCall(MatSetOption(A_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
    {
      // rigid-body modes (3 translations, 3 rotations about the origin) as near null space, for multigrid PCs
      Vec modes[6];
      for (int k = 0; k < 6; ++k) {
        PetscScalar *a;
        PetscCall(MatCreateVecs(A_, &modes[k], NULL));
        PetscCall(VecGetArray(modes[k], &a));
        for (int n = node_begin_; n < node_end_; ++n) {
          PetscScalar *v = a + 6 * (n - node_begin_);
          for (int c = 0; c < 6; ++c) v[c] = 0;
          if (k < 3) {
            v[k] = 1;
          } else {
            const Vec3 w = Vec3::Unit(k - 3), t = w.cross(X_[n]);
            for (int c = 0; c < 3; ++c) v[c] = t(c);
            v[k] = 1;
          }
        }
        PetscCall(VecRestoreArray(modes[k], &a));
      }
      PetscCall(VecNormalize(modes[0], NULL));  // orthonormalise (Gram-Schmidt), as MatNullSpaceCreate wants
      for (int k = 1; k < 6; ++k) {
        PetscScalar dots[6];
        PetscCall(VecMDot(modes[k], k, modes, dots));
        for (int j = 0; j < k; ++j) dots[j] = -dots[j];
        PetscCall(VecMAXPY(modes[k], k, dots, modes));
        PetscCall(VecNormalize(modes[k], NULL));
      }
      MatNullSpace nsp;
      PetscCall(MatNullSpaceCreate(comm_, PETSC_FALSE, 6, modes, &nsp));
      PetscCall(MatSetNearNullSpace(A_, nsp));
      PetscCall(MatNullSpaceDestroy(&nsp));
      for (int k = 0; k < 6; ++k) PetscCall(VecDestroy(&modes[k]));
    }
    PetscCall(MatCreateVecs(A_, &x_sol_, &b_));
    PetscCall(VecScatterCreateToAll(x_sol_, &scatter_, &x_all_));
    PetscCall(KSPCreate(comm_, &ksp_));
    PetscCall(KSPSetOptionsPrefix(ksp_, "shell_"));
    PetscCall(KSPSetFromOptions(ksp_));
    detail::check_mumps_ordering(ksp_);
    PetscBool monitor = PETSC_FALSE;
    PetscCall(PetscOptionsHasName(NULL, "shell_", "-monitor", &monitor));
    verbose_ = monitor;
    PetscCall(register_events());
    // modified Newton (doc/shellfe.md, Options): the input's tangent_reuse unless -shell_tangent_reuse is given;
    // the factorised tangent survives changed interface springs (a new contact stiffness each exchange) by default
    // when modified Newton is on
    PetscInt reuse = problem_.analysis.tangent_reuse;
    PetscCall(PetscOptionsGetInt(NULL, "shell_", "-tangent_reuse", &reuse, NULL));
    if (reuse < 0) throw Error("-shell_tangent_reuse must be >= 0");
    tangent_reuse_ = (int)reuse;
    PetscBool persists = tangent_reuse_ > 0 ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsGetBool(NULL, "shell_", "-tangent_reuse_persists", &persists, NULL));
    tangent_persists_ = persists;
    PetscReal ratio = tangent_refresh_;
    PetscCall(PetscOptionsGetReal(NULL, "shell_", "-tangent_refresh_ratio", &ratio, NULL));
    if (!(ratio > 0 && ratio <= 1)) throw Error("-shell_tangent_refresh_ratio must be in (0, 1]");
    tangent_refresh_ = ratio;
    PetscBool spring_refresh = tangent_persists_ ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsGetBool(NULL, "shell_", "-tangent_spring_refresh", &spring_refresh, NULL));
    spring_refresh_ = spring_refresh && problem_.analysis.nonlinear && tangent_reuse_ > 0;
    PetscBool predictor = tangent_reuse_ > 0 ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsGetBool(NULL, "shell_", "-predictor", &predictor, NULL));
    predictor_ = predictor;
    // -shell_OPTION: the hand-written driver (value native, the default) or PETSc's (value petsc); true for PETSc's
    const auto petsc_driver = [](const char *option, const std::string &native, const std::string &petsc,
                                 const char *unknown) {
      char value[32] = {0};
      native.copy(value, sizeof value - 1);
      petsc_check(PetscOptionsGetString(NULL, "shell_", (std::string("-") + option).c_str(), value, sizeof value, NULL),
                  option);
      const std::string v = value;
      if (v != native && v != petsc) throw Error(std::string("-shell_") + option + " " + v + ": " + unknown);
      return v == petsc;
    };
    // the static driver: the hand-written Newton (default) or PETSc's SNES (snes_driver.cpp)
    use_snes_ = petsc_driver("nonlinear", "newton", "snes",
                             "unknown static driver; allowed: newton (the hand-written Newton, default) or snes "
                             "(PETSc SNES, options -shell_snes_...)");
    if (use_snes_) PetscCall(setup_snes());
    // the dynamic driver: the hand-written generalized-alpha Newton (default) or PETSc's TS TSALPHA2 (ts_driver.cpp)
    use_ts_ = petsc_driver("dynamic", "native", "ts",
                           "unknown dynamic driver; allowed: native (the hand-written generalized-alpha step, "
                           "default) or ts (PETSc TS of type alpha2, options -shell_ts_...)");
    if (use_ts_) PetscCall(setup_ts());
    PetscFunctionReturn(0);
  };
  petsc_check(setup(), "solver setup");
}

double Solver::dof_value(int d) const {
  const int n = d / 6, c = d % 6;
  if (c < 3) return u_[n](c);
  if (!problem_.analysis.nonlinear) return theta_[n](c - 3);
  return rotation_log(R_[n])(c - 3);
}

std::vector<Vec3> Solver::displacements() const {
  std::vector<Vec3> u(N_);
  for (int n = 0; n < N_; ++n) u[n] = u_[n];
  return u;
}

std::vector<Vec3> Solver::positions() const {
  std::vector<Vec3> x(N_);
  for (int n = 0; n < N_; ++n) x[n] = X_[n] + u_[n];
  return x;
}

std::vector<Vec3> Solver::velocities() const {
  std::vector<Vec3> v(N_);
  for (int n = 0; n < N_; ++n) v[n] = Vec3(v_[6 * n], v_[6 * n + 1], v_[6 * n + 2]);
  return v;
}

std::vector<Vec3> Solver::rotation_vectors() const {
  std::vector<Vec3> r(N_);
  for (int n = 0; n < N_; ++n) r[n] = problem_.analysis.nonlinear ? rotation_log(R_[n]) : theta_[n];
  return r;
}

Vec6 Solver::reaction(const std::string &set) const {
  Vec6 s = Vec6::Zero();
  for (int n : problem_.mesh.node_set(set))
    for (int c = 0; c < 6; ++c) s(c) += reaction_full_[6 * n + c];
  return s;
}

std::vector<double> Solver::internal_force() const {
  std::vector<double> f;
  const_cast<Solver *>(this)->internal(f, false, 1, 0);
  return f;
}

std::vector<Resultants> Solver::element_resultants() const {
  std::vector<Resultants> out(elems_.size());
  for (size_t e = 0; e < elems_.size(); ++e) {
    Vec24 d;
    if (problem_.analysis.nonlinear) {
      std::array<Vec3, 4> x;
      std::array<Mat3, 4> R;
      element_state((int)e, x, R);
      d = elems_[e].deformation(x, R);
    } else {
      d = elems_[e].to_initial_local(element_linear_dofs((int)e));
    }
    out[e] = elems_[e].local().resultants(d);
  }
  return out;
}

std::vector<Mat3> Solver::element_frames() const {
  std::vector<Mat3> out(elems_.size());
  for (size_t e = 0; e < elems_.size(); ++e) {
    const auto &q = problem_.mesh.quads[e];
    if (!problem_.analysis.nonlinear) {
      out[e] = elems_[e].initial_frame().T;  // linear: resultants refer to the initial configuration
      continue;
    }
    out[e] = element_frame({X_[q[0]] + u_[q[0]], X_[q[1]] + u_[q[1]], X_[q[2]] + u_[q[2]], X_[q[3]] + u_[q[3]]}).T;
  }
  return out;
}

void Solver::apply_rigid_motion(const Mat3 &Q, const Vec3 &o, const Vec3 &t) {
  have_conv_ = have_inc_ = predicted_ = false;
  struct_valid_ = false;  // the kept element tangents belong to the unrotated mesh
  for (int n = 0; n < N_; ++n) {
    u_[n] = Q * (X_[n] + u_[n] - o) + o + t - X_[n];
    R_[n] = Q * R_[n];
  }
}

double Solver::total_mass() const {
  double m = 0;
  for (int n = 0; n < N_; ++n) m += mass_[6 * n];
  return m;
}

double Solver::kinetic_energy() const {
  double k = 0;
  for (int d = 0; d < ndof_; ++d) k += 0.5 * mass_[d] * v_[d] * v_[d];
  return k;
}

}  // namespace shellfe
