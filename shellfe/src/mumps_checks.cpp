// What shellfe knows about its default direct solver, MUMPS through PETSc: the meaning of the MUMPS error codes a
// failed factorisation leaves in INFOG(1) (so that the message says what went wrong instead of guessing "singular"),
// the one PETSc option that must not be combined with MUMPS (a PETSc fill-reducing ordering), and the threshold
// below which MUMPS's null-pivot detection (ICNTL(24) = 1, solver.cpp) calls a pivot null.
#include <algorithm>
#include <cstring>

#include "solver_detail.h"

namespace shellfe {
namespace detail {

std::string mumps_error_text(PetscInt infog1, PetscInt infog2) {
  const std::string code = "MUMPS INFOG(1) = " + std::to_string((long long)infog1) + ", INFOG(2) = " +
                           std::to_string((long long)infog2);
  switch (infog1) {
    case -10:
      return code + ": numerically singular matrix (missing supports?)";
    case -4:
      return code + ": the pivot order given to MUMPS (PERM_IN, ICNTL(7) = 1) is invalid at variable INFOG(2) "
                    "(a PETSc ordering, -shell_pc_factor_mat_ordering_type?)";
    case -8:
    case -9:
    case -11:
    case -12:
    case -14:
    case -15:
    case -17:
    case -20:
      return code + ": a MUMPS work array is too small (raise -shell_mat_mumps_icntl_14, the memory relaxation in "
                    "percent, MUMPS default 20)";
    case -13:
      return code + ": MUMPS could not allocate memory (INFOG(2) < 0: in millions of entries)";
    case -19:
      return code + ": the working memory allowed by -shell_mat_mumps_icntl_23 (MB) is too small";
    default:
      return code + " (see the MUMPS users' guide, INFOG(1))";
  }
}

namespace {
// The KSP's preconditioner if it is a MUMPS factorisation (LU or Cholesky), else nullptr; `what` names the caller
// in PETSc error messages.
PC mumps_factor_pc(KSP ksp, const char *what) {
  PC pc;
  PetscBool is_lu = PETSC_FALSE, is_chol = PETSC_FALSE;
  MatSolverType type = nullptr;
  petsc_check(KSPGetPC(ksp, &pc), (std::string(what) + " (KSPGetPC)").c_str());
  petsc_check(PetscObjectTypeCompare((PetscObject)pc, PCLU, &is_lu), (std::string(what) + " (PC type)").c_str());
  petsc_check(PetscObjectTypeCompare((PetscObject)pc, PCCHOLESKY, &is_chol), (std::string(what) + " (PC type)").c_str());
  if (!is_lu && !is_chol) return nullptr;
  petsc_check(PCFactorGetMatSolverType(pc, &type), (std::string(what) + " (PCFactorGetMatSolverType)").c_str());
  return type && std::strcmp(type, MATSOLVERMUMPS) == 0 ? pc : nullptr;
}
}  // namespace

void check_mumps_ordering(KSP ksp) {
  if (!mumps_factor_pc(ksp, "solver setup")) return;
  PetscBool set = PETSC_FALSE;
  char ordering[64] = "";
  petsc_check(PetscOptionsGetString(NULL, "shell_", "-pc_factor_mat_ordering_type", ordering, sizeof ordering, &set),
              "solver setup (options)");
  // 'external' lets MUMPS order (PETSc's default with MUMPS); 'natural' is the identity, its own inverse, and accepted
  if (!set || std::strcmp(ordering, MATORDERINGEXTERNAL) == 0 || std::strcmp(ordering, MATORDERINGNATURAL) == 0) return;
  // PETSc 3.18 hands its ordering to MUMPS as a given pivot order (PERM_IN, ICNTL(7) = 1) and, from the matrix's
  // block size, ICNTL(15) = -6 (MUMPS compresses the 6-dof node blocks). Together MUMPS stops in its analysis with
  // INFOG(1) = -4 (invalid PERM_IN), measured with every PETSc ordering (nd, rcm, qmd, 1wd) on plates with a
  // prescribed head dof, a tie or both, from 4 x 8 elements up (a plate that is only clamped was accepted); the
  // same order is accepted with ICNTL(15) = 0. Where it is accepted it is PETSc's row permutation, the inverse of
  // what PERM_IN means, and factorises with 2.7 times the factor entries and 7 times the operations of MUMPS's own
  // ordering (nd, 2 plates of 20 x 60 elements; doc/shellfe.md, "Linear solver").
  throw Error(std::string("-shell_pc_factor_mat_ordering_type ") + ordering +
              " is not allowed with the MUMPS solver: PETSc passes its ordering to MUMPS as a given pivot order, which "
              "MUMPS rejects for shellfe's plates with prescribed or tied dofs (INFOG(1) = -4, invalid PERM_IN) and "
              "which otherwise fills worse than MUMPS's own; allowed: no ordering option (MUMPS orders the matrix itself, "
              "-shell_mat_mumps_icntl_7 chooses how), 'external' or 'natural', or a PETSc ordering with "
              "-shell_pc_factor_mat_solver_type petsc");
}

// MUMPS calls a pivot null when its row is below CNTL(3) times the norm of the matrix it factorises, which it has
// scaled first (ICNTL(8) = 77: rows and columns equilibrated). MUMPS's own threshold for CNTL(3) = 0 is round-off
// level (2e-14 on the plate pair of 2 x 4800 elements), below the round-off left in the pivots of a truly singular
// shell stiffness: it found 1 of the 6 rigid-body modes of a free 0.5 mm plate of 4 x 8 elements, 0 of 6 at
// 20 x 60, and 0 of the 2 mechanisms of two plates pinned along an edge at any mesh from 2 x 4 to 40 x 120 (those
// were reported only through the residual check when the load happened to excite them). The smallest genuine
// pivots of a supported shell scale with the bending-to-membrane ratio (t / h)^2: with CNTL(3) raised, the well
// supported plate pair of in.hload (0.5 mm) first shows spurious null pivots at CNTL(3) = 1e-3 (none at 1e-4), and
// at 0.05 mm at 1e-5 (none at 1e-6), i.e. at about (t / h)^2 / 30; the drilling penalty does not move it (drill
// 1e-2 and 1e-5 alike). The rigid-body modes and mechanisms show from about 1e-8 (all of them, both mechanisms,
// up to 40 x 120 at 0.5 mm; 1 to 6 of the 6 free-plate modes). 1e-4 (t / h)^2 lies about two decades from both,
// with h the largest element side (the coarsest element has the smallest genuine pivots); at most 1e-5 for thick
// shells, where round-off, not bending, sets the scale.
double mumps_null_pivot_threshold(double thickness, double h_max) {
  if (!(h_max > 0)) return 1e-5;
  const double r = thickness / h_max;
  return std::min(1e-5, 1e-4 * r * r);
}

void set_mumps_null_pivot_threshold(KSP ksp, double cntl3) {
  PC pc = mumps_factor_pc(ksp, "null-pivot threshold");
  if (!pc) return;
  PetscBool user = PETSC_FALSE, mat_set = PETSC_FALSE, pmat_set = PETSC_FALSE;
  petsc_check(PetscOptionsHasName(NULL, "shell_", "-mat_mumps_cntl_3", &user), "null-pivot threshold (options)");
  if (user) return;  // the user's threshold: PETSc sets it at the analysis
  petsc_check(PCGetOperatorsSet(pc, &mat_set, &pmat_set), "null-pivot threshold (PCGetOperatorsSet)");
  if (!pmat_set) return;
  Mat F;
  // creates the factor if the PC has none yet; set before the first factorisation, the value persists
  petsc_check(PCFactorSetUpMatSolverType(pc), "null-pivot threshold (PCFactorSetUpMatSolverType)");
  petsc_check(PCFactorGetMatrix(pc, &F), "null-pivot threshold (PCFactorGetMatrix)");
  // a factor made here has no options prefix (PCSetUp would give it the PC's): without it the -shell_mat_mumps_...
  // options, ICNTL(24) among them, would not reach MUMPS
  const char *prefix = nullptr;
  petsc_check(PCGetOptionsPrefix(pc, &prefix), "null-pivot threshold (PCGetOptionsPrefix)");
  petsc_check(MatSetOptionsPrefix(F, prefix), "null-pivot threshold (MatSetOptionsPrefix)");
  petsc_check(MatMumpsSetCntl(F, 3, cntl3), "null-pivot threshold (MatMumpsSetCntl)");
}

}  // namespace detail
}  // namespace shellfe
