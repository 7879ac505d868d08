#include "shellfe/mesh.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace shellfe {

const std::vector<int> &Mesh::node_set(const std::string &name) const {
  auto it = node_sets.find(name);
  if (it == node_sets.end()) {
    std::string known;
    for (auto &kv : node_sets) known += " " + kv.first;
    throw Error("unknown node set '" + name + "' (defined:" + known + ")");
  }
  return it->second;
}

const std::vector<int> &Mesh::element_set(const std::string &name) const {
  auto it = element_sets.find(name);
  if (it == element_sets.end()) {
    std::string known;
    for (auto &kv : element_sets) known += " " + kv.first;
    throw Error("unknown element set '" + name + "' (defined:" + known + ")");
  }
  return it->second;
}

void Mesh::add_box_node_set(const std::string &name, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi) {
  const double tol = 1e-9 * std::max(1.0, (hi - lo).cwiseAbs().maxCoeff());
  std::vector<int> ids;
  for (int i = 0; i < (int)nodes.size(); ++i) {
    const Eigen::Vector3d &x = nodes[i];
    if ((x.array() >= lo.array() - tol).all() && (x.array() <= hi.array() + tol).all()) ids.push_back(i);
  }
  if (ids.empty()) throw Error("nodeset " + name + " box: no node inside the box");
  node_sets[name] = ids;
}

void Mesh::add_box_element_set(const std::string &name, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi) {
  const double tol = 1e-9 * std::max(1.0, (hi - lo).cwiseAbs().maxCoeff());
  std::vector<int> ids;
  for (int e = 0; e < (int)quads.size(); ++e) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) c += 0.25 * nodes[quads[e][a]];
    if ((c.array() >= lo.array() - tol).all() && (c.array() <= hi.array() + tol).all()) ids.push_back(e);
  }
  if (ids.empty()) throw Error("elemset " + name + " box: no element centroid inside the box");
  element_sets[name] = ids;
}

void add_plate(Mesh &mesh, const PlateSpec &p) {
  if (p.nu < 1 || p.nv < 1)
    throw Error("plate " + p.name + ": divisions must be >= 1 (got " + std::to_string(p.nu) + " " + std::to_string(p.nv) + ")");
  // The generator's node numbering is int, and a plate of more elements than this is a typing error (the solver
  // would need far more memory than any machine it runs on): refused here, before anything is allocated.
  constexpr long kMaxPlateElements = 1000000;
  if (static_cast<long>(p.nu) * p.nv > kMaxPlateElements)
    throw Error("plate " + p.name + ": divisions " + std::to_string(p.nu) + " " + std::to_string(p.nv) + " give " +
                std::to_string(static_cast<long>(p.nu) * p.nv) + " elements; allowed: at most " +
                std::to_string(kMaxPlateElements) + " per plate");
  if (!(p.length_u > 0) || !(p.length_v > 0) || !std::isfinite(p.length_u) || !std::isfinite(p.length_v))
    throw Error("plate " + p.name + ": size must be > 0 and finite");
  if (!p.origin.allFinite() || !p.axis_u.allFinite() || !p.axis_v.allFinite())
    throw Error("plate " + p.name + ": origin, axis_u and axis_v must be finite");
  const Eigen::Vector3d u = p.axis_u.normalized(), v = p.axis_v.normalized();
  if (p.axis_u.norm() == 0 || p.axis_v.norm() == 0 || std::abs(u.dot(v)) > 1e-9)
    throw Error("plate " + p.name + ": axis_u and axis_v must be non-zero and orthogonal");
  if (mesh.node_sets.count(p.name)) throw Error("plate " + p.name + ": name already used");
  const int base = (int)mesh.nodes.size();
  auto id = [&](int i, int j) { return base + j * (p.nu + 1) + i; };
  for (int j = 0; j <= p.nv; ++j)
    for (int i = 0; i <= p.nu; ++i)
      mesh.nodes.push_back(p.origin + (p.length_u * i / p.nu) * u + (p.length_v * j / p.nv) * v);
  std::vector<int> elems;
  for (int j = 0; j < p.nv; ++j)
    for (int i = 0; i < p.nu; ++i) {
      elems.push_back((int)mesh.quads.size());
      mesh.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  std::vector<int> all, u0, u1, v0, v1;
  for (int j = 0; j <= p.nv; ++j)
    for (int i = 0; i <= p.nu; ++i) all.push_back(id(i, j));
  for (int j = 0; j <= p.nv; ++j) {
    u0.push_back(id(0, j));
    u1.push_back(id(p.nu, j));
  }
  for (int i = 0; i <= p.nu; ++i) {
    v0.push_back(id(i, 0));
    v1.push_back(id(i, p.nv));
  }
  mesh.node_sets[p.name] = all;
  mesh.node_sets[p.name + ".u0"] = u0;
  mesh.node_sets[p.name + ".u1"] = u1;
  mesh.node_sets[p.name + ".v0"] = v0;
  mesh.node_sets[p.name + ".v1"] = v1;
  mesh.element_sets[p.name] = elems;
}

void read_quad_mesh(Mesh &mesh, const std::string &path) {
  std::ifstream in(path);
  if (!in) throw Error("mesh: cannot open file '" + path + "'");
  std::unordered_map<long, int> node_of_id, elem_of_id;
  const int node_base = (int)mesh.nodes.size();
  int lineno = 0;
  std::string line;
  auto next = [&](std::istringstream &ss) -> bool {
    while (std::getline(in, line)) {
      ++lineno;
      auto h = line.find('#');
      if (h != std::string::npos) line.erase(h);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      ss.clear();
      ss.str(line);
      return true;
    }
    return false;
  };
  auto fail = [&](const std::string &what) {
    throw Error("mesh " + path + " line " + std::to_string(lineno) + ": " + what);
  };
  std::istringstream ss;
  while (next(ss)) {
    std::string kw;
    long count = -1;
    ss >> kw;
    if (kw == "nodes") {
      if (!(ss >> count) || count < 1) fail("'nodes' needs a count >= 1");
      for (long k = 0; k < count; ++k) {
        if (!next(ss)) fail("file ends inside the node block");
        long id;
        double x, y, z;
        if (!(ss >> id >> x >> y >> z)) fail("node line must be: id x y z");
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) fail("node " + std::to_string(id) + ": coordinates must be finite");
        if (node_of_id.count(id)) fail("duplicate node id " + std::to_string(id));
        node_of_id[id] = (int)mesh.nodes.size();
        mesh.nodes.emplace_back(x, y, z);
      }
    } else if (kw == "quads") {
      if (!(ss >> count) || count < 1) fail("'quads' needs a count >= 1");
      for (long k = 0; k < count; ++k) {
        if (!next(ss)) fail("file ends inside the quad block");
        long id, n[4];
        if (!(ss >> id >> n[0] >> n[1] >> n[2] >> n[3])) fail("quad line must be: id n1 n2 n3 n4");
        std::array<int, 4> q;
        for (int a = 0; a < 4; ++a) {
          auto it = node_of_id.find(n[a]);
          if (it == node_of_id.end()) fail("quad " + std::to_string(id) + " uses unknown node " + std::to_string(n[a]));
          q[a] = it->second;
        }
        if (elem_of_id.count(id)) fail("duplicate quad id " + std::to_string(id));
        elem_of_id[id] = (int)mesh.quads.size();
        mesh.quads.push_back(q);
      }
    } else if (kw == "nodeset" || kw == "elemset") {
      std::string name;
      if (!(ss >> name >> count) || count < 1) fail("'" + kw + "' needs: name count (count >= 1) then the ids");
      std::vector<int> ids;
      while ((long)ids.size() < count) {
        if (!next(ss)) fail("file ends inside " + kw + " " + name);
        long id;
        while ((long)ids.size() < count && ss >> id) {
          auto &map = kw == "nodeset" ? node_of_id : elem_of_id;
          auto it = map.find(id);
          if (it == map.end()) fail(kw + " " + name + ": unknown id " + std::to_string(id));
          ids.push_back(it->second);
        }
        // a word that is not an id stops the extraction before the end of the line
        std::string word;
        if ((long)ids.size() < count && !ss.eof() && (ss.clear(), ss >> word))
          fail(kw + " " + name + ": '" + word + "' is not an id (allowed: the integer ids of the " +
               (kw == "nodeset" ? "nodes" : "quads") + " block)");
      }
      (kw == "nodeset" ? mesh.node_sets : mesh.element_sets)[name] = ids;
    } else {
      fail("unknown keyword '" + kw + "' (allowed: nodes, quads, nodeset, elemset)");
    }
  }
  if ((int)mesh.nodes.size() == node_base) throw Error("mesh " + path + ": no nodes");
}

}  // namespace shellfe
