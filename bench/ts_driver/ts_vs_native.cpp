// ts_vs_native: shellfe's two dynamic drivers side by side in one run (bench/ts_driver/run.sh): the hand-written
// generalized-alpha step (-shell_dynamic native) and PETSc's TS TSALPHA2 (-shell_dynamic ts), the same problem and
// steps for both, interleaved, each case and driver `-repeats R` times (times: the minimum). The problems: a cantilever
// strip 0.2 x 0.02 x 0.002 m (40 x 4 elements) and a cantilever plate 0.2 x 0.2 x 0.002 m (24 x 24 elements), aluminium
// (E 70 GPa, nu 0.3, rho 2700 kg/m^3), released from a static tip load, rho_inf 0.8, dt = 1/80 of the strip's
// first period; linear, and co-rotational with a tip deflection of about 0.1 of the length.
//
//   ts_vs_native [-steps N (100)] [-repeats R (3)] [-case NAME (all)] [PETSc options for both drivers]
//
// Prints one line per case and driver: "ts_vs_native case=... driver=... steps= newton_its= factorisations=
// ms_per_step= rel_diff=" (rel_diff: the largest difference of any nodal displacement from the hand-written
// driver's in the same case, over all steps, relative to the largest displacement).
#include <petscksp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "benchmarks.h"

namespace {

using namespace shelltest;

struct Case {
  std::string name;
  Problem problem;
};

Problem released(double b, int nx, int ny, bool nonlinear) {
  const double L = 0.2, t = 0.002, E = 7e10;
  Problem p = cantilever(L, b, t, E, 0.3, nx, ny);
  p.density = 2700;
  p.analysis.nonlinear = nonlinear;
  p.analysis.rho_inf = 0.8;
  const double EI = E * b * t * t * t / 12;
  add_tip_load(p, UZ, (nonlinear ? 0.02 : 0.001) * 3 * EI / (L * L * L));  // P L^3 / (3 E I) = 20 mm / 1 mm
  return p;
}

struct Result {
  int its = 0, factorisations = 0;
  double ms = 1e300;
  std::vector<std::vector<Vec3>> u;
};

Result run_case(const Case &c, const char *driver, int steps, double dt) {
  Result r;
  PetscOptionsSetValue(NULL, "-shell_dynamic", driver);
  Solver s(c.problem, PETSC_COMM_WORLD);
  PetscOptionsClearValue(NULL, "-shell_dynamic");
  s.solve_static(c.problem.analysis.nonlinear ? 4 : 1);
  s.set_load_factor(0.0);
  const int lu0 = petsc_event_count("MatLUFactorNum");
  const double t0 = MPI_Wtime();
  for (int k = 0; k < steps; ++k) {
    r.its += s.advance(dt).iterations;
    r.u.push_back(s.displacements());
  }
  r.ms = 1e3 * (MPI_Wtime() - t0) / steps;
  r.factorisations = petsc_event_count("MatLUFactorNum") - lu0;
  return r;
}

}  // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, "ts_vs_native [-steps N] [-repeats R] [-case NAME] [PETSc options]\n"));
  PetscCall(PetscLogDefaultBegin());
  PetscInt steps = 100, repeats = 3;
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-repeats", &repeats, NULL));
  char only[64] = "";
  PetscCall(PetscOptionsGetString(NULL, NULL, "-case", only, sizeof only, NULL));
  int rc = 0;
  try {
    const double L = 0.2, b = 0.02, t = 0.002, E = 7e10, rho = 2700;
    const double f1 = 1.875104 * 1.875104 / (2 * M_PI * L * L) * std::sqrt(E * (b * t * t * t / 12) / (rho * b * t));
    const double dt = 1 / f1 / 80;
    const std::vector<Case> cases = {{"strip_40x4_linear", released(0.02, 40, 4, false)},
                                     {"strip_40x4_nonlinear", released(0.02, 40, 4, true)},
                                     {"plate_24x24_linear", released(0.2, 24, 24, false)},
                                     {"plate_24x24_nonlinear", released(0.2, 24, 24, true)}};
    const char *drivers[] = {"native", "ts"};
    for (const Case &c : cases) {
      if (*only && c.name != only) continue;
      Result best[2];
      for (int rep = 0; rep < repeats; ++rep)
        for (int k = 0; k < 2; ++k) {
          Result r = run_case(c, drivers[k], (int)steps, dt);
          if (rep == 0) best[k] = r;
          best[k].ms = std::min(best[k].ms, r.ms);
        }
      double diff = 0, umax = 0;
      for (size_t k = 0; k < best[0].u.size(); ++k)
        for (size_t n = 0; n < best[0].u[k].size(); ++n) {
          diff = std::max(diff, (best[1].u[k][n] - best[0].u[k][n]).cwiseAbs().maxCoeff());
          umax = std::max(umax, best[0].u[k][n].cwiseAbs().maxCoeff());
        }
      for (int k = 0; k < 2; ++k)
        if (rank() == 0)
          std::printf("ts_vs_native case=%s driver=%s steps=%d newton_its=%d factorisations=%d ms_per_step=%.3f "
                      "rel_diff=%.1e\n",
                      c.name.c_str(), drivers[k], (int)steps, best[k].its, best[k].factorisations, best[k].ms,
                      k == 0 ? 0.0 : diff / umax);
    }
  } catch (const std::exception &e) {
    std::fprintf(stderr, "ERROR: ts_vs_native: %s\n", e.what());
    rc = 1;
  }
  PetscCall(PetscFinalize());
  return rc;
}
