// shellfe::Solver, linear solve: one KSP solve of the assembled operator (options prefix shell_), with the checks
// that turn a singular or inaccurate solve into shellfe::Error (MUMPS null pivots and errors, KSP reason, true
// residual); the
// SNES driver (snes_driver.cpp) runs the same checks after each of its KSP solves.
#include <cmath>

#include "solver_detail.h"

namespace shellfe {

PetscErrorCode Solver::linear_solve_measures(KSP ksp, Vec b, Vec x, KSPConvergedReason *reason, double *relres,
                                             FactorStatus *factor) {
  PetscFunctionBeginUser;
  PetscCall(KSPGetConvergedReason(ksp, reason));
  *factor = FactorStatus();
  {
    PC pc;
    PetscBool is_lu, is_chol;
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCLU, &is_lu));
    PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCCHOLESKY, &is_chol));
    if (is_lu || is_chol) {
      MatSolverType type;
      PetscCall(PCFactorGetMatSolverType(pc, &type));
      if (type && std::string(type) == MATSOLVERMUMPS) {
        Mat F;
        PetscCall(PCFactorGetMatrix(pc, &F));
        factor->mumps = true;
        PetscCall(MatMumpsGetInfog(F, 28, &factor->null_pivots));  // INFOG(28): null pivots found (ICNTL(24) = 1)
        PetscCall(MatMumpsGetInfog(F, 1, &factor->infog1));        // < 0: the analysis or factorisation failed
        PetscCall(MatMumpsGetInfog(F, 2, &factor->infog2));
      }
    }
  }
  // true relative residual of the linear system
  Mat A;
  Vec r;
  PetscReal rn, bn;
  PetscCall(KSPGetOperators(ksp, &A, NULL));
  PetscCall(VecDuplicate(b, &r));
  PetscCall(MatMult(A, x, r));
  PetscCall(VecAXPY(r, -1.0, b));
  PetscCall(VecNorm(r, NORM_2, &rn));
  PetscCall(VecNorm(b, NORM_2, &bn));
  PetscCall(VecDestroy(&r));
  *relres = bn > 0 ? rn / bn : rn;
  PetscFunctionReturn(0);
}

std::string Solver::linear_solve_failure(KSPConvergedReason reason, double relres, const FactorStatus &factor,
                                         bool finite) {
  const std::string rs = KSPConvergedReasons[reason];
  if (factor.null_pivots > 0)
    return "singular stiffness: the direct solver found " + std::to_string((int)factor.null_pivots) +
           " null pivot(s); the structure is not supported against all rigid-body motions (missing supports?)";
  // a MUMPS failure names its error code: not every failed factorisation is a singular matrix
  if (reason == KSP_DIVERGED_PC_FAILED && factor.mumps && factor.infog1 < 0)
    return "linear solver failed: KSP reason " + rs + ", " + detail::mumps_error_text(factor.infog1, factor.infog2);
  if (reason < 0)
    return "linear solver failed: KSP reason " + rs +
           (reason == KSP_DIVERGED_PC_FAILED ? " (factorization failed: singular system / missing supports?)" : "");
  if (!finite || !(relres < 1e-6))
    return "linear solve inaccurate (relative residual " + std::to_string(relres) + ", KSP reason " + rs +
           "): singular or ill-conditioned system (missing supports?) or a loose -shell_ksp_rtol";
  return "";
}

PetscErrorCode Solver::record_linear_solve(KSP ksp, Vec b, Vec x, std::string *failure, std::string *ksp_reason) {
  KSPConvergedReason reason;
  double relres;
  FactorStatus factor;
  PetscReal xn;
  PetscFunctionBeginUser;
  PetscCall(linear_solve_measures(ksp, b, x, &reason, &relres, &factor));
  PetscCall(VecNorm(x, NORM_INFINITY, &xn));
  const std::string found = linear_solve_failure(reason, relres, factor, std::isfinite(xn));
  if (!found.empty() && failure->empty()) *failure = found;
  *ksp_reason = KSPConvergedReasons[reason];
  PetscFunctionReturn(0);
}

PetscErrorCode Solver::petsc_solve(const std::vector<double> &rhs, std::vector<double> &dx, KSPConvergedReason *reason,
                                   double *relres, FactorStatus *factor) {
  PetscScalar *b;
  const PetscScalar *xa;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(b_, &b));
  for (int d = 6 * node_begin_; d < 6 * node_end_; ++d) b[d - 6 * node_begin_] = rhs[d];
  PetscCall(VecRestoreArray(b_, &b));
  detail::set_mumps_null_pivot_threshold(ksp_, null_pivot_cntl3_);
  PetscCall(KSPSolve(ksp_, b_, x_sol_));
  PetscCall(linear_solve_measures(ksp_, b_, x_sol_, reason, relres, factor));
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
  FactorStatus factor;
  detail::petsc_check(petsc_solve(rhs, dx, &reason, &relres, &factor), "linear solve");
  bool finite = true;
  for (double v : dx) finite = finite && std::isfinite(v);
  const std::string failure = linear_solve_failure(reason, relres, factor, finite);
  if (!failure.empty()) throw Error(failure);
  return KSPConvergedReasons[reason];
}

}  // namespace shellfe
