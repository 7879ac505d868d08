// snes_vs_newton: shellfe's two static drivers side by side in one run (bench/snes_driver/run.sh): the hand-written
// Newton (-shell_nonlinear newton) and PETSc's SNES (-shell_nonlinear snes), on the nonlinear benchmarks of
// tests/shellfe (benchmarks.h: Sze cantilever under end shear, with full and modified Newton; the end-moment roll-up
// into a full circle; the paper's plate with its head moved 15 mm and held in Z) and on partner-like sequences of
// small load changes (the cantilever's load raised in many consecutive solves of one step each, started from the
// last increment as the partner does, with full Newton and with the partner's modified Newton, tangent_reuse 100;
// and the same load in a quarter of the solves).
//
//   snes_vs_newton [-solves N (200)] [-case NAME (all)] [PETSc options for both drivers]
//
// Prints one line per case and driver: "snes_vs_newton case=... driver=... solves= newton_its= tangents=
// factorisations= ms_per_solve= rel_diff=" (rel_diff: the largest difference of any nodal displacement from the
// hand-written driver's in the same case, over all solves, relative to the largest displacement).
#include <petscksp.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "benchmarks.h"

namespace {

using namespace shelltest;

struct Driver {
  const char *name;
  std::vector<std::pair<const char *, const char *>> options;
};

struct Case {
  std::string name;
  Problem problem;
  // the solves of the case; returns the displacements after each solve and adds the iterations
  std::function<void(Solver &, std::vector<std::vector<Vec3>> &, int &, int &)> run;
};

Problem sze(int tangent_reuse) {
  Problem p = sze_cantilever(1, 4.0);
  p.analysis.steps = 10;
  p.analysis.tangent_reuse = tangent_reuse;
  p.analysis.max_iter = 60;
  return p;
}

void once(Solver &s, std::vector<std::vector<Vec3>> &u, int &its, int &solves) {
  its += s.solve_static().iterations;
  u.push_back(s.displacements());
  ++solves;
}

int run(int n_solves, const std::string &only) {
  const std::vector<Driver> drivers = {
      {"newton", {{"-shell_nonlinear", "newton"}}},
      // the SNES driver's defaults: shellfe's refresh hook and line search (full step with the take-back)
      {"snes", {{"-shell_nonlinear", "snes"}}},
      // PETSc's full step without the take-back (modified Newton cases only)
      {"snes_basic", {{"-shell_nonlinear", "snes"}, {"-shell_snes_linesearch_type", "basic"}}},
      // PETSc alone: its lag schedule and full step, neither refresh hook nor take-back (modified Newton cases only)
      {"snes_lag_only",
       {{"-shell_nonlinear", "snes"}, {"-shell_snes_lag_refresh", "0"}, {"-shell_snes_linesearch_type", "basic"}}},
      // PETSc's default line search for newtonls (backtracking on ||F||)
      {"snes_bt", {{"-shell_nonlinear", "snes"}, {"-shell_snes_linesearch_type", "bt"}}},
  };
  std::vector<Case> cases;
  cases.push_back({"sze_end_shear", sze(0), once});
  cases.push_back({"sze_end_shear_modified", sze(4), once});
  cases.push_back({"rollup_end_moment", end_moment_rollup(), [](Solver &s, std::vector<std::vector<Vec3>> &u, int &its, int &n) {
                     s.set_load_factor(0.5);
                     its += s.solve_static(10).iterations;
                     u.push_back(s.displacements());
                     s.set_load_factor(1.0);
                     its += s.solve_static(10).iterations;
                     u.push_back(s.displacements());
                     n += 2;
                   }});
  {
    Problem p = paper_plate(0.015, true, true);
    p.analysis.nonlinear = true;
    p.analysis.steps = 10;
    cases.push_back({"paper_plate_held", p, once});
  }
  auto sequence = [](int n_solves) {
    return [n_solves](Solver &s, std::vector<std::vector<Vec3>> &u, int &its, int &n) {
    for (int k = 1; k <= n_solves; ++k) {
      s.set_load_factor(double(k) / n_solves);
      s.predict(1.0);  // no-op without -shell_predictor (on with tangent_reuse > 0), as in the partner
      its += s.solve_static(1).iterations;
      u.push_back(s.displacements());
      ++n;
    }
    };
  };
  cases.push_back({"sequence_full_newton", sze(0), sequence(n_solves)});
  cases.push_back({"sequence_modified", sze(100), sequence(n_solves)});
  // the same load in a quarter of the solves: larger changes per solve, where a kept tangent overshoots
  cases.push_back({"sequence_modified_coarse", sze(100), sequence(std::max(n_solves / 4, 1))});

  // untimed warm-up of both drivers (PETSc's and the solver's first-call set-up, the events' registration)
  for (int k = 0; k < 2; ++k) {
    PetscCall(PetscOptionsSetValue(NULL, "-shell_nonlinear", drivers[k].options[0].second));
    Solver s(sze(0), PETSC_COMM_WORLD);
    s.set_load_factor(0.1);
    s.solve_static(1);
    PetscCall(PetscOptionsClearValue(NULL, "-shell_nonlinear"));
  }
  for (const Case &c : cases) {
    if (!only.empty() && c.name != only) continue;
    std::vector<std::vector<Vec3>> reference;
    for (const Driver &d : drivers) {
      const std::string dn = d.name;
      if ((dn == "snes_lag_only" || dn == "snes_basic") && c.problem.analysis.tangent_reuse == 0) continue;
      for (const auto &o : d.options) PetscCall(PetscOptionsSetValue(NULL, o.first, o.second));
      std::vector<std::vector<Vec3>> u;
      int its = 0, solves = 0;
      const int tan0 = petsc_event_count("ShellTangent"), lu0 = petsc_event_count("MatLUFactorNum");
      double wall = 0;
      try {
        Solver s(c.problem, PETSC_COMM_WORLD);
        const double t0 = MPI_Wtime();
        c.run(s, u, its, solves);
        wall = MPI_Wtime() - t0;
      } catch (const std::exception &e) {
        if (shelltest::rank() == 0)
          std::printf("snes_vs_newton case=%s driver=%s failed: %s\n", c.name.c_str(), d.name, e.what());
        for (const auto &o : d.options) PetscCall(PetscOptionsClearValue(NULL, o.first));
        continue;
      }
      for (const auto &o : d.options) PetscCall(PetscOptionsClearValue(NULL, o.first));
      if (reference.empty()) reference = u;
      double diff = 0, umax = 0;
      for (size_t k = 0; k < u.size() && k < reference.size(); ++k)
        for (size_t n = 0; n < u[k].size(); ++n) {
          diff = std::max(diff, (u[k][n] - reference[k][n]).cwiseAbs().maxCoeff());
          umax = std::max(umax, reference[k][n].cwiseAbs().maxCoeff());
        }
      if (shelltest::rank() == 0)
        std::printf("snes_vs_newton case=%s driver=%s solves=%d newton_its=%d tangents=%d factorisations=%d "
                    "ms_per_solve=%.3f rel_diff=%.2e\n",
                    c.name.c_str(), d.name, solves, its, petsc_event_count("ShellTangent") - tan0,
                    petsc_event_count("MatLUFactorNum") - lu0,
                    1e3 * wall / std::max(solves, 1), umax > 0 ? diff / umax : diff);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, "snes_vs_newton [-solves N] [PETSc options]\n"));
  PetscCall(PetscLogDefaultBegin());
  PetscInt n = 200;
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-solves", &n, NULL));
  char only[64] = "";
  PetscCall(PetscOptionsGetString(NULL, NULL, "-case", only, sizeof only, NULL));
  int rc = 0;
  try {
    rc = run((int)n, only);
  } catch (const std::exception &e) {
    std::fprintf(stderr, "ERROR: snes_vs_newton: %s\n", e.what());
    rc = 1;
  }
  PetscCall(PetscFinalize());
  return rc;
}
