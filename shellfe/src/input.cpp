#include "shellfe/input.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace shellfe {
namespace {

struct Line {
  std::vector<std::string> w;
  int no;
  std::string where;
  [[noreturn]] void fail(const std::string &msg) const {
    throw Error(where + " line " + std::to_string(no) + ": " + w[0] + ": " + msg);
  }
  double num(size_t i, const std::string &what) const {
    if (i >= w.size()) fail("missing value for " + what);
    try {
      size_t pos;
      double v = std::stod(w[i], &pos);
      if (pos != w[i].size()) throw std::invalid_argument("");
      if (!std::isfinite(v)) throw std::out_of_range("");
      return v;
    } catch (const std::exception &) {
      fail(what + " '" + w[i] + "' is not a finite number");
    }
  }
  int integer(size_t i, const std::string &what) const {
    double v = num(i, what);
    if (v != std::floor(v) || std::abs(v) > 2147483647.0) fail(what + " '" + w[i] + "' is not an integer (32-bit)");
    return (int)v;
  }
  Eigen::Vector3d vec(size_t i, const std::string &what) const {
    return Eigen::Vector3d(num(i, what), num(i + 1, what), num(i + 2, what));
  }
  // Six numbers from word i on: xlo xhi ylo yhi zlo zhi (the box of `nodeset ... box` and `elemset ... box`).
  void box(size_t i, Eigen::Vector3d &lo, Eigen::Vector3d &hi) const {
    lo = Eigen::Vector3d(num(i, "xlo"), num(i + 2, "ylo"), num(i + 4, "zlo"));
    hi = Eigen::Vector3d(num(i + 1, "xhi"), num(i + 3, "yhi"), num(i + 5, "zhi"));
  }
  const std::string &str(size_t i, const std::string &what) const {
    if (i >= w.size()) fail("missing " + what);
    return w[i];
  }
};

}  // namespace

Problem parse_input(const std::string &text, const std::string &origin) {
  Problem p;
  std::istringstream in(text);
  std::string raw;
  int no = 0;
  bool have_material = false;
  // node-set definitions by box are resolved after all meshes exist, in order
  struct Deferred {
    Line l;
  };
  std::vector<Line> lines;
  while (std::getline(in, raw)) {
    ++no;
    auto h = raw.find('#');
    if (h != std::string::npos) raw.erase(h);
    std::istringstream ss(raw);
    Line l{{}, no, origin};
    std::string t;
    while (ss >> t) l.w.push_back(t);
    if (!l.w.empty()) lines.push_back(l);
  }
  for (const Line &l : lines) {
    const std::string &cmd = l.w[0];
    if (cmd == "material") {
      have_material = true;
      bool E = false, t = false;
      for (size_t i = 1; i < l.w.size(); i += 2) {
        const std::string &k = l.w[i];
        const double v = l.num(i + 1, k);
        if (k == "E") p.section.E = v, E = true;
        else if (k == "nu") p.section.nu = v;
        else if (k == "thickness") p.section.thickness = v, t = true;
        else if (k == "density") p.density = v;
        else if (k == "drill") p.section.drill_alpha = v;
        else l.fail("unknown keyword '" + k + "' (allowed: E nu thickness density drill)");
      }
      if (!E || !t) l.fail("E and thickness are required");
      if (!(p.section.thickness > 0)) {
        std::ostringstream v;
        v << p.section.thickness;
        l.fail("thickness " + v.str() + " is not allowed: must be > 0");
      }
    } else if (cmd == "plate") {
      PlateSpec s;
      s.name = l.str(1, "plate name");
      bool size = false, div = false;
      for (size_t i = 2; i < l.w.size();) {
        const std::string &k = l.w[i];
        if (k == "origin") s.origin = l.vec(i + 1, k), i += 4;
        else if (k == "axis_u") s.axis_u = l.vec(i + 1, k), i += 4;
        else if (k == "axis_v") s.axis_v = l.vec(i + 1, k), i += 4;
        else if (k == "size") s.length_u = l.num(i + 1, k), s.length_v = l.num(i + 2, k), i += 3, size = true;
        else if (k == "divisions") s.nu = l.integer(i + 1, k), s.nv = l.integer(i + 2, k), i += 3, div = true;
        else l.fail("unknown keyword '" + k + "' (allowed: origin axis_u axis_v size divisions)");
      }
      if (!size || !div) l.fail("'size Lu Lv' and 'divisions nu nv' are required");
      try {
        add_plate(p.mesh, s);
      } catch (const Error &e) {
        l.fail(e.what());
      }
    } else if (cmd == "mesh") {
      try {
        read_quad_mesh(p.mesh, l.str(1, "file name"));
      } catch (const Error &e) {
        l.fail(e.what());
      }
    } else if (cmd == "nodeset") {
      const std::string &name = l.str(1, "set name");
      const std::string &how = l.str(2, "'box' or 'nodes'");
      if (how == "box") {
        Eigen::Vector3d lo, hi;
        l.box(3, lo, hi);
        try {
          p.mesh.add_box_node_set(name, lo, hi);
        } catch (const Error &e) {
          l.fail(e.what());
        }
      } else if (how == "nodes") {
        std::vector<int> ids;
        for (size_t i = 3; i < l.w.size(); ++i) {
          int n = l.integer(i, "node index");
          if (n < 0 || n >= (int)p.mesh.nodes.size())
            l.fail("node index " + std::to_string(n) + " out of range 0.." + std::to_string((int)p.mesh.nodes.size() - 1));
          ids.push_back(n);
        }
        if (ids.empty()) l.fail("no node given");
        p.mesh.node_sets[name] = ids;
      } else {
        l.fail("unknown kind '" + how + "' (allowed: box nodes)");
      }
    } else if (cmd == "elemset") {
      const std::string &name = l.str(1, "set name");
      const std::string &how = l.str(2, "'box'");
      if (how != "box") l.fail("unknown kind '" + how + "' (allowed: box)");
      Eigen::Vector3d lo, hi;
      l.box(3, lo, hi);
      try {
        p.mesh.add_box_element_set(name, lo, hi);
      } catch (const Error &e) {
        l.fail(e.what());
      }
    } else if (cmd == "fix") {
      const std::string &set = l.str(1, "node set");
      try {
        p.mesh.node_set(set);
      } catch (const Error &e) {
        l.fail(e.what());
      }
      if (l.w.size() < 3) l.fail("needs 'clamp', 'pin' or dof value pairs (ux uy uz rx ry rz)");
      for (size_t i = 2; i < l.w.size();) {
        const std::string &k = l.w[i];
        if (k == "clamp") {
          p.clamp(set);
          ++i;
        } else if (k == "pin") {
          for (int c = 0; c < 3; ++c) p.prescribed.push_back({set, c, 0.0});
          ++i;
        } else {
          int d;
          try {
            d = dof_from_name(k);
          } catch (const Error &e) {
            l.fail(std::string(e.what()) + " or clamp/pin");
          }
          p.prescribed.push_back({set, d, l.num(i + 1, k)});
          i += 2;
        }
      }
    } else if (cmd == "tie") {
      Tie t;
      t.master = l.str(1, "master node set");
      t.slave = l.str(2, "slave node set");
      for (const auto &s : {t.master, t.slave}) try {
          p.mesh.node_set(s);
        } catch (const Error &e) {
          l.fail(e.what());
        }
      for (size_t i = 3; i < l.w.size(); ++i) try {
          t.dofs.push_back(dof_from_name(l.w[i]));
        } catch (const Error &e) {
          l.fail(e.what());
        }
      if (t.dofs.empty()) l.fail("no dof given (allowed: ux uy uz rx ry rz)");
      p.ties.push_back(t);
    } else if (cmd == "spring") {
      // spring NODESET DOF K [rigid] [anchor VALUE]
      SupportSpring sp;
      sp.set = l.str(1, "node set");
      try {
        p.mesh.node_set(sp.set);
        sp.dof = dof_from_name(l.str(2, "dof"));
      } catch (const Error &e) {
        l.fail(e.what());
      }
      sp.k = l.num(3, "stiffness k");
      if (!(sp.k > 0) || !std::isfinite(sp.k)) l.fail("stiffness '" + l.w[3] + "' not allowed: must be > 0 and finite");
      for (size_t i = 4; i < l.w.size();) {
        if (l.w[i] == "rigid") sp.rigid = true, ++i;
        else if (l.w[i] == "anchor") sp.anchor = l.num(i + 1, "anchor"), i += 2;
        else l.fail("unknown keyword '" + l.w[i] + "' (allowed: rigid anchor)");
      }
      p.springs.push_back(sp);
    } else if (cmd == "force") {
      NodalLoad f;
      f.set = l.str(1, "node set");
      try {
        p.mesh.node_set(f.set);
      } catch (const Error &e) {
        l.fail(e.what());
      }
      const std::string &mode = l.str(2, "'each' or 'total'");
      if (mode != "each" && mode != "total") l.fail("mode '" + mode + "' not allowed (allowed: each total)");
      f.total = mode == "total";
      if (l.w.size() != 6 && l.w.size() != 9) l.fail("needs fx fy fz [mx my mz]");
      for (size_t i = 3; i < l.w.size(); ++i) f.value(i - 3) = l.num(i, "component");
      p.loads.push_back(f);
    } else if (cmd == "pressure" || cmd == "surface_load") {
      SurfaceLoad s;
      s.set = l.str(1, "element set");
      try {
        p.mesh.element_set(s.set);
      } catch (const Error &e) {
        l.fail(e.what());
      }
      s.pressure = cmd == "pressure";
      if (s.pressure)
        s.p = l.num(2, "p");
      else
        s.q = l.vec(2, "q");
      p.surface_loads.push_back(s);
    } else if (cmd == "analysis") {
      Analysis &a = p.analysis;
      const std::string &kind = l.str(1, "'static' or 'dynamic'");
      if (kind != "static" && kind != "dynamic") l.fail("kind '" + kind + "' not allowed (allowed: static dynamic)");
      a.dynamic = kind == "dynamic";
      const std::string &mode = l.str(2, "'linear' or 'nonlinear'");
      if (mode != "linear" && mode != "nonlinear") l.fail("mode '" + mode + "' not allowed (allowed: linear nonlinear)");
      a.nonlinear = mode == "nonlinear";
      for (size_t i = 3; i < l.w.size(); i += 2) {
        const std::string &k = l.w[i];
        if (k == "steps") a.steps = l.integer(i + 1, k);
        else if (k == "max_iter") a.max_iter = l.integer(i + 1, k);
        else if (k == "cutbacks") a.cutbacks = l.integer(i + 1, k);
        else if (k == "tangent_reuse") a.tangent_reuse = l.integer(i + 1, k);
        else if (k == "tol") a.tol = l.num(i + 1, k);
        else if (k == "dt") a.dt = l.num(i + 1, k);
        else if (k == "time") a.end_time = l.num(i + 1, k);
        else if (k == "ramp") a.ramp_time = l.num(i + 1, k);
        else if (k == "rho_inf") a.rho_inf = l.num(i + 1, k);
        else l.fail("unknown keyword '" + k + "' (allowed: steps max_iter tol cutbacks tangent_reuse dt time ramp rho_inf)");
      }
      if (a.steps < 1) l.fail("steps " + std::to_string(a.steps) + " not allowed: must be >= 1");
      if (a.max_iter < 1) l.fail("max_iter must be >= 1");
    } else if (cmd == "output") {
      p.output.prefix = l.str(1, "file prefix");
      for (size_t i = 2; i < l.w.size(); i += 2) {
        if (l.w[i] == "every") p.output.every = l.integer(i + 1, "every");
        else l.fail("unknown keyword '" + l.w[i] + "' (allowed: every)");
      }
      if (p.output.every < 1) l.fail("every must be >= 1");
    } else if (cmd == "partner") {
      // partner mode's lines (plates, heads, reactions, motion): read by shellfe/partner/partner_spec.h
      p.partner_commands.push_back({l.w, l.no, l.where});
    } else {
      l.fail("unknown command (allowed: material plate mesh nodeset elemset fix tie spring force pressure surface_load analysis output partner)");
    }
  }
  if (!have_material) throw Error(origin + ": no 'material' command (E, nu, thickness are required)");
  p.validate();
  return p;
}

Problem read_input(const std::string &path) {
  std::ifstream f(path);
  if (!f) throw Error("cannot open input file '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_input(ss.str(), path);
}

}  // namespace shellfe
