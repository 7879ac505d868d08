// shellfe::Solver, TS dynamic driver (-shell_dynamic ts): one generalized-alpha step as one TSStep of a PETSc TS of
// type TSALPHA2 (options prefix shell_: -shell_ts_monitor, -shell_ts_view, -shell_snes_monitor, -shell_ksp_... apply),
// on the residual of dynamic_residual (dynamic_driver.cpp) and the operator of assembly.cpp. Its parameters are
// TSALPHA2's (TSAlpha2SetRadius(rho_inf); -shell_ts_alpha_radius overrides), read back with TSAlpha2GetParams.
//
// What TSALPHA2 is given and what shellfe keeps (doc/shellfe.md, "The dynamic drivers"):
// * The unknown. TSALPHA2 interpolates its unknown additively (X_a = X_0 + alpha_f (X_1 - X_0)), but the nodal
//   rotations are composed. The TS unknown is therefore the increment of the step (X_0 = 0 at every step), and the
//   configuration is the solver's: every Newton correction is applied by Solver::update (translations added,
//   rotations composed) in this driver's line search (a SNESLINESEARCHSHELL), and the unknown sums the corrections,
//   as the hand-written driver's increment does. The residual therefore reads the solver's configuration, not
//   the Vec; a residual asked at another point (PETSc's bt line search, -snes_fd, -snes_test_jacobian) is refused.
// * The acceleration. TSALPHA2 keeps the start-of-step acceleration inside the TS with no call to set it
//   (TS2SetSolution gives displacement and velocity only), and begins its first step with its own start: two
//   backward-Euler half steps whose velocities estimate it. shellfe has the acceleration (a0 = M^-1 (f_ext - f_int)
//   at the first step, then the scheme's, across static solves and restore_state), so the residual uses the
//   solver's v0, a0 with TSALPHA2's parameters (dynamic_residual, the same formulas as the hand-written driver),
//   and TSALPHA2's start is answered with F = 0 (converged at once: no tangent, no solve; recognised by its half
//   time step). The velocity and acceleration of the step's end are the solver's (dynamic_driver.cpp), not
//   TSALPHA2's, which follow its own acceleration.
// * The forces. TSALPHA2 evaluates the residual at the alpha-level state X_a; shellfe's scheme interpolates the
//   forces instead ((1 - af) f_int(n+1) + af f_int(n), as Chung & Hulbert for the linear case): the same for a
//   linear structure, and the hand-written driver's equations for the nonlinear one. The Jacobian of that residual
//   with respect to X_a is K + shift_A M, TSALPHA2's shift (TSSetI2Jacobian), assembled as the operator with
//   c_stiff = 1, c_mass = shift_A.
// Convergence test, checks after each linear solve and the failure message are the hand-written driver's.
// Modified Newton (nonlinear, the input's tangent_reuse K > 0), as the SNES static driver (snes_driver.cpp): the
// TS's SNES keeps its Jacobian for K + 1 iterations (-shell_snes_lag_jacobian K+1), across steps
// (-shell_snes_lag_jacobian_persists, on with -shell_tangent_reuse_persists); a new one is forced (converged below)
// when an iteration reduced the residual by less than -shell_tangent_refresh_ratio, and at the start of a step whose
// operator in A_ is not the TS's (changed interface springs that do not persist, a static solve, a restored state,
// another shift); a correction with a kept Jacobian that made the residual grow is taken back (line_search). A new
// Jacobian after changed interface springs re-uses the last element tangents (-shell_tangent_spring_refresh).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "solver_detail.h"

namespace shellfe {

using detail::norm2;
using detail::petsc_check;

// The TS callbacks: C functions on the Solver (context), turning its C++ errors into PETSc errors.
struct TsCallbacks {
  // TSALPHA2's start (TSAlpha_Restart) solves with half the step and backward-Euler parameters: recognised by the
  // time step, which is the solver's dt in the step itself.
  static PetscErrorCode in_start_phase(TS ts, const Solver::TsContext &c, bool *start) {
    PetscReal dt;
    PetscFunctionBeginUser;
    PetscCall(TSGetTimeStep(ts, &dt));
    *start = dt != c.dyn.dt;
    PetscFunctionReturn(0);
  }

  // F = -(the hand-written driver's right-hand side rr): free rows (1 - af) f_int + inertia - f_ext_eff, constraint
  // rows row_scale (1 - af) (value - prescribed). TSALPHA2 scales it by 1 / alpha_f = 1 / (1 - af).
  static PetscErrorCode residual(TS ts, PetscReal, Vec xa, Vec, Vec, Vec f, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::TsContext &c = *s.ts_ctx_;
    bool start;
    PetscFunctionBeginUser;
    PetscCall(in_start_phase(ts, c, &start));
    c.start_phase = start;
    if (start) {
      PetscCall(VecZeroEntries(f));
      PetscFunctionReturn(0);
    }
    {  // the configuration is the solver's; the Vec must be the increment it was moved by (see the top of the file)
      const PetscScalar *xv;
      const double alpha_f = 1 - c.dyn.af;
      double dev = 0, size = 0;
      PetscCall(VecGetArrayRead(xa, &xv));
      for (int d = 6 * s.node_begin_; d < 6 * s.node_end_; ++d) {
        dev = std::max(dev, std::abs(xv[d - 6 * s.node_begin_] - alpha_f * c.inc[d]));
        size = std::max(size, std::abs(alpha_f * c.inc[d]));
      }
      PetscCall(VecRestoreArrayRead(xa, &xv));
      double m[2] = {dev, size};
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, m, 2, MPI_DOUBLE, MPI_MAX, s.comm_));
      if (!(m[0] <= 1e-12 * m[1])) {
        std::ostringstream msg;
        msg << "-shell_dynamic ts: the residual was asked at a point the solver's configuration was not moved to (by "
            << m[0] << " of " << m[1] << "); the TS driver applies every correction itself (rotations composed) and "
            << "cannot be used with -shell_snes_fd, -shell_snes_mf, -shell_snes_test_jacobian or PETSc's line searches";
        c.refused = msg.str();
        // every rank takes this branch (the Allreduce above), so each raises it on its own: an error raised on a
        // communicator of several ranks makes PETSc's handler end every rank but the first (exit after a pause),
        // and the caller could not turn it into an exception there (found by shellfe_dynamic_np2)
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s", c.refused.c_str());
      }
    }
    try {
      s.internal(c.fint, false, 1, 0);
    } catch (const std::exception &e) {  // on every rank alike (internal()), so raised by each (see above)
      c.refused = std::string("shellfe internal force: ") + e.what();
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "%s", c.refused.c_str());
    }
    const int n = s.ndof_;
    c.r.resize(n), c.rr.resize(n), c.a1.resize(n), c.inertia.resize(n);
    s.dynamic_residual(c.dyn, *c.fe, c.inc, c.fint, c.r, c.a1, c.inertia);
    c.rn2 = s.constrained_residual(c.r, *c.pv, 1 - c.dyn.af, c.rr, c.gap);
    c.residual = std::sqrt(c.rn2) / s.residual_reference(norm2(*c.fe), norm2(c.fint), norm2(c.inertia));
    PetscScalar *fa;
    PetscCall(VecGetArray(f, &fa));
    for (int d = 6 * s.node_begin_; d < 6 * s.node_end_; ++d) fa[d - 6 * s.node_begin_] = -c.rr[d];
    PetscCall(VecRestoreArray(f, &fa));
    PetscFunctionReturn(0);
  }

  // dF/dX_a + shift_A dF/dA_a = K + shift_A M at the solver's configuration (the constraint rows row_scale).
  static PetscErrorCode jacobian(TS ts, PetscReal, Vec, Vec, Vec, PetscReal, PetscReal shift_a, Mat, Mat, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::TsContext &c = *s.ts_ctx_;
    SNES snes;
    PetscFunctionBeginUser;
    PetscCall(TSGetSNES(ts, &snes));
    PetscCall(SNESGetIterationNumber(snes, &c.jacobian_iter));
    c.jacobian_shift = shift_a;
    try {
      s.form_tangent(1, shift_a);  // linear analyses: assembled once per shift, then reused (assembly.cpp)
    } catch (const std::exception &e) {  // (as in residual)
      c.refused = std::string("shellfe tangent: ") + e.what();
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "%s", c.refused.c_str());
    }
    PetscFunctionReturn(0);
  }

  // The full Newton step, applied to the solver's configuration by Solver::update and summed in the unknown; taken
  // back when it was made with a kept Jacobian that persists across steps and the residual grew (as the SNES static
  // driver's line search): the configuration and the unknown stay, and converged() forces a new Jacobian.
  static PetscErrorCode line_search(SNESLineSearch ls, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::TsContext &c = *s.ts_ctx_;
    SNES snes;
    Vec X, F, Y, W, G;
    PetscReal xnorm, fnorm, ynorm;
    PetscInt it;
    const PetscScalar *ya;
    PetscFunctionBeginUser;
    PetscCall(SNESLineSearchGetSNES(ls, &snes));
    PetscCall(SNESLineSearchGetVecs(ls, &X, &F, &Y, &W, &G));
    PetscCall(SNESGetIterationNumber(snes, &it));
    PetscCall(VecWAXPY(W, -1.0, Y, X));
    PetscCall(VecScatterBegin(s.scatter_, Y, s.x_all_, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(s.scatter_, Y, s.x_all_, INSERT_VALUES, SCATTER_FORWARD));
    std::vector<double> dx(s.ndof_);
    PetscCall(VecGetArrayRead(s.x_all_, &ya));
    for (int d = 0; d < s.ndof_; ++d) dx[d] = -ya[d];  // SNES's step is X - Y: the correction is -Y
    PetscCall(VecRestoreArrayRead(s.x_all_, &ya));
    const bool kept_jacobian = c.jacobian_iter != it && c.lagged.persists;
    if (kept_jacobian) c.u_back = s.u_, c.R_back = s.R_, c.th_back = s.theta_, c.inc_back = c.inc;
    s.update(dx);
    for (int d = 0; d < s.ndof_; ++d) c.inc[d] += dx[d];
    // the round-off floor of the hand-written driver: a correction after the first below 1e-10 of the displacements
    double dmax = 0, umax = 0;
    for (int n = 0; n < s.N_; ++n) {
      umax = std::max(umax, s.u_[n].cwiseAbs().maxCoeff());
      for (int k = 0; k < 3; ++k) dmax = std::max(dmax, std::abs(dx[6 * n + k]));
    }
    c.negligible = it > 0 && dmax <= 1e-10 * std::max(umax, 1e-9 * s.model_scale());
    PetscCall(SNESComputeFunction(snes, W, G));
    if (kept_jacobian && c.residual > c.tested) {
      if (s.verbose_ && s.rank_ == 0) std::printf("shellfe:   correction with the kept Jacobian taken back\n");
      s.u_ = c.u_back, s.R_ = c.R_back, s.theta_ = c.th_back, c.inc = c.inc_back;
      c.residual = c.tested, c.gap = c.tested_gap;  // of X, which stays (and so does F)
      c.negligible = false;
      c.taken_back = true;
      PetscCall(SNESLineSearchGetNorms(ls, &xnorm, &fnorm, &ynorm));
      PetscCall(SNESLineSearchSetNorms(ls, xnorm, fnorm, 0.0));
      PetscCall(SNESLineSearchSetReason(ls, SNES_LINESEARCH_SUCCEEDED));
      PetscFunctionReturn(0);
    }
    PetscCall(VecCopy(W, X));
    PetscCall(VecCopy(G, F));
    PetscCall(VecNorm(X, NORM_2, &xnorm));
    PetscCall(VecNorm(F, NORM_2, &fnorm));
    PetscCall(VecNorm(Y, NORM_2, &ynorm));
    PetscCall(SNESLineSearchSetNorms(ls, xnorm, fnorm, ynorm));
    PetscCall(SNESLineSearchSetReason(ls, SNES_LINESEARCH_SUCCEEDED));
    PetscFunctionReturn(0);
  }

  // The hand-written driver's test (nonlinear_driver.cpp) on the last evaluation (the accepted point).
  static PetscErrorCode converged(SNES snes, PetscInt it, PetscReal, PetscReal, PetscReal, SNESConvergedReason *reason,
                                  void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    Solver::TsContext &c = *s.ts_ctx_;
    PetscInt maxit, maxf;
    PetscReal atol, rtol, stol;
    PetscFunctionBeginUser;
    *reason = SNES_CONVERGED_ITERATING;
    if (c.start_phase) {  // TSALPHA2's own start, not used (top of the file)
      *reason = SNES_CONVERGED_FNORM_ABS;
      PetscFunctionReturn(0);
    }
    PetscCall(SNESGetTolerances(snes, &atol, &rtol, &stol, &maxit, &maxf));
    c.prev_tested = it == 0 ? 0.0 : c.tested;
    c.tested = c.residual, c.tested_gap = c.gap;
    const bool taken_back = c.taken_back;
    c.taken_back = false;
    if (s.verbose_ && s.rank_ == 0)
      std::printf("shellfe:   ts newton %d  relative residual %.3e  constraint gap %.3e\n", (int)it, c.residual, c.gap);
    *reason = detail::newton_verdict(!c.linear_failure.empty(), c.residual, c.rn2 == 0 && !taken_back, c.negligible,
                                     s.problem_.analysis.tol, c.gap, 1e-12 * s.model_scale(), it, maxit);
    if (*reason != SNES_CONVERGED_ITERATING) PetscFunctionReturn(0);
    // modified Newton: the Jacobian of the next iteration (SNESComputeJacobian comes after this test)
    PetscCall(c.lagged.restore(snes));
    const bool stale_operator = !s.matrix_valid_ || s.matrix_ck_ != 1 || s.matrix_cm_ != c.jacobian_shift;
    const bool slow = it > 0 && c.lagged.converging_slowly(c.tested, c.prev_tested, s.tangent_refresh_);
    if ((it == 0 && stale_operator) || slow || taken_back) PetscCall(c.lagged.force(snes));
    PetscFunctionReturn(0);
  }

  // After every KSP solve: the hand-written driver's checks (linear_solver.cpp); a failure stops the SNES at its
  // next convergence test with the same message.
  static PetscErrorCode post_solve(KSP ksp, Vec b, Vec x, void *ctx) {
    Solver &s = *static_cast<Solver *>(ctx);
    PetscFunctionBeginUser;
    PetscCall(Solver::record_linear_solve(ksp, b, x, &s.ts_ctx_->linear_failure, &s.ts_ctx_->ksp_reason));
    PetscFunctionReturn(0);
  }
};

PetscErrorCode Solver::setup_ts() {
  const Analysis &an = problem_.analysis;
  SNES snes;
  SNESLineSearch ls;
  KSP ksp;
  TSType type;
  PetscFunctionBeginUser;
  ts_ctx_ = std::make_unique<TsContext>();
  PetscCall(TSCreate(comm_, &ts_));
  PetscCall(TSSetOptionsPrefix(ts_, "shell_"));
  PetscCall(TSSetType(ts_, TSALPHA2));
  PetscCall(TSSetProblemType(ts_, TS_NONLINEAR));
  PetscCall(TSAlpha2SetRadius(ts_, an.rho_inf));
  PetscCall(VecDuplicate(b_, &ts_x_));
  PetscCall(VecDuplicate(b_, &ts_v_));
  PetscCall(VecDuplicate(b_, &ts_f_));
  PetscCall(TS2SetSolution(ts_, ts_x_, ts_v_));
  PetscCall(TSSetI2Function(ts_, ts_f_, TsCallbacks::residual, this));
  PetscCall(TSSetI2Jacobian(ts_, A_, A_, TsCallbacks::jacobian, this));
  // one TSStep per advance(dt), the step given by the caller: no adaptivity, no end time
  PetscCall(TSSetMaxSteps(ts_, PETSC_MAX_INT - 1));
  PetscCall(TSSetExactFinalTime(ts_, TS_EXACTFINALTIME_STEPOVER));
  PetscCall(TSSetErrorIfStepFails(ts_, PETSC_FALSE));  // a failed step is reported as shellfe::Error (ts_step)
  PetscCall(TSGetSNES(ts_, &snes));
  PetscCall(SNESSetType(snes, SNESNEWTONLS));
  PetscCall(SNESSetConvergenceTest(snes, TsCallbacks::converged, this, NULL));
  PetscCall(SNESSetTolerances(snes, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, an.max_iter, 1000000000));
  PetscCall(SNESGetLineSearch(snes, &ls));
  PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHSHELL));
  PetscCall(SNESLineSearchShellSetUserFunc(ls, TsCallbacks::line_search, this));
  PetscCall(SNESGetKSP(snes, &ksp));
  PetscCall(KSPSetPostSolve(ksp, TsCallbacks::post_solve, this));
  // modified Newton of the shellfe options, as PETSc's lag (the PETSc options read below override)
  PetscCall(ts_ctx_->lagged.configure(snes, an.nonlinear && tangent_reuse_ > 0, tangent_reuse_, tangent_persists_));
  PetscCall(TSSetFromOptions(ts_));  // also the SNES's and the KSP's options (same prefix)
  PetscCall(ts_ctx_->lagged.read_options(snes));
  PetscCall(TSGetType(ts_, &type));
  if (std::string(type) != TSALPHA2)
    throw Error(std::string("-shell_ts_type ") + type + ": the TS dynamic driver (-shell_dynamic ts) is " + TSALPHA2 +
                " only");
  {
    SNESLineSearchType lt;
    PetscCall(SNESLineSearchGetType(ls, &lt));
    if (std::string(lt) != SNESLINESEARCHSHELL)
      throw Error(std::string("-shell_snes_linesearch_type ") + lt +
                  ": the TS dynamic driver (-shell_dynamic ts) applies every Newton correction itself (rotations "
                  "composed) in its own line search; allowed: shell (the default)");
  }
  PetscFunctionReturn(0);
}

Solver::Dynamic Solver::ts_coefficients(double dt) {
  PetscReal alpha_m, alpha_f, gamma, beta;
  petsc_check(TSAlpha2GetParams(ts_, &alpha_m, &alpha_f, &gamma, &beta), "TSAlpha2GetParams");
  Dynamic dyn{};
  dyn.dt = dt;
  dyn.am = 1 - alpha_m;  // Chung & Hulbert's alpha_m, alpha_f (solver_detail.h)
  dyn.af = 1 - alpha_f;
  dyn.gamma = gamma;
  dyn.beta = beta;
  return dyn;
}

SolveInfo Solver::ts_step(const std::vector<double> &fe, const std::vector<double> &pv, const Dynamic &dyn) {
  TsContext &c = *ts_ctx_;
  c.dyn = dyn;
  c.fe = &fe, c.pv = &pv;
  c.inc.assign(ndof_, 0.0);
  c.linear_failure.clear();
  c.refused.clear();
  c.negligible = false;
  c.start_phase = false;
  c.taken_back = false;
  c.jacobian_iter = -1;  // no Jacobian formed in this step yet (a kept one is of an earlier step)
  SNESConvergedReason reason = SNES_CONVERGED_ITERATING;
  TSConvergedReason ts_reason;
  PetscInt its = 0;
  auto run = [&]() -> PetscErrorCode {
    SNES snes;
    KSP ksp;
    PetscScalar *va;
    PetscInt step;
    PetscFunctionBeginUser;
    PetscCall(VecZeroEntries(ts_x_));  // the unknown is the step's increment
    PetscCall(VecGetArray(ts_v_, &va));
    for (int d = 6 * node_begin_; d < 6 * node_end_; ++d) va[d - 6 * node_begin_] = (*dyn.v0)[d];
    PetscCall(VecRestoreArray(ts_v_, &va));
    PetscCall(TSSetTime(ts_, time_));
    PetscCall(TSSetTimeStep(ts_, dyn.dt));
    PetscCall(TSGetSNES(ts_, &snes));
    PetscCall(SNESGetKSP(snes, &ksp));
    detail::set_mumps_null_pivot_threshold(ksp, null_pivot_cntl3_);  // before its first factorisation
    PetscCall(TSStep(ts_));
    PetscCall(TSGetConvergedReason(ts_, &ts_reason));
    PetscCall(SNESGetConvergedReason(snes, &reason));
    PetscCall(SNESGetIterationNumber(snes, &its));
    PetscCall(TSGetStepNumber(ts_, &step));
    if (ts_reason >= 0) PetscCall(TSMonitor(ts_, step, time_ + dyn.dt, ts_x_));  // -shell_ts_monitor (TSStep has none)
    PetscFunctionReturn(0);
  };
  const PetscErrorCode ierr = run();
  if (ierr && !c.refused.empty()) throw Error(c.refused);
  petsc_check(ierr, "TSStep");
  if (ts_reason < 0 || reason <= 0) {
    if (!c.linear_failure.empty()) throw Error(c.linear_failure);
    std::ostringstream s;
    s << "Newton (TS) did not converge: " << SNESConvergedReasons[reason] << " after " << its
      << " iterations, relative residual " << c.residual << " > tol " << problem_.analysis.tol
      << " (smaller time steps, or a larger max_iter)";
    throw Error(s.str());
  }
  // reactions: f_int + inertia - f_ext at the end of the step (the last evaluation is the accepted point)
  for (int d = 0; d < ndof_; ++d) reaction_full_[d] = c.fint[d] - support_force(d) + mass_[d] * c.a1[d] - fe[d];
  a_ = c.a1;
  SolveInfo info;
  info.iterations = (int)its;
  info.residual = c.residual;
  info.ksp_reason = c.ksp_reason;
  return info;
}

}  // namespace shellfe
