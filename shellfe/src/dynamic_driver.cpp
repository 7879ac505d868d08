// shellfe::Solver, dynamic driver: one implicit generalized-alpha step (Chung & Hulbert 1993). The iteration within
// the step is the Newton of nonlinear_driver.cpp with the effective operator and residual (default,
// -shell_dynamic native) or a PETSc TS of type TSALPHA2 (-shell_dynamic ts, ts_driver.cpp); both solve the same
// equations, built here (dynamic_residual), and share the start and the end of the step.
#include "solver_detail.h"

namespace shellfe {

void Solver::dynamic_residual(const Dynamic &dyn, const std::vector<double> &fe, const std::vector<double> &inc,
                              const std::vector<double> &fint, std::vector<double> &r, std::vector<double> &a1,
                              std::vector<double> &inertia) const {
  const double ck = 1 - dyn.af;
  for (int d = 0; d < ndof_; ++d) {
    const double fe_eff = (1 - dyn.af) * fe[d] + dyn.af * ((*dyn.fe0)[d] - (*dyn.fint0)[d]);
    a1[d] = (inc[d] - dyn.dt * (*dyn.v0)[d] - dyn.dt * dyn.dt * (0.5 - dyn.beta) * (*dyn.a0)[d]) / (dyn.beta * dyn.dt * dyn.dt);
    inertia[d] = mass_[d] * ((1 - dyn.am) * a1[d] + dyn.am * (*dyn.a0)[d]);
    r[d] = fe_eff - ck * fint[d] - inertia[d];
  }
}

SolveInfo Solver::advance(double dt) {
  if (!(dt > 0)) throw Error("advance: dt must be > 0");
  if (!(problem_.density > 0)) throw Error("advance: dynamic analysis needs material density > 0");
  Dynamic dyn;
  dyn.dt = dt;
  if (use_ts_) {
    dyn = ts_coefficients(dt);  // TSALPHA2's parameters (TSAlpha2SetRadius(rho_inf) unless overridden)
  } else {
    const double rho = problem_.analysis.rho_inf;
    dyn.am = (2 * rho - 1) / (rho + 1);
    dyn.af = rho / (rho + 1);
    dyn.gamma = 0.5 - dyn.am + dyn.af;
    dyn.beta = 0.25 * (1 - dyn.am + dyn.af) * (1 - dyn.am + dyn.af);
  }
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
    si = use_ts_ ? ts_step(fe, pv, dyn) : newton(fe, pv, &dyn);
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
