#include "shellfe/solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace shellfe {

namespace {
// Turns a PETSc error code into a shellfe::Error at the boundary between PETSc-style and C++ code.
void petsc_check(PetscErrorCode ierr, const char *what) {
  if (ierr) throw Error(std::string("PETSc call failed in ") + what + " (error code " + std::to_string((int)ierr) + ")");
}

double norm2(const std::vector<double> &v) {
  double s = 0;
  for (double a : v) s += a * a;
  return std::sqrt(s);
}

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

// Events for -log_view (bench/fe_exchange): the element loop for the internal force alone and for the tangent with
// its assembly; the factorisation and the solves are PETSc's own events (MatLUFactorNum, MatSolve).
PetscLogEvent ev_force = 0, ev_tangent = 0;
PetscErrorCode register_events() {
  PetscFunctionBeginUser;
  if (!ev_force) {
    PetscCall(PetscLogEventRegister("ShellIntForce", KSP_CLASSID, &ev_force));
    PetscCall(PetscLogEventRegister("ShellTangent", KSP_CLASSID, &ev_tangent));
  }
  PetscFunctionReturn(0);
}
}  // namespace

// Generalized-alpha coefficients and the start-of-step state (Chung & Hulbert 1993, J. Appl. Mech. 60:371).
struct Solver::Dynamic {
  double dt, am, af, beta, gamma;
  const std::vector<double> *v0, *a0, *fint0, *fe0;
};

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
  v_.assign(ndof_, 0.0);
  a_.assign(ndof_, 0.0);
  reaction_full_.assign(ndof_, 0.0);
  setup_petsc();
}

Solver::~Solver() {
  // destructors must not throw; errors here are ignored on purpose
  if (ksp_) (void)KSPDestroy(&ksp_);
  if (A_) (void)MatDestroy(&A_);
  if (b_) (void)VecDestroy(&b_);
  if (x_sol_) (void)VecDestroy(&x_sol_);
  if (x_all_) (void)VecDestroy(&x_all_);
  if (scatter_) (void)VecScatterDestroy(&scatter_);
}

void Solver::setup_constraints() {
  kind_.assign(ndof_, 0);
  master_.assign(ndof_, -1);
  slaves_of_.assign(ndof_, {});
  pres_base_.assign(ndof_, 0.0);
  pres_applied_.assign(ndof_, 0.0);
  pres_absolute_.assign(ndof_, 0);
  const Mesh &m = problem_.mesh;
  for (const auto &p : problem_.prescribed)
    for (int n : m.node_set(p.set)) {
      kind_[6 * n + p.dof] = 1;
      pres_base_[6 * n + p.dof] = p.value;
    }
  for (const auto &t : problem_.ties) {
    const auto &a = m.node_set(t.master), &b = m.node_set(t.slave);
    for (size_t k = 0; k < a.size(); ++k)
      for (int c : t.dofs) {
        int md = 6 * a[k] + c, sd = 6 * b[k] + c;
        if (md == sd) continue;
        while (kind_[md] == 2) md = master_[md];  // chains of ties end at one master
        if (kind_[sd] == 1)
          throw Error("tie " + t.master + " " + t.slave + ": dof " + dof_name(c) + " of slave node " + std::to_string(b[k]) +
                      " is also prescribed (prescribe the master instead)");
        if (kind_[sd] == 2) {
          if (master_[sd] == md) continue;
          throw Error("tie " + t.master + " " + t.slave + ": slave node " + std::to_string(b[k]) + " dof " + dof_name(c) +
                      " is already tied to another node");
        }
        if (md == sd) continue;
        kind_[sd] = 2;
        master_[sd] = md;
      }
  }
  // rigid support springs: the set moves as one body in the spring's dof (its nodes follow the set's first node)
  for (const SupportSpring &sp : problem_.springs) {
    if (!sp.rigid) continue;
    const auto &ids = m.node_set(sp.set);
    int md = 6 * ids[0] + sp.dof;
    while (kind_[md] == 2) md = master_[md];
    for (size_t k = 1; k < ids.size(); ++k) {
      const int sd = 6 * ids[k] + sp.dof;
      int root = sd;
      while (kind_[root] == 2) root = master_[root];
      if (root == md) continue;  // already moves with the first node (e.g. through a tie)
      if (kind_[sd] != 0)
        throw Error("spring " + sp.set + " " + dof_name(sp.dof) + " rigid: node " + std::to_string(ids[k]) +
                    " is already prescribed or tied to another node in that dof");
      kind_[sd] = 2;
      master_[sd] = md;
    }
  }
  for (int d = 0; d < ndof_; ++d)
    if (kind_[d] == 2) {
      // resolve a master that became a slave later
      int md = master_[d];
      while (kind_[md] == 2) md = master_[md];
      master_[d] = md;
      slaves_of_[md].push_back(d);
    }
  support_k_.assign(ndof_, 0.0);
  support_a_.assign(ndof_, 0.0);
  for (const SupportSpring &sp : problem_.springs) {
    const auto &ids = m.node_set(sp.set);
    for (size_t k = 0; k < (sp.rigid ? 1 : ids.size()); ++k) {
      int d = 6 * ids[k] + sp.dof;
      if (sp.rigid)
        while (kind_[d] == 2) d = master_[d];
      if (kind_[d] != 0)
        throw Error("spring " + sp.set + " " + dof_name(sp.dof) + ": node " + std::to_string(ids[k]) +
                    " is prescribed or tied in that dof (a spring needs a free dof)");
      support_k_[d] += sp.k;
      support_a_[d] = sp.anchor;
    }
  }
}

void Solver::set_spring_anchor(const std::string &set, int dof, double value) {
  const SupportSpring *sp = problem_.spring_on(set, dof);
  if (!sp) throw Error("set_spring_anchor: node set '" + set + "' has no support spring in " + dof_name(dof));
  if (!std::isfinite(value)) throw Error("set_spring_anchor: anchor must be finite");
  const auto &ids = problem_.mesh.node_set(set);
  for (size_t k = 0; k < (sp->rigid ? 1 : ids.size()); ++k) {
    int d = 6 * ids[k] + dof;
    if (sp->rigid)
      while (kind_[d] == 2) d = master_[d];
    support_a_[d] = value;
  }
}

double Solver::support_force(int d) const {
  return support_k_.empty() || support_k_[d] == 0 ? 0.0 : support_k_[d] * (dof_value(d) - support_a_[d]);
}

void Solver::setup_loads() {
  load_base_.assign(ndof_, 0.0);
  partner_.assign(ndof_, 0.0);
  fext_applied_.assign(ndof_, 0.0);
  mass_.assign(ndof_, 0.0);
  const Mesh &m = problem_.mesh;
  for (const auto &l : problem_.loads) {
    const auto &ids = m.node_set(l.set);
    const double s = l.total ? 1.0 / ids.size() : 1.0;
    for (int n : ids)
      for (int c = 0; c < 6; ++c) load_base_[6 * n + c] += s * l.value(c);
  }
  for (const auto &sl : problem_.surface_loads)
    for (int e : m.element_set(sl.set)) {
      const double A = elems_[e].local().area();
      const Vec3 n = elems_[e].initial_frame().T.row(2).transpose();
      const Vec3 f = (sl.pressure ? Vec3(-sl.p * n) : Vec3(sl.q)) * (A / 4);
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 3; ++c) load_base_[6 * m.quads[e][a] + c] += f(c);
    }
  // lumped masses: rho t A / 4 per node; rotary inertia rho t^3/12 A/4 about every axis (plate section)
  const double t = problem_.section.thickness, rho = problem_.density;
  for (size_t e = 0; e < m.quads.size(); ++e) {
    const double A = elems_[e].local().area();
    for (int a = 0; a < 4; ++a) {
      const int n = m.quads[e][a];
      for (int c = 0; c < 3; ++c) {
        mass_[6 * n + c] += rho * t * A / 4;
        mass_[6 * n + 3 + c] += rho * t * t * t / 12 * A / 4;
      }
    }
  }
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
    PetscBool predictor = tangent_reuse_ > 0 ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsGetBool(NULL, "shell_", "-predictor", &predictor, NULL));
    predictor_ = predictor;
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

void Solver::set_external_forces(const std::vector<double> &f, int per_node) {
  if (per_node != 3 && per_node != 6) throw Error("set_external_forces: per_node must be 3 or 6");
  if ((int)f.size() != per_node * N_)
    throw Error("set_external_forces: vector has " + std::to_string(f.size()) + " entries, expected " +
                std::to_string(per_node * N_));
  std::fill(partner_.begin(), partner_.end(), 0.0);
  for (int n = 0; n < N_; ++n)
    for (int c = 0; c < per_node; ++c) partner_[6 * n + c] = f[per_node * n + c];
}

void Solver::set_prescribed(const std::string &set, int dof, double value) {
  if (dof < 0 || dof > 5) throw Error("set_prescribed: dof must be 0..5");
  for (int n : problem_.mesh.node_set(set)) {
    if (kind_[6 * n + dof] != 1)
      throw Error("set_prescribed: node set '" + set + "' has no prescribed " + dof_name(dof) + " in the problem");
    pres_base_[6 * n + dof] = value;
    pres_absolute_[6 * n + dof] = 1;
  }
}

void Solver::set_interface_springs(const std::vector<double> &k, const std::vector<double> &u0) {
  // Modified Newton may keep a tangent formed with the previous springs (-shell_tangent_reuse_persists): the
  // residual has the new ones, the iteration converges to the same state, the tangent is refreshed if it slows.
  const bool keep_tangent = problem_.analysis.nonlinear && tangent_reuse_ > 0 && tangent_persists_;
  if (k.empty() && u0.empty()) {
    spring_k_.clear();
    spring_u0_.clear();
    if (!keep_tangent) matrix_valid_ = false;
    return;
  }
  if ((int)k.size() != 3 * N_ || (int)u0.size() != 3 * N_)
    throw Error("set_interface_springs: k and u0 need 3 entries per node (" + std::to_string(3 * N_) + "), got " +
                std::to_string(k.size()) + " and " + std::to_string(u0.size()));
  spring_k_.assign(ndof_, 0.0);
  spring_u0_.assign(ndof_, 0.0);
  for (int n = 0; n < N_; ++n)
    for (int c = 0; c < 3; ++c) {
      if (!(k[3 * n + c] >= 0)) throw Error("set_interface_springs: stiffness must be >= 0");
      spring_k_[6 * n + c] = k[3 * n + c];
      spring_u0_[6 * n + c] = u0[3 * n + c];
    }
  if (!keep_tangent) matrix_valid_ = false;
}

void Solver::set_load_factor(double lambda) {
  if (!std::isfinite(lambda)) throw Error("set_load_factor: factor must be finite");
  lambda_ = lambda;
}

// Internal forces of the current state (replicated on all ranks) and, if asked, the operator
// c_stiff * K_tangent + c_mass * M assembled in parallel with constraint rows.
void Solver::internal(std::vector<double> &f, bool matrix, double c_stiff, double c_mass) {
  const bool nl = problem_.analysis.nonlinear;
  std::vector<double> floc(ndof_, 0.0);
  const bool reuse = matrix && !nl && matrix_valid_ && matrix_ck_ == c_stiff && matrix_cm_ == c_mass;
  const bool assemble = matrix && !reuse;
  const PetscLogEvent ev = assemble ? ev_tangent : ev_force;
  petsc_check(PetscLogEventBegin(ev, 0, 0, 0, 0), "PetscLogEventBegin");
  if (assemble) petsc_check(MatZeroEntries(A_), "MatZeroEntries");
  std::vector<PetscInt> rows(24), cols(24);
  Eigen::Matrix<double, 24, 24, Eigen::RowMajor> Kr;
  for (int e = elem_begin_; e < elem_end_; ++e) {
    const auto &q = problem_.mesh.quads[e];
    Vec24 fe;
    Mat24 Ke;
    if (nl) {
      std::array<Vec3, 4> x = {u_[q[0]], u_[q[1]], u_[q[2]], u_[q[3]]};
      std::array<Mat3, 4> R = {R_[q[0]], R_[q[1]], R_[q[2]], R_[q[3]]};
      if (assemble)
        Ke = elems_[e].tangent(x, R, &fe);
      else
        fe = elems_[e].internal_force(x, R);
    } else {
      Vec24 d;
      for (int a = 0; a < 4; ++a) {
        d.segment<3>(6 * a) = u_[q[a]];
        d.segment<3>(6 * a + 3) = theta_[q[a]];
      }
      Ke = elems_[e].linear_stiffness();
      fe = Ke * d;
    }
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 6; ++c) floc[6 * q[a] + c] += fe(6 * a + c);
    if (assemble) {
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 6; ++c) {
          const int d = 6 * q[a] + c;
          cols[6 * a + c] = d;
          // slave rows go to the master's equation; rows of prescribed dofs (and of slaves of a prescribed
          // master) are replaced by the constraint: -1 drops them
          rows[6 * a + c] = kind_[d] == 0 ? d : (kind_[d] == 2 && kind_[master_[d]] == 0 ? master_[d] : -1);
        }
      Kr = c_stiff * Ke;
      petsc_check(MatSetValues(A_, 24, rows.data(), 24, cols.data(), Kr.data(), ADD_VALUES), "MatSetValues");
    }
  }
  f.assign(ndof_, 0.0);
  MPI_Allreduce(floc.data(), f.data(), ndof_, MPI_DOUBLE, MPI_SUM, comm_);
  if (!spring_k_.empty())  // interface springs, on the replicated vector (same on every rank)
    for (int n = 0; n < N_; ++n)
      for (int c = 0; c < 3; ++c) f[6 * n + c] += spring_k_[6 * n + c] * (u_[n](c) - spring_u0_[6 * n + c]);
  for (int d = 0; d < ndof_; ++d) f[d] += support_force(d);  // support springs (replicated, as the above)
  if (assemble) {
    auto finish = [&]() -> PetscErrorCode {
      PetscFunctionBeginUser;
      for (int d = 6 * node_begin_; d < 6 * node_end_; ++d) {
        // constraint rows scaled like the stiffness (better conditioned for iterative solvers)
        const PetscScalar one = row_scale_ * c_stiff, mone = -row_scale_ * c_stiff;
        const PetscInt row = d;
        if (kind_[d] == 1) {
          PetscCall(MatSetValues(A_, 1, &row, 1, &row, &one, ADD_VALUES));
        } else if (kind_[d] == 2) {
          const PetscInt m = master_[d];
          PetscCall(MatSetValues(A_, 1, &row, 1, &row, &one, ADD_VALUES));
          PetscCall(MatSetValues(A_, 1, &row, 1, &m, &mone, ADD_VALUES));
        }
      }
      // lumped mass: the slave's inertia goes with its equation into the master row
      if (c_mass != 0)
        for (int d = 6 * node_begin_; d < 6 * node_end_; ++d) {
          if (kind_[d] == 1 || mass_[d] == 0 || (kind_[d] == 2 && kind_[master_[d]] == 1)) continue;
          const PetscInt row = kind_[d] == 2 ? master_[d] : d, col = d;
          const PetscScalar v = c_mass * mass_[d];
          PetscCall(MatSetValues(A_, 1, &row, 1, &col, &v, ADD_VALUES));
        }
      if (!spring_k_.empty())
        for (int d = 6 * node_begin_; d < 6 * node_end_; ++d) {
          if (spring_k_[d] == 0 || kind_[d] == 1 || (kind_[d] == 2 && kind_[master_[d]] == 1)) continue;
          const PetscInt row = kind_[d] == 2 ? master_[d] : d, col = d;
          const PetscScalar v = c_stiff * spring_k_[d];
          PetscCall(MatSetValues(A_, 1, &row, 1, &col, &v, ADD_VALUES));
        }
      for (int d = 6 * node_begin_; d < 6 * node_end_; ++d)
        if (support_k_[d] != 0) {  // on free dofs only (setup_constraints)
          const PetscInt row = d;
          const PetscScalar v = c_stiff * support_k_[d];
          PetscCall(MatSetValues(A_, 1, &row, 1, &row, &v, ADD_VALUES));
        }
      PetscCall(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY));
      PetscCall(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY));
      PetscCall(KSPSetOperators(ksp_, A_, A_));
      PetscFunctionReturn(0);
    };
    petsc_check(finish(), "matrix assembly");
    matrix_valid_ = true;
    matrix_ck_ = c_stiff;
    matrix_cm_ = c_mass;
  }
  petsc_check(PetscLogEventEnd(ev, 0, 0, 0, 0), "PetscLogEventEnd");
}

PetscErrorCode Solver::petsc_solve(const std::vector<double> &rhs, std::vector<double> &dx, KSPConvergedReason *reason,
                                   double *relres, PetscInt *null_pivots) {
  PetscScalar *b;
  const PetscScalar *xa;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(b_, &b));
  for (int d = 6 * node_begin_; d < 6 * node_end_; ++d) b[d - 6 * node_begin_] = rhs[d];
  PetscCall(VecRestoreArray(b_, &b));
  PetscCall(KSPSolve(ksp_, b_, x_sol_));
  PetscCall(KSPGetConvergedReason(ksp_, reason));
  *null_pivots = 0;
  {
    PC pc;
    PetscBool is_lu, is_chol;
    PetscCall(KSPGetPC(ksp_, &pc));
    PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCLU, &is_lu));
    PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCCHOLESKY, &is_chol));
    if (is_lu || is_chol) {
      MatSolverType type;
      PetscCall(PCFactorGetMatSolverType(pc, &type));
      if (type && std::string(type) == MATSOLVERMUMPS) {
        Mat F;
        PetscCall(PCFactorGetMatrix(pc, &F));
        PetscCall(MatMumpsGetInfog(F, 28, null_pivots));  // INFOG(28): null pivots found (ICNTL(24) = 1)
      }
    }
  }
  // true relative residual of the linear system
  Vec r;
  PetscReal rn, bn;
  PetscCall(VecDuplicate(b_, &r));
  PetscCall(MatMult(A_, x_sol_, r));
  PetscCall(VecAXPY(r, -1.0, b_));
  PetscCall(VecNorm(r, NORM_2, &rn));
  PetscCall(VecNorm(b_, NORM_2, &bn));
  PetscCall(VecDestroy(&r));
  *relres = bn > 0 ? rn / bn : rn;
  PetscCall(VecScatterBegin(scatter_, x_sol_, x_all_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(scatter_, x_sol_, x_all_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArrayRead(x_all_, &xa));
  dx.assign(xa, xa + ndof_);
  PetscCall(VecRestoreArrayRead(x_all_, &xa));
  PetscFunctionReturn(0);
}

std::string Solver::linear_solve(const std::vector<double> &rhs, std::vector<double> &dx) {
  KSPConvergedReason reason;
  double relres = 0;
  PetscInt null_pivots = 0;
  petsc_check(petsc_solve(rhs, dx, &reason, &relres, &null_pivots), "linear solve");
  const std::string rs = KSPConvergedReasons[reason];
  if (null_pivots > 0)
    throw Error("singular stiffness: the direct solver found " + std::to_string((int)null_pivots) +
                " null pivot(s); the structure is not supported against all rigid-body motions (missing supports?)");
  if (reason < 0)
    throw Error("linear solver failed: KSP reason " + rs +
                (reason == KSP_DIVERGED_PC_FAILED ? " (factorization failed: singular system / missing supports?)" : ""));
  bool finite = true;
  for (double v : dx) finite = finite && std::isfinite(v);
  if (!finite || !(relres < 1e-6))
    throw Error("linear solve inaccurate (relative residual " + std::to_string(relres) + ", KSP reason " + rs +
                "): singular or ill-conditioned system (missing supports?) or a loose -shell_ksp_rtol");
  return rs;
}

void Solver::update(const std::vector<double> &dx) {
  const bool nl = problem_.analysis.nonlinear;
  for (int n = 0; n < N_; ++n) {
    const Vec3 du(dx[6 * n], dx[6 * n + 1], dx[6 * n + 2]);
    const Vec3 dw(dx[6 * n + 3], dx[6 * n + 4], dx[6 * n + 5]);
    u_[n] += du;
    if (nl)
      R_[n] = rotation_exp(dw) * R_[n];  // composition, not addition
    else
      theta_[n] += dw;
  }
}

SolveInfo Solver::newton(const std::vector<double> &fe, const std::vector<double> &pv, const Dynamic *dyn) {
  const Analysis &an = problem_.analysis;
  SolveInfo info;
  std::vector<double> fint, r(ndof_), rr(ndof_), dx, inc(ndof_, 0.0), inertia(ndof_, 0.0), a1(ndof_, 0.0);
  const double ck = dyn ? 1 - dyn->af : 1.0;
  const double cm = dyn ? (1 - dyn->am) / (dyn->beta * dyn->dt * dyn->dt) : 0.0;
  double scale_u = 0;  // size of the structure, for the prescribed-gap test
  for (const Vec3 &p : X_) scale_u = std::max(scale_u, p.cwiseAbs().maxCoeff());
  scale_u = std::max(scale_u, 1.0);
  // Second criterion, for loads so small that the residual reaches the round-off floor of the co-rotational
  // force (in-plane round-off ~1e-16 of the element size times the membrane stiffness): the last Newton correction
  // was negligible (< 1e-10 of the displacement scale) and the residual is small (< 1e-5).
  bool correction_negligible = false;
  double prev_residual = 0;
  // -shell_tangent_reuse_persists: a correction with a kept tangent that made the residual grow (e.g. new stiff
  // interface springs the old tangent lacks: an overshoot) is taken back, and the next one uses a new tangent
  bool stale_step = false, force_new = false;
  std::vector<Vec3> u_back, th_back;
  std::vector<Mat3> R_back;
  std::vector<double> inc_back;
  for (int it = 0;; ++it) {
    internal(fint, false, ck, cm);
    // effective residual r = f_ext_eff - ck f_int - inertia
    for (int d = 0; d < ndof_; ++d) {
      double fe_eff = fe[d];
      if (dyn) {
        fe_eff = (1 - dyn->af) * fe[d] + dyn->af * ((*dyn->fe0)[d] - (*dyn->fint0)[d]);
        a1[d] = (inc[d] - dyn->dt * (*dyn->v0)[d] - dyn->dt * dyn->dt * (0.5 - dyn->beta) * (*dyn->a0)[d]) /
                (dyn->beta * dyn->dt * dyn->dt);
        inertia[d] = mass_[d] * ((1 - dyn->am) * a1[d] + dyn->am * (*dyn->a0)[d]);
      }
      r[d] = fe_eff - ck * fint[d] - inertia[d];
    }
    double rn2 = 0, gap = 0;
    for (int d = 0; d < ndof_; ++d) {
      if (kind_[d] == 0) {
        rr[d] = r[d];
        for (int s : slaves_of_[d]) rr[d] += r[s];
        rn2 += rr[d] * rr[d];
      } else if (kind_[d] == 1) {
        rr[d] = pv[d] - dof_value(d);
        gap = std::max(gap, std::abs(rr[d]));
        rr[d] *= row_scale_ * ck;
      } else {
        rr[d] = dof_value(master_[d]) - dof_value(d);
        gap = std::max(gap, std::abs(rr[d]));
        rr[d] *= row_scale_ * ck;
      }
    }
    // the residual is relative to the forces present; with (almost) none (an unloaded start), relative to the force
    // of a displacement of 1e-12 of the structure's size, so that round-off does not read as "not converged"
    const double ref = std::max({norm2(fe), norm2(fint), norm2(inertia), 1e-12 * row_scale_ * scale_u, 1e-300});
    info.residual = std::sqrt(rn2) / ref;
    if (verbose_ && rank_ == 0)
      std::printf("shellfe:   newton %d  relative residual %.3e  constraint gap %.3e\n", it, info.residual, gap);
    if (!std::isfinite(info.residual))
      throw Error("Newton diverged: residual is not finite at iteration " + std::to_string(it));
    const bool converged =
        (info.residual <= an.tol || rn2 == 0 || (correction_negligible && info.residual <= 1e-5)) && gap <= 1e-12 * scale_u;
    if (converged) {
      // reactions: f_int + inertia - f_ext at the end of the step
      for (int d = 0; d < ndof_; ++d)
        reaction_full_[d] = fint[d] - support_force(d) + (dyn ? mass_[d] * a1[d] : 0.0) - fe[d];
      if (dyn) a_ = a1;
      info.iterations += it;
      return info;
    }
    if (it >= an.max_iter || info.residual > 1e12) {
      std::ostringstream s;
      s << "Newton did not converge: " << (it >= an.max_iter ? "max_iter " + std::to_string(an.max_iter) + " reached" : "residual blew up")
        << ", relative residual " << info.residual << " > tol " << an.tol
        << " (smaller load steps: analysis ... steps N, or a larger max_iter)";
      throw Error(s.str());
    }
    if (stale_step && tangent_persists_ && info.residual > prev_residual) {
      if (verbose_ && rank_ == 0) std::printf("shellfe:   correction with the kept tangent taken back\n");
      u_ = u_back, R_ = R_back, theta_ = th_back, inc = inc_back;
      stale_step = false, force_new = true, correction_negligible = false;
      continue;  // the residual of the restored state, then a new tangent
    }
    std::vector<double> ftmp;
    const double t0 = MPI_Wtime();
    // modified Newton (nonlinear, tangent_reuse > 0): keep the factorised tangent while it still converges well
    const bool keep = problem_.analysis.nonlinear && tangent_reuse_ > 0 && matrix_valid_ && tangent_age_ < tangent_reuse_ &&
                      matrix_ck_ == ck && matrix_cm_ == cm && (it == 0 || info.residual < tangent_refresh_ * prev_residual) &&
                      !force_new;
    stale_step = keep;
    force_new = false;
    if (keep) {
      ++tangent_age_;
      if (tangent_persists_) u_back = u_, R_back = R_, th_back = theta_, inc_back = inc;
    } else {
      internal(ftmp, true, ck, cm);  // tangent (linear mode: assembled once and reused)
      tangent_age_ = 0;
    }
    prev_residual = info.residual;
    const double t1 = MPI_Wtime();
    info.ksp_reason = linear_solve(rr, dx);
    if (verbose_ && rank_ == 0)
      std::printf("shellfe:   tangent + assembly %.3f s, linear solve %.3f s (%s)\n", t1 - t0, MPI_Wtime() - t1,
                  info.ksp_reason.c_str());
    update(dx);
    for (int d = 0; d < ndof_; ++d) inc[d] += dx[d];
    double dmax = 0, umax = 0;
    for (int n = 0; n < N_; ++n) {
      umax = std::max(umax, u_[n].cwiseAbs().maxCoeff());
      for (int c = 0; c < 3; ++c) dmax = std::max(dmax, std::abs(dx[6 * n + c]));
    }
    correction_negligible = it > 0 && dmax <= 1e-10 * std::max(umax, 1e-9 * scale_u);
  }
}

SolveInfo Solver::solve_static(int steps) {
  // Newton failing with what modified Newton carries over from the last solve (a kept tangent, the predictor's
  // start): the solve is redone from the last converged state with a new tangent and without them (as with
  // -shell_tangent_reuse_persists 0 -shell_predictor 0).
  const bool carried = predicted_ || (tangent_persists_ && tangent_reuse_ > 0 && problem_.analysis.nonlinear);
  const std::vector<Vec3> u0 = predicted_ ? conv_u_ : u_, th0 = predicted_ ? conv_th_ : theta_;
  const std::vector<Mat3> R0 = predicted_ ? conv_R_ : R_;
  predicted_ = false;
  try {
    return solve_static_ramp(steps);
  } catch (const Error &e) {
    if (!carried || std::string(e.what()).find("Newton") == std::string::npos) throw;
    if (verbose_ && rank_ == 0) std::printf("shellfe:   Newton failed; solving again with a new tangent from the last state\n");
    u_ = u0, theta_ = th0, R_ = R0;
    matrix_valid_ = false;
    tangent_age_ = 0;
    const bool persists = tangent_persists_;
    tangent_persists_ = false;
    try {
      SolveInfo si = solve_static_ramp(steps);
      tangent_persists_ = persists;
      return si;
    } catch (...) {
      tangent_persists_ = persists;
      throw;
    }
  }
}

SolveInfo Solver::solve_static_ramp(int steps) {
  if (steps <= 0) steps = problem_.analysis.steps;
  std::vector<double> fe_target(ndof_), pv_target(ndof_), fe(ndof_), pv(ndof_);
  for (int d = 0; d < ndof_; ++d) {
    fe_target[d] = lambda_ * load_base_[d] + partner_[d];
    pv_target[d] = pres_absolute_[d] ? pres_base_[d] : lambda_ * pres_base_[d];
  }
  SolveInfo total;
  std::vector<double> fe_prev = fext_applied_, pv_prev = pres_applied_;
  for (int s = 1; s <= steps; ++s) {
    const double w = double(s) / steps;
    for (int d = 0; d < ndof_; ++d) {
      fe[d] = fext_applied_[d] + w * (fe_target[d] - fext_applied_[d]);
      pv[d] = pres_applied_[d] + w * (pv_target[d] - pres_applied_[d]);
    }
    if (verbose_ && rank_ == 0) std::printf("shellfe: load step %d/%d\n", s, steps);
    SolveInfo si;
    try {
      si = static_step(fe_prev, pv_prev, fe, pv, problem_.analysis.cutbacks);
    } catch (const Error &e) {
      throw Error(std::string(e.what()) + " [load step " + std::to_string(s) + " of " + std::to_string(steps) + "]");
    }
    fe_prev = fe;
    pv_prev = pv;
    total.iterations += si.iterations;
    total.residual = si.residual;
    if (!si.ksp_reason.empty()) total.ksp_reason = si.ksp_reason;
  }
  total.steps = steps;
  fext_applied_ = fe_target;
  pres_applied_ = pv_target;
  // the increment of this solve, for predict() before the next one
  if (have_conv_) {
    for (int n = 0; n < N_; ++n) {
      inc_u_[n] = u_[n] - conv_u_[n];
      inc_w_[n] = problem_.analysis.nonlinear ? rotation_log(R_[n] * conv_R_[n].transpose()) : Vec3(theta_[n] - conv_th_[n]);
    }
    have_inc_ = true;
  }
  conv_u_ = u_, conv_R_ = R_, conv_th_ = theta_;
  inc_u_.resize(N_), inc_w_.resize(N_);
  have_conv_ = true;
  return total;
}

void Solver::predict(double s) {
  if (!predictor_ || !have_inc_ || !(s > 0) || !std::isfinite(s)) return;
  predicted_ = true;
  for (int n = 0; n < N_; ++n) {
    u_[n] += s * inc_u_[n];
    if (problem_.analysis.nonlinear)
      R_[n] = rotation_exp(s * inc_w_[n]) * R_[n];
    else
      theta_[n] += s * inc_w_[n];
  }
}

SolveInfo Solver::static_step(const std::vector<double> &fe0, const std::vector<double> &pv0,
                               const std::vector<double> &fe1, const std::vector<double> &pv1, int depth) {
  if (depth <= 0) return newton(fe1, pv1, nullptr);
  const std::vector<Vec3> u0 = u_, th0 = theta_;
  const std::vector<Mat3> R0 = R_;
  try {
    return newton(fe1, pv1, nullptr);
  } catch (const Error &e) {
    if (std::string(e.what()).find("Newton") == std::string::npos) throw;  // only Newton failures are retried
    u_ = u0, theta_ = th0, R_ = R0;
    std::vector<double> fm(ndof_), pm(ndof_);
    for (int d = 0; d < ndof_; ++d) fm[d] = 0.5 * (fe0[d] + fe1[d]), pm[d] = 0.5 * (pv0[d] + pv1[d]);
    if (verbose_ && rank_ == 0) std::printf("shellfe:   Newton failed, cutting the step in two (%d cutbacks left)\n", depth - 1);
    SolveInfo a = static_step(fe0, pv0, fm, pm, depth - 1);
    SolveInfo b = static_step(fm, pm, fe1, pv1, depth - 1);
    b.iterations += a.iterations;
    return b;
  }
}

SolveInfo Solver::advance(double dt) {
  if (!(dt > 0)) throw Error("advance: dt must be > 0");
  if (!(problem_.density > 0)) throw Error("advance: dynamic analysis needs material density > 0");
  const double rho = problem_.analysis.rho_inf;
  Dynamic dyn;
  dyn.dt = dt;
  dyn.am = (2 * rho - 1) / (rho + 1);
  dyn.af = rho / (rho + 1);
  dyn.gamma = 0.5 - dyn.am + dyn.af;
  dyn.beta = 0.25 * (1 - dyn.am + dyn.af) * (1 - dyn.am + dyn.af);
  if (!dyn_started_) {
    internal(fint_prev_, false, 1, 0);
    fext_prev_ = fext_applied_;
    // start from the current state: a0 = M^-1 (f_ext - f_int) on free dofs
    for (int d = 0; d < ndof_; ++d) a_[d] = (kind_[d] == 0 && mass_[d] > 0) ? (fext_prev_[d] - fint_prev_[d]) / mass_[d] : 0.0;
    dyn_started_ = true;
  }
  std::vector<double> fe(ndof_), pv(ndof_);
  for (int d = 0; d < ndof_; ++d) {
    fe[d] = lambda_ * load_base_[d] + partner_[d];
    pv[d] = pres_absolute_[d] ? pres_base_[d] : lambda_ * pres_base_[d];
  }
  const std::vector<double> v0 = v_, a0 = a_;
  dyn.v0 = &v0;
  dyn.a0 = &a0;
  dyn.fint0 = &fint_prev_;
  dyn.fe0 = &fext_prev_;
  SolveInfo si;
  try {
    si = newton(fe, pv, &dyn);
  } catch (const Error &e) {
    throw Error(std::string(e.what()) + " [dynamic step at t = " + std::to_string(time_ + dt) + "]");
  }
  // a_ holds a_{n+1} now
  for (int d = 0; d < ndof_; ++d) v_[d] = v0[d] + dt * ((1 - dyn.gamma) * a0[d] + dyn.gamma * a_[d]);
  internal(fint_prev_, false, 1, 0);
  fext_prev_ = fe;
  fext_applied_ = fe;
  pres_applied_ = pv;
  time_ += dt;
  si.steps = 1;
  return si;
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
    const auto &q = problem_.mesh.quads[e];
    Vec24 d;
    if (problem_.analysis.nonlinear) {
      std::array<Vec3, 4> x = {u_[q[0]], u_[q[1]], u_[q[2]], u_[q[3]]};
      std::array<Mat3, 4> R = {R_[q[0]], R_[q[1]], R_[q[2]], R_[q[3]]};
      d = elems_[e].deformation(x, R);
    } else {
      Vec24 g;
      for (int a = 0; a < 4; ++a) {
        g.segment<3>(6 * a) = u_[q[a]];
        g.segment<3>(6 * a + 3) = theta_[q[a]];
      }
      d = elems_[e].to_initial_local(g);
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

}  // namespace shellfe

namespace shellfe {
double Solver::kinetic_energy() const {
  double k = 0;
  for (int d = 0; d < ndof_; ++d) k += 0.5 * mass_[d] * v_[d] * v_[d];
  return k;
}

// ---- restart ----
// Layout: {format, N, ndof}, then each array as {length, values...} in the order of the sections below.
namespace {
constexpr double kStateFormat = 2;  // 2: support spring anchors added

void put(std::vector<double> &out, const std::vector<double> &v) {
  out.push_back(static_cast<double>(v.size()));
  out.insert(out.end(), v.begin(), v.end());
}

// Reads one array; `need` = its only allowed length, or -1 for "0 or `alt`" (arrays that may be empty).
std::vector<double> take(const std::vector<double> &in, std::size_t &pos, long need, long alt, const char *what) {
  if (pos >= in.size()) throw Error(std::string("restore_state: saved solver state ends before ") + what);
  const long n = static_cast<long>(in[pos]);
  if ((need >= 0 && n != need) || (need < 0 && n != 0 && n != alt) || pos + 1 + n > in.size())
    throw Error(std::string("restore_state: saved ") + what + " has " + std::to_string(n) +
                " values, this problem needs " + std::to_string(need >= 0 ? need : alt));
  std::vector<double> v(in.begin() + pos + 1, in.begin() + pos + 1 + n);
  pos += 1 + n;
  return v;
}
}  // namespace

std::vector<double> Solver::save_state() const {
  std::vector<double> out = {kStateFormat, double(N_), double(ndof_)};
  std::vector<double> u, R, th;
  for (int n = 0; n < N_; ++n) {
    for (int c = 0; c < 3; ++c) u.push_back(u_[n](c)), th.push_back(theta_[n](c));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R.push_back(R_[n](r, c));
  }
  put(out, u);
  put(out, R);
  put(out, th);
  put(out, v_);
  put(out, a_);
  put(out, fint_prev_);
  put(out, fext_prev_);
  put(out, reaction_full_);
  put(out, pres_base_);
  put(out, pres_applied_);
  put(out, std::vector<double>(pres_absolute_.begin(), pres_absolute_.end()));
  put(out, partner_);
  put(out, fext_applied_);
  put(out, spring_k_);
  put(out, spring_u0_);
  put(out, support_a_);
  put(out, {time_, dyn_started_ ? 1.0 : 0.0, lambda_});
  return out;
}

void Solver::restore_state(const std::vector<double> &in) {
  if (in.size() < 3 || in[0] != kStateFormat || in[1] != N_ || in[2] != ndof_)
    throw Error("restore_state: the saved solver state is not of this problem (" +
                (in.size() < 3 ? std::string("too short") : std::to_string(long(in[1])) + " nodes, this problem " +
                                                                std::to_string(N_)) + ")");
  std::size_t pos = 3;
  const long nd = ndof_;
  const std::vector<double> u = take(in, pos, 3 * N_, 0, "displacements");
  const std::vector<double> R = take(in, pos, 9 * N_, 0, "rotations");
  const std::vector<double> th = take(in, pos, 3 * N_, 0, "rotation vectors");
  std::vector<double> v = take(in, pos, nd, 0, "velocities"), a = take(in, pos, nd, 0, "accelerations");
  std::vector<double> fint0 = take(in, pos, -1, nd, "start-of-step internal force");
  std::vector<double> fe0 = take(in, pos, -1, nd, "start-of-step external force");
  std::vector<double> reac = take(in, pos, nd, 0, "reactions");
  std::vector<double> pb = take(in, pos, nd, 0, "prescribed values"), pa = take(in, pos, nd, 0, "applied prescribed values");
  const std::vector<double> pabs = take(in, pos, nd, 0, "prescribed-value flags");
  std::vector<double> fp = take(in, pos, nd, 0, "partner forces"), fa = take(in, pos, nd, 0, "applied forces");
  std::vector<double> sk = take(in, pos, -1, nd, "interface springs"), su = take(in, pos, -1, nd, "spring anchors");
  std::vector<double> sa = take(in, pos, nd, 0, "support spring anchors");
  const std::vector<double> sc = take(in, pos, 3, 0, "time and flags");
  if (pos != in.size()) throw Error("restore_state: " + std::to_string(in.size() - pos) + " values left over in the saved solver state");
  for (int n = 0; n < N_; ++n) {
    for (int c = 0; c < 3; ++c) u_[n](c) = u[3 * n + c], theta_[n](c) = th[3 * n + c];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R_[n](r, c) = R[9 * n + 3 * r + c];
  }
  v_ = std::move(v);
  a_ = std::move(a);
  fint_prev_ = std::move(fint0);
  fext_prev_ = std::move(fe0);
  reaction_full_ = std::move(reac);
  pres_base_ = std::move(pb);
  pres_applied_ = std::move(pa);
  for (int d = 0; d < ndof_; ++d) pres_absolute_[d] = pabs[d] != 0;
  partner_ = std::move(fp);
  fext_applied_ = std::move(fa);
  spring_k_ = std::move(sk);
  spring_u0_ = std::move(su);
  support_a_ = std::move(sa);
  time_ = sc[0];
  dyn_started_ = sc[1] != 0;
  lambda_ = sc[2];
  // The factorised tangent belongs to the state before the restore: form a new one at the next solve; no
  // predictor before the next solve (its increment is not saved).
  have_conv_ = have_inc_ = predicted_ = false;
  matrix_valid_ = false;
  matrix_cm_ = matrix_ck_ = -1;
  tangent_age_ = 0;
}

}  // namespace shellfe
