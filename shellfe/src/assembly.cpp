// shellfe::Solver, assembly: the internal force of the current state (elements, interface and support springs)
// and the operator c_stiff K + c_mass M with the constraint rows, assembled in parallel into the PETSc matrix.
#include "solver_detail.h"

namespace shellfe {

using detail::petsc_check;

void Solver::element_state(int e, std::array<Vec3, 4> &u, std::array<Mat3, 4> &R) const {
  const auto &q = problem_.mesh.quads[e];
  for (int a = 0; a < 4; ++a) u[a] = u_[q[a]], R[a] = R_[q[a]];
}

Vec24 Solver::element_linear_dofs(int e) const {
  const auto &q = problem_.mesh.quads[e];
  Vec24 d;
  for (int a = 0; a < 4; ++a) {
    d.segment<3>(6 * a) = u_[q[a]];
    d.segment<3>(6 * a + 3) = theta_[q[a]];
  }
  return d;
}

// The message of the lowest rank that has one (non-empty), on every rank: collective.
std::string Solver::agree_on_message(const std::string &mine) const {
  int me = 0, size = 1;
  MPI_Comm_rank(comm_, &me);
  MPI_Comm_size(comm_, &size);
  int from = mine.empty() ? size : me;
  MPI_Allreduce(MPI_IN_PLACE, &from, 1, MPI_INT, MPI_MIN, comm_);
  if (from == size) return "an element failed";
  int n = (int)mine.size();
  MPI_Bcast(&n, 1, MPI_INT, from, comm_);
  std::string msg = me == from ? mine : std::string(n, ' ');
  MPI_Bcast(&msg[0], n, MPI_CHAR, from, comm_);
  return msg;
}

// Internal forces of the current state (replicated on all ranks) and, if asked, the operator
// c_stiff * K_tangent + c_mass * M assembled in parallel with constraint rows.
void Solver::internal(std::vector<double> &f, bool matrix, double c_stiff, double c_mass) {
  const bool nl = problem_.analysis.nonlinear;
  // one more entry than the dofs: the number of ranks whose elements failed, summed with the forces (below)
  std::vector<double> floc(ndof_ + 1, 0.0);
  std::string failure;
  const bool reuse = matrix && !nl && matrix_valid_ && matrix_ck_ == c_stiff && matrix_cm_ == c_mass;
  const bool assemble = matrix && !reuse;
  const PetscLogEvent ev = assemble ? detail::ev_tangent : detail::ev_force;
  petsc_check(PetscLogEventBegin(ev, 0, 0, 0, 0), "PetscLogEventBegin");
  if (assemble) petsc_check(MatZeroEntries(A_), "MatZeroEntries");
  std::vector<PetscInt> rows(24), cols(24);
  Eigen::Matrix<double, 24, 24, Eigen::RowMajor> Kr;
  try {
    for (int e = elem_begin_; e < elem_end_; ++e) {
      const auto &q = problem_.mesh.quads[e];
      Vec24 fe;
      Mat24 Ke;
      if (nl) {
        std::array<Vec3, 4> x;
        std::array<Mat3, 4> R;
        element_state(e, x, R);
        if (assemble)
          Ke = elems_[e].tangent(x, R, &fe);
        else
          fe = elems_[e].internal_force(x, R);
      } else {
        Ke = elems_[e].linear_stiffness();
        fe = Ke * element_linear_dofs(e);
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
  } catch (const std::exception &e) {  // an element of this rank (a degenerate one, say): the others must know
    failure = e.what();
    floc[ndof_] = 1;
  }
  f.assign(ndof_ + 1, 0.0);
  MPI_Allreduce(floc.data(), f.data(), ndof_ + 1, MPI_DOUBLE, MPI_SUM, comm_);
  // A failure on one rank stops every rank here, with its message: thrown on that rank alone, it left the others
  // waiting in the sum above (a hang on 2 ranks, test ShellParallel.ElementFailingOnOneRankStopsEveryRank)
  if (f[ndof_] > 0) throw Error(agree_on_message(failure));
  f.pop_back();
  if (!spring_k_.empty())  // interface springs, on the replicated vector (same on every rank)
    for (int n = 0; n < N_; ++n)
      for (int c = 0; c < 3; ++c) f[6 * n + c] += spring_k_[6 * n + c] * (u_[n](c) - spring_u0_[6 * n + c]);
  for (int d : sprung_dofs_) f[d] += support_force(d);  // support springs (replicated, as the above)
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
      for (int d : sprung_dofs_)
        if (d >= 6 * node_begin_ && d < 6 * node_end_) {  // owned rows; free dofs only (setup_constraints)
          const PetscInt row = d;
          const PetscScalar v = c_stiff * support_k_[d];
          PetscCall(MatSetValues(A_, 1, &row, 1, &row, &v, ADD_VALUES));
        }
      if (spring_refresh_) {  // keep the operator without the interface springs for refresh_springs()
        PetscCall(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY));
        PetscCall(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY));
        if (!A_struct_) PetscCall(MatDuplicate(A_, MAT_COPY_VALUES, &A_struct_));
        else PetscCall(MatCopy(A_, A_struct_, SAME_NONZERO_PATTERN));
        struct_valid_ = true;
        struct_ck_ = c_stiff;
        struct_cm_ = c_mass;
      }
      PetscCall(add_interface_springs(c_stiff));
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

PetscErrorCode Solver::add_interface_springs(double c_stiff) {
  PetscFunctionBeginUser;
  if (!spring_k_.empty())
    for (int d = 6 * node_begin_; d < 6 * node_end_; ++d) {
      if (spring_k_[d] == 0 || kind_[d] == 1 || (kind_[d] == 2 && kind_[master_[d]] == 1)) continue;
      const PetscInt row = kind_[d] == 2 ? master_[d] : d, col = d;
      const PetscScalar v = c_stiff * spring_k_[d];
      PetscCall(MatSetValues(A_, 1, &row, 1, &col, &v, ADD_VALUES));
    }
  PetscFunctionReturn(0);
}

void Solver::form_tangent(double c_stiff, double c_mass) {
  if (spring_refresh_ && springs_changed_ && struct_valid_ && struct_ck_ == c_stiff && struct_cm_ == c_mass) {
    refresh_springs();  // the last element tangents with the new interface springs
  } else {
    std::vector<double> f;
    internal(f, true, c_stiff, c_mass);
  }
  springs_changed_ = false;
}

void Solver::refresh_springs() {
  auto run = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(PetscLogEventBegin(detail::ev_spring_refresh, 0, 0, 0, 0));
    PetscCall(MatCopy(A_struct_, A_, SAME_NONZERO_PATTERN));
    PetscCall(add_interface_springs(struct_ck_));
    PetscCall(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY));
    PetscCall(KSPSetOperators(ksp_, A_, A_));  // the next solve factorises the changed operator
    PetscCall(PetscLogEventEnd(detail::ev_spring_refresh, 0, 0, 0, 0));
    PetscFunctionReturn(0);
  };
  petsc_check(run(), "spring refresh of the tangent");
  matrix_valid_ = true;
  matrix_ck_ = struct_ck_;
  matrix_cm_ = struct_cm_;
}

}  // namespace shellfe
