// Shared by the shellfe-partner tests (test_shellfe_partner.cpp, test_partner_restart.cpp): one sheet pile of the
// paper's specimen size (60 mm wide, 160 mm high, aluminium 0.5 mm; doc/reference.md section 1), mid-surface at
// x = 30 mm, normal +X; base (pile.v0) clamped, head (pile.v1) with a prescribed ux for the partner to drive.
#pragma once
#include "petsc_environment.h"
#include "shellfe/mesh.h"
#include "shellfe/problem.h"

namespace dspile_test {

// div_w x div_h elements across the width and along the height.
inline shellfe::Problem sheet_pile_problem(int div_w, int div_h) {
  shellfe::Problem p;
  p.section = {7e10, 0.3, 5e-4};
  p.density = 2700;  // kg/m^3, used by dynamic analyses only
  shellfe::PlateSpec s;
  s.name = "pile";
  s.origin = Eigen::Vector3d(0.03, 0, 0);
  s.axis_u = Eigen::Vector3d::UnitY();
  s.axis_v = Eigen::Vector3d::UnitZ();
  s.length_u = 0.06;
  s.length_v = 0.16;
  s.nu = div_w;
  s.nv = div_h;
  shellfe::add_plate(p.mesh, s);
  p.clamp("pile.v0");
  p.prescribed.push_back({"pile.v1", shellfe::UX, 0.0});
  return p;
}

}  // namespace dspile_test
