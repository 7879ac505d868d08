// shellfe::Solver, dynamic driver: one implicit generalized-alpha step (Chung & Hulbert 1993); the iteration
// within the step is the Newton of nonlinear_driver.cpp with the effective operator and residual.
#include "solver_detail.h"

namespace shellfe {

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
  std::vector<double> fe, pv;
  load_targets(fe, pv);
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

}  // namespace shellfe
