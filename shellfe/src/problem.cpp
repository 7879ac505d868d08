#include "shellfe/problem.h"

#include <cmath>
#include <sstream>

namespace shellfe {

static const char *kDofNames[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};

int dof_from_name(const std::string &name) {
  for (int k = 0; k < 6; ++k)
    if (name == kDofNames[k]) return k;
  throw Error("unknown dof '" + name + "' (allowed: ux uy uz rx ry rz)");
}

const char *dof_name(int dof) { return kDofNames[dof]; }

void Problem::clamp(const std::string &set) {
  for (int k = 0; k < 6; ++k) prescribed.push_back({set, k, 0.0});
}

const SupportSpring *Problem::spring_on(const std::string &set, int dof) const {
  for (const SupportSpring &s : springs)
    if (s.set == set && s.dof == dof) return &s;
  return nullptr;
}

static std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void Problem::validate() const {
  if (!(section.thickness > 0)) throw Error("material thickness " + num(section.thickness) + " is not allowed: must be > 0");
  if (!(section.E > 0)) throw Error("material E " + num(section.E) + " is not allowed: must be > 0");
  if (!(section.nu > -1 && section.nu < 0.5)) throw Error("material nu " + num(section.nu) + " is not allowed: must be in (-1, 0.5)");
  if (!(section.drill_alpha > 0)) throw Error("material drill " + num(section.drill_alpha) + " is not allowed: must be > 0");
  if (mesh.quads.empty()) throw Error("no elements: define a plate or read a mesh");
  for (auto &p : prescribed) mesh.node_set(p.set);
  for (auto &t : ties) {
    const auto &a = mesh.node_set(t.master), &b = mesh.node_set(t.slave);
    if (a.size() != b.size())
      throw Error("tie " + t.master + " " + t.slave + ": node sets differ in size (" + std::to_string(a.size()) + " vs " +
                  std::to_string(b.size()) + ")");
    if (t.dofs.empty()) throw Error("tie " + t.master + " " + t.slave + ": no dof given (allowed: ux uy uz rx ry rz)");
  }
  for (auto &s : springs) {
    mesh.node_set(s.set);
    if (!(s.k > 0) || !std::isfinite(s.k))
      throw Error("spring " + s.set + " " + dof_name(s.dof) + ": stiffness " + num(s.k) + " is not allowed: must be > 0 and finite");
    if (!std::isfinite(s.anchor)) throw Error("spring " + s.set + " " + dof_name(s.dof) + ": anchor must be finite");
    for (auto &p : prescribed)
      if (p.set == s.set && p.dof == s.dof)
        throw Error("spring " + s.set + " " + dof_name(s.dof) + ": that dof is also fixed (a dof is either prescribed or on a spring)");
    for (auto &o : springs)
      if (&o != &s && o.set == s.set && o.dof == s.dof)
        throw Error("spring " + s.set + " " + dof_name(s.dof) + ": given twice");
  }
  for (auto &l : loads) mesh.node_set(l.set);
  for (auto &s : surface_loads) mesh.element_set(s.set);
  if (analysis.steps < 1) throw Error("analysis steps " + std::to_string(analysis.steps) + " is not allowed: must be >= 1");
  if (analysis.max_iter < 1) throw Error("analysis max_iter must be >= 1");
  if (analysis.cutbacks < 0 || analysis.cutbacks > 20) throw Error("analysis cutbacks must be in 0..20");
  if (analysis.tangent_reuse < 0) throw Error("analysis tangent_reuse must be >= 0");
  if (!(analysis.tol > 0)) throw Error("analysis tol must be > 0");
  if (analysis.dynamic) {
    if (!(density > 0)) throw Error("dynamic analysis needs material density > 0");
    if (!(analysis.dt > 0)) throw Error("analysis dynamic dt " + num(analysis.dt) + " is not allowed: must be > 0");
    if (!(analysis.end_time > 0)) throw Error("analysis dynamic time must be > 0");
    if (!(analysis.rho_inf >= 0 && analysis.rho_inf <= 1)) throw Error("analysis rho_inf must be in [0, 1]");
  }
  for (size_t e = 0; e < mesh.quads.size(); ++e)
    for (int a = 0; a < 4; ++a)
      if (mesh.quads[e][a] < 0 || mesh.quads[e][a] >= (int)mesh.nodes.size())
        throw Error("element " + std::to_string(e) + " refers to a node that does not exist");
}

}  // namespace shellfe
