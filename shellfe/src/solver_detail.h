// Private to shellfe/src: what the files of shellfe::Solver (solver.cpp, constraints.cpp, loads.cpp, assembly.cpp,
// linear_solver.cpp, nonlinear_driver.cpp, dynamic_driver.cpp, state_io.cpp) share and callers must not see.
#pragma once
#include <petscsys.h>

#include <cmath>
#include <string>
#include <vector>

#include "shellfe/solver.h"

namespace shellfe {
namespace detail {

// Turns a PETSc error code into a shellfe::Error at the boundary between PETSc-style and C++ code.
inline void petsc_check(PetscErrorCode ierr, const char *what) {
  if (ierr) throw Error(std::string("PETSc call failed in ") + what + " (error code " + std::to_string((int)ierr) + ")");
}

inline double norm2(const std::vector<double> &v) {
  double s = 0;
  for (double a : v) s += a * a;
  return std::sqrt(s);
}

// Events for -log_view (bench/fe_exchange): the element loop for the internal force alone and for the tangent with
// its assembly; the factorisation and the solves are PETSc's own events (MatLUFactorNum, MatSolve). Registered
// once by the first Solver (solver.cpp), used by the assembly (assembly.cpp).
extern PetscLogEvent ev_force, ev_tangent;

}  // namespace detail

// Generalized-alpha coefficients and the start-of-step state (Chung & Hulbert 1993, J. Appl. Mech. 60:371): set by
// advance (dynamic_driver.cpp), read by the Newton iteration (nonlinear_driver.cpp).
struct Solver::Dynamic {
  double dt, am, af, beta, gamma;
  const std::vector<double> *v0, *a0, *fint0, *fe0;
};

}  // namespace shellfe
