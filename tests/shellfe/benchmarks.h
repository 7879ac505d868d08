// Benchmark problems of doc/reference.md section 6, built in C++ (symmetric parts of the shells, as is standard).
#pragma once
#include "shell_test_util.h"

namespace shelltest {
using shellfe::Problem;
using namespace shellfe;

// Cantilever strip along x: length L, width b, thickness t, clamped at x = 0; tip node set "tip" (x = L).
inline Problem cantilever(double L, double b, double t, double E, double nu, int nx, int ny) {
  Problem p;
  p.section = {E, nu, t};
  PlateSpec s;
  s.name = "strip";
  s.length_u = L;
  s.length_v = b;
  s.nu = nx;
  s.nv = ny;
  add_plate(p.mesh, s);
  p.mesh.node_sets["root"] = p.mesh.node_sets["strip.u0"];
  p.mesh.node_sets["tip"] = p.mesh.node_sets["strip.u1"];
  p.clamp("root");
  return p;
}

// An end load on the cantilever's "tip" set: value on dof is the total, shared by the tip nodes.
inline void add_tip_load(Problem &p, int dof, double value) {
  NodalLoad f;
  f.set = "tip";
  f.total = true;
  f.value(dof) = value;
  p.loads.push_back(f);
}

// Sze, Liu & Lo 2004 (Finite Elem. Anal. Des. 40:1551) cantilever strip, geometrically nonlinear: L 10, b 1, t 0.1,
// E 1.2e6, nu 0, 16 x ny elements, total end shear P along z. Load steps and iteration limits are the caller's.
inline Problem sze_cantilever(int ny, double P) {
  Problem p = cantilever(10, 1, 0.1, 1.2e6, 0.0, 16, ny);
  p.analysis.nonlinear = true;
  add_tip_load(p, UZ, P);
  return p;
}

// End-moment roll-up of the same strip (20 x 1 elements, nonlinear): M = 2 pi E I / L (I = b t^3 / 12) bends it
// into a full circle, so the tip comes back to the root.
inline Problem end_moment_rollup() {
  const double L = 10, b = 1, t = 0.1, E = 1.2e6, I = b * t * t * t / 12;
  Problem p = cantilever(L, b, t, E, 0.0, 20, 1);
  p.analysis.nonlinear = true;
  add_tip_load(p, RY, 2 * M_PI * E * I / L);  // theta_y > 0 turns the strip toward -z
  return p;
}

// The paper's plate alone (test_nonlinear.cpp): 60 mm wide, 160 mm free height, 0.5 mm aluminium (E 7e10, nu 0.3),
// 6 x 16 elements in the y-z plane, clamped at the bottom (node set "pile.v0"), the head ("pile.v1") moved by d in X;
// guided: head rotation RY held; hold_z: head held in Z.
inline Problem paper_plate(double d, bool guided, bool hold_z) {
  Problem p;
  p.section = {7e10, 0.3, 5e-4};
  PlateSpec ps;  // plate in the y-z plane (normal x): u along y (width), v along z (height)
  ps.name = "pile";
  ps.axis_u = Eigen::Vector3d::UnitY();
  ps.axis_v = Eigen::Vector3d::UnitZ();
  ps.length_u = 0.06;
  ps.length_v = 0.16;
  ps.nu = 6;
  ps.nv = 16;
  add_plate(p.mesh, ps);
  p.clamp("pile.v0");
  p.prescribed.push_back({"pile.v1", UX, d});
  if (hold_z) p.prescribed.push_back({"pile.v1", UZ, 0.0});
  if (guided) p.prescribed.push_back({"pile.v1", RY, 0.0});
  return p;
}

// Scordelis-Lo roof, quarter model: x in [0, 25] (diaphragm at x = 0, mid-span at x = 25), angle 0 (crown) to
// 40 deg (free edge). n x n elements. Point of interest: mid-span free edge, set "A".
inline Problem scordelis_lo(int n) {
  const double R = 25, L2 = 25, phi = 40 * M_PI / 180;
  Problem p;
  p.section = {4.32e8, 0.0, 0.25};
  add_mapped_patch(p.mesh, n, n, [&](double s, double t) {
    const double a = t * phi;
    return Eigen::Vector3d(s * L2, R * std::sin(a), R * std::cos(a));
  });
  auto &m = p.mesh;
  m.node_sets["diaphragm"] = nodes_where(m, [](const Eigen::Vector3d &x) { return std::abs(x.x()) < 1e-9; });
  m.node_sets["midspan"] = nodes_where(m, [&](const Eigen::Vector3d &x) { return std::abs(x.x() - L2) < 1e-9; });
  m.node_sets["crown"] = nodes_where(m, [](const Eigen::Vector3d &x) { return std::abs(x.y()) < 1e-9; });
  m.node_sets["A"] = {nearest_node(m, Eigen::Vector3d(L2, R * std::sin(phi), R * std::cos(phi)))};
  std::vector<int> all(m.quads.size());
  for (size_t e = 0; e < all.size(); ++e) all[e] = (int)e;
  m.element_sets["roof"] = all;
  fix(p, "diaphragm", {UY, UZ});
  fix(p, "midspan", {UX, RY, RZ});
  fix(p, "crown", {UY, RX, RZ});
  SurfaceLoad g;
  g.set = "roof";
  g.pressure = false;
  g.q = Eigen::Vector3d(0, 0, -90);  // self weight 90 per unit area
  p.surface_loads.push_back(g);
  return p;
}

// Pinched cylinder with end diaphragms, octant: x in [0, 300] (x = 0 mid-length, x = 300 diaphragm), angle 0..90 deg
// from the loaded top generator (y = 0, z = R) to z = 0. Load P/4 = 0.25 radial inward at node "load".
inline Problem pinched_cylinder(int n) {
  const double R = 300, L2 = 300;
  Problem p;
  p.section = {3e6, 0.3, 3.0};
  add_mapped_patch(p.mesh, n, n, [&](double s, double t) {
    const double a = t * M_PI / 2;
    return Eigen::Vector3d(s * L2, R * std::sin(a), R * std::cos(a));
  });
  auto &m = p.mesh;
  m.node_sets["diaphragm"] = nodes_where(m, [&](const Eigen::Vector3d &x) { return std::abs(x.x() - L2) < 1e-9; });
  m.node_sets["sym_x"] = nodes_where(m, [](const Eigen::Vector3d &x) { return std::abs(x.x()) < 1e-9; });
  m.node_sets["sym_y"] = nodes_where(m, [](const Eigen::Vector3d &x) { return std::abs(x.y()) < 1e-9; });
  m.node_sets["sym_z"] = nodes_where(m, [](const Eigen::Vector3d &x) { return std::abs(x.z()) < 1e-6; });
  m.node_sets["load"] = {nearest_node(m, Eigen::Vector3d(0, 0, R))};
  fix(p, "diaphragm", {UY, UZ, RX});
  fix(p, "sym_x", {UX, RY, RZ});
  fix(p, "sym_y", {UY, RX, RZ});
  fix(p, "sym_z", {UZ, RX, RY});
  NodalLoad f;
  f.set = "load";
  f.value(UZ) = -0.25;
  p.loads.push_back(f);
  return p;
}

// The quarter hemispheres' shared part (x >= 0, y >= 0, radius R): symmetry on the planes x = 0 ("sym_x") and
// y = 0 ("sym_y"), and the unit radial pinch, outward at "Px" = (R, 0, 0) and inward at "Py" = (0, R, 0). The caller
// adds the support that removes the rigid vertical translation.
inline void add_quarter_symmetry_and_pinch(Problem &p, double R) {
  auto &m = p.mesh;
  m.node_sets["sym_x"] = nodes_where(m, [](const Eigen::Vector3d &x) { return std::abs(x.x()) < 1e-9; });
  m.node_sets["sym_y"] = nodes_where(m, [](const Eigen::Vector3d &x) { return std::abs(x.y()) < 1e-9; });
  m.node_sets["Px"] = {nearest_node(m, Eigen::Vector3d(R, 0, 0))};
  m.node_sets["Py"] = {nearest_node(m, Eigen::Vector3d(0, R, 0))};
  fix(p, "sym_x", {UX, RY, RZ});
  fix(p, "sym_y", {UY, RX, RZ});
  NodalLoad fx, fy;
  fx.set = "Px";
  fx.value(UX) = 1.0;
  fy.set = "Py";
  fy.value(UY) = -1.0;
  p.loads.push_back(fx);
  p.loads.push_back(fy);
}

// Closed pinched hemisphere, quarter model (x >= 0, y >= 0, z >= 0 with the pole on z): three cube-sphere patches
// of n x n elements each (equi-angular). Unit radial loads: outward at (R, 0, 0), inward at (0, R, 0)
// (full-model loads of 2, as in MacNeal & Harder 1985). Node sets "Px", "Py".
inline Problem hemisphere(int n) {
  const double R = 10;
  Problem p;
  p.section = {6.825e7, 0.3, 0.04};
  auto cube = [](double s) { return std::tan(s * M_PI / 4); };  // equi-angular spacing on a cube face
  auto onsphere = [&](Eigen::Vector3d c) { return Eigen::Vector3d(R * c.normalized()); };
  // faces x = 1, y = 1, z = 1 of the unit cube corner, oriented so that the normals point outward
  add_mapped_patch(p.mesh, n, n, [&](double s, double t) { return onsphere({1, cube(s), cube(t)}); });
  add_mapped_patch(p.mesh, n, n, [&](double s, double t) { return onsphere({cube(t), 1, cube(s)}); });
  add_mapped_patch(p.mesh, n, n, [&](double s, double t) { return onsphere({cube(s), cube(t), 1}); });
  auto &m = p.mesh;
  m.node_sets["pole"] = {nearest_node(m, Eigen::Vector3d(0, 0, R))};
  add_quarter_symmetry_and_pinch(p, R);
  fix(p, "pole", {UZ});  // removes the rigid vertical translation; the loads are self-equilibrated
  return p;
}

// Hemisphere with an 18-degree hole at the pole (MacNeal & Harder 1985, reference 0.094): latitude-longitude mesh
// of n x n planar trapezoids, quarter model with the same loads as above.
inline Problem hemisphere_with_hole(int n) {
  const double R = 10;
  Problem p;
  p.section = {6.825e7, 0.3, 0.04};
  add_mapped_patch(p.mesh, n, n, [&](double s, double t) {
    const double az = s * M_PI / 2, lat = t * 72.0 * M_PI / 180;
    return Eigen::Vector3d(R * std::cos(lat) * std::cos(az), R * std::cos(lat) * std::sin(az), R * std::sin(lat));
  });
  add_quarter_symmetry_and_pinch(p, R);
  fix(p, "Px", {UZ});
  return p;
}

}  // namespace shelltest
