// fix shell/couple with shellfe itself as the (in-process) partner, through the test adapter ShellfePartner:
//  - grains on a thin clamped plate whose contacts are ~1e3 times stiffer than the plate: without the interface
//    stiffness the staggered exchange is unstable, with it the plate settles under exactly the grains' weight and
//    its deflection is shellfe's static answer to the forces sent; the early deflection converges as the coupling
//    interval shrinks;
//  - a plate with no sand, base clamped, head pushed in X at constant velocity, exchanged every 10 DEM steps, ends
//    exactly where shellfe alone puts it after the same load steps (node positions of the LIGGGHTS mesh and the
//    head reaction reported through the protocol, bit for bit).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "atom.h"
#include "fix_mesh_surface.h"
#include "fix_shell_couple.h"
#include "inprocess_transport.h"
#include "lammps.h"
#include "lammps_session.h"
#include "modify.h"
#include "sheet_pile_problem.h"
#include "shellfe_partner.h"
#include "tri_mesh.h"

namespace cpl = dspile::coupling;
using dspile_test::LammpsSession;
using dspile_test::ShellfePartner;

namespace {

auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new dspile_test::PetscEnvironment);

// One sheet pile, sand on its -X side (sheet_pile_problem.h).
shellfe::Problem pile_problem() { return dspile_test::sheet_pile_problem(4, 8); }

// A clamped square aluminium plate, 20 x 20 mm, 0.1 mm thick (centre stiffness a few N/m), under a layer of 64
// grains with contacts of 1e4 N/m: the contacts are ~1e3 times stiffer than the plate.
shellfe::Problem thin_plate() {
  shellfe::Problem p;
  p.section = {7e10, 0.3, 1e-4};
  shellfe::PlateSpec s;
  s.name = "base";
  s.origin = Eigen::Vector3d(0, 0, -0.5e-4);
  s.length_u = 0.02;
  s.length_v = 0.02;
  s.nu = 8;
  s.nv = 8;
  shellfe::add_plate(p.mesh, s);
  for (const char *e : {"base.u0", "base.u1", "base.v0", "base.v1"}) p.clamp(e);
  return p;
}

// The start of both inputs: a box (region block `box`, in m) with atom types 1 (grains) and 2 (the plate's wall),
// hooke/stiffness contacts of stiffness k [N/m] normal and tangential, damping gamma [kg/s] normal and tangential,
// friction 0.5, and the DEM step dt [s].
std::string hooke_box_script(const char *box, double k, double gamma, double dt) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"(units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
region box block %s units box
create_box 2 box
neighbor 0.0005 bin
neigh_modify delay 0
fix kn all property/global kn peratomtypepair 2 %g %g %g %g
fix kt all property/global kt peratomtypepair 2 %g %g %g %g
fix gn all property/global gamman peratomtypepair 2 %g %g %g %g
fix gt all property/global gammat peratomtypepair 2 %g %g %g %g
fix mu all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
pair_style gran model hooke/stiffness tangential history
pair_coeff * *
timestep %.17g
)",
                box, k, k, k, k, k, k, k, k, gamma, gamma, gamma, gamma, gamma, gamma, gamma, gamma, dt);
  return buf;
}

struct GrainsOnPlate {
  std::vector<double> fz;       // sent vertical force after each chunk [N]
  std::vector<double> w_centre;  // plate centre deflection after each chunk [m]
  std::vector<double> forces;   // last nodal forces
  int atoms = 0;
};

const double kGrainWeight = 64 * 2500 * 4.0 / 3.0 * M_PI * 1e-9 * 9.81;  // 64 grains of 2 mm [N]

GrainsOnPlate grains_on_thin_plate(int every, const std::string &stiffness, int chunks, int chunk_steps) {
  ShellfePartner partner(thin_plate(), {{"base", +1}}, {"base.u0"}, {}, PETSC_COMM_WORLD);
  cpl::register_inprocess_partner("thin", &partner);
  GrainsOnPlate out;
  {
    LammpsSession s(MPI_COMM_WORLD, /*verbose=*/true);
    char buf[512];
    s.commands(hooke_box_script("-0.001 0.021 -0.001 0.021 -0.005 0.02", 1e4, 2000, 2e-6));
    std::snprintf(buf, sizeof buf,
                  "fix cpl all shell/couple partner inprocess thin every %d interface_stiffness %s stl_prefix thin_", every,
                  stiffness.c_str());
    s.command(buf);
    s.commands(R"(fix base all mesh/surface/stress file thin_base.stl type 2
fix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes base
lattice sc 0.002 origin 0.5 0.5 0.5
region grains block 0.003 0.017 0.003 0.017 0.0009 0.0015 units box
create_atoms 1 region grains
set atom * diameter 0.002 density 2500
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere)");
    LAMMPS_NS::Modify *m = s.lmp()->modify;
    std::snprintf(buf, sizeof buf, "run %d", chunk_steps);
    for (int c = 0; c < chunks; ++c) {
      s.command(buf);
      auto *fc = dynamic_cast<LAMMPS_NS::FixShellCouple *>(m->fix[m->find_fix("cpl")]);
      out.fz.push_back(fc->compute_vector(2));
      out.w_centre.push_back(partner.solver().displacements()[40].z());  // node (4, 4) of the 9 x 9 grid
      out.forces = fc->last_forces();
    }
    out.atoms = static_cast<int>(s.lmp()->atom->natoms);
  }
  cpl::unregister_inprocess_partner("thin");
  return out;
}

}  // namespace

TEST(ShellfePartner, InterfaceStiffnessMakesTheStaggeredExchangeStable) {
  // Without the interface stiffness the quasi-static plate answers the last forces and overshoots: the force on
  // the plate swings far from the grains' weight (this is the instability of doc/reference.md section 7).
  const GrainsOnPlate bare = grains_on_thin_plate(10, "none", 12, 250);
  double swing = 0;
  for (double f : bare.fz) swing = std::max(swing, std::fabs(f + kGrainWeight));
  std::printf("no interface stiffness: max |Fz + W| = %.3g W\n", swing / kGrainWeight);
  EXPECT_GT(swing, 0.5 * kGrainWeight);

  // With the contacts' stiffness in the plate's tangent (shellfe interface springs anchored at the sent state) the
  // grains settle and the plate carries exactly their weight; its deflection is shellfe's static answer under the
  // nodal forces it was sent.
  // Both the fixed contact stiffness and the secant estimate |F_n| / overlap of each contact.
  for (const char *stiffness : {"contact 1e4 1e4", "secant 1"}) {
    SCOPED_TRACE(stiffness);
    const GrainsOnPlate stab = grains_on_thin_plate(10, stiffness, 12, 250);
    std::printf("interface_stiffness %s: Fz = %.10g N, weight %.10g N, centre deflection %.6g m\n", stiffness,
                stab.fz.back(), kGrainWeight, stab.w_centre.back());
    EXPECT_EQ(stab.atoms, 64);
    for (std::size_t c = 0; c < stab.fz.size(); ++c)
      std::printf("  step %zu: (Fz + W) / W = %.3g\n", 250 * (c + 1), (stab.fz[c] + kGrainWeight) / kGrainWeight);
    // Settled from step 1500 on (the history printed above decays in magnitude, to ~1e-4 W).
    for (std::size_t c = 5; c < stab.fz.size(); ++c)
      EXPECT_NEAR(stab.fz[c], -kGrainWeight, 1e-3 * kGrainWeight) << "chunk " << c;
    shellfe::Solver alone(thin_plate(), PETSC_COMM_WORLD);
    alone.set_external_forces(stab.forces, 3);
    alone.solve_static(1);
    const double w_alone = alone.displacements()[40].z();
    EXPECT_LT(w_alone, 0.0);
    EXPECT_NEAR(stab.w_centre.back(), w_alone, 1e-3 * std::fabs(w_alone));
  }
}

TEST(ShellfePartner, SettledStateConvergesAsTheCouplingIntervalShrinks) {
  // The same stabilised run with intervals of 40, 20, 10 and 5 DEM steps: the plate's centre deflection early in
  // the settling (after 1000 steps) converges as the interval shrinks (successive differences fall).
  std::vector<double> w;
  for (int every : {40, 20, 10, 5}) w.push_back(grains_on_thin_plate(every, "contact 1e4 1e4", 1, 1000).w_centre.back());
  std::printf("centre deflection at step 1000: every 40 %.8g, 20 %.8g, 10 %.8g, 5 %.8g m\n", w[0], w[1], w[2], w[3]);
  const double d1 = std::fabs(w[0] - w[1]), d2 = std::fabs(w[1] - w[2]), d3 = std::fabs(w[2] - w[3]);
  EXPECT_LT(d2, d1);
  EXPECT_LT(d3, d2);
}

TEST(ShellfePartner, PlateWithoutSandReproducesShellfeAlone) {
  const double v = 1.0, dt = 1e-6;  // head velocity [m/s], DEM step [s]
  const int every = 10, steps = 500;
  ShellfePartner partner(pile_problem(), {{"pile", -1}}, {"pile.v1", "pile.v0"}, {{"pile.v1", shellfe::UX, v}},
                         PETSC_COMM_WORLD);
  cpl::register_inprocess_partner("shellfe", &partner);
  {
    LammpsSession s(MPI_COMM_WORLD, /*verbose=*/true);
    char buf[256];
    s.commands(hooke_box_script("-0.01 0.07 -0.01 0.07 -0.01 0.17", 100, 1, dt));
    std::snprintf(buf, sizeof buf, "fix cpl all shell/couple partner inprocess shellfe every %d stl_prefix shellfe_test_", every);
    s.command(buf);
    s.commands(R"(fix pile all mesh/surface/stress file shellfe_test_pile.stl type 2
fix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes pile
create_atoms 1 single 0.005 0.03 0.08 units box
set atom * diameter 0.002 density 2500
fix nve all nve/sphere)");
    std::snprintf(buf, sizeof buf, "run %d", steps);
    s.command(buf);

    // shellfe alone, the same load steps: head at v t_k, one static step each (t_k summed interval by interval,
    // as the exchanges report it).
    shellfe::Solver alone(pile_problem(), PETSC_COMM_WORLD);
    double t = 0;
    for (int k = 1; k <= steps / every; ++k) {
      t += every * dt;
      alone.set_prescribed("pile.v1", shellfe::UX, v * t);
      alone.solve_static(1);
    }
    EXPECT_EQ(partner.time(), t);
    const std::vector<double> face = ShellfePartner::contact_face(alone, partner.offsets());
    EXPECT_EQ(partner.positions(), face);
    // The head moved by v t (mid-surface), and the plate bent (the middle moved, less than the head).
    const double u_head = v * steps * dt;
    for (int n : alone.node_set("pile.v1")) EXPECT_NEAR(alone.displacements()[n].x(), u_head, 1e-15);

    // The LIGGGHTS mesh: every node copy is exactly at shellfe's contact face.
    LAMMPS_NS::Modify *m = s.lmp()->modify;
    auto *fm = dynamic_cast<LAMMPS_NS::FixMeshSurface *>(m->fix[m->find_fix("pile")]);
    auto *fc = dynamic_cast<LAMMPS_NS::FixShellCouple *>(m->fix[m->find_fix("cpl")]);
    LAMMPS_NS::TriMesh *mesh = fm->triMesh();
    int found_all = 0;
    for (int i = 0; i < mesh->sizeLocal() + mesh->sizeGhost(); ++i)
      for (int j = 0; j < 3; ++j) {
        double x[3];
        mesh->node(i, j, x);
        bool found = false;
        for (std::size_t q = 0; q < face.size() / 3 && !found; ++q)
          found = x[0] == face[3 * q] && x[1] == face[3 * q + 1] && x[2] == face[3 * q + 2];
        found_all += found;
        EXPECT_TRUE(found) << "element " << i << " node " << j;
      }
    EXPECT_EQ(found_all, 3 * 64);  // 32 quads -> 64 triangles
    // Head and base reactions through the protocol equal shellfe's, and balance (no sand: nothing else loads it).
    const shellfe::Vec6 rh = alone.reaction("pile.v1"), rb = alone.reaction("pile.v0");
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(fc->compute_vector(6 + d), rh(d));
      EXPECT_EQ(fc->compute_vector(9 + d), rb(d));
      EXPECT_NEAR(rh(d) + rb(d), 0.0, 1e-9 * std::abs(rh(0)));
    }
    // Cantilever with a lateral head displacement and free head rotation: F = 3 EI u / L^3, between the beam value
    // (E b t^3 / 12) and the plate-strip value (E / (1 - nu^2) b t^3 / 12).
    const double I = 0.06 * 5e-4 * 5e-4 * 5e-4 / 12, L3 = 0.16 * 0.16 * 0.16;
    EXPECT_GT(rh(0), 0.99 * 3 * 7e10 * I * u_head / L3);
    EXPECT_LT(rh(0), 1.01 * 3 * 7e10 / (1 - 0.09) * I * u_head / L3);
    std::printf("head displacement %.3g m, head reaction %.6g N (x)\n", u_head, rh(0));
    // Nothing was sent: no sand.
    for (double f : fc->last_forces()) EXPECT_EQ(f, 0.0);
  }
  cpl::unregister_inprocess_partner("shellfe");
}
