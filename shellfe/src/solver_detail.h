// Private to shellfe/src: what the files of shellfe::Solver (solver.cpp, constraints.cpp, loads.cpp, assembly.cpp,
// linear_solver.cpp, nonlinear_driver.cpp, snes_driver.cpp, dynamic_driver.cpp, ts_driver.cpp, state_io.cpp) share
// and callers must not see.
#pragma once
#include <petscsys.h>

#include <cmath>
#include <string>
#include <vector>

#include "shellfe/solver.h"

namespace shellfe {
namespace detail {

// Turns a PETSc error code into a shellfe::Error at the boundary between PETSc-style and C++ code.
inline void petsc_check(PetscErrorCode ierr, const char *what) {
  if (ierr) throw Error(std::string("PETSc call failed in ") + what + " (error code " + std::to_string((int)ierr) + ")");
}

inline double norm2(const std::vector<double> &v) {
  double s = 0;
  for (double a : v) s += a * a;
  return std::sqrt(s);
}

// MUMPS (mumps_checks.cpp): the meaning of a MUMPS error code INFOG(1) < 0 (with INFOG(2)) for the failure
// message, the refusal (shellfe::Error) of a PETSc ordering option with MUMPS as the factorisation package, and the
// null-pivot threshold.
std::string mumps_error_text(PetscInt infog1, PetscInt infog2);
void check_mumps_ordering(KSP ksp);
// The MUMPS null-pivot threshold CNTL(3) for shells of thickness t whose largest element side is h_max, and its
// setting on the factor of a KSP with operators (unless -shell_mat_mumps_cntl_3 is given; not MUMPS: nothing).
double mumps_null_pivot_threshold(double thickness, double h_max);
void set_mumps_null_pivot_threshold(KSP ksp, double cntl3);

// Events for -log_view (bench/fe_exchange): the element loop for the internal force alone and for the tangent with
// its assembly; the factorisation and the solves are PETSc's own events (MatLUFactorNum, MatSolve). Registered
// once by the first Solver (solver.cpp), used by the assembly (assembly.cpp).
extern PetscLogEvent ev_force, ev_tangent, ev_spring_refresh;

// The verdict of the PETSc drivers' convergence tests (snes_driver.cpp, ts_driver.cpp), the hand-written Newton's
// rules: a failed linear solve or a non-finite residual stops the iteration; converged when the relative residual
// is at tol, exactly zero, or below 1e-5 with a correction under the round-off floor (negligible), and the
// constraint gap within gap_tol; else too many iterations, or diverging above 1e12.
inline SNESConvergedReason newton_verdict(bool linear_failed, double residual, bool exact, bool negligible,
                                          double tol, double gap, double gap_tol, PetscInt it, PetscInt maxit) {
  if (linear_failed) return SNES_DIVERGED_LINEAR_SOLVE;
  if (!std::isfinite(residual)) return SNES_DIVERGED_FNORM_NAN;
  if ((residual <= tol || exact || (negligible && residual <= 1e-5)) && gap <= gap_tol) return SNES_CONVERGED_FNORM_ABS;
  if (it >= maxit) return SNES_DIVERGED_MAX_IT;
  if (residual > 1e12) return SNES_DIVERGED_DTOL;
  return SNES_CONVERGED_ITERATING;
}

// Modified Newton on a SNES with a lagged Jacobian (both PETSc drivers: snes_driver.cpp, ts_driver.cpp): the
// shellfe options mapped onto PETSc's lag, and the forced refresh. force() makes the next SNESComputeJacobian form
// a new Jacobian: lag -2, which PETSc forms once and then turns into -1 (never again); restore() puts the
// configured lag back once that has happened. Nothing to force with lag 1 (a new Jacobian every iteration) or when
// one is forced already.
struct LaggedJacobian {
  PetscInt lag = 1;                  // -shell_snes_lag_jacobian as configured, restored after a forced new Jacobian
  bool forced = false;               // a new Jacobian was forced (lag -2): restore `lag` once it is formed
  PetscBool persists = PETSC_FALSE;  // the lagged Jacobian persists across solves (-shell_snes_lag_jacobian_persists)
  PetscBool refresh = PETSC_TRUE;    // -shell_snes_lag_refresh: a new Jacobian when an iteration converges slowly

  // Before SNESSetFromOptions: modified Newton (tangent_reuse K > 0 of a nonlinear analysis) as lag K + 1, the
  // lag persisting if persists_default (-shell_tangent_reuse_persists); the PETSc options read later override.
  PetscErrorCode configure(SNES snes, bool modified, int tangent_reuse, bool persists_default) {
    PetscFunctionBeginUser;
    PetscCall(SNESSetLagJacobian(snes, modified ? tangent_reuse + 1 : 1));
    persists = modified && persists_default ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsGetBool(NULL, "shell_", "-snes_lag_jacobian_persists", &persists, NULL));
    PetscCall(SNESSetLagJacobianPersists(snes, persists));
    PetscFunctionReturn(0);
  }
  // After SNESSetFromOptions: the lag in force and -shell_snes_lag_refresh.
  PetscErrorCode read_options(SNES snes) {
    PetscFunctionBeginUser;
    PetscCall(SNESGetLagJacobian(snes, &lag));
    PetscCall(PetscOptionsGetBool(NULL, "shell_", "-snes_lag_refresh", &refresh, NULL));
    PetscFunctionReturn(0);
  }
  PetscErrorCode force(SNES snes) {
    PetscInt now;
    PetscFunctionBeginUser;
    PetscCall(SNESGetLagJacobian(snes, &now));
    if (now == 1 || now == -2) PetscFunctionReturn(0);
    PetscCall(SNESSetLagJacobian(snes, -2));
    forced = true;
    PetscFunctionReturn(0);
  }
  PetscErrorCode restore(SNES snes) {
    PetscInt now;
    PetscFunctionBeginUser;
    if (!forced) PetscFunctionReturn(0);
    PetscCall(SNESGetLagJacobian(snes, &now));
    if (now == -1) {
      PetscCall(SNESSetLagJacobian(snes, lag));
      forced = false;
    }
    PetscFunctionReturn(0);
  }
  // modified Newton's refresh: the kept Jacobian reduced the residual by less than `ratio` in the last iteration
  bool converging_slowly(double tested, double prev_tested, double ratio) const {
    return refresh && lag > 1 && !(tested < ratio * prev_tested);
  }
};

}  // namespace detail

// Generalized-alpha coefficients and the start-of-step state (Chung & Hulbert 1993, J. Appl. Mech. 60:371): set by
// advance (dynamic_driver.cpp), read by the residual of both dynamic drivers (dynamic_residual). am, af are Chung &
// Hulbert's (M a_{n+1-am}, f(n+1-af)); PETSc's TSALPHA2 calls 1 - am, 1 - af alpha_m, alpha_f.
struct Solver::Dynamic {
  double dt, am, af, beta, gamma;
  const std::vector<double> *v0, *a0, *fint0, *fe0;
};

// What the TS driver's callbacks (ts_driver.cpp) share during one dynamic step.
struct Solver::TsContext {
  Dynamic dyn{};                                            // the step's coefficients and start-of-step state
  const std::vector<double> *fe = nullptr, *pv = nullptr;  // the step's targets
  std::vector<double> inc;                                 // the step's increment, as the Newton corrections summed
  std::vector<double> fint, r, rr, a1, inertia;            // of the last residual evaluation
  double residual = 0, gap = 0, rn2 = 0;  // relative residual (free rows), constraint gap, squared free norm
  bool negligible = false;                // the last correction was below the round-off floor (nonlinear_driver)
  bool start_phase = false;               // TSALPHA2's own start (backward-Euler half steps), answered with F = 0
  std::string linear_failure, ksp_reason;
  std::string refused;  // why the residual or the tangent could not be evaluated (ts_driver.cpp), for advance's
                        // exception
  // modified Newton (tangent_reuse K > 0, nonlinear): the SNES's lagged Jacobian, as in SnesContext below
  double tested = 0, prev_tested = 0, tested_gap = 0;  // relative residual and gap at the last two tests
  PetscInt jacobian_iter = -1;   // the SNES iteration at which the Jacobian was last formed (this step)
  double jacobian_shift = -1;    // TSALPHA2's shift the Jacobian in A_ was formed with
  bool taken_back = false;       // the line search took this iteration's correction back
  std::vector<Vec3> u_back, th_back;  // the configuration before a correction with a kept Jacobian
  std::vector<Mat3> R_back;
  std::vector<double> inc_back;
  detail::LaggedJacobian lagged;  // the SNES's lag (persisting: across steps)
};

// What the SNES driver's callbacks (snes_driver.cpp) share during one static solve.
struct Solver::SnesContext {
  const std::vector<double> *fe = nullptr, *pv = nullptr;  // the load step's targets
  // the base configuration the SNES unknown is an increment from (rebased every iteration, snes_driver.cpp)
  std::vector<Vec3> base_u, base_th;
  std::vector<Mat3> base_R;
  std::vector<double> inc, fint, r, rr;  // of the last residual evaluation
  double residual = 0, gap = 0;          // relative residual (free rows) and constraint gap of the last evaluation
  double tested = 0, prev_tested = 0;    // relative residuals at the last two convergence tests
  double tested_gap = 0;                 // constraint gap at the last convergence test
  PetscInt jacobian_iter = -1;           // the SNES iteration at which the Jacobian was last formed
  bool taken_back = false;               // the line search took this iteration's correction back
  Vec x_eval = nullptr;                  // the unknown of the last residual evaluation
  bool eval_valid = false;               // fint above is of the current unknown relative to the current base
  std::string linear_failure, ksp_reason;
  std::string element_failure;  // an element's error in a callback (snes_driver.cpp), for solve_static's exception
  detail::LaggedJacobian lagged;  // the SNES's lag (persisting: across solves)
};

}  // namespace shellfe
