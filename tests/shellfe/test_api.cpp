// Partner API (used by the coupling layer) and the input readers: partner forces equal the same problem load,
// set_prescribed moves a head, a general quad-mesh file gives the same answer as the plate generator, and the
// keyword input reproduces the C++-built problem.
#include <random>
#include <cstdio>
#include <fstream>

#include "benchmarks.h"
#include "shellfe/input.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

static double max_diff(const std::vector<Vec3> &a, const std::vector<Vec3> &b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}

TEST(ShellApi, PartnerForcesEqualProblemLoads) {
  for (bool nl : {false, true}) {
    Problem p = cantilever(1, 0.1, 0.01, 1e9, 0.3, 10, 2);
    p.analysis.nonlinear = nl;
    Problem q = p;
    NodalLoad f;
    f.set = "tip";
    f.value = (Vec6() << 0.1, 0, -1, 0, 0.05, 0).finished();
    q.loads.push_back(f);
    Solver a(p, PETSC_COMM_WORLD), b(q, PETSC_COMM_WORLD);
    std::vector<double> f6(6 * a.num_nodes(), 0.0), f3(3 * a.num_nodes(), 0.0);
    for (int n : a.node_set("tip")) {
      for (int c = 0; c < 6; ++c) f6[6 * n + c] = f.value(c);
      for (int c = 0; c < 3; ++c) f3[3 * n + c] = f.value(c);
    }
    a.set_external_forces(f6, 6);
    a.solve_static(3);
    b.solve_static(3);
    EXPECT_LT(max_diff(a.displacements(), b.displacements()), 1e-12 * std::abs(b.displacements()[a.node_set("tip")[0]].z()));
    // the reaction balances the applied load
    const Vec6 r = a.reaction("root");
    EXPECT_NEAR(r(UZ), -3 * -1.0, 1e-8);
    // 3 components per node: only the forces; replaces the previous partner forces
    a.set_external_forces(f3, 3);
    a.solve_static(3);
    EXPECT_NEAR(a.reaction("root")(RY) * 0 + a.reaction("root")(UZ), 3.0, 1e-8);
  }
  Solver s(cantilever(1, 0.1, 0.01, 1e9, 0.3, 2, 1), PETSC_COMM_WORLD);
  EXPECT_THROW(s.set_external_forces(std::vector<double>(5, 0.0), 3), Error);
  EXPECT_THROW(s.set_prescribed("tip", UX, 1.0), Error);  // tip has no prescribed ux
  EXPECT_THROW(s.reaction("nothere"), Error);
}

TEST(ShellApi, PrescribedHeadDisplacementSteps) {
  Problem p = cantilever(0.16, 0.06, 5e-4, 7e10, 0.3, 8, 3);
  p.prescribed.push_back({"tip", UX, 0.0});
  p.prescribed.push_back({"tip", RY, 0.0});
  p.analysis.nonlinear = true;
  Solver s(p, PETSC_COMM_WORLD);
  double prev = 0;
  for (int k = 1; k <= 3; ++k) {
    s.set_prescribed("tip", UX, 0.005 * k);  // total value, as the coupling layer sets it each interval
    s.solve_static(1);
    for (int n : s.node_set("tip")) EXPECT_NEAR(s.positions()[n].x() - s.reference_coordinates()[n].x(), 0.005 * k, 1e-14);
    const double F = s.reaction("tip")(UX);
    EXPECT_GT(F, prev);
    prev = F;
  }
}

// The quad-mesh text format: the plate written as a mesh file gives the same displacements as the generator.
TEST(ShellApi, QuadMeshFileMatchesGenerator) {
  Problem g = cantilever(1, 0.1, 0.01, 1e9, 0.3, 6, 2);
  const char *path = "shellfe_api_test.mesh";
  if (rank() == 0) {
    std::ofstream f(path);
    f.precision(17);
    f << "# cantilever written by the test\nnodes " << g.mesh.nodes.size() << "\n";
    for (size_t i = 0; i < g.mesh.nodes.size(); ++i)
      f << i + 1 << " " << g.mesh.nodes[i].x() << " " << g.mesh.nodes[i].y() << " " << g.mesh.nodes[i].z() << "\n";
    f << "quads " << g.mesh.quads.size() << "\n";
    for (size_t e = 0; e < g.mesh.quads.size(); ++e)
      f << 100 + e << " " << g.mesh.quads[e][0] + 1 << " " << g.mesh.quads[e][1] + 1 << " " << g.mesh.quads[e][2] + 1 << " "
        << g.mesh.quads[e][3] + 1 << "\n";
    for (const char *set : {"root", "tip"}) {
      f << "nodeset " << set << " " << g.mesh.node_sets[set].size() << "\n";
      for (int n : g.mesh.node_sets[set]) f << n + 1 << " ";
      f << "\n";
    }
    f << "elemset all " << g.mesh.quads.size() << "\n";
    for (size_t e = 0; e < g.mesh.quads.size(); ++e) f << 100 + e << "\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const std::string input = std::string("material E 1e9 nu 0.3 thickness 0.01\nmesh ") + path +
                            "\nfix root clamp\nforce tip total 0 0 -1\npressure all 10\nanalysis static linear\n";
  Problem m = parse_input(input);
  ASSERT_EQ(m.mesh.nodes.size(), g.mesh.nodes.size());
  add_tip_load(g, UZ, -1);
  std::vector<int> all(g.mesh.quads.size());
  for (size_t e = 0; e < all.size(); ++e) all[e] = (int)e;
  g.mesh.element_sets["all"] = all;
  SurfaceLoad sl;
  sl.set = "all";
  sl.p = 10;
  g.surface_loads.push_back(sl);
  Solver a(g, PETSC_COMM_WORLD), b(m, PETSC_COMM_WORLD);
  a.solve_static();
  b.solve_static();
  EXPECT_LT(max_diff(a.displacements(), b.displacements()), 1e-14);
  EXPECT_GT(std::abs(a.displacements()[a.node_set("tip")[0]].z()), 1e-3);
}

// Interface springs: a cantilever with a spring k at the tip under tip load P deflects P / (k + 3 E I / L^3)
// (beam theory, nu = 0); with an anchor u0 the spring pulls toward u0.
TEST(ShellApi, InterfaceSpringsAtTheTip) {
  const double L = 1, b = 0.1, t = 0.01, E = 1e9, I = b * t * t * t / 12, kb = 3 * E * I / (L * L * L);
  for (bool nl : {false, true}) {
    Problem p = cantilever(L, b, t, E, 0.0, 20, 1);
    p.analysis.nonlinear = nl;
    Solver s(p, PETSC_COMM_WORLD);
    const auto &tip = s.node_set("tip");
    std::vector<double> k(3 * s.num_nodes(), 0.0), u0(3 * s.num_nodes(), 0.0), f(3 * s.num_nodes(), 0.0);
    const double ks = 2 * kb, P = -1e-3;  // small load: linear regime also for the co-rotational run
    for (int n : tip) {
      k[3 * n + 2] = ks / tip.size();
      f[3 * n + 2] = P / tip.size();
    }
    s.set_interface_springs(k, u0);
    s.set_external_forces(f, 3);
    s.solve_static(1);
    double w = 0;
    for (int n : tip) w += s.displacements()[n].z() / tip.size();
    const double ref = P / (ks + kb);
    if (rank() == 0) std::printf("tip spring (%s): w = %.6e, beam %.6e (%.3f %%)\n", nl ? "nonlinear" : "linear", w, ref, 100 * (w / ref - 1));
    EXPECT_NEAR(w / ref, 1.0, 0.01);
    // anchor at w_a, no load: w = ks w_a / (ks + kb)
    for (int n : tip) u0[3 * n + 2] = 0.002;
    s.set_interface_springs(k, u0);
    s.set_external_forces(std::vector<double>(3 * s.num_nodes(), 0.0), 3);
    s.solve_static(1);
    w = 0;
    for (int n : tip) w += s.displacements()[n].z() / tip.size();
    EXPECT_NEAR(w / (ks * 0.002 / (ks + kb)), 1.0, 0.01);
  }
}

// Modified Newton across solves whose interface springs change (the coupled run's exchanges: contacts open and
// close, so the springs change at every exchange): the kept tangent, refreshed with the new springs on the last
// element tangents (-shell_tangent_spring_refresh, on by default), must reach the equilibrium that full Newton
// reaches from the same loads and springs. A cantilever bent to a tip deflection of about a fifth of its length
// (geometrically nonlinear), springs on every node in z with a pattern that changes at each of 12 solves (a third
// of them off), the tip load rising by 2 % per solve. Full Newton is the other driver of the same equations; both
// converge to tol 1e-8 on the residual, so their states must agree to about that (1e-6 of the largest
// displacement).
TEST(ShellApi, SpringRefreshReachesFullNewtonsEquilibrium) {
  const double L = 1, b = 0.1, t = 0.01, E = 1e9, I = b * t * t * t / 12, kb = 3 * E * I / (L * L * L);
  Problem p = cantilever(L, b, t, E, 0.0, 20, 1);
  p.analysis.nonlinear = true;
  Problem pm = p, pf = p;
  pm.analysis.tangent_reuse = 100;  // modified Newton: tangent kept across solves, spring refresh on
  pf.analysis.tangent_reuse = 0;    // full Newton
  Solver sm(pm, PETSC_COMM_WORLD), sf(pf, PETSC_COMM_WORLD);
  const int N = sm.num_nodes();
  const auto &tip = sm.node_set("tip");
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double worst = 0, wmax = 0;
  for (int solve = 0; solve < 12; ++solve) {
    std::vector<double> k(3 * N, 0.0), u0(3 * N, 0.0), f(3 * N, 0.0);
    for (int n = 0; n < N; ++n) {
      const double r = uni(rng);
      k[3 * n + 2] = r < 1.0 / 3 ? 0.0 : 0.2 * kb * r / N;  // a third of the contacts open
    }
    const double P = -6.0 * (1 + 0.02 * solve);
    for (int n : tip) f[3 * n + 2] = P / tip.size();
    for (Solver *s : {&sm, &sf}) {
      s->set_interface_springs(k, u0);
      s->set_external_forces(f, 3);
      s->solve_static(1);
    }
    double d = 0;
    for (int n = 0; n < N; ++n) {
      d = std::max(d, (sm.displacements()[n] - sf.displacements()[n]).norm());
      wmax = std::max(wmax, sf.displacements()[n].norm());
    }
    worst = std::max(worst, d);
  }
  if (rank() == 0) std::printf("spring refresh: largest state difference %.3e m, largest displacement %.3e m\n", worst, wmax);
  EXPECT_GT(wmax, 0.15 * L);  // the nonlinear regime the test claims
  EXPECT_LT(worst, 1e-6 * wmax);
}

// Element set by box: a pressure on the elements below a height loads only that part of the plate. A clamped plate
// of 1 x 2 (plate axis u = z) with 32 x 4 elements and the pressure on the lower quarter (z in [0, 0.5]) must have
// a root reaction of p times that area (statics), and the upper plate part must carry no load, so a cantilever with
// the pressure q on [0, a] only has the tip rotation of q a^3 / (6 E I) per unit width (beam theory, nu = 0) for
// every point above a. (8 element rows in the loaded part: the A/4 lumping of the pressure alone is 10 % off the
// distributed-load tip deflection with 2 rows, a discretisation error of the load, not of the element set.)
TEST(ShellApi, ElementSetByBoxLoadsPartOfAPlate) {
  const std::string input =
      "material E 1e9 nu 0 thickness 0.01\n"
      "plate p origin 0 0 0 axis_u 0 0 1 axis_v 0 1 0 size 2 1 divisions 32 4\n"
      "elemset low box -1 1 -1 2 -1 0.5\n"
      "fix p.u0 clamp\npressure low 10\nanalysis static linear\n";
  Problem m = parse_input(input);
  ASSERT_EQ(m.mesh.element_set("low").size(), 32u);  // 8 element rows of 4
  Solver s(m, PETSC_COMM_WORLD);
  s.solve_static();
  const Vec6 r = s.reaction("p.u0");
  // u x v = z x y = -x: pressure acts along +x, so the root reaction is -p A in x
  EXPECT_NEAR(r(UX), -10 * 0.5 * 1.0, 1e-8);  // to the linear solver's tolerance, as the other reaction checks
  // above the loaded part the plate is straight: the tip deflection is w(a) + theta(a) (L - a)
  const double EI = 1e9 * 0.01 * 0.01 * 0.01 / 12, q = 10, a = 0.5, L = 2;
  const double w_a = q * a * a * a * a / (8 * EI), th_a = q * a * a * a / (6 * EI);
  const double w_tip = s.displacements()[s.node_set("p.u1")[0]].x();
  EXPECT_NEAR(w_tip, w_a + th_a * (L - a), 0.02 * (w_a + th_a * (L - a)));
  EXPECT_THROW(parse_input("material E 1e9 nu 0 thickness 0.01\n"
                           "plate p origin 0 0 0 axis_u 0 0 1 axis_v 0 1 0 size 2 1 divisions 8 4\n"
                           "elemset none box 5 6 5 6 5 6\n"),
               Error);
}
