// shellfe::Solver, restart: save_state / restore_state, everything the next solve or step depends on as doubles.
#include <string>

#include "solver_detail.h"

namespace shellfe {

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
  struct_valid_ = false;
  tangent_age_ = 0;
}

}  // namespace shellfe
