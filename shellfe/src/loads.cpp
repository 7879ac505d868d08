// shellfe::Solver, loads and mass: the problem's nodal and surface loads, the lumped masses, the partner forces,
// the interface springs, the load factor, and the targets of the next solve or step they make together.
#include <algorithm>
#include <cmath>

#include "solver_detail.h"

namespace shellfe {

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

void Solver::load_targets(std::vector<double> &fe, std::vector<double> &pv) const {
  fe.resize(ndof_);
  pv.resize(ndof_);
  for (int d = 0; d < ndof_; ++d) {
    fe[d] = lambda_ * load_base_[d] + partner_[d];
    pv[d] = pres_absolute_[d] ? pres_base_[d] : lambda_ * pres_base_[d];
  }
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

void Solver::set_interface_springs(const std::vector<double> &k, const std::vector<double> &u0) {
  // Modified Newton may keep a tangent formed with the previous springs (-shell_tangent_reuse_persists): the
  // residual has the new ones, the iteration converges to the same state, the tangent is refreshed if it slows.
  const bool keep_tangent = problem_.analysis.nonlinear && tangent_reuse_ > 0 && tangent_persists_;
  springs_changed_ = true;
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

}  // namespace shellfe
