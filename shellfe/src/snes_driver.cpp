// shellfe::Solver, SNES static driver (-shell_nonlinear snes): the equilibrium of one static load step solved by a
// PETSc SNES (options prefix shell_, so -shell_snes_monitor, -shell_snes_lag_jacobian, -shell_snes_linesearch_type,
// ... apply) on the residual and tangent of assembly.cpp. The load ramp, the cutbacks and the retry around it stay
// in nonlinear_driver.cpp (SNES solves one nonlinear system).
//
// The rotations. SNES updates its unknown additively (x <- x - lambda y), but the nodal rotations are composed
// (R <- exp(spin(dw)) R). The SNES unknown x is therefore the increment from a base configuration, translations
// added and rotations composed, R = exp(spin(x_w)) R_base (Solver::update), and the residual F(x) is evaluated at
// that configuration: F is a true function of the Vec, so that every line search, -snes_test_jacobian or -snes_fd
// sees one consistent F. The spin tangent the elements assemble is dF/dx only at x = 0 (elsewhere it lacks the left
// Jacobian of SO(3), an error of order |x_w|), so at the start of every iteration (SNESSetUpdate, which runs before
// the Jacobian is formed) the configuration of the current x becomes the new base and x is set back to 0: the
// Jacobian is then the exact one (quadratic convergence, as the hand-written Newton), SNES's stored residual stays
// valid (the configuration is the same), and a full step (lambda = 1, the basic line search, the default here) is
// exactly the hand-written multiplicative update. The alternative, a post-check of the line search that applies the
// update to the solver's state with a residual reading that state instead of the Vec, would make F depend on
// hidden state, which line searches that evaluate several points and the Jacobian tests of PETSc cannot know.
//
// Convergence: the hand-written test (SNESSetConvergenceTest; relative residual of the free rows <= tol, or the
// round-off floor, and all constraint gaps below 1e-12 of the model size), so that both drivers stop at the same
// point; -shell_snes_convergence_test default selects PETSc's own. Modified Newton: -shell_tangent_reuse K (the
// input's tangent_reuse) maps onto -snes_lag_jacobian K+1 (a new Jacobian every K+1 iterations) and
// -shell_tangent_reuse_persists onto -snes_lag_jacobian_persists; the PETSc options override. The refresh on slow
// convergence (-shell_tangent_refresh_ratio) has no SNES option; the update hook forces a new Jacobian (lag -2, then
// the lag again) when an iteration reduced the residual by less than the ratio (-shell_snes_lag_refresh 0: off,
// PETSc's fixed schedule alone). The take-back of a correction with a kept tangent that made the residual grow
// (-shell_tangent_reuse_persists) is shellfe's line search (a SNESLINESEARCHSHELL, line_search below); PETSc's
// own (-shell_snes_linesearch_type basic: the full step without it; bt: backtracking on ||F||) are selectable.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "solver_detail.h"

namespace shellfe {

using detail::norm2;
using detail::petsc_check;

PetscErrorCode Solver::snes_set_state(Vec x) {
  SnesContext &c = *snes_ctx_;
  const PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecScatterBegin(scatter_, x, x_all_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(scatter_, x, x_all_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArrayRead(x_all_, &a));
  c.inc.assign(a, a + ndof_);
  PetscCall(VecRestoreArrayRead(x_all_, &a));
  u_ = c.base_u, R_ = c.base_R, theta_ = c.base_th;
  update(c.inc);  // translations added, rotations composed
  PetscFunctionReturn(0);
}

// The SNES callbacks: C functions on the Solver (context), turning its C++ errors into PETSc errors.
struct SnesCallbacks {
  // F(x) = f_int - f_ext on the free rows (slaves in their masters' rows), row_scale (value - prescribed) on the
  // constraint rows: minus the hand-written Newton's right-hand side, so that J = the assembled operator.
  static PetscErrorCode residual(SNES, Vec x, Vec f, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::SnesContext &c = *s.snes_ctx_;
    PetscScalar *fa;
    PetscFunctionBeginUser;
    PetscCall(s.snes_set_state(x));
    try {
      s.internal(c.fint, false, 1, 0);
    } catch (const std::exception &e) {
      // internal() throws on every rank alike, so each raises it on its own (an error on a communicator of several
      // ranks makes PETSc's handler end all but the first); solve_static throws c.element_failure
      c.element_failure = std::string("shellfe internal force: ") + e.what();
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "%s", c.element_failure.c_str());
    }
    const std::vector<double> &fe = *c.fe;
    c.r.resize(s.ndof_);
    c.rr.resize(s.ndof_);
    for (int d = 0; d < s.ndof_; ++d) c.r[d] = fe[d] - c.fint[d];
    const double rn2 = s.constrained_residual(c.r, *c.pv, 1.0, c.rr, c.gap);
    c.residual = std::sqrt(rn2) / s.residual_reference(norm2(fe), norm2(c.fint), 0.0);
    PetscCall(VecGetArray(f, &fa));
    for (int d = 6 * s.node_begin_; d < 6 * s.node_end_; ++d) fa[d - 6 * s.node_begin_] = -c.rr[d];
    PetscCall(VecRestoreArray(f, &fa));
    PetscCall(VecCopy(x, c.x_eval));
    c.eval_valid = true;
    PetscFunctionReturn(0);
  }

  static PetscErrorCode jacobian(SNES snes, Vec x, Mat, Mat, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    std::vector<double> f;
    PetscFunctionBeginUser;
    PetscCall(SNESGetIterationNumber(snes, &s.snes_ctx_->jacobian_iter));
    PetscCall(s.snes_set_state(x));  // x = 0 after the rebase (newtonls): the base configuration
    try {
      s.internal(f, true, 1, 0);  // assembles the tangent into A_, the SNES's Jacobian
    } catch (const std::exception &e) {  // (as in residual)
      s.snes_ctx_->element_failure = std::string("shellfe tangent: ") + e.what();
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "%s", s.snes_ctx_->element_failure.c_str());
    }
    s.snes_ctx_->eval_valid = false;  // the state is now of x, maybe not of the last residual evaluation
    PetscFunctionReturn(0);
  }

  // Start of every iteration, before the Jacobian: the rebase (see the top of the file) and the tangent refresh.
  static PetscErrorCode update(SNES snes, PetscInt step) {
    void *ctx;
    PetscFunctionBeginUser;
    PetscCall(SNESGetApplicationContext(snes, &ctx));
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::SnesContext &c = *s.snes_ctx_;
    PetscCall(c.lagged.restore(snes));
    if (step > 0) {
      Vec x;
      PetscBool same = PETSC_FALSE;
      PetscCall(SNESGetSolution(snes, &x));
      PetscCall(s.snes_set_state(x));
      c.base_u = s.u_, c.base_R = s.R_, c.base_th = s.theta_;
      if (c.eval_valid) PetscCall(VecEqual(x, c.x_eval, &same));
      PetscCall(VecSet(x, 0.0));
      PetscCall(VecSet(c.x_eval, 0.0));
      c.eval_valid = same;
      // modified Newton's refresh: the kept tangent reduced the residual by less than the ratio
      if (c.lagged.converging_slowly(c.tested, c.prev_tested, s.tangent_refresh_)) PetscCall(c.lagged.force(snes));
    } else if (!s.matrix_valid_) {
      PetscCall(c.lagged.force(snes));  // changed interface springs (not persisting) or a restored state
    }
    PetscFunctionReturn(0);
  }

  // shellfe's line search (a SNESLINESEARCHSHELL): the full Newton step, taken back when it was made with a kept
  // (lagged) Jacobian, the Jacobian persists across solves, and the free residual grew (as the hand-written
  // driver's take-back): the iterate stays, and the update hook forms a new Jacobian for the next iteration because
  // the residual did not fall. PETSc's own line searches judge the step by ||F|| and cannot know which Jacobian
  // made it.
  static PetscErrorCode line_search(SNESLineSearch ls, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::SnesContext &c = *s.snes_ctx_;
    SNES snes;
    Vec X, F, Y, W, G;
    PetscReal xnorm, fnorm, ynorm;
    PetscInt it;
    PetscFunctionBeginUser;
    PetscCall(SNESLineSearchGetSNES(ls, &snes));
    PetscCall(SNESLineSearchGetVecs(ls, &X, &F, &Y, &W, &G));
    PetscCall(SNESGetIterationNumber(snes, &it));
    PetscCall(VecWAXPY(W, -1.0, Y, X));
    PetscCall(SNESComputeFunction(snes, W, G));
    if (c.jacobian_iter != it && c.lagged.persists && c.residual > c.tested) {
      if (s.verbose_ && s.rank_ == 0) std::printf("shellfe:   correction with the kept Jacobian taken back\n");
      c.residual = c.tested, c.gap = c.tested_gap;  // of X, which stays
      c.eval_valid = false;
      c.taken_back = true;
      PetscCall(SNESLineSearchGetNorms(ls, &xnorm, &fnorm, &ynorm));
      PetscCall(SNESLineSearchSetNorms(ls, xnorm, fnorm, 0.0));
    } else {
      PetscCall(VecCopy(W, X));
      PetscCall(VecCopy(G, F));
      PetscCall(VecNorm(X, NORM_2, &xnorm));
      PetscCall(VecNorm(F, NORM_2, &fnorm));
      PetscCall(VecNorm(Y, NORM_2, &ynorm));
      PetscCall(SNESLineSearchSetNorms(ls, xnorm, fnorm, ynorm));
    }
    PetscCall(SNESLineSearchSetReason(ls, SNES_LINESEARCH_SUCCEEDED));
    PetscFunctionReturn(0);
  }

  // The hand-written Newton's test (nonlinear_driver.cpp), on the last evaluation (the accepted point).
  static PetscErrorCode converged(SNES snes, PetscInt it, PetscReal, PetscReal, PetscReal, SNESConvergedReason *reason,
                                  void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::SnesContext &c = *s.snes_ctx_;
    PetscInt maxit, maxf;
    PetscReal atol, rtol, stol;
    PetscFunctionBeginUser;
    PetscCall(SNESGetTolerances(snes, &atol, &rtol, &stol, &maxit, &maxf));
    *reason = SNES_CONVERGED_ITERATING;
    c.prev_tested = it == 0 ? 0.0 : c.tested;
    c.tested = c.residual, c.tested_gap = c.gap;
    const bool taken_back = c.taken_back;
    c.taken_back = false;
    const double scale_u = s.model_scale();
    if (s.verbose_ && s.rank_ == 0)
      std::printf("shellfe:   snes %d  relative residual %.3e  constraint gap %.3e\n", (int)it, c.residual, c.gap);
    const bool stopped = !c.linear_failure.empty() || !std::isfinite(c.residual);  // the same on every rank
    // the round-off floor: the last correction (x, after the rebase the step of this iteration) below 1e-10 of
    // the displacement scale, not counting the first correction
    bool negligible = false;
    if (!stopped && it >= 2 && !taken_back) {
      Vec x;
      const PetscScalar *a;
      double dmax = 0, umax = 0;
      PetscCall(SNESGetSolution(snes, &x));
      PetscCall(VecGetArrayRead(x, &a));
      for (int n = s.node_begin_; n < s.node_end_; ++n)
        for (int k = 0; k < 3; ++k) dmax = std::max(dmax, std::abs(a[6 * (n - s.node_begin_) + k]));
      PetscCall(VecRestoreArrayRead(x, &a));
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &dmax, 1, MPI_DOUBLE, MPI_MAX, s.comm_));
      for (const Vec3 &u : s.u_) umax = std::max(umax, u.cwiseAbs().maxCoeff());
      negligible = dmax <= 1e-10 * std::max(umax, 1e-9 * scale_u);
    }
    *reason = detail::newton_verdict(!c.linear_failure.empty(), c.residual, c.residual == 0, negligible,
                                     s.problem_.analysis.tol, c.gap, 1e-12 * scale_u, it, maxit);
    PetscFunctionReturn(0);
  }

  // After every KSP solve of the SNES: the hand-written driver's checks (linear_solver.cpp); a failure stops the
  // SNES at its next convergence test with the same message.
  static PetscErrorCode post_solve(KSP ksp, Vec b, Vec x, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    PetscFunctionBeginUser;
    PetscCall(Solver::record_linear_solve(ksp, b, x, &s.snes_ctx_->linear_failure, &s.snes_ctx_->ksp_reason));
    PetscFunctionReturn(0);
  }
};

PetscErrorCode Solver::setup_snes() {
  const Analysis &an = problem_.analysis;
  KSP ksp;
  SNESLineSearch ls;
  PetscFunctionBeginUser;
  snes_ctx_ = std::make_unique<SnesContext>();
  PetscCall(SNESCreate(comm_, &snes_));
  PetscCall(SNESSetOptionsPrefix(snes_, "shell_"));
  PetscCall(SNESSetType(snes_, SNESNEWTONLS));
  PetscCall(VecDuplicate(b_, &snes_f_));
  PetscCall(VecDuplicate(b_, &snes_x_));
  PetscCall(VecDuplicate(b_, &snes_ctx_->x_eval));
  PetscCall(SNESSetApplicationContext(snes_, this));
  PetscCall(SNESSetFunction(snes_, snes_f_, SnesCallbacks::residual, this));
  PetscCall(SNESSetJacobian(snes_, A_, A_, SnesCallbacks::jacobian, this));
  PetscCall(SNESSetUpdate(snes_, SnesCallbacks::update));
  PetscCall(SNESSetConvergenceTest(snes_, SnesCallbacks::converged, this, NULL));
  PetscCall(SNESSetTolerances(snes_, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, an.max_iter, 1000000000));
  // the full Newton step with the take-back, as the hand-written driver (PETSc's default for newtonls is bt, which
  // fails on the benchmarks: bench/results.md); -shell_snes_linesearch_type basic: the full step alone
  PetscCall(SNESGetLineSearch(snes_, &ls));
  PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHSHELL));
  PetscCall(SNESLineSearchShellSetUserFunc(ls, SnesCallbacks::line_search, this));
  // modified Newton of the shellfe options, as PETSc's lag (the PETSc options below override)
  PetscCall(snes_ctx_->lagged.configure(snes_, an.nonlinear && tangent_reuse_ > 0, tangent_reuse_, tangent_persists_));
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPSetPostSolve(ksp, SnesCallbacks::post_solve, this));
  PetscCall(SNESSetFromOptions(snes_));
  PetscCall(snes_ctx_->lagged.read_options(snes_));
  PetscFunctionReturn(0);
}

SolveInfo Solver::static_newton(const std::vector<double> &fe, const std::vector<double> &pv) {
  return use_snes_ ? snes_newton(fe, pv) : newton(fe, pv, nullptr);
}

SolveInfo Solver::snes_newton(const std::vector<double> &fe, const std::vector<double> &pv) {
  SnesContext &c = *snes_ctx_;
  c.fe = &fe, c.pv = &pv;
  c.base_u = u_, c.base_R = R_, c.base_th = theta_;
  c.linear_failure.clear();
  c.element_failure.clear();
  c.eval_valid = false;
  SNESConvergedReason reason;
  PetscInt its;
  PetscBool same = PETSC_FALSE;
  auto run = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(VecSet(snes_x_, 0.0));
    {  // the SNES's own KSP factorises A_ too: the same MUMPS null-pivot threshold (set before its factorisation)
      KSP ksp;
      PetscCall(SNESGetKSP(snes_, &ksp));
      PetscCall(KSPSetOperators(ksp, A_, A_));
      detail::set_mumps_null_pivot_threshold(ksp, null_pivot_cntl3_);
    }
    PetscCall(SNESSolve(snes_, NULL, snes_x_));
    PetscCall(SNESGetConvergedReason(snes_, &reason));
    PetscCall(SNESGetIterationNumber(snes_, &its));
    PetscCall(VecEqual(snes_x_, c.x_eval, &same));
    PetscCall(snes_set_state(snes_x_));  // the converged (or last) configuration
    PetscFunctionReturn(0);
  };
  const PetscErrorCode ierr = run();
  if (ierr && !c.element_failure.empty()) throw Error(c.element_failure);
  petsc_check(ierr, "SNESSolve");
  if (reason <= 0) {
    if (!c.linear_failure.empty()) throw Error(c.linear_failure);
    std::ostringstream s;
    s << "Newton (SNES) did not converge: " << SNESConvergedReasons[reason] << " after " << its
      << " iterations, relative residual " << c.residual << " > tol " << problem_.analysis.tol
      << " (smaller load steps: analysis ... steps N, or a larger max_iter)";
    throw Error(s.str());
  }
  if (!(c.eval_valid && same)) internal(c.fint, false, 1, 0);
  // reactions: f_int - f_ext at the converged state
  for (int d = 0; d < ndof_; ++d) reaction_full_[d] = c.fint[d] - support_force(d) - fe[d];
  SolveInfo info;
  info.iterations = (int)its;
  info.residual = c.residual;
  info.ksp_reason = c.ksp_reason;
  return info;
}

}  // namespace shellfe
