// PETSc initialised once per GoogleTest program (MPI is initialised by the shared main, mpi_gtest_main.cpp):
//   static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new dspile_test::PetscEnvironment);
#pragma once
#include <gtest/gtest.h>
#include <petscsys.h>

namespace dspile_test {

class PetscEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { ASSERT_EQ(PetscInitializeNoArguments(), 0); }
  void TearDown() override { PetscFinalize(); }
};

}  // namespace dspile_test
