// Helpers for the shellfe tests: PETSc initialisation for the GoogleTest executables (MPI is initialised by the
// shared main), meshes of curved benchmark shells, and node lookup.
#pragma once
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <functional>
#include <map>

#include "petsc_environment.h"
#include "shellfe/problem.h"
#include "shellfe/solver.h"

namespace shelltest {

using PetscEnvironment = dspile_test::PetscEnvironment;

// Builds a structured mesh of a mapped patch: node (i, j) at map(i / nu, j / nv), i.e. s, t in [0, 1].
// Nodes closer than tol to an existing one are merged (so patches can be glued). Returns the node ids grid.
inline std::vector<std::vector<int>> add_mapped_patch(shellfe::Mesh &m, int nu, int nv,
                                                      const std::function<Eigen::Vector3d(double, double)> &map,
                                                      double tol = 1e-9) {
  std::vector<std::vector<int>> id(nu + 1, std::vector<int>(nv + 1));
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) {
      const Eigen::Vector3d p = map(double(i) / nu, double(j) / nv);
      int found = -1;
      for (int k = 0; k < (int)m.nodes.size(); ++k)
        if ((m.nodes[k] - p).norm() < tol) {
          found = k;
          break;
        }
      if (found < 0) {
        found = (int)m.nodes.size();
        m.nodes.push_back(p);
      }
      id[i][j] = found;
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) m.quads.push_back({id[i][j], id[i + 1][j], id[i + 1][j + 1], id[i][j + 1]});
  return id;
}

// Node set of all nodes with pred(x) true.
inline std::vector<int> nodes_where(const shellfe::Mesh &m, const std::function<bool(const Eigen::Vector3d &)> &pred) {
  std::vector<int> ids;
  for (int k = 0; k < (int)m.nodes.size(); ++k)
    if (pred(m.nodes[k])) ids.push_back(k);
  return ids;
}

inline int nearest_node(const shellfe::Mesh &m, const Eigen::Vector3d &p) {
  int best = 0;
  for (int k = 1; k < (int)m.nodes.size(); ++k)
    if ((m.nodes[k] - p).norm() < (m.nodes[best] - p).norm()) best = k;
  return best;
}

inline void fix(shellfe::Problem &p, const std::string &set, std::initializer_list<int> dofs) {
  for (int d : dofs) p.prescribed.push_back({set, d, 0.0});
}

// Fixture of tests that run with both static drivers (the hand-written Newton and PETSc's SNES), selected through
// the options database as a user would: INSTANTIATE_TEST_SUITE_P(Drivers, SUITE, ::testing::Values("newton", "snes")).
class StaticDriverTest : public ::testing::TestWithParam<const char *> {
 protected:
  void SetUp() override { PetscOptionsSetValue(NULL, "-shell_nonlinear", GetParam()); }
  void TearDown() override { PetscOptionsClearValue(NULL, "-shell_nonlinear"); }
};

// How often the PETSc log event EVENT ran so far (main stage; 0 if unknown): factorisations, tangents, ...
inline int petsc_event_count(const char *event) {
  PetscLogEvent id;
  PetscEventPerfInfo info;
  if (PetscLogEventGetId(event, &id)) return 0;
  if (PetscLogEventGetPerfInfo(0, id, &info)) return 0;
  return info.count;
}

inline int rank() {
  int r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

}  // namespace shelltest
