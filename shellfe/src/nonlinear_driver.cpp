// shellfe::Solver, nonlinear driver: the Newton iteration (full, or modified Newton with the tangent reuse),
// the co-rotational update, and the static solve: load ramp, cutbacks, the retry without what modified Newton
// carries over, and the predictor between static solves.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "solver_detail.h"

namespace shellfe {

using detail::norm2;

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

double Solver::constrained_residual(const std::vector<double> &r, const std::vector<double> &pv, double ck,
                                    std::vector<double> &rr, double &gap) const {
  double rn2 = 0;
  gap = 0;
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
  return rn2;
}

double Solver::model_scale() const {
  double scale_u = 0;
  for (const Vec3 &p : X_) scale_u = std::max(scale_u, p.cwiseAbs().maxCoeff());
  return std::max(scale_u, 1.0);
}

double Solver::residual_reference(double fe_norm, double fint_norm, double inertia_norm) const {
  // the residual is relative to the forces present; with (almost) none (an unloaded start), relative to the force
  // of a displacement of 1e-12 of the structure's size, so that round-off does not read as "not converged"
  return std::max({fe_norm, fint_norm, inertia_norm, 1e-12 * row_scale_ * model_scale(), 1e-300});
}

SolveInfo Solver::newton(const std::vector<double> &fe, const std::vector<double> &pv, const Dynamic *dyn) {
  const Analysis &an = problem_.analysis;
  SolveInfo info;
  std::vector<double> fint, r(ndof_), rr(ndof_), dx, inc(ndof_, 0.0), inertia(ndof_, 0.0), a1(ndof_, 0.0);
  const double ck = dyn ? 1 - dyn->af : 1.0;
  const double cm = dyn ? (1 - dyn->am) / (dyn->beta * dyn->dt * dyn->dt) : 0.0;
  const double scale_u = model_scale();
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
    // effective residual r = f_ext_eff - ck f_int - inertia (dynamic: dynamic_driver.cpp)
    if (dyn)
      dynamic_residual(*dyn, fe, inc, fint, r, a1, inertia);
    else
      for (int d = 0; d < ndof_; ++d) r[d] = fe[d] - ck * fint[d] - inertia[d];
    double gap = 0;
    const double rn2 = constrained_residual(r, pv, ck, rr, gap);
    const double ref = residual_reference(norm2(fe), norm2(fint), norm2(inertia));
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
      form_tangent(ck, cm);  // (linear mode: assembled once and reused)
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
    struct_valid_ = false;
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
  std::vector<double> fe_target, pv_target, fe(ndof_), pv(ndof_);
  load_targets(fe_target, pv_target);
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
  if (depth <= 0) return static_newton(fe1, pv1);
  const std::vector<Vec3> u0 = u_, th0 = theta_;
  const std::vector<Mat3> R0 = R_;
  try {
    return static_newton(fe1, pv1);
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

}  // namespace shellfe
