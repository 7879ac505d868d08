// shellfe: command-line driver of the shell solver.
//   usage: [mpirun -np N] shellfe INPUT [PETSc options]            standalone: static ramp or dynamic analysis
//          shellfe -in INPUT -partner [PETSc options]             structure partner of fix shell/couple
//          shellfe -partner [PETSc options]                       MPMD partner that receives its input (and more
//                                                                 options) from fix shell/couple's args
// Standalone it reads the keyword input (doc/shellfe.md), runs the static ramp or the dynamic analysis and writes
// VTK/CSV output. In partner mode (spawned by `fix shell/couple partner spawn`, or the second application of an
// MPMD launch) it connects to the DEM side, runs PETSc on its own ranks only and answers the coupling protocol
// (doc/coupling_protocol.md) with the plates, heads and reactions of the input's `partner` commands.
#include <petscsys.h>

#include <cstdio>
#include <cstring>
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include "shellfe/input.h"
#include "shellfe/output.h"
#include "shellfe/solver.h"
#include "launch.h"
#include "shellfe_partner.h"
#include "stop_signals.h"
#include "structure_input.h"
#include "structure_server.h"

// Constrained and tied node sets, in input order (the columns of the reaction CSV).
static std::vector<std::string> constrained_sets(const shellfe::Problem &p) {
  std::vector<std::string> sets;
  std::set<std::string> seen;
  for (auto &c : p.prescribed)
    if (seen.insert(c.set).second) sets.push_back(c.set);
  for (auto &t : p.ties)
    for (auto &n : {t.master, t.slave})
      if (seen.insert(n).second) sets.push_back(n);
  return sets;
}

static int run(const char *path) {
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  shellfe::Problem p = shellfe::read_input(path);
  // A standalone run of a partner input: its `partner` lines are checked and its heads held where they are.
  shellfe::prescribe_heads(p, shellfe::read_partner_spec(p).heads);
  shellfe::Solver s(p, PETSC_COMM_WORLD);
  PetscBool verbose = PETSC_FALSE;
  PetscOptionsHasName(NULL, "shell_", "-monitor", &verbose);
  s.set_verbose(verbose);
  const std::vector<std::string> sets = constrained_sets(p);  // for the reaction CSV
  std::unique_ptr<shellfe::OutputWriter> out;
  if (!p.output.prefix.empty()) out.reset(new shellfe::OutputWriter(p.output.prefix, sets, PETSC_COMM_WORLD));
  if (rank == 0)
    std::printf("shellfe: %d nodes, %zu elements, %s %s analysis\n", s.num_nodes(), p.mesh.quads.size(),
                p.analysis.nonlinear ? "nonlinear (co-rotational)" : "linear", p.analysis.dynamic ? "dynamic" : "static");
  const double t0 = MPI_Wtime();
  int written = 0;
  if (out) out->write(s, 0.0), ++written;
  if (!p.analysis.dynamic) {
    const int n = p.analysis.steps;
    for (int k = 1; k <= n; ++k) {
      s.set_load_factor(double(k) / n);
      shellfe::SolveInfo info = s.solve_static(1);
      if (rank == 0)
        std::printf("shellfe: step %d/%d load factor %.4g: %d Newton iteration(s), residual %.3e, KSP %s\n", k, n,
                    double(k) / n, info.iterations, info.residual, info.ksp_reason.c_str());
      if (out && (k % p.output.every == 0 || k == n)) out->write(s, double(k) / n);
    }
  } else {
    const auto &a = p.analysis;
    const int n = (int)std::ceil(a.end_time / a.dt - 1e-9);
    for (int k = 1; k <= n; ++k) {
      const double t = k * a.dt;
      s.set_load_factor(a.ramp_time > 0 ? std::min(1.0, t / a.ramp_time) : 1.0);
      shellfe::SolveInfo info = s.advance(a.dt);
      if (rank == 0 && verbose)
        std::printf("shellfe: t = %.6g: %d Newton iteration(s), KSP %s\n", t, info.iterations, info.ksp_reason.c_str());
      if (out && (k % p.output.every == 0 || k == n)) out->write(s, t);
    }
  }
  const double t1 = MPI_Wtime();
  if (rank == 0) {
    std::printf("shellfe: solved in %.3f s\n", t1 - t0);
    for (const auto &set : sets) {
      const shellfe::Vec6 r = s.reaction(set);
      std::printf("shellfe: reaction %s: F = (%.6g, %.6g, %.6g) M = (%.6g, %.6g, %.6g)\n", set.c_str(), r(0), r(1), r(2),
                  r(3), r(4), r(5));
    }
    // displacement extremes, for quick checks from scripts
    const auto u = s.displacements();
    double m[3] = {0, 0, 0};
    for (auto &v : u)
      for (int c = 0; c < 3; ++c)
        if (std::abs(v(c)) > std::abs(m[c])) m[c] = v(c);
    std::printf("shellfe: max displacement ux %.8g uy %.8g uz %.8g\n", m[0], m[1], m[2]);
  }
  return 0;
}

// A partner that could not be built (bad input): it refuses the handshake, so the DEM side stops with this
// message (fix shell/couple prints what the partner said) instead of a bare MPI abort.
class RefusingPartner : public dspile::coupling::StructurePartner {
 public:
  explicit RefusingPartner(std::string why) : why_(std::move(why)) {}
  dspile::coupling::ShellMesh mesh() override { throw shellfe::Error(why_); }
  void set_forces(std::int64_t, const std::vector<double> &, const std::vector<double> &) override {}
  void advance(std::int64_t, double) override {}
  std::vector<double> positions() override { return {}; }
  std::vector<double> velocities() override { return {}; }
  std::array<double, 3> reaction(const std::string &) override { return {{0, 0, 0}}; }

 private:
  std::string why_;
};

// The input's `output PREFIX every k` in partner mode: the state after every k-th exchange (time = DEM time since
// the coupling started), the same files as a standalone run.
class WritingPartner : public shellfe::ShellfePartner {
 public:
  WritingPartner(const shellfe::Problem &p, MPI_Comm comm) : ShellfePartner(p, comm), every_(p.output.every) {
    if (p.output.prefix.empty()) return;
    out_.reset(new shellfe::OutputWriter(p.output.prefix, constrained_sets(p), comm));
    out_->write(solver(), 0.0);
  }
  void advance(std::int64_t step, double dt) override {
    const double t0 = MPI_Wtime();
    ShellfePartner::advance(step, dt);
    solve_time_ += MPI_Wtime() - t0;
    ++exchanges_;
    if (out_ && exchanges_ % every_ == 0) out_->write(solver(), time()), written_ = exchanges_;
  }
  void finish() override {
    if (out_ && written_ != exchanges_) out_->write(solver(), time());  // the last state, as a standalone run does
    int rank;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    // bench/coupling_overhead.sh reads this line: the FE share of the DEM side's wait per exchange
    if (rank == 0 && exchanges_ > 0)
      std::printf("shellfe partner: %d exchanges, FE solves %.3f s (%.3f ms per exchange)\n", exchanges_,
                  solve_time_, 1000.0 * solve_time_ / exchanges_);
  }

 private:
  std::unique_ptr<shellfe::OutputWriter> out_;
  int every_ = 1, exchanges_ = 0, written_ = 0;
  double solve_time_ = 0;  // [s] wall time in ShellfePartner::advance (the solves)
};

// Partner mode: the coupled run. Returns the exit status (0: the DEM side shut the session down cleanly).
// The input is the file `path`, or (path == nullptr) the one the DEM side sent.
static int run_partner(const char *path, const dspile::coupling::StructureInput &sent, MPI_Comm local, MPI_Comm inter) {
  int rank;
  MPI_Comm_rank(local, &rank);
  // The DEM side bounds its own waits (fix shell/couple timeout); this bound only ends an orphaned partner.
  const double timeout_s = 3600.0;
  std::unique_ptr<WritingPartner> partner;
  shellfe::Problem p;
  shellfe::PartnerSpec spec;
  try {
    p = path ? shellfe::read_input(path) : shellfe::parse_input(sent.text, sent.origin);
    // -shell_output_prefix P replaces the input's `output` prefix: a partner restored from a checkpoint
    // (inputs/include/hload_resume.in) starts a new series and must not overwrite the first run's files
    char prefix[PETSC_MAX_PATH_LEN];
    PetscBool prefix_set = PETSC_FALSE;
    if (PetscOptionsGetString(NULL, "shell_", "-output_prefix", prefix, sizeof prefix, &prefix_set) != 0)
      throw shellfe::Error("cannot read the option -shell_output_prefix");
    if (prefix_set) {
      if (p.output.prefix.empty()) throw shellfe::Error("-shell_output_prefix given, but the input has no `output` line");
      p.output.prefix = prefix;
    }
    spec = shellfe::read_partner_spec(p);
    shellfe::prescribe_heads(p, spec.heads);  // the reaction CSV's columns include the heads, as standalone
    partner.reset(new WritingPartner(p, local));
  } catch (const std::exception &e) {  // shellfe errors are collective
    if (rank == 0) std::fprintf(stderr, "ERROR: shellfe partner: %s\n", e.what());
    RefusingPartner refuse(std::string("shellfe partner: ") + e.what());
    dspile::coupling::serve_structure(refuse, inter, local, timeout_s);
    return 1;
  }
  if (rank == 0)
    std::printf("shellfe partner: %d nodes, %zu plate(s), %zu head motion(s), %s %s analysis\n",
                partner->solver().num_nodes(), spec.plates.size(), spec.heads.size(),
                p.analysis.nonlinear ? "nonlinear (co-rotational)" : "linear", p.analysis.dynamic ? "dynamic" : "static");
  return dspile::coupling::serve_structure(*partner, inter, local, timeout_s);
}

// Finds `-partner` and `-in FILE` in the command line (and removes them, so PETSc does not see them).
static bool take_partner_args(int &argc, char **argv, const char **in) {
  bool partner = false;
  int k = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-partner") == 0) {
      partner = true;
    } else if (std::strcmp(argv[i], "-in") == 0 && i + 1 < argc) {
      *in = argv[++i];
    } else {
      argv[k++] = argv[i];
    }
  }
  argc = k;
  argv[argc] = nullptr;
  return partner;
}

static int main_partner(int argc, char **argv, const char *in) {
  MPI_Init(&argc, &argv);
  dspile::coupling::StructureConnection c = dspile::coupling::structure_connect();
  int rank;
  MPI_Comm_rank(c.local, &rank);
  if (c.inter == MPI_COMM_NULL || (in == nullptr && c.spawned)) {
    if (rank == 0)
      std::fprintf(stderr, "ERROR: shellfe: %s\n",
                   c.inter != MPI_COMM_NULL
                       ? "-partner needs '-in INPUT' when spawned (usage: shellfe -in INPUT -partner [PETSc options])"
                       : "-partner: not started by a DEM application (neither spawned by fix shell/couple "
                         "nor part of an MPMD launch)");
    MPI_Finalize();
    return 1;
  }
  // MPMD without -in: the DEM side sends the input once it has written it (fix shell/couple partner mpmd args).
  dspile::coupling::StructureInput sent;
  if (in == nullptr) {
    try {
      sent = dspile::coupling::receive_structure_input(c.inter, c.local);
    } catch (const std::exception &e) {
      if (rank == 0) std::fprintf(stderr, "ERROR: shellfe partner: %s\n", e.what());
      MPI_Comm_free(&c.inter);
      MPI_Comm_free(&c.local);
      MPI_Finalize();
      return 1;
    }
  }
  PETSC_COMM_WORLD = c.local;  // MPMD: PETSc on the structure's ranks only (must precede PetscInitialize)
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, NULL, "shellfe -in INPUT -partner [PETSc options]\n");
  if (ierr) {
    MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
  // The options sent with the input come after the command line's, so they win where both name one.
  if (in == nullptr && PetscOptionsInsertString(NULL, sent.options.c_str()) != 0) MPI_Abort(MPI_COMM_WORLD, 1);
  // The DEM side decides when a coupled run ends (coupling/stop_signals.h): on a batch system's SIGTERM its
  // checkpoint asks this partner for its state, then shuts it down. PETSc's handler would abort the job instead.
  dspile::coupling::ignore_stop_signals();
  const int rc = run_partner(in, sent, c.local, c.inter);
  dspile::coupling::default_stop_signals();  // served and written: nothing left to protect
  PetscFinalize();
  if (rc == 0 && c.spawned) MPI_Comm_disconnect(&c.inter);
  // MPMD: the split communicator and the intercommunicator are ours to free (valgrind, bench/soak.sh: PETSc's
  // attribute on the never-freed local communicator was 72 bytes definitely lost)
  if (!c.spawned && c.inter != MPI_COMM_NULL) MPI_Comm_free(&c.inter);
  if (c.local != MPI_COMM_WORLD && c.local != MPI_COMM_NULL) MPI_Comm_free(&c.local);
  MPI_Finalize();
  return rc;
}

int main(int argc, char **argv) {
  const char *in = nullptr;
  if (take_partner_args(argc, argv, &in)) return main_partner(argc, argv, in);
  PetscCall(PetscInitialize(&argc, &argv, NULL, "shellfe INPUT [PETSc options]\n"));
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  int rc = 0;
  if (argc < 2 || argv[1][0] == '-') {
    if (rank == 0) std::fprintf(stderr, "ERROR: shellfe: usage: shellfe INPUT [PETSc options]\n");
    rc = 1;
  } else {
    try {
      rc = run(argv[1]);
    } catch (const std::exception &e) {
      // shellfe errors are collective (every rank holds the same data and takes the same decisions)
      if (rank == 0) std::fprintf(stderr, "ERROR: shellfe: %s\n", e.what());
      rc = 1;
    }
  }
  PetscCall(PetscFinalize());
  return rc;
}
