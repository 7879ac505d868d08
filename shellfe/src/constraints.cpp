// shellfe::Solver, constraints: which dofs are free, prescribed or slaves of a master (ties, rigid support
// springs), the prescribed values, and the support springs (problem.springs) with their anchors.
#include <cmath>

#include "solver_detail.h"

namespace shellfe {

int Solver::root_dof(int d) const {
  while (kind_[d] == 2) d = master_[d];  // chains of ties end at one master
  return d;
}

std::vector<Solver::SpringDof> Solver::spring_dofs(const SupportSpring &sp) const {
  const auto &ids = problem_.mesh.node_set(sp.set);
  std::vector<SpringDof> out;
  if (sp.rigid) {
    // the set moves as one body: one dof, the first node's (or the master it is tied to)
    out.push_back({ids[0], root_dof(6 * ids[0] + sp.dof)});
  } else {
    for (int n : ids) out.push_back({n, 6 * n + sp.dof});
  }
  return out;
}

void Solver::setup_constraints() {
  kind_.assign(ndof_, 0);
  master_.assign(ndof_, -1);
  slaves_of_.assign(ndof_, {});
  pres_base_.assign(ndof_, 0.0);
  pres_applied_.assign(ndof_, 0.0);
  pres_absolute_.assign(ndof_, 0);
  const Mesh &m = problem_.mesh;
  for (const auto &p : problem_.prescribed)
    for (int n : m.node_set(p.set)) {
      kind_[6 * n + p.dof] = 1;
      pres_base_[6 * n + p.dof] = p.value;
    }
  for (const auto &t : problem_.ties) {
    const auto &a = m.node_set(t.master), &b = m.node_set(t.slave);
    for (size_t k = 0; k < a.size(); ++k)
      for (int c : t.dofs) {
        int md = 6 * a[k] + c;
        const int sd = 6 * b[k] + c;
        if (md == sd) continue;
        md = root_dof(md);
        if (kind_[sd] == 1)
          throw Error("tie " + t.master + " " + t.slave + ": dof " + dof_name(c) + " of slave node " + std::to_string(b[k]) +
                      " is also prescribed (prescribe the master instead)");
        if (kind_[sd] == 2) {
          if (master_[sd] == md) continue;
          throw Error("tie " + t.master + " " + t.slave + ": slave node " + std::to_string(b[k]) + " dof " + dof_name(c) +
                      " is already tied to another node");
        }
        if (md == sd) continue;
        kind_[sd] = 2;
        master_[sd] = md;
      }
  }
  // rigid support springs: the set moves as one body in the spring's dof (its nodes follow the set's first node)
  for (const SupportSpring &sp : problem_.springs) {
    if (!sp.rigid) continue;
    const auto &ids = m.node_set(sp.set);
    const int md = spring_dofs(sp)[0].dof;
    for (size_t k = 1; k < ids.size(); ++k) {
      const int sd = 6 * ids[k] + sp.dof;
      if (root_dof(sd) == md) continue;  // already moves with the first node (e.g. through a tie)
      if (kind_[sd] != 0)
        throw Error("spring " + sp.set + " " + dof_name(sp.dof) + " rigid: node " + std::to_string(ids[k]) +
                    " is already prescribed or tied to another node in that dof");
      kind_[sd] = 2;
      master_[sd] = md;
    }
  }
  for (int d = 0; d < ndof_; ++d)
    if (kind_[d] == 2) {
      master_[d] = root_dof(master_[d]);  // resolve a master that became a slave later
      slaves_of_[master_[d]].push_back(d);
    }
  support_k_.assign(ndof_, 0.0);
  support_a_.assign(ndof_, 0.0);
  for (const SupportSpring &sp : problem_.springs)
    for (const SpringDof &s : spring_dofs(sp)) {
      if (kind_[s.dof] != 0)
        throw Error("spring " + sp.set + " " + dof_name(sp.dof) + ": node " + std::to_string(s.node) +
                    " is prescribed or tied in that dof (a spring needs a free dof)");
      support_k_[s.dof] += sp.k;
      support_a_[s.dof] = sp.anchor;
    }
  // the dofs that carry a support spring, so that the assembly visits only them
  sprung_dofs_.clear();
  for (int d = 0; d < ndof_; ++d)
    if (support_k_[d] != 0) sprung_dofs_.push_back(d);
}

void Solver::set_spring_anchor(const std::string &set, int dof, double value) {
  const SupportSpring *sp = problem_.spring_on(set, dof);
  if (!sp) throw Error("set_spring_anchor: node set '" + set + "' has no support spring in " + dof_name(dof));
  if (!std::isfinite(value)) throw Error("set_spring_anchor: anchor must be finite");
  for (const SpringDof &s : spring_dofs(*sp)) support_a_[s.dof] = value;
}

double Solver::support_force(int d) const {
  return support_k_.empty() || support_k_[d] == 0 ? 0.0 : support_k_[d] * (dof_value(d) - support_a_[d]);
}

void Solver::set_prescribed(const std::string &set, int dof, double value) {
  if (dof < 0 || dof > 5) throw Error("set_prescribed: dof must be 0..5");
  for (int n : problem_.mesh.node_set(set)) {
    if (kind_[6 * n + dof] != 1)
      throw Error("set_prescribed: node set '" + set + "' has no prescribed " + dof_name(dof) + " in the problem");
    pres_base_[6 * n + dof] = value;
    pres_absolute_[6 * n + dof] = 1;
  }
}

}  // namespace shellfe
